//! Triangle kernels: triangle–triangle by Möller's test (each triangle against the other's
//! plane, then the two intervals on the planes' common line; nearly parallel planes take the
//! nine edge–edge separating axes instead, and coplanar pairs or parallel edges the six
//! in-plane edge normals) and triangle–box (Akenine-Möller: the box's three
//! axes, the triangle's normal, the nine edge–axis crosses). These are what the mesh queries
//! run per candidate pair instead of GJK. Touching counts: a gap separates only when it
//! exceeds `eps` (a length). A zero-area triangle (a segment or a point) goes to GJK.
//! Cost: ~60 flops for tri–tri at a clear angle (≤ 17 axes when nearly parallel), ≤ 13
//! axes for tri–box; separated pairs usually end at the first plane or axis.

use super::gjk::gjk_intersects;
use glam::DVec3;

/// The point of triangle `v` farthest along `d`.
#[inline]
pub(crate) fn tri_support(v: &[DVec3; 3], d: DVec3) -> DVec3 {
    let (a, b, c) = (v[0].dot(d), v[1].dot(d), v[2].dot(d));
    if a >= b && a >= c {
        v[0]
    } else if b >= c {
        v[1]
    } else {
        v[2]
    }
}

#[inline]
fn range3(x: f64, y: f64, z: f64) -> (f64, f64) {
    (x.min(y).min(z), x.max(y).max(z))
}

/// Whether `axis` separates the triangles `a` and `b` by more than `eps`: their projections'
/// gap exceeds eps·|axis| (compared squared, no square root).
#[inline]
fn separates(axis: DVec3, a: &[DVec3; 3], b: &[DVec3; 3], eps: f64) -> bool {
    let (alo, ahi) = range3(axis.dot(a[0]), axis.dot(a[1]), axis.dot(a[2]));
    let (blo, bhi) = range3(axis.dot(b[0]), axis.dot(b[1]), axis.dot(b[2]));
    let gap = (blo - ahi).max(alo - bhi);
    gap > 0.0 && gap * gap > eps * eps * axis.length_squared()
}

/// Signed distances (times |n|) of `v` from the plane of normal `n` through `p`, those
/// within eps·|n| snapped to 0; None when all lie strictly on one side (separated).
#[inline]
fn plane_side(n: DVec3, p: DVec3, v: &[DVec3; 3], eps: f64) -> Option<[f64; 3]> {
    let tol = eps * n.length();
    let d = [n.dot(v[0] - p), n.dot(v[1] - p), n.dot(v[2] - p)].map(|x| if x.abs() <= tol { 0.0 } else { x });
    if (d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0) || (d[0] < 0.0 && d[1] < 0.0 && d[2] < 0.0) {
        None
    } else {
        Some(d)
    }
}

/// Möller's interval: where a triangle straddling the other's plane (signed distances `d`,
/// not all 0) meets the line of the two planes, as positions `p` (the vertices projected on
/// the line's direction). The vertex alone on its side is cut against the other two.
#[inline]
fn interval(p: [f64; 3], d: [f64; 3]) -> (f64, f64) {
    let k = if d[0] * d[1] > 0.0 {
        2
    } else if d[0] * d[2] > 0.0 {
        1
    } else if d[1] * d[2] > 0.0 || d[0] != 0.0 {
        0
    } else if d[1] != 0.0 {
        1
    } else {
        2
    };
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let t1 = p[i] + (p[k] - p[i]) * (d[i] / (d[i] - d[k]));
    let t2 = p[j] + (p[k] - p[j]) * (d[j] / (d[j] - d[k]));
    (t1.min(t2), t1.max(t2))
}

fn degenerate(n: DVec3, e: &[DVec3; 3]) -> bool {
    let scale = e.iter().map(|v| v.length_squared()).fold(0.0, f64::max);
    n.length_squared() <= 1e-24 * scale * scale
}

