//! GJK's simplex step: the point of a simplex (1 to 4 vertices of the Minkowski difference
//! A − B) nearest the origin, the simplex reduced in place to the vertices that support it.
//! Two forms over the one kernel set of [`crate::collide::closest`]: plain points for the
//! detection and distance loops, which keep the vertices of the origin's Voronoi region,
//! and witnessed vertices for the determination loop, which keeps the non-zero barycentric
//! weights and so can rebuild the closest points of A and B. They differ on region
//! boundaries and in the rounding of the segment case, so each keeps its own (merging them
//! would change answers). Cost: O(1).

use crate::collide::closest::{tetrahedron_face, triangle_region};
use glam::DVec3;

/// A vertex of the Minkowski difference with the support points it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Vert {
    pub w: DVec3,
    pub a: DVec3,
    pub b: DVec3,
}

/// Closest point to the origin of the simplex `s[..n]`; the simplex is reduced in place to
/// the vertices of the origin's Voronoi region. Returns the point, or None when the origin
/// lies inside a tetrahedron.
pub(crate) fn closest_on_simplex(s: &mut [DVec3; 4], n: &mut usize) -> Option<DVec3> {
    match *n {
        1 => Some(s[0]),
        2 => {
            let (a, b) = (s[0], s[1]);
            let ab = b - a;
            let t = -a.dot(ab);
            if t <= 0.0 {
                *n = 1;
                return Some(a);
            }
            let l = ab.dot(ab);
            if t >= l {
                s[0] = b;
                *n = 1;
                return Some(b);
            }
            Some(a + ab * (t / l))
        }
        3 => {
            let (w, keep) = triangle_region(s[0], s[1], s[2]);
            let p = s[0] * w[0] + s[1] * w[1] + s[2] * w[2];
            let tri = [s[0], s[1], s[2]];
            keep_region(s, n, &tri, keep);
            Some(p)
        }
        _ => {
            let f = tetrahedron_face(s)?;
            let tri = f.idx.map(|i| s[i]);
            keep_region(s, n, &tri, f.region);
            Some(f.point)
        }
    }
}

/// Keeps the corners of `tri` that `keep` marks as the simplex.
fn keep_region(s: &mut [DVec3; 4], n: &mut usize, tri: &[DVec3; 3], keep: [bool; 3]) {
    let mut k = 0;
    for i in 0..3 {
        if keep[i] {
            s[k] = tri[i];
            k += 1;
        }
    }
    *n = k;
}

/// Keeps the vertices of `s[..n]` with non-zero weight; returns the weighted point.
fn reduce(s: &mut [Vert; 4], n: &mut usize, wts: &[f64], lam: &mut [f64; 4]) -> DVec3 {
    let src = *s;
    let mut k = 0;
    let mut p = DVec3::ZERO;
    for (i, &l) in wts.iter().enumerate() {
        if l > 0.0 {
            s[k] = src[i];
            lam[k] = l;
            p += src[i].w * l;
            k += 1;
        }
    }
    *n = k;
    p
}

/// The closest point of the witnessed simplex to the origin with its weights in `lam`, the
/// simplex reduced to its support; None when the origin is inside the tetrahedron.
pub(crate) fn closest_on_witness_simplex(
    s: &mut [Vert; 4],
    n: &mut usize,
    lam: &mut [f64; 4],
) -> Option<DVec3> {
    match *n {
        1 => {
            lam[0] = 1.0;
            Some(s[0].w)
        }
        2 => {
            let (a, b) = (s[0].w, s[1].w);
            let ab = b - a;
            let l = ab.dot(ab);
            let t = if l > 0.0 { (-a.dot(ab) / l).clamp(0.0, 1.0) } else { 0.0 };
            Some(reduce(s, n, &[1.0 - t, t], lam))
        }
        3 => {
            let wts = triangle_region(s[0].w, s[1].w, s[2].w).0;
            Some(reduce(s, n, &wts, lam))
        }
        _ => {
            let f = tetrahedron_face(&[s[0].w, s[1].w, s[2].w, s[3].w])?;
            let tri = f.idx.map(|i| s[i]);
            s[..3].copy_from_slice(&tri);
            *n = 3;
            Some(reduce(s, n, &f.weights, lam))
        }
    }
}
