//! Mesh–mesh clearance below a bound: the distance between two meshes when it is below
//! `bound`, else some value ≥ `bound` — what certified validation asks (`enough`: a state
//! farther than that certifies its whole interval), with no detection pass before it.
//!
//! Mechanisms, each measured in `bench/results/omplapp-2026-12-18e.md`:
//! - **the bound prunes from the start**: the branch and bound begins with `best = bound`,
//!   so a pair of nodes whose volumes are `bound` apart is never descended; the validator's
//!   rejection test of a motion's endpoint asks with a bound of ~1e-9 and costs what a
//!   detection query costs;
//! - **warm start**: the leaf pair that was nearest in the last query of this mesh (kept in
//!   the mesh, see [`super::TriMesh`]'s hint) is measured first, so `best` is tight before
//!   the descent (the validator asks states along one motion, one after another);
//! - **crossings at the leaves**: [`tri_tri_gap_sq`] answers 0 for crossing triangles, so
//!   the query is exact in collision too and needs no detection pass first (solid meshes
//!   add their containment test when the surfaces are apart).
//!
//! The answer is a pure function of the poses and the bound (the hint only reorders work):
//! exact below the bound, `bound` itself when the meshes are at least that far apart.
//! Cost: one pass over the node pairs nearer than the current best; O(log n) pairs for
//! meshes far apart, O(k) for k triangle pairs within the bound.

use super::tree::{box_gap, child_pairs, Mover};
use super::TriMesh;
use crate::collide::triangle::tri_tri_gap_sq;
use crate::collide::Pose;

/// The distance between `a` at `pa` and `b` at `pb` when below `bound` (0 when they touch,
/// cross or, solid, contain one another), else `bound` (any value ≥ `bound` is a valid
/// answer to the caller; this one is deterministic).
pub(crate) fn mesh_mesh_clearance(a: &TriMesh, pa: &Pose, b: &TriMesh, pb: &Pose, bound: f64) -> f64 {
    let rel = pa.inv_mul(pb);
    let d = nearest_below(a, b, &rel, bound);
    if d > 0.0 && (a.solid || b.solid) {
        let inside = (a.solid
            && a.contains_point(rel.transform_point(b.vertices[b.triangles[0][0] as usize])))
            || (b.solid && b.contains_point(rel.inv_mul_point(a.vertices[a.triangles[0][0] as usize])));
        if inside {
            return 0.0;
        }
    }
    d
}

