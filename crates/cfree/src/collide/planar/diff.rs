//! The Minkowski difference A ⊕ (−B) of two convex polygons (≥ 3 vertices each,
//! counter-clockwise), built by merging the two edge sequences in angle order, and the pair
//! queries it answers in O(n + m) where the core scans take O(n m) (nearest vertex–edge
//! pair) or O((n + m)²) (every axis against every vertex):
//!
//! - A and B overlap (touching counts) iff the origin is in the difference;
//! - for disjoint polygons, their distance is the origin's distance to the difference's
//!   boundary, and its nearest point there is `a − b` for the two nearest points, read off
//!   the edge it lies on (each edge of the difference is an edge of A minus a vertex of B, a
//!   vertex of A minus an edge of B, or both edges when they are parallel);
//! - for overlapping polygons, the penetration depth is the origin's least distance to an
//!   edge's line, along that edge's outward normal (the separating-axis least overlap: the
//!   difference's edge normals are the edge normals of A and B).
//!
//! Used by the core queries (`core.rs`) when both cores are polygons with at most
//! [`MAX`] vertices together; points, segments and larger polygons keep the scans.
//! Rounding: every edge is a segment of the exact difference's vertices (a − b), so a
//! distance is never below the exact one by more than the rounding of those differences;
//! two nearly parallel edges merged in the wrong order leave a dent of the order of that
//! rounding (tested against the scans on random polygons to 1e-12 of their size).
//!
//! Cost: O(n + m) with no allocation (the difference is kept on the stack).

use super::core::{perp, Core, Penetration};
use glam::DVec2;

/// The most vertices the difference holds (n + m); larger pairs use the scans.
pub(crate) const MAX: usize = 32;

/// A ⊕ (−B): its vertices, counter-clockwise (vertex `n` repeats vertex 0, so edge k is
/// `v[k] → v[k + 1]` without a wrap), each with the vertices of A and B it is the
/// difference of.
pub(crate) struct Diff {
    v: [DVec2; MAX + 1],
    ia: [u8; MAX + 1],
    ib: [u8; MAX + 1],
    n: usize,
}

/// The index of the lowest vertex (least y, then least x); `flip` takes the highest (the
/// lowest of the negated polygon).
#[inline]
fn lowest(p: &[DVec2], flip: bool) -> usize {
    let key = |q: DVec2| if flip { (-q.y, -q.x) } else { (q.y, q.x) };
    let mut best = 0;
    for i in 1..p.len() {
        if key(p[i]) < key(p[best]) {
            best = i;
        }
    }
    best
}

/// `i + 1` modulo `n` (no division).
#[inline(always)]
fn next(i: usize, n: usize) -> usize {
    if i + 1 == n {
        0
    } else {
        i + 1
    }
}

impl Diff {
    /// The difference of two polygon cores, or None when either is not a polygon (fewer
    /// than 3 vertices) or they have more than [`MAX`] vertices together.
    #[inline]
    pub(crate) fn new(a: &Core, b: &Core) -> Option<Diff> {
        let (pa, pb) = (a.pts(), b.pts());
        let (n, m) = (pa.len(), pb.len());
        if n < 3 || m < 3 || n + m > MAX {
            return None;
        }
        let (mut ai, mut bj) = (lowest(pa, false), lowest(pb, true));
        let mut d = Diff { v: [DVec2::ZERO; MAX + 1], ia: [0; MAX + 1], ib: [0; MAX + 1], n: 0 };
        let (mut i, mut j) = (0, 0);
        while i < n || j < m {
            d.v[d.n] = pa[ai] - pb[bj];
            d.ia[d.n] = ai as u8;
            d.ib[d.n] = bj as u8;
            d.n += 1;
            let (an, bn) = (next(ai, n), next(bj, m));
            // The next edge of A, and of −B (−b_{j+1} − (−b_j)).
            let c = (pa[an] - pa[ai]).perp_dot(pb[bj] - pb[bn]);
            let mut step_a = i < n && (j == m || c >= 0.0);
            let mut step_b = j < m && (i == n || c <= 0.0);
            if !step_a && !step_b {
                // Only a NaN gets here: advance both so the loop ends.
                (step_a, step_b) = (true, true);
            }
            if step_a {
                i += 1;
                ai = an;
            }
            if step_b {
                j += 1;
                bj = bn;
            }
        }
        d.v[d.n] = d.v[0];
        d.ia[d.n] = d.ia[0];
        d.ib[d.n] = d.ib[0];
        Some(d)
    }

