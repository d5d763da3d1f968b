//! The queries on meshes that the dispatchers call: mesh–convex and mesh–mesh detection
//! (first hit ends it; a solid mesh also contains, by ray parity), and their distances by
//! nearest-first branch and bound over the trees (box gaps, oriented-box gaps, triangle
//! balls and shadows as lower bounds; GJK or the exact triangle–triangle distance at the
//! leaves). Cost: O(log n + k) for k candidate triangles (pairs, for two meshes).

use super::tree::{box_gap, child_pairs, leaf_pairs, Mover};
use super::TriMesh;
use crate::collide::gjk::{gjk_distance, gjk_intersects};
use crate::collide::triangle::{tri_box as triangle_box, tri_support, tri_tri, tri_tri_distance_sq};
use crate::collide::{Pose, Shape};
use glam::DVec3;

impl TriMesh {
    /// Whether point `p` (mesh frame) is inside the closed mesh: the parity of the crossings
    /// of a ray from p (a fixed irrational direction, so edges and vertices are not hit in
    /// practice).
    pub fn contains_point(&self, p: DVec3) -> bool {
        let d = DVec3::new(0.577_350_269_189_625_8, 0.577_350_269_189_625_8, 0.577_350_269_189_625_7)
            .normalize()
            + DVec3::new(1e-3, 2e-3, 0.0);
        let d = d.normalize();
        let mut crossings = 0usize;
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let n = self.nodes[i];
            if !ray_box(p, d, n.lo, n.hi) {
                continue;
            }
            if n.count > 0 {
                for &t in &self.order[n.start as usize..(n.start + n.count) as usize] {
                    if ray_triangle(p, d, &self.triangle(t as usize)) {
                        crossings += 1;
                    }
                }
            } else {
                stack.push(n.start as usize);
                stack.push(n.start as usize + 1);
            }
        }
        crossings % 2 == 1
    }
}

fn ray_box(o: DVec3, d: DVec3, lo: DVec3, hi: DVec3) -> bool {
    let inv = d.recip();
    let (t1, t2) = ((lo - o) * inv, (hi - o) * inv);
    let tmin = t1.min(t2).max_element().max(0.0);
    let tmax = t1.max(t2).min_element();
    tmin <= tmax
}

/// Möller–Trumbore: does the ray o + t d, t > 0, cross the triangle?
fn ray_triangle(o: DVec3, d: DVec3, v: &[DVec3; 3]) -> bool {
    let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return false;
    }
    let inv = 1.0 / det;
    let s = o - v[0];
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let q = s.cross(e1);
    let w = d.dot(q) * inv;
    if w < 0.0 || u + w > 1.0 {
        return false;
    }
    e2.dot(q) * inv > 0.0
}

/// The box of `shape` at `pose` expressed in a frame `frame` (both world poses).
fn box_in(frame: &Pose, shape: &Shape, pose: &Pose) -> (DVec3, DVec3) {
    let b = crate::collide::aabb(shape, &frame.inv_mul(pose));
    (b.lo, b.hi)
}

/// Mesh at `pm` against a convex shape at `ps`.
pub(crate) fn mesh_convex(m: &TriMesh, pm: &Pose, s: &Shape, ps: &Pose) -> bool {
    let rel = pm.inv_mul(ps); // the shape in the mesh's frame
    let (lo, hi) = box_in(pm, s, ps);
    let size = (hi - lo).max_element();
    let eps = 1e-12 * (1.0 + size);
    let support_s = |d: DVec3| rel.transform_point(s.local_support(rel.rotation.conjugate() * d));
    let hit = if let Shape::Cuboid { half_extents } = *s {
        // Separating axes in the box's frame.
        let e = DVec3::from_array(half_extents);
        let inv = rel.rotation.conjugate();
        m.any_in_box(lo, hi, |t| {
            let v = t.map(|p| inv * (p - rel.translation));
            triangle_box(&v, e, eps)
        })
    } else {
        m.any_in_box(lo, hi, |v| {
            gjk_intersects(|d| tri_support(v, d), support_s, v[0] - rel.translation, eps)
        })
    };
    hit || (m.solid && m.contains_point(rel.translation))
}

/// Two meshes.
pub(crate) fn mesh_mesh(a: &TriMesh, pa: &Pose, b: &TriMesh, pb: &Pose) -> bool {
    let rel = pa.inv_mul(pb); // b's frame in a's
    let eps = 1e-12 * (1.0 + (a.nodes[0].hi - a.nodes[0].lo).max_element());
    if leaf_pairs(a, b, &rel, |_, va, _, vb| tri_tri(va, vb, eps)) {
        return true;
    }
    // No surfaces cross: one may still lie inside the other.
    (a.solid && a.contains_point(rel.transform_point(b.vertices[b.triangles[0][0] as usize])))
        || (b.solid && b.contains_point(rel.inv_mul_point(a.vertices[a.triangles[0][0] as usize])))
}

/// Mesh–convex distance: branch and bound over the tree, nearer boxes first, pruned by the
/// gap between boxes; GJK on candidate triangles. 0 when they touch (or, solid, contain).
pub(crate) fn mesh_convex_distance(m: &TriMesh, pm: &Pose, s: &Shape, ps: &Pose) -> f64 {
    mesh_convex_clearance(m, pm, s, ps, f64::INFINITY)
}

