//! GJK as a boolean test: whether two convex sets touch or overlap, stopping at the first
//! separating plane a support point reveals (no), or when the simplex encloses the origin
//! or comes within `eps` of it (yes). Cost: as [`super::distance`]'s loop, far fewer
//! iterations on separated pairs.

use super::simplex::closest_on_simplex;
use glam::DVec3;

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