/// Whether triangles `a` and `b` (in one frame) touch or overlap, within `eps`.
pub(crate) fn tri_tri(a: &[DVec3; 3], b: &[DVec3; 3], eps: f64) -> bool {
    let ea = [a[1] - a[0], a[2] - a[1], a[0] - a[2]];
    let eb = [b[1] - b[0], b[2] - b[1], b[0] - b[2]];
    let na = ea[0].cross(ea[1]);
    let nb = eb[0].cross(eb[1]);
    if degenerate(na, &ea) || degenerate(nb, &eb) {
        return gjk_intersects(|d| tri_support(a, d), |d| tri_support(b, d), a[0] - b[0], eps);
    }
    let Some(db) = plane_side(na, a[0], b, eps) else { return false };
    let Some(da) = plane_side(nb, b[0], a, eps) else { return false };
    let coplanar = db == [0.0; 3] || da == [0.0; 3];
    let line = na.cross(nb);
    if !coplanar && line.length_squared() > 1e-6 * na.length_squared() * nb.length_squared() {
        // Planes at a clear angle: both triangles cross the line of the planes; they meet
        // iff their intervals on it overlap (positions scaled by |line|).
        let o = a[0];
        let (alo, ahi) = interval(a.map(|q| line.dot(q - o)), da);
        let (blo, bhi) = interval(b.map(|q| line.dot(q - o)), db);
        let gap = (blo - ahi).max(alo - bhi);
        return !(gap > 0.0 && gap * gap > eps * eps * line.length_squared());
    }
    let mut parallel_edges = false;
    if !coplanar {
        // Nearly parallel planes (intervals ill-conditioned): the nine edge–edge axes.
        for x in &ea {
            for y in &eb {
                let axis = x.cross(*y);
                if axis.length_squared() <= 1e-24 * x.length_squared() * y.length_squared() {
                    parallel_edges = true;
                } else if separates(axis, a, b, eps) {
                    return false;
                }
            }
        }
    }
    if coplanar || parallel_edges {
        for x in &ea {
            if separates(na.cross(*x), a, b, eps) {
                return false;
            }
        }
        for y in &eb {
            if separates(nb.cross(*y), a, b, eps) {
                return false;
            }
        }
    }
    true
}

/// The squared distance between two disjoint triangles (Ericson §5.1.9 applied to every
/// feature pair: the nine edge–edge and six vertex–triangle closest points), or None when
/// it cannot be below `bound²`: each triangle's plane first gives a lower bound (the other's
/// vertices all beyond it). Intersecting triangles are the caller's to rule out.
pub(crate) fn tri_tri_distance_sq(a: &[DVec3; 3], b: &[DVec3; 3], bound: f64) -> Option<f64> {
    plane_bounds(a, b, bound)?;
    features_sq(a, b, bound * bound)
}

/// The squared distance between two triangles, exact whether or not they meet: 0 when they
/// cross or touch (Möller's test within `eps`, run only when each triangle straddles the
/// other's plane, the one case where the feature distances miss a crossing), or None when
/// it cannot be below `bound²`. What a distance query with no detection pass before it runs
/// on a leaf pair. Cost: [`tri_tri_distance_sq`]'s, plus ~60 flops for a straddling pair.
pub(crate) fn tri_tri_gap_sq(a: &[DVec3; 3], b: &[DVec3; 3], bound: f64, eps: f64) -> Option<f64> {
    if plane_bounds(a, b, bound)? && tri_tri(a, b, eps) {
        return Some(0.0);
    }
    features_sq(a, b, bound * bound)
}

/// Each triangle's plane as a lower bound on the distance: None when the other's vertices
/// all lie `bound` or more beyond it, else whether both triangles straddle (or, degenerate,
/// may straddle) the other's plane.
#[inline]
fn plane_bounds(a: &[DVec3; 3], b: &[DVec3; 3], bound: f64) -> Option<bool> {
    let b2 = bound * bound;
    let mut straddle = true;
    for (s, t) in [(a, b), (b, a)] {
        let n = (s[1] - s[0]).cross(s[2] - s[0]);
        let l2 = n.length_squared();
        if l2 > 0.0 {
            let d = [n.dot(t[0] - s[0]), n.dot(t[1] - s[0]), n.dot(t[2] - s[0])];
            let lo = if d.iter().all(|&x| x > 0.0) {
                d[0].min(d[1]).min(d[2])
            } else if d.iter().all(|&x| x < 0.0) {
                -d[0].max(d[1]).max(d[2])
            } else {
                0.0
            };
            if lo * lo >= b2 * l2 {
                return None;
            }
            straddle &= lo == 0.0;
        }
    }
    Some(straddle)
}

