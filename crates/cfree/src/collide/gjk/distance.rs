//! GJK distance (Gilbert, Johnson & Keerthi 1988) between convex sets given by support
//! functions: the point of the simplex nearest the origin ([`super::simplex`]) walks down
//! to the Minkowski difference's nearest point. For polytopes (boxes) it terminates with
//! the exact distance up to rounding; for curved shapes it stops when the duality gap
//! |v|² − v·w falls below 1e-14 |v|². Cost: a handful of iterations of one support call
//! per shape and an O(1) simplex step.

use super::simplex::closest_on_simplex;
use glam::DVec3;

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