    /// Whether the origin is in the difference (the polygons overlap; touching counts):
    /// the tests' check of [`Diff::nearest`]'s None.
    #[cfg(test)]
    pub(crate) fn contains_origin(&self) -> bool {
        (0..self.n).all(|k| (self.v[k + 1] - self.v[k]).perp_dot(-self.v[k]) >= 0.0)
    }

    /// The nearest points of the two polygons, or None when they overlap (touching
    /// counts): (distance, on A, on B), as `cores_nearest` gives them. One pass: an edge
    /// is measured only when the origin is strictly outside its line (the nearest point
    /// of a convex polygon to an outside point lies on such an edge).
    pub(crate) fn nearest(&self, a: &Core, b: &Core) -> Option<(f64, DVec2, DVec2)> {
        let (mut best, mut at, mut t) = (f64::INFINITY, usize::MAX, 0.0);
        for k in 0..self.n {
            let (s, e) = (self.v[k], self.v[k + 1]);
            let se = e - s;
            if se.perp_dot(-s) >= 0.0 {
                continue;
            }
            let l2 = se.length_squared();
            let tk = if l2 > 0.0 { ((-s).dot(se) / l2).clamp(0.0, 1.0) } else { 0.0 };
            let d = (s + se * tk).length_squared();
            if d < best {
                (best, at, t) = (d, k, tk);
            }
        }
        if at == usize::MAX {
            return None;
        }
        let (pa, pb) = (a.pts(), b.pts());
        let qa = pa[self.ia[at] as usize].lerp(pa[self.ia[at + 1] as usize], t);
        let qb = pb[self.ib[at] as usize].lerp(pb[self.ib[at + 1] as usize], t);
        Some((best.sqrt(), qa, qb))
    }