/// The least squared distance over the nine edge–edge and six vertex–triangle feature
/// pairs, when below `b2`.
#[inline]
fn features_sq(a: &[DVec3; 3], b: &[DVec3; 3], b2: f64) -> Option<f64> {
    let mut best = f64::INFINITY;
    for i in 0..3 {
        let (p1, q1) = (a[i], a[(i + 1) % 3]);
        for j in 0..3 {
            let (x, y) = super::closest::segment_segment(p1, q1, b[j], b[(j + 1) % 3]);
            best = best.min((x - y).length_squared());
        }
    }
    for (s, t) in [(a, b), (b, a)] {
        for &p in s.iter() {
            let q = super::closest::closest_on_triangle(p, t);
            best = best.min((q - p).length_squared());
        }
    }
    (best < b2).then_some(best)
}

/// Whether triangle `v` (in the box's frame) touches or overlaps the box of half extents `e`
/// centred on the origin, within `eps`.
pub(crate) fn tri_box(v: &[DVec3; 3], e: DVec3, eps: f64) -> bool {
    // The box's face normals: the triangle's own box against it.
    let lo = v[0].min(v[1]).min(v[2]);
    let hi = v[0].max(v[1]).max(v[2]);
    if lo.cmpgt(e + eps).any() || hi.cmplt(-e - eps).any() {
        return false;
    }
    let ed = [v[1] - v[0], v[2] - v[1], v[0] - v[2]];
    let n = ed[0].cross(ed[1]);
    if degenerate(n, &ed) {
        let half = |d: DVec3| DVec3::new(e.x.copysign(d.x), e.y.copysign(d.y), e.z.copysign(d.z));
        return gjk_intersects(|d| tri_support(v, d), half, v[0], eps);
    }
    // The triangle's plane against the box: the box's radius along n.
    let r = e.dot(n.abs());
    let s = n.dot(v[0]);
    if s.abs() > r + eps * n.length() {
        return false;
    }
    // Edge × box axis: for axis k, a = e_k × edge has a zero k-component, so its projection
    // takes two multiplies per vertex.
    for d in &ed {
        for axis in [DVec3::new(0.0, -d.z, d.y), DVec3::new(d.z, 0.0, -d.x), DVec3::new(-d.y, d.x, 0.0)] {
            let l2 = axis.length_squared();
            if l2 == 0.0 {
                continue;
            }
            let (p0, p1, p2) = (axis.dot(v[0]), axis.dot(v[1]), axis.dot(v[2]));
            let (plo, phi) = range3(p0, p1, p2);
            let rad = e.dot(axis.abs());
            let gap = (plo - rad).max(-rad - phi);
            if gap > 0.0 && gap * gap > eps * eps * l2 {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::Pcg64;
    use rand_core::{RngCore, SeedableRng};

    fn unit(rng: &mut Pcg64) -> f64 {
        (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn tri(rng: &mut Pcg64, c: DVec3, s: f64) -> [DVec3; 3] {
        let mut p = || c + DVec3::new(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5) * s;
        [p(), p(), p()]
    }

    /// Exact oracle: two non-coplanar triangles meet iff an edge of one crosses the other
    /// (segment–triangle by barycentric coordinates), up to the sign tolerance.
    fn segment_hits(p: DVec3, q: DVec3, t: &[DVec3; 3]) -> Option<bool> {
        let n = (t[1] - t[0]).cross(t[2] - t[0]);
        let (dp, dq) = (n.dot(p - t[0]), n.dot(q - t[0]));
        let tol = 1e-9 * n.length();
        if (dp > tol && dq > tol) || (dp < -tol && dq < -tol) {
            return Some(false);
        }
        if dp.abs() <= tol || dq.abs() <= tol {
            return None; // an endpoint on the plane: too close to call
        }
        let x = p + (q - p) * (dp / (dp - dq));
        let mut inside = true;
        for k in 0..3 {
            let (u, w) = (t[k], t[(k + 1) % 3]);
            let s = n.dot((w - u).cross(x - u));
            if s.abs() <= 1e-9 * n.length() * (w - u).length() {
                return None;
            }
            inside &= s > 0.0;
        }
        Some(inside)
    }

    fn exact_tri_tri(a: &[DVec3; 3], b: &[DVec3; 3]) -> Option<bool> {
        let mut any = false;
        for (s, t) in [(a, b), (b, a)] {
            for k in 0..3 {
                any |= segment_hits(s[k], s[(k + 1) % 3], t)?;
            }
        }
        Some(any)
    }

    #[test]
    fn triangle_pairs_agree_with_the_exact_edge_crossing_oracle_and_gjk() {
        let mut rng = Pcg64::seed_from_u64(21);
        let (mut hits, mut n) = (0, 0);
        for _ in 0..20_000 {
            let a = tri(&mut rng, DVec3::ZERO, 1.0);
            let c = DVec3::new(unit(&mut rng), unit(&mut rng), unit(&mut rng)) * 0.4;
            let b = tri(&mut rng, c, 1.0);
            let ours = tri_tri(&a, &b, 1e-12);
            assert_eq!(ours, tri_tri(&b, &a, 1e-12));
            if let Some(want) = exact_tri_tri(&a, &b) {
                assert_eq!(ours, want, "{a:?} {b:?}");
                n += 1;
                hits += want as usize;
            }
            let g = gjk_intersects(|d| tri_support(&a, d), |d| tri_support(&b, d), a[0] - b[0], 1e-12);
            let gap = crate::collide::gjk::gjk_distance(
                |d| tri_support(&a, d),
                |d| tri_support(&b, d),
                a[0] - b[0],
            );
            if gap > 1e-9 || gap == 0.0 {
                assert_eq!(ours, g, "gap {gap}");
            }
        }
        assert!(n > 19_000 && hits > 2000 && hits < n - 2000, "{n} {hits}");
    }

    #[test]
    fn coplanar_parallel_and_degenerate_triangles() {
        let t = |p: [[f64; 3]; 3]| p.map(DVec3::from_array);
        let a = t([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
        // Coplanar: overlapping, touching at a vertex, separated by an in-plane gap.
        assert!(tri_tri(&a, &t([[0.2, 0.2, 0.0], [2.0, 0.2, 0.0], [0.2, 2.0, 0.0]]), 1e-12));
        assert!(tri_tri(&a, &t([[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 1.0, 0.0]]), 1e-12));
        assert!(!tri_tri(&a, &t([[0.6, 0.6, 0.0], [2.0, 0.6, 0.0], [0.6, 2.0, 0.0]]), 1e-12));
        // A tiny triangle within tolerance of a big one's plane, though not vice versa.
        let big = t([[-1e6, -1e6, 0.0], [1e6, -1e6, 0.0], [0.0, 1e6, 1.0]]);
        let tiny = t([[0.0, 0.0, 0.5], [1e-13, 0.0, 0.5], [0.0, 1e-13, 0.5]]);
        assert!(tri_tri(&tiny, &big, 1e-12) && tri_tri(&big, &tiny, 1e-12));
        // Parallel planes.
        assert!(!tri_tri(&a, &t([[0.0, 0.0, 0.1], [1.0, 0.0, 0.1], [0.0, 1.0, 0.1]]), 1e-12));
        // Perpendicular, sharing an edge direction (parallel edges), apart and crossing.
        assert!(!tri_tri(&a, &t([[0.0, -0.1, -0.5], [1.0, -0.1, -0.5], [0.5, -0.1, 0.5]]), 1e-12));
        assert!(tri_tri(&a, &t([[0.0, 0.1, -0.5], [1.0, 0.1, -0.5], [0.5, 0.1, 0.5]]), 1e-12));
        // A segment (zero area) through the triangle and beside it.
        assert!(tri_tri(&a, &t([[0.2, 0.2, -1.0], [0.2, 0.2, 1.0], [0.2, 0.2, 1.0]]), 1e-12));
        assert!(!tri_tri(&a, &t([[0.8, 0.8, -1.0], [0.8, 0.8, 1.0], [0.8, 0.8, 1.0]]), 1e-12));
        // Boxes: corner triangle, face-parallel, edge-on, degenerate.
        let e = DVec3::splat(0.5);
        assert!(tri_box(&t([[0.4, 0.4, 0.4], [2.0, 0.4, 0.4], [0.4, 2.0, 0.4]]), e, 1e-12));
        assert!(!tri_box(&t([[0.0, 0.0, 0.6], [1.0, 0.0, 0.6], [0.0, 1.0, 0.6]]), e, 1e-12));
        assert!(tri_box(&t([[0.0, 0.0, 0.5], [1.0, 0.0, 0.5], [0.0, 1.0, 0.5]]), e, 1e-12));
        // A vertical triangle beside the box's vertical edge (its normal separates).
        assert!(!tri_box(&t([[1.05, 0.0, -3.0], [0.0, 1.05, -3.0], [0.5, 0.55, 3.0]]), e, 1e-12));
        assert!(tri_box(&t([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [3.0, 0.0, 0.0]]), e, 1e-12));
    }

    #[test]
    fn triangle_distances_agree_with_gjk() {
        let mut rng = Pcg64::seed_from_u64(23);
        let mut n = 0;
        for _ in 0..20_000 {
            let a = tri(&mut rng, DVec3::ZERO, 1.0);
            let c = DVec3::new(unit(&mut rng), unit(&mut rng), unit(&mut rng)) * 2.0;
            let b = tri(&mut rng, c, 1.0);
            if tri_tri(&a, &b, 1e-12) {
                continue;
            }
            let g = crate::collide::gjk::gjk_distance(
                |d| tri_support(&a, d),
                |d| tri_support(&b, d),
                a[0] - b[0],
            );
            let d = tri_tri_distance_sq(&a, &b, f64::INFINITY).unwrap().sqrt();
            assert!((d - g).abs() <= 1e-9 * (1.0 + g), "{d} vs gjk {g}");
            // The bound prunes only pairs at least that far apart.
            assert!(tri_tri_distance_sq(&a, &b, g * 0.999).is_none());
            assert!(tri_tri_distance_sq(&a, &b, g * 1.001).is_some());
            n += 1;
        }
        assert!(n > 15_000, "{n}");
    }

    #[test]
    fn triangle_box_agrees_with_gjk_on_random_pairs() {
        let mut rng = Pcg64::seed_from_u64(22);
        let (mut hits, mut n) = (0, 0);
        for _ in 0..20_000 {
            let e = DVec3::new(unit(&mut rng), unit(&mut rng), unit(&mut rng)) * 0.6 + 0.05;
            let c = DVec3::new(unit(&mut rng), unit(&mut rng), unit(&mut rng)) * 1.6 - 0.8;
            let v = tri(&mut rng, c, 1.2);
            let half = |d: DVec3| DVec3::new(e.x.copysign(d.x), e.y.copysign(d.y), e.z.copysign(d.z));
            let gap = crate::collide::gjk::gjk_distance(|d| tri_support(&v, d), half, v[0]);
            let ours = tri_box(&v, e, 1e-12);
            if gap > 1e-9 || gap == 0.0 {
                assert_eq!(ours, gap == 0.0, "gap {gap} {v:?} {e:?}");
                n += 1;
                hits += ours as usize;
            }
        }
        assert!(n > 19_000 && hits > 3000 && hits < n - 3000, "{n} {hits}");
    }
}
