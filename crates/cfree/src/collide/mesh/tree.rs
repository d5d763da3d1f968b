//! The mesh's AABB tree: built top-down over the triangles' boxes (binned SAH over 12 bins
//! or the median of the centroids, along the centroids' widest axis; leaves of up to 4),
//! its box query, and the simultaneous descent of two trees that mesh–mesh detection and
//! contacts run, with the node test chosen by the meshes' [`Bv`]. Cost: O(n log n) to
//! build; O(log n + k) a box query.

use super::{Bv, Node, Split, TriMesh, LEAF};
use crate::collide::Pose;
use glam::DVec3;

/// A triangle's box.
pub(super) fn tri_box(v: &[DVec3; 3]) -> (DVec3, DVec3) {
    (v[0].min(v[1]).min(v[2]), v[0].max(v[1]).max(v[2]))
}

/// Half the surface area of the box [lo, hi] (the SAH cost's measure).
pub(super) fn area(lo: DVec3, hi: DVec3) -> f64 {
    let e = (hi - lo).max(DVec3::ZERO);
    e.x * e.y + e.y * e.z + e.z * e.x
}

/// The two child pairs of the node pair (i, j) = (`na`, `nb`) in a nearest-pair descent, each
/// with its `gap`, the nearer first. `na` is split when `nb` is a leaf, or when neither is and
/// `na`'s box is the larger (by [`area`]); else `nb`.
pub(super) fn child_pairs(
    na: &super::Node,
    nb: &super::Node,
    i: usize,
    j: usize,
    gap: impl Fn(usize, usize) -> f64,
) -> [((usize, usize), f64); 2] {
    let split_a = nb.count > 0 || (na.count == 0 && area(na.lo, na.hi) >= area(nb.lo, nb.hi));
    let (c1, c2) = if split_a {
        let c = na.start as usize;
        ((c, j), (c + 1, j))
    } else {
        let c = nb.start as usize;
        ((i, c), (i, c + 1))
    };
    let (g1, g2) = (gap(c1.0, c1.1), gap(c2.0, c2.1));
    if g1 <= g2 {
        [(c1, g1), (c2, g2)]
    } else {
        [(c2, g2), (c1, g1)]
    }
}

/// The distance between boxes a and b (0 when they overlap): a lower bound on any distance
/// between their contents.
pub(super) fn box_gap(alo: DVec3, ahi: DVec3, blo: DVec3, bhi: DVec3) -> f64 {
    let d = (blo - ahi).max(alo - bhi).max(DVec3::ZERO);
    d.length()
}