    /// The penetration of the two polygons, assumed overlapping: the edge whose line is
    /// nearest the origin, its outward normal (from A to B) and whether it is an edge of B.
    pub(crate) fn penetration(&self) -> Penetration {
        let mut best = Penetration { depth: f64::INFINITY, normal: DVec2::X, reference_b: false };
        // depth_k = u_k · s, the origin's distance to edge k's line (u_k its outward unit
        // normal); the winner's normal is made once.
        let mut win = usize::MAX;
        let mut win_depth = f64::INFINITY;
        for k in 0..self.n {
            let (s, e) = (self.v[k], self.v[k + 1]);
            let l = (e - s).length();
            if l <= 0.0 {
                continue;
            }
            let depth = perp(e - s).dot(s) / l;
            if depth < win_depth {
                (win, win_depth) = (k, depth);
            }
        }
        if win != usize::MAX {
            let (s, e) = (self.v[win], self.v[win + 1]);
            let u = perp(e - s) / (e - s).length();
            // An edge of B when A's vertex stays (parallel pairs count as A's).
            let reference_b = self.ia[win] == self.ia[win + 1];
            best = Penetration { depth: win_depth.max(0.0), normal: u, reference_b };
        }
        if !best.depth.is_finite() {
            best.depth = 0.0;
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::super::core::point_segment;
    use super::super::core::{cores_nearest, cores_overlap, cores_penetration};
    use super::super::{Pose, Shape};
    use super::*;
    use crate::sample::{Engine, Pcg64};
    use rand_core::SeedableRng;

    /// A random convex polygon (3–12 vertices) or rectangle, posed at random.
    fn random_core(rng: &mut Pcg64, spread: f64) -> Core {
        let mut u = || rng.next_unit();
        let n = 3 + (u() * 10.0) as usize;
        let shape = if n == 12 {
            Shape::rectangle([0.05 + u(), 0.05 + u()]).unwrap()
        } else {
            let pts: Vec<[f64; 2]> = (0..n).map(|_| [u() * 2.0 - 1.0, u() * 2.0 - 1.0]).collect();
            Shape::convex_polygon(&pts).unwrap()
        };
        let pose = Pose::new((u() - 0.5) * spread, (u() - 0.5) * spread, u() * 7.0);
        shape.core(&pose).unwrap()
    }

    /// The difference answers as the scans: the same overlap verdict (away from touching),
    /// the same distance and nearest points (their difference is the distance), the same
    /// penetration depth, on random convex polygon pairs far apart, near and overlapping.
    #[test]
    fn the_difference_answers_as_the_scans() {
        let mut rng = Pcg64::seed_from_u64(11);
        let (mut apart, mut overlapping) = (0, 0);
        for i in 0..4000 {
            let spread = [1.0, 3.0, 8.0][i % 3];
            let (a, b) = (random_core(&mut rng, spread), random_core(&mut rng, spread));
            let Some(d) = Diff::new(&a, &b) else { panic!("polygons of ≤ 24 vertices") };
            let scale = 10.0;
            let over = cores_overlap(&a, &b);
            let (dist, qa, qb) = cores_nearest(&a, &b);
            if d.contains_origin() != over {
                // Only at touching: the verdicts differ within rounding of the boundary.
                assert!(dist < 1e-12 * scale || cores_penetration(&a, &b).depth < 1e-12 * scale, "pair {i}");
                continue;
            }
            if over {
                overlapping += 1;
                let (p, q) = (d.penetration(), cores_penetration(&a, &b));
                assert!((p.depth - q.depth).abs() <= 1e-12 * scale, "pair {i}: {} vs {}", p.depth, q.depth);
                assert!((p.normal.length() - 1.0).abs() < 1e-12);
                // Moving B by the depth along the normal makes the pair touch, not overlap.
                let moved: Vec<DVec2> = b.pts().iter().map(|v| *v + p.normal * (p.depth + 1e-9)).collect();
                let b2 = Core::new(moved.into_iter(), 0.0, false);
                assert!(!cores_overlap(&a, &b2), "pair {i}: the normal does not separate");
            } else {
                apart += 1;
                let (x, pa, pb) = d.nearest(&a, &b).expect("apart");
                assert!((x - dist).abs() <= 1e-12 * scale, "pair {i}: {x} vs {dist} ({qa} {qb})");
                assert!((pa.distance(pb) - x).abs() <= 1e-12 * scale, "pair {i}: witnesses");
                // The witnesses lie on the polygons (on an edge: within rounding of it).
                for (w, c) in [(pa, &a), (pb, &b)] {
                    let p = c.pts();
                    let on = (0..p.len())
                        .any(|k| w.distance(point_segment(w, p[k], p[(k + 1) % p.len()])) < 1e-12 * scale);
                    assert!(on, "pair {i}: a witness off its polygon");
                }
            }
        }
        assert!(apart > 1000 && overlapping > 1000, "{apart} apart, {overlapping} overlapping");
    }

    #[test]
    fn points_segments_and_large_polygons_keep_the_scans() {
        let p = Pose::new(0.0, 0.0, 0.0);
        let tri = Shape::triangle([0.0, 0.0], [1.0, 0.0], [0.0, 1.0]).unwrap().core(&p).unwrap();
        let seg = Shape::segment([0.0, 0.0], [1.0, 0.0]).unwrap().core(&p).unwrap();
        assert!(Diff::new(&tri, &seg).is_none() && Diff::new(&seg, &tri).is_none());
        let ring: Vec<[f64; 2]> = (0..30).map(|i| [(i as f64 * 0.2).cos(), (i as f64 * 0.2).sin()]).collect();
        let big = Shape::convex_polygon(&ring).unwrap().core(&p).unwrap();
        assert!(Diff::new(&big, &tri).is_none(), "30 + 3 > MAX");
        assert!(Diff::new(&tri, &tri).is_some());
    }
}
