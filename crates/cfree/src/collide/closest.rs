//! GJK that keeps its witnesses: each simplex vertex w = a − b remembers the support points
//! a ∈ A and b ∈ B it came from, and the closest point of the simplex is found with its
//! barycentric coordinates (Ericson, Real-Time Collision Detection §5.1.5 and §9.5), so the
//! closest points of A and B are the same combinations of the a's and b's. On overlap it
//! returns the simplex that encloses the origin, from which EPA starts.
//! Cost: as [`super::gjk`] plus carrying two more points per vertex; used by the
//! determination queries (contacts, closest points), not by detection.

use glam::DVec3;

/// A vertex of the Minkowski difference with the support points it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Vert {
    pub w: DVec3,
    pub a: DVec3,
    pub b: DVec3,
}

/// What GJK found: the distance, the closest points, and the final simplex (on overlap,
/// the simplex that holds the origin; its size `n` is 4 unless the origin lies on it).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Closest {
    pub distance: f64,
    pub pa: DVec3,
    pub pb: DVec3,
    pub simplex: [Vert; 4],
    pub n: usize,
}

/// Barycentric coordinates of the point of triangle abc nearest the origin; zero weights
/// mark the vertices that do not support it.
fn triangle_weights(a: DVec3, b: DVec3, c: DVec3) -> [f64; 3] {
    triangle_region(a, b, c).0
}

/// The weights of [`triangle_weights`] and the vertices of the Voronoi region the origin is
/// in (Ericson §5.1.5): a vertex, an edge, or the face.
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
    let w = triangle_weights(t[0] - p, t[1] - p, t[2] - p);
    t[0] * w[0] + t[1] * w[1] + t[2] * w[2]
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

/// The closest point of the simplex to the origin with its weights, the simplex reduced to
/// its support; None when the origin is inside the tetrahedron.
fn closest_on_simplex(s: &mut [Vert; 4], n: &mut usize, lam: &mut [f64; 4]) -> Option<DVec3> {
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
            let wts = triangle_weights(s[0].w, s[1].w, s[2].w);
            Some(reduce(s, n, &wts, lam))
        }
        _ => {
            let v = [s[0].w, s[1].w, s[2].w, s[3].w];
            let faces = [[0, 1, 2, 3], [0, 2, 3, 1], [0, 3, 1, 2], [1, 3, 2, 0]];
            let vol = (v[1] - v[0]).dot((v[2] - v[0]).cross(v[3] - v[0]));
            let scale = (v[1] - v[0]).length().max((v[2] - v[0]).length()).max((v[3] - v[0]).length());
            let flat = vol.abs() <= 1e-12 * scale * scale * scale;
            let mut best: Option<(f64, [usize; 3], [f64; 3])> = None;
            let mut inside = true;
            for [p, q, r, o] in faces {
                let nrm = (v[q] - v[p]).cross(v[r] - v[p]);
                let side_origin = (-v[p]).dot(nrm);
                let side_opp = (v[o] - v[p]).dot(nrm);
                if flat || side_origin * side_opp < 0.0 {
                    inside = false;
                    let wts = triangle_weights(v[p], v[q], v[r]);
                    let x = v[p] * wts[0] + v[q] * wts[1] + v[r] * wts[2];
                    let d = x.length_squared();
                    if best.is_none_or(|b| d < b.0) {
                        best = Some((d, [p, q, r], wts));
                    }
                }
            }
            if inside && !flat {
                return None;
            }
            let (_, idx, wts) = best.expect("a flat or outside tetrahedron has a face towards the origin");
            let tri = [s[idx[0]], s[idx[1]], s[idx[2]]];
            s[..3].copy_from_slice(&tri);
            *n = 3;
            Some(reduce(s, n, &wts, lam))
        }
    }
}

/// GJK between convex A and B (support functions in one frame) with the closest points.
/// `distance` is 0 on overlap or touching (within `eps`), and then `simplex[..n]` holds
/// the origin (up to `eps`).
pub(crate) fn gjk_closest(
    support_a: impl Fn(DVec3) -> DVec3,
    support_b: impl Fn(DVec3) -> DVec3,
    initial: DVec3,
    eps: f64,
) -> Closest {
    let vert = |d: DVec3| {
        let (a, b) = (support_a(d), support_b(-d));
        Vert { w: a - b, a, b }
    };
    let first = vert(if initial.length_squared() > 0.0 { initial } else { DVec3::X });
    let mut s = [first; 4];
    let mut lam = [1.0, 0.0, 0.0, 0.0];
    let mut n = 1usize;
    let mut v = first.w;
    let done = |s: &[Vert; 4], n: usize, lam: &[f64; 4], d: f64| {
        let (mut pa, mut pb) = (DVec3::ZERO, DVec3::ZERO);
        for i in 0..n {
            pa += s[i].a * lam[i];
            pb += s[i].b * lam[i];
        }
        Closest { distance: d, pa, pb, simplex: *s, n }
    };
    for _ in 0..128 {
        let vv = v.length_squared();
        if vv <= eps * eps {
            return done(&s, n, &lam, 0.0);
        }
        let w = vert(-v);
        if vv - v.dot(w.w) <= 1e-14 * vv || s[..n].iter().any(|x| x.w == w.w) {
            break;
        }
        s[n] = w;
        n += 1;
        let mut trial = s;
        let mut tn = n;
        let mut tl = lam;
        match closest_on_simplex(&mut trial, &mut tn, &mut tl) {
            None => return done(&trial, 4, &lam, 0.0),
            Some(p) => {
                if p.length_squared() >= vv {
                    // No progress (rounding): keep the previous simplex and point.
                    n -= 1;
                    break;
                }
                (s, n, lam, v) = (trial, tn, tl, p);
            }
        }
    }
    done(&s, n, &lam, v.length())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn witnesses_of_two_boxes_and_a_point_and_a_triangle() {
        let unit_box = |c: DVec3, h: f64| {
            move |d: DVec3| c + DVec3::new(h.copysign(d.x), h.copysign(d.y), h.copysign(d.z))
        };
        let r = gjk_closest(
            unit_box(DVec3::ZERO, 0.5),
            unit_box(DVec3::new(3.0, 0.2, 0.1), 0.5),
            DVec3::X,
            1e-12,
        );
        assert!((r.distance - 2.0).abs() < 1e-12, "{r:?}");
        assert!((r.pa.x - 0.5).abs() < 1e-12 && (r.pb.x - 2.5).abs() < 1e-12);
        assert!((r.pa.y - r.pb.y).abs() < 1e-12 && (r.pa.z - r.pb.z).abs() < 1e-12);
        let tri = [DVec3::new(0.0, 0.0, 1.0), DVec3::new(1.0, 0.0, 1.0), DVec3::new(0.0, 1.0, 1.0)];
        let support_t = move |d: DVec3| super::super::triangle::tri_support(&tri, d);
        let r = gjk_closest(|_| DVec3::new(0.2, 0.3, 0.0), support_t, -DVec3::Z, 1e-12);
        assert!((r.distance - 1.0).abs() < 1e-12 && (r.pb - DVec3::new(0.2, 0.3, 1.0)).length() < 1e-12);
        let r = gjk_closest(
            unit_box(DVec3::ZERO, 0.5),
            unit_box(DVec3::new(0.3, 0.0, 0.0), 0.5),
            DVec3::X,
            1e-12,
        );
        assert_eq!(r.distance, 0.0);
    }
}
