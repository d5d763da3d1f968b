//! GJK distance (Gilbert, Johnson & Keerthi 1988) between convex shapes given by support
//! functions, with the closest point of each simplex found by Voronoi-region tests
//! (Ericson, Real-Time Collision Detection §5.1). For polytopes (boxes) it terminates with
//! the exact distance up to rounding; for curved shapes it stops when the duality gap
//! |v|² − v·w falls below 1e-14 |v|².
//! Cost: a handful of iterations of one support call per shape and an O(1) simplex step.

use glam::DVec3;

/// Closest point to the origin of the simplex `s[..n]`; the simplex is reduced in place to
/// the vertices that support that point. Returns the point, or None when the origin lies
/// inside a tetrahedron.
fn closest_on_simplex(s: &mut [DVec3; 4], n: &mut usize) -> Option<DVec3> {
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
            let (p, verts) = closest_on_triangle(s[0], s[1], s[2]);
            let mut k = 0;
            let tri = [s[0], s[1], s[2]];
            for (i, keep) in verts.iter().enumerate() {
                if *keep {
                    s[k] = tri[i];
                    k += 1;
                }
            }
            *n = k;
            Some(p)
        }
        _ => {
            let (a, b, c, d) = (s[0], s[1], s[2], s[3]);
            // A flat tetrahedron (the new point in the old triangle's plane, common with box
            // corners) has no inside: its closest point is the nearest of its faces'.
            let vol = (b - a).dot((c - a).cross(d - a));
            let scale = (b - a).length().max((c - a).length()).max((d - a).length());
            let flat = vol.abs() <= 1e-12 * scale * scale * scale;
            let faces = [(a, b, c, d), (a, c, d, b), (a, d, b, c), (b, d, c, a)];
            let mut best: Option<(f64, DVec3, [DVec3; 3], [bool; 3])> = None;
            let mut inside = true;
            for (p, q, r, opp) in faces {
                let nrm = (q - p).cross(r - p);
                let side_origin = (-p).dot(nrm);
                let side_opp = (opp - p).dot(nrm);
                // The origin is outside this face when it lies on the other side from the
                // opposite vertex; a flat tetrahedron contains nothing, so every face counts.
                if flat || side_origin * side_opp < 0.0 {
                    inside = false;
                    let (x, keep) = closest_on_triangle(p, q, r);
                    let d2 = x.length_squared();
                    if best.is_none_or(|b| d2 < b.0) {
                        best = Some((d2, x, [p, q, r], keep));
                    }
                }
            }
            if inside {
                return None;
            }
            let (_, x, tri, keep) = best.expect("outside some face");
            let mut k = 0;
            for i in 0..3 {
                if keep[i] {
                    s[k] = tri[i];
                    k += 1;
                }
            }
            *n = k;
            Some(x)
        }
    }
}

/// Closest point to the origin of triangle abc and which vertices support it (the Voronoi
/// region's vertices, shared with the witness-keeping GJK).
fn closest_on_triangle(a: DVec3, b: DVec3, c: DVec3) -> (DVec3, [bool; 3]) {
    let (w, keep) = super::closest::triangle_region(a, b, c);
    (a * w[0] + b * w[1] + c * w[2], keep)
}

/// The distance between convex sets A and B given their support functions
/// (`support_a(d)` = the point of A farthest along d); 0 when they touch or overlap.
pub(crate) fn gjk_distance(
    support_a: impl Fn(DVec3) -> DVec3,
    support_b: impl Fn(DVec3) -> DVec3,
    initial: DVec3,
) -> f64 {
    let md = |d: DVec3| support_a(d) - support_b(-d);
    let mut v = md(if initial.length_squared() > 0.0 { initial } else { DVec3::X });
    // The simplex starts as {v}, so that v is always its closest point and |v| decreases.
    let mut s = [v, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO];
    let mut n = 1usize;
    for _ in 0..64 {
        let vv = v.length_squared();
        if vv <= 1e-300 {
            return 0.0;
        }
        let w = md(-v);
        // Duality gap: |v|² − v·w bounds how far |v| is above the true distance.
        if vv - v.dot(w) <= 1e-14 * vv || s[..n].contains(&w) {
            break;
        }
        s[n] = w;
        n += 1;
        match closest_on_simplex(&mut s, &mut n) {
            None => return 0.0,
            Some(p) => {
                if p.length_squared() >= vv {
                    // No progress (rounding): v is as good as it gets.
                    break;
                }
                v = p;
            }
        }
    }
    v.length()
}

/// Whether convex sets A and B touch or overlap (GJK as a boolean test): stops as soon as a
/// support point fails to pass the origin (a separating plane, so no), the simplex encloses
/// the origin, or the closest point comes within `eps` of it (yes). Far cheaper than the
/// distance on separated pairs, which exit after a few iterations.
pub(crate) fn gjk_intersects(
    support_a: impl Fn(DVec3) -> DVec3,
    support_b: impl Fn(DVec3) -> DVec3,
    initial: DVec3,
    eps: f64,
) -> bool {
    let md = |d: DVec3| support_a(d) - support_b(-d);
    let mut v = md(if initial.length_squared() > 0.0 { initial } else { DVec3::X });
    let mut s = [v, DVec3::ZERO, DVec3::ZERO, DVec3::ZERO];
    let mut n = 1usize;
    for _ in 0..128 {
        let vv = v.length_squared();
        if vv <= eps * eps {
            return true;
        }
        let w = md(-v);
        // All of A − B lies beyond the plane through w normal to v: the origin is outside
        // by at least v·w / |v|.
        if v.dot(w) > eps * vv.sqrt() {
            return false;
        }
        // Converged without separating: the distance is below the duality gap.
        if vv - v.dot(w) <= 1e-14 * vv || s[..n].contains(&w) {
            return vv.sqrt() <= eps;
        }
        s[n] = w;
        n += 1;
        match closest_on_simplex(&mut s, &mut n) {
            None => return true,
            Some(p) => {
                if p.length_squared() >= vv {
                    return vv.sqrt() <= eps;
                }
                v = p;
            }
        }
    }
    v.length() <= eps
}
