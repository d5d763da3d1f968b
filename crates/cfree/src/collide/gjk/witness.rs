//! GJK that keeps its witnesses: each simplex vertex w = a − b remembers the support points
//! a ∈ A and b ∈ B it came from, and the closest point of the simplex is found with its
//! barycentric coordinates (Ericson, Real-Time Collision Detection §5.1.5 and §9.5), so the
//! closest points of A and B are the same combinations of the a's and b's. On overlap it
//! returns the simplex that encloses the origin, from which EPA starts.
//! Cost: as [`super::distance`] plus carrying two more points per vertex; used by the
//! determination queries (contacts, closest points), not by detection.

use super::simplex::{closest_on_witness_simplex, Vert};
use glam::DVec3;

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
        match closest_on_witness_simplex(&mut trial, &mut tn, &mut tl) {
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
        let support_t = move |d: DVec3| crate::collide::triangle::tri_support(&tri, d);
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