impl TriMesh {
    /// Builds the hierarchy over the triangles, top-down by `split`.
    pub(super) fn build(&mut self, split: Split) {
        let boxes: Vec<(DVec3, DVec3)> = (0..self.len()).map(|i| tri_box(&self.triangle(i))).collect();
        let cent: Vec<DVec3> = boxes.iter().map(|(a, b)| (*a + *b) * 0.5).collect();
        self.order = (0..self.len() as u32).collect();
        self.nodes = vec![Node { lo: DVec3::ZERO, hi: DVec3::ZERO, start: 0, count: 0 }];
        let mut stack = vec![(0usize, 0usize, self.len())];
        while let Some((node, s, e)) = stack.pop() {
            let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            let (mut clo, mut chi) = (lo, hi);
            for &t in &self.order[s..e] {
                let (a, b) = boxes[t as usize];
                lo = lo.min(a);
                hi = hi.max(b);
                clo = clo.min(cent[t as usize]);
                chi = chi.max(cent[t as usize]);
            }
            let ext = chi - clo;
            let axis = if ext.x >= ext.y && ext.x >= ext.z {
                0
            } else if ext.y >= ext.z {
                1
            } else {
                2
            };
            if e - s <= LEAF || ext[axis] <= 0.0 {
                self.nodes[node] = Node { lo, hi, start: s as u32, count: (e - s) as u32 };
                continue;
            }
            let slice = &mut self.order[s..e];
            let mid = match split {
                Split::Median => {
                    let k = slice.len() / 2;
                    slice.select_nth_unstable_by(k, |a, b| {
                        cent[*a as usize][axis].total_cmp(&cent[*b as usize][axis])
                    });
                    k
                }
                Split::Sah => {
                    const BINS: usize = 12;
                    let bin = |t: u32| {
                        (((cent[t as usize][axis] - clo[axis]) / ext[axis] * BINS as f64) as usize)
                            .min(BINS - 1)
                    };
                    let mut bl =
                        [(DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY), 0usize); BINS];
                    for &t in slice.iter() {
                        let b = &mut bl[bin(t)];
                        b.0 = b.0.min(boxes[t as usize].0);
                        b.1 = b.1.max(boxes[t as usize].1);
                        b.2 += 1;
                    }
                    // Cost of splitting after bin k: area(left)·n_left + area(right)·n_right.
                    let (mut best, mut best_k) = (f64::INFINITY, BINS / 2);
                    for k in 1..BINS {
                        let f = |r: std::ops::Range<usize>| {
                            r.fold(
                                (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY), 0usize),
                                |acc, i| (acc.0.min(bl[i].0), acc.1.max(bl[i].1), acc.2 + bl[i].2),
                            )
                        };
                        let (l, r) = (f(0..k), f(k..BINS));
                        if l.2 == 0 || r.2 == 0 {
                            continue;
                        }
                        let c = area(l.0, l.1) * l.2 as f64 + area(r.0, r.1) * r.2 as f64;
                        if c < best {
                            best = c;
                            best_k = k;
                        }
                    }
                    let mut i = 0;
                    for j in 0..slice.len() {
                        if bin(slice[j]) < best_k {
                            slice.swap(i, j);
                            i += 1;
                        }
                    }
                    if i == 0 || i == slice.len() {
                        slice.len() / 2
                    } else {
                        i
                    }
                }
            };
            let left = self.nodes.len();
            self.nodes.push(Node { lo: DVec3::ZERO, hi: DVec3::ZERO, start: 0, count: 0 });
            self.nodes.push(Node { lo: DVec3::ZERO, hi: DVec3::ZERO, start: 0, count: 0 });
            self.nodes[node] = Node { lo, hi, start: left as u32, count: 0 };
            stack.push((left, s, s + mid));
            stack.push((left + 1, s + mid, e));
        }
    }

    /// Visits the triangles whose boxes overlap [lo, hi] (mesh frame) until `f` returns true.
    pub(super) fn any_in_box(&self, lo: DVec3, hi: DVec3, mut f: impl FnMut(&[DVec3; 3]) -> bool) -> bool {
        self.leaves_in_box(lo, hi, |_, t| f(t))
    }

    /// As `any_in_box`, with each triangle's leaf position (see [`TriMesh::leaf_triangle`]).
    pub(crate) fn leaves_in_box(
        &self,
        lo: DVec3,
        hi: DVec3,
        mut f: impl FnMut(usize, &[DVec3; 3]) -> bool,
    ) -> bool {
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let n = self.nodes[i];
            if n.lo.cmpgt(hi).any() || n.hi.cmplt(lo).any() {
                continue;
            }
            if n.count > 0 {
                let s = n.start as usize;
                for (k, t) in self.corners[s..s + n.count as usize].iter().enumerate() {
                    if f(s + k, t) {
                        return true;
                    }
                }
            } else {
                stack.push(n.start as usize);
                stack.push(n.start as usize + 1);
            }
        }
        false
    }
}

/// The box [lo, hi] of one frame moved by `pose` (whose rotation matrix is `r`), boxed
/// again: centre moved, half extents through |R|.
pub(crate) fn moved_box(pose: &Pose, r: &glam::DMat3, lo: DVec3, hi: DVec3) -> (DVec3, DVec3) {
    Mover::new(pose, r).boxed(lo, hi)
}

/// A rigid motion as matrix rows and their absolute values, for boxing many boxes.
pub(super) struct Mover {
    rows: [DVec3; 3],
    abs: [DVec3; 3],
    t: DVec3,
}

impl Mover {
    pub(super) fn new(pose: &Pose, r: &glam::DMat3) -> Self {
        let rows = [r.row(0), r.row(1), r.row(2)];
        Mover { rows, abs: rows.map(|v| v.abs()), t: pose.translation }
    }

    #[inline]
    pub(super) fn boxed(&self, lo: DVec3, hi: DVec3) -> (DVec3, DVec3) {
        let (c, e) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
        let c = DVec3::new(self.rows[0].dot(c), self.rows[1].dot(c), self.rows[2].dot(c)) + self.t;
        let ext = DVec3::new(self.abs[0].dot(e), self.abs[1].dot(e), self.abs[2].dot(e));
        (c - ext, c + ext)
    }

    #[inline]
    pub(super) fn point(&self, p: DVec3) -> DVec3 {
        DVec3::new(self.rows[0].dot(p), self.rows[1].dot(p), self.rows[2].dot(p)) + self.t
    }
}