/// [`mesh_convex_distance`] when below `bound`, else `bound`: triangles whose boxes are
/// `bound` away are never measured.
pub(crate) fn mesh_convex_clearance(m: &TriMesh, pm: &Pose, s: &Shape, ps: &Pose, bound: f64) -> f64 {
    if mesh_convex(m, pm, s, ps) {
        return 0.0;
    }
    nearest_to_convex_below(m, pm, s, ps, bound).0.min(bound)
}

/// The least triangle–shape distance and the leaf position of that triangle (no solid
/// containment, no early exit on contact).
pub(crate) fn nearest_to_convex(m: &TriMesh, pm: &Pose, s: &Shape, ps: &Pose) -> (f64, usize) {
    nearest_to_convex_below(m, pm, s, ps, f64::INFINITY)
}

/// [`nearest_to_convex`] with the search bounded by `bound` (`bound` and position 0 when no
/// triangle is nearer).
fn nearest_to_convex_below(m: &TriMesh, pm: &Pose, s: &Shape, ps: &Pose, bound: f64) -> (f64, usize) {
    let rel = pm.inv_mul(ps);
    let (lo, hi) = box_in(pm, s, ps);
    let support_s = |d: DVec3| rel.transform_point(s.local_support(rel.rotation.conjugate() * d));
    let (mut best, mut arg) = (if bound.is_nan() { f64::INFINITY } else { bound }, 0);
    let mut stack = vec![0usize];
    while let Some(i) = stack.pop() {
        let n = m.nodes[i];
        if box_gap(n.lo, n.hi, lo, hi) >= best {
            continue;
        }
        if n.count > 0 {
            let st = n.start as usize;
            for (k, v) in m.corners[st..st + n.count as usize].iter().enumerate() {
                let d = gjk_distance(|d| tri_support(v, d), support_s, v[0] - rel.translation);
                if d < best {
                    (best, arg) = (d, st + k);
                }
            }
        } else {
            let (l, r) = (m.nodes[n.start as usize], m.nodes[n.start as usize + 1]);
            let (gl, gr) = (box_gap(l.lo, l.hi, lo, hi), box_gap(r.lo, r.hi, lo, hi));
            // Nearer child last, so it is popped first.
            if gl <= gr {
                stack.push(n.start as usize + 1);
                stack.push(n.start as usize);
            } else {
                stack.push(n.start as usize);
                stack.push(n.start as usize + 1);
            }
        }
    }
    (best, arg)
}

/// The least triangle–triangle distance between `a` and `b` (at `rel` in a's frame) and the
/// leaf positions of that pair.
pub(crate) fn nearest_pair(a: &TriMesh, b: &TriMesh, rel: &Pose) -> (f64, usize, usize) {
    let r = glam::DMat3::from_quat(rel.rotation);
    let (to_a, to_b) = (Mover::new(rel, &r), Mover::new(&rel.inv_mul(&Pose::IDENTITY), &r.transpose()));
    let (oa, ob) = (a.obbs(), b.obbs());
    // Lower bounds: each AABB re-boxed in the other's frame, and the oriented boxes'
    // separating-axis gap (b's box moved into a's frame); the largest is kept.
    let gap = |i: usize, j: usize| {
        let (na, nb) = (&a.nodes[i], &b.nodes[j]);
        let (lo, hi) = to_a.boxed(nb.lo, nb.hi);
        let (lo2, hi2) = to_b.boxed(na.lo, na.hi);
        let g = box_gap(na.lo, na.hi, lo, hi).max(box_gap(nb.lo, nb.hi, lo2, hi2));
        let (x, y) = (&oa[i], &ob[j]);
        g.max(x.gap(to_a.point(y.c), &(r * y.axes), y.e))
    };
    let (mut best, mut arg) = (f64::INFINITY, (0, 0));
    // Depth first, the nearer child pair popped first, so a good bound comes early.
    let mut stack = vec![(0usize, 0usize, 0.0f64)];
    while let Some((i, j, g)) = stack.pop() {
        if g >= best {
            continue;
        }
        let (na, nb) = (a.nodes[i], b.nodes[j]);
        match (na.count > 0, nb.count > 0) {
            (true, true) => {
                let (sa, sb) = (na.start as usize, nb.start as usize);
                let ta = &a.corners[sa..sa + na.count as usize];
                for (jb, tb) in b.corners[sb..sb + nb.count as usize].iter().enumerate() {
                    let vb = tb.map(|p| to_a.point(p));
                    let (cb, rb) = b.balls[sb + jb];
                    let cb = to_a.point(cb);
                    for (ia, va) in ta.iter().enumerate() {
                        let (ca, ra) = a.balls[sa + ia];
                        let u = cb - ca;
                        let len = u.length();
                        if len - ra - rb >= best {
                            continue;
                        }
                        // The gap of the two triangles' shadows on the line of their centres
                        // is a lower bound too, and tighter than the balls' for flat pairs.
                        let hi_a = va[0].dot(u).max(va[1].dot(u)).max(va[2].dot(u));
                        let lo_b = vb[0].dot(u).min(vb[1].dot(u)).min(vb[2].dot(u));
                        if lo_b - hi_a > best * len {
                            continue;
                        }
                        if let Some(d2) = tri_tri_distance_sq(va, &vb, best) {
                            (best, arg) = (d2.sqrt(), (sa + ia, sb + jb));
                        }
                    }
                }
            }
            _ => {
                let [near, far] = child_pairs(&na, &nb, i, j, gap);
                if far.1 < best {
                    stack.push((far.0 .0, far.0 .1, far.1));
                }
                if near.1 < best {
                    stack.push((near.0 .0, near.0 .1, near.1));
                }
            }
        }
    }
    (best, arg.0, arg.1)
}
