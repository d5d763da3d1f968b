//! Contacts and closest points of two convex sets, each a core (a point, a segment, a
//! triangle or the whole shape) inflated by a radius: GJK with witnesses on the cores, the
//! radii applied along the line between the closest points when the cores are apart, EPA on
//! the full sets when they overlap. Cost: one GJK, plus EPA on deep overlaps.

use super::{ClosestPoints, Contact};
use crate::collide::gjk::{epa, gjk_closest};
use crate::collide::triangle::tri_support;
use crate::collide::{Pose, Shape};
use glam::DVec3;

/// The inner part of a convex shape, in some frame: a point (sphere), a segment (capsule),
/// a triangle, or the whole shape.
#[derive(Clone, Copy)]
pub(super) enum Core<'a> {
    Point(DVec3),
    Segment(DVec3, DVec3),
    Triangle([DVec3; 3]),
    Whole(&'a Shape, Pose),
}

impl Core<'_> {
    #[inline]
    pub(super) fn support(&self, d: DVec3) -> DVec3 {
        match *self {
            Core::Point(p) => p,
            Core::Segment(a, b) => {
                if (b - a).dot(d) > 0.0 {
                    b
                } else {
                    a
                }
            }
            Core::Triangle(ref t) => tri_support(t, d),
            Core::Whole(s, ref p) => p.transform_point(s.local_support(p.rotation.conjugate() * d)),
        }
    }

    fn centre(&self) -> DVec3 {
        match *self {
            Core::Point(p) => p,
            Core::Segment(a, b) => (a + b) * 0.5,
            Core::Triangle(t) => (t[0] + t[1] + t[2]) / 3.0,
            Core::Whole(_, p) => p.translation,
        }
    }
}

/// A convex primitive (not a mesh) at `p` as core and radius.
pub(super) fn core<'a>(s: &'a Shape, p: &Pose) -> (Core<'a>, f64) {
    match *s {
        Shape::Sphere { radius } => (Core::Point(p.translation), radius),
        Shape::Capsule { half_height, radius } => (
            Core::Segment(
                p.transform_point(DVec3::new(0.0, 0.0, -half_height)),
                p.transform_point(DVec3::new(0.0, 0.0, half_height)),
            ),
            radius,
        ),
        _ => (Core::Whole(s, *p), 0.0),
    }
}

pub(super) fn unit(d: DVec3) -> DVec3 {
    let l = d.length();
    if l > 0.0 {
        d / l
    } else {
        DVec3::X
    }
}

/// The penetration of two overlapping convex sets (cores with radii): EPA on the full sets.
pub(super) fn deep(a: &Core<'_>, ra: f64, b: &Core<'_>, rb: f64, scale: f64) -> Contact {
    let fa = |d: DVec3| a.support(d) + unit(d) * ra;
    let fb = |d: DVec3| b.support(d) + unit(d) * rb;
    let g = gjk_closest(fa, fb, a.centre() - b.centre(), 1e-12 * scale);
    Contact::of(epa(fa, fb, &g.simplex[..g.n], scale))
}

/// The contact of two convex sets, None when they are apart by more than the tolerance.
pub(super) fn pair_contact(a: &Core<'_>, ra: f64, b: &Core<'_>, rb: f64, scale: f64) -> Option<Contact> {
    let eps = 1e-12 * scale;
    let g = gjk_closest(|d| a.support(d), |d| b.support(d), a.centre() - b.centre(), eps);
    if g.distance > ra + rb + eps {
        return None;
    }
    if g.distance > eps {
        let n = (g.pb - g.pa) / g.distance;
        return Some(Contact {
            point_a: g.pa + n * ra,
            point_b: g.pb - n * rb,
            normal: n,
            depth: (ra + rb - g.distance).max(0.0),
            feature_a: 0,
            feature_b: 0,
        });
    }
    if ra == 0.0 && rb == 0.0 {
        return Some(Contact::of(epa(|d| a.support(d), |d| b.support(d), &g.simplex[..g.n], scale)));
    }
    Some(deep(a, ra, b, rb, scale))
}

/// The closest points of two convex sets (on overlap, the contact's midpoint twice).
pub(super) fn pair_closest(a: &Core<'_>, ra: f64, b: &Core<'_>, rb: f64, scale: f64) -> ClosestPoints {
    let eps = 1e-12 * scale;
    let g = gjk_closest(|d| a.support(d), |d| b.support(d), a.centre() - b.centre(), eps);
    if g.distance > ra + rb {
        let n = (g.pb - g.pa) / g.distance;
        return ClosestPoints {
            distance: g.distance - ra - rb,
            point_a: g.pa + n * ra,
            point_b: g.pb - n * rb,
            feature_a: 0,
            feature_b: 0,
        };
    }
    let c = pair_contact(a, ra, b, rb, scale).unwrap_or_else(|| deep(a, ra, b, rb, scale));
    ClosestPoints::touching(Some(c), c.point())
}
