//! The closest-point kernels, one set for every query that needs one: point–segment and
//! segment–segment (Ericson, Real-Time Collision Detection §5.1.2 and §5.1.9), the origin's
//! Voronoi region of a triangle with its barycentric weights (§5.1.5) and the point of a
//! triangle nearest a point, the face of a tetrahedron nearest the origin (the step both
//! GJK loops take on a 4-vertex simplex), and the point–box and segment–box distances the
//! capsule and sphere pairs use. Cost: O(1) each (the segment–box search: 80 point–box
//! distances).

use glam::DVec3;

/// Closest points of segments p1q1 and p2q2 (Ericson, Real-Time Collision Detection §5.1.9):
/// returns (c1, c2). Degenerate (point) segments are handled.
pub(crate) fn segment_segment(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> (DVec3, DVec3) {
    const EPS: f64 = 1e-300;
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.dot(d1);
    let e = d2.dot(d2);
    let f = d2.dot(r);
    let (s, t);
    if a <= EPS && e <= EPS {
        return (p1, p2);
    }
    if a <= EPS {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(r);
        if e <= EPS {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 1e-14 * a * e { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    (p1 + d1 * s, p2 + d2 * t)
}

/// The point of segment ab closest to p.
pub(crate) fn point_segment(p: DVec3, a: DVec3, b: DVec3) -> DVec3 {
    let d = b - a;
    let l = d.dot(d);
    if l <= 1e-300 {
        return a;
    }
    a + d * ((p - a).dot(d) / l).clamp(0.0, 1.0)
}

/// Distance from p (in the box frame) to the box of half extents e (0 inside).
#[inline]
pub(crate) fn point_box(p: DVec3, e: DVec3) -> f64 {
    (p.abs() - e).max(DVec3::ZERO).length()
}

/// Distance from segment ab (in the box frame) to the box of half extents e: the distance is
/// convex along the segment, so a golden-section search finds its minimum (80 steps shrink
/// the bracket by 0.618^80 ≈ 2e-17).
pub(crate) fn segment_box(a: DVec3, b: DVec3, e: DVec3) -> f64 {
    let f = |t: f64| point_box(a + (b - a) * t, e);
    let g = 0.618_033_988_749_894_9;
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let mut x1 = hi - g * (hi - lo);
    let mut x2 = lo + g * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..80 {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    f(0.0).min(f(1.0)).min(f1).min(f2)
}

/// Barycentric weights of the point of triangle abc nearest the origin, and the vertices of
/// the Voronoi region the origin is in (Ericson §5.1.5): a vertex, an edge, or the face.
/// Zero weights mark vertices that do not support the point (a region's own vertex may
/// still get weight 0 on its boundary, which is why GJK keeps the region's vertices and the
/// witness GJK the non-zero weights).
pub(crate) fn triangle_region(a: DVec3, b: DVec3, c: DVec3) -> ([f64; 3], [bool; 3]) {
    let (ab, ac, ap) = (b - a, c - a, -a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return ([1.0, 0.0, 0.0], [true, false, false]);
    }
    let bp = -b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return ([0.0, 1.0, 0.0], [false, true, false]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return ([1.0 - v, v, 0.0], [true, true, false]);
    }
    let cp = -c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return ([0.0, 0.0, 1.0], [false, false, true]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return ([1.0 - w, 0.0, w], [true, false, true]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return ([0.0, 1.0 - w, w], [false, true, true]);
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    ([1.0 - v - w, v, w], [true, true, true])
}

/// The point of triangle `t` nearest `p`.
pub(crate) fn closest_on_triangle(p: DVec3, t: &[DVec3; 3]) -> DVec3 {
    let w = triangle_region(t[0] - p, t[1] - p, t[2] - p).0;
    t[0] * w[0] + t[1] * w[1] + t[2] * w[2]
}

/// The face of a tetrahedron nearest the origin, as [`tetrahedron_face`] finds it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NearestFace {
    /// The face's corners (indices into the tetrahedron).
    pub idx: [usize; 3],
    /// Its point nearest the origin.
    pub point: DVec3,
    /// That point's barycentric weights and Voronoi region (see [`triangle_region`]).
    pub weights: [f64; 3],
    pub region: [bool; 3],
}

/// The nearest face to the origin of tetrahedron `v` among the faces the origin lies outside
/// of; None when the origin is inside. A flat tetrahedron (the new point in the old
/// triangle's plane, common with box corners) has no inside: every face counts.
pub(crate) fn tetrahedron_face(v: &[DVec3; 4]) -> Option<NearestFace> {
    let faces = [[0, 1, 2, 3], [0, 2, 3, 1], [0, 3, 1, 2], [1, 3, 2, 0]];
    let vol = (v[1] - v[0]).dot((v[2] - v[0]).cross(v[3] - v[0]));
    let scale = (v[1] - v[0]).length().max((v[2] - v[0]).length()).max((v[3] - v[0]).length());
    let flat = vol.abs() <= 1e-12 * scale * scale * scale;
    let mut best: Option<(f64, NearestFace)> = None;
    for [p, q, r, o] in faces {
        let nrm = (v[q] - v[p]).cross(v[r] - v[p]);
        let side_origin = (-v[p]).dot(nrm);
        let side_opp = (v[o] - v[p]).dot(nrm);
        // The origin is outside this face when it lies on the other side from the opposite
        // vertex.
        if flat || side_origin * side_opp < 0.0 {
            let (weights, region) = triangle_region(v[p], v[q], v[r]);
            let point = v[p] * weights[0] + v[q] * weights[1] + v[r] * weights[2];
            let d2 = point.length_squared();
            if best.is_none_or(|b| d2 < b.0) {
                best = Some((d2, NearestFace { idx: [p, q, r], point, weights, region }));
            }
        }
    }
    best.map(|b| b.1)
}