/// Visits the pairs of leaf triangles of `a` and `b` whose boxes overlap (b at `rel` in a's
/// frame): `f(ka, tri_a, kb, tri_b)` with leaf positions and corners in a's frame, until it
/// returns true. Simultaneous descent; a pair of nodes is kept when each box overlaps the
/// other boxed in its frame (the six face axes of the boxes' separating-axis test).
/// Both meshes test with the same kind of volume when they agree on it, else boxes.
pub(crate) fn leaf_pairs(
    a: &TriMesh,
    b: &TriMesh,
    rel: &Pose,
    f: impl FnMut(usize, &[DVec3; 3], usize, &[DVec3; 3]) -> bool,
) -> bool {
    let r = glam::DMat3::from_quat(rel.rotation);
    let back = rel.inv_mul(&Pose::IDENTITY);
    let (to_a, to_b) = (Mover::new(rel, &r), Mover::new(&back, &r.transpose()));
    let boxes = |i: usize, j: usize| {
        let (na, nb) = (&a.nodes[i], &b.nodes[j]);
        let (lo, hi) = to_a.boxed(nb.lo, nb.hi);
        if na.lo.cmpgt(hi).any() || na.hi.cmplt(lo).any() {
            return false;
        }
        let (lo, hi) = to_b.boxed(na.lo, na.hi);
        !(nb.lo.cmpgt(hi).any() || nb.hi.cmplt(lo).any())
    };
    match (a.bv, b.bv) {
        (Bv::Obb, Bv::Obb) => {
            let (oa, ob) = (a.obbs(), b.obbs());
            descend(a, b, &to_a, |i, j| oa[i].overlaps(to_a.point(ob[j].c), &(r * ob[j].axes), ob[j].e), f)
        }
        (Bv::Sphere, Bv::Sphere) => {
            let (sa, sb) = (&a.volumes.spheres, &b.volumes.spheres);
            descend(
                a,
                b,
                &to_a,
                |i, j| (sa[i].0 - to_a.point(sb[j].0)).length_squared() <= (sa[i].1 + sb[j].1).powi(2),
                f,
            )
        }
        (Bv::Kdop18, Bv::Kdop18) => {
            // Each side's slab directions seen from the other's frame, with |·| for box radii.
            let dirs = crate::collide::kdop::directions_3d(18).expect("k = 18");
            let rt = r.transpose();
            let in_b: Vec<(DVec3, DVec3)> = dirs.iter().map(|d| (rt * *d, (rt * *d).abs())).collect();
            let in_a: Vec<(DVec3, DVec3)> = dirs.iter().map(|d| (r * *d, (r * *d).abs())).collect();
            let (ka, kb) = (&a.volumes.kdops, &b.volumes.kdops);
            // The k-DOP `k` (own frame) against the box [lo, hi] of the other node, whose
            // frame maps to this one by `shift` and directions `dv` (direction in the box's
            // frame, its absolute value).
            let slabs = |k: &[f64; 18], lo: DVec3, hi: DVec3, dv: &[(DVec3, DVec3)], shift: Slabs9| {
                let (c, e) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
                (0..9).all(|d| {
                    let (m, rad) = (dv[d].0.dot(c) + shift[d], dv[d].1.dot(e));
                    m - rad <= k[9 + d] && m + rad >= k[d]
                })
            };
            let (ta, tb) = (rel.translation, back.translation);
            let sa: Slabs9 = std::array::from_fn(|d| dirs[d].dot(ta));
            let sb: Slabs9 = std::array::from_fn(|d| dirs[d].dot(tb));
            descend(
                a,
                b,
                &to_a,
                |i, j| {
                    let (na, nb) = (&a.nodes[i], &b.nodes[j]);
                    slabs(&ka[i], nb.lo, nb.hi, &in_b, sa) && slabs(&kb[j], na.lo, na.hi, &in_a, sb)
                },
                f,
            )
        }
        _ => descend(a, b, &to_a, boxes, f),
    }
}

type Slabs9 = [f64; 9];

/// The simultaneous descent of [`leaf_pairs`], keeping node pairs that `keep(i, j)` passes.
#[inline(always)]
fn descend(
    a: &TriMesh,
    b: &TriMesh,
    to_a: &Mover,
    keep: impl Fn(usize, usize) -> bool,
    mut f: impl FnMut(usize, &[DVec3; 3], usize, &[DVec3; 3]) -> bool,
) -> bool {
    let mut stack = vec![(0usize, 0usize)];
    while let Some((i, j)) = stack.pop() {
        let (na, nb) = (a.nodes[i], b.nodes[j]);
        if !keep(i, j) {
            continue;
        }
        match (na.count > 0, nb.count > 0) {
            (true, true) => {
                // Each of b's triangles moved once into a's frame.
                let (sa, sb) = (na.start as usize, nb.start as usize);
                let ta = &a.corners[sa..sa + na.count as usize];
                for (jb, tb) in b.corners[sb..sb + nb.count as usize].iter().enumerate() {
                    let vb = tb.map(|p| to_a.point(p));
                    for (ia, va) in ta.iter().enumerate() {
                        if f(sa + ia, va, sb + jb, &vb) {
                            return true;
                        }
                    }
                }
            }
            // Descend the larger node (or the inner one).
            (false, true) => stack.extend([(na.start as usize, j), (na.start as usize + 1, j)]),
            (true, false) => stack.extend([(i, nb.start as usize), (i, nb.start as usize + 1)]),
            (false, false) => {
                if area(na.lo, na.hi) >= area(nb.lo, nb.hi) {
                    stack.extend([(na.start as usize, j), (na.start as usize + 1, j)]);
                } else {
                    stack.extend([(i, nb.start as usize), (i, nb.start as usize + 1)]);
                }
            }
        }
    }
    false
}