/// The least triangle–triangle distance (crossings 0) between `a` and `b` (at `rel` in a's
/// frame) when below `bound`, else `bound`; reads and updates `a`'s warm-start hint.
pub(crate) fn nearest_below(a: &TriMesh, b: &TriMesh, rel: &Pose, bound: f64) -> f64 {
    let bound = if bound.is_nan() { f64::INFINITY } else { bound.max(0.0) };
    let r = glam::DMat3::from_quat(rel.rotation);
    let (to_a, to_b) = (Mover::new(rel, &r), Mover::new(&rel.inv_mul(&Pose::IDENTITY), &r.transpose()));
    let (oa, ob) = (a.obbs(), b.obbs());
    let eps = 1e-12 * (1.0 + (a.nodes[0].hi - a.nodes[0].lo).max_element());
    let mut best = bound;
    let mut arg = None;
    // Warm start: the last nearest pair, if it still names triangles of these meshes.
    if let Some((ka, kb)) = a.hint.get().filter(|&(ka, kb)| ka < a.len() && kb < b.len()) {
        let vb = b.corners[kb].map(|p| to_a.point(p));
        if let Some(d2) = tri_tri_gap_sq(&a.corners[ka], &vb, best, eps) {
            // Within eps is touching, as detection counts it.
            best = if d2 <= eps * eps { 0.0 } else { d2.sqrt() };
            arg = Some((ka, kb));
        }
    }
    if best == 0.0 {
        return 0.0;
    }
    // Lower bounds of a node pair: each AABB re-boxed in the other's frame, and the oriented
    // boxes' separating-axis gap; the largest is kept.
    let gap = |i: usize, j: usize| {
        let (na, nb) = (&a.nodes[i], &b.nodes[j]);
        let (lo, hi) = to_a.boxed(nb.lo, nb.hi);
        let (lo2, hi2) = to_b.boxed(na.lo, na.hi);
        let g = box_gap(na.lo, na.hi, lo, hi).max(box_gap(nb.lo, nb.hi, lo2, hi2));
        let (x, y) = (&oa[i], &ob[j]);
        g.max(x.gap(to_a.point(y.c), &(r * y.axes), y.e))
    };
    let g0 = gap(0, 0);
    let mut stack: Vec<(u32, u32, f64)> = Vec::with_capacity(64);
    if g0 < best {
        stack.push((0, 0, g0));
    }
    while let Some((i, j, g)) = stack.pop() {
        if g >= best {
            continue;
        }
        let (i, j) = (i as usize, j as usize);
        let (na, nb) = (a.nodes[i], b.nodes[j]);
        if na.count > 0 && nb.count > 0 {
            let (sa, sb) = (na.start as usize, nb.start as usize);
            for jb in sb..sb + nb.count as usize {
                let vb = b.corners[jb].map(|p| to_a.point(p));
                let (cb, rb) = b.balls[jb];
                let cb = to_a.point(cb);
                for ia in sa..sa + na.count as usize {
                    let (ca, ra) = a.balls[ia];
                    let u = cb - ca;
                    let len = u.length();
                    if len - ra - rb >= best {
                        continue;
                    }
                    let va = &a.corners[ia];
                    // The gap of the two triangles' shadows on the line of their centres.
                    let hi_a = va[0].dot(u).max(va[1].dot(u)).max(va[2].dot(u));
                    let lo_b = vb[0].dot(u).min(vb[1].dot(u)).min(vb[2].dot(u));
                    if lo_b - hi_a >= best * len {
                        continue;
                    }
                    if let Some(d2) = tri_tri_gap_sq(va, &vb, best, eps) {
                        best = if d2 <= eps * eps { 0.0 } else { d2.sqrt() };
                        arg = Some((ia, jb));
                        if best == 0.0 {
                            a.hint.set(ia, jb);
                            return 0.0;
                        }
                    }
                }
            }
            continue;
        }
        let [near, far] = child_pairs(&na, &nb, i, j, gap);
        // The nearer pair popped first, so the bound tightens early.
        if far.1 < best {
            stack.push((far.0 .0 as u32, far.0 .1 as u32, far.1));
        }
        if near.1 < best {
            stack.push((near.0 .0 as u32, near.0 .1 as u32, near.1));
        }
    }
    if let Some((ka, kb)) = arg {
        a.hint.set(ka, kb);
    }
    best
}

/// The warm-start hint of a mesh: the leaf positions (this mesh's, the other's) of the pair
/// that was nearest in its last clearance query, or none. Shared by every thread that
/// queries the mesh (a relaxed atomic: any value is a sound hint, only the work changes).
#[derive(Debug)]
pub(crate) struct Hint(std::sync::atomic::AtomicU64);

impl Hint {
    const NONE: u64 = u64::MAX;

    pub(crate) fn new() -> Self {
        Hint(std::sync::atomic::AtomicU64::new(Self::NONE))
    }

    fn get(&self) -> Option<(usize, usize)> {
        let v = self.0.load(std::sync::atomic::Ordering::Relaxed);
        (v != Self::NONE).then_some(((v >> 32) as usize, (v & 0xffff_ffff) as usize))
    }

    fn set(&self, ka: usize, kb: usize) {
        let v = ((ka as u64) << 32) | (kb as u64 & 0xffff_ffff);
        self.0.store(v, std::sync::atomic::Ordering::Relaxed);
    }
}

impl Clone for Hint {
    fn clone(&self) -> Self {
        Hint::new()
    }
}
