//! Any pair with a cylinder or a convex hull (or any other pair without a closed form):
//! GJK on the two shapes' support functions ([`Shape::local_support`] mapped through the
//! poses). Detection is GJK as a boolean test (a separating plane ends it early) with a
//! touching tolerance of 1e-12 · size. The distance is GJK run to convergence: it stops on
//! the duality gap |v|² − v·w ≤ 1e-14 |v|² (or after 64 steps, or when rounding stops
//! progress); the reported distance is the length of a point of A − B, so never below the
//! true one, and within ~1e-10 of it in the tests (curved shapes converge in tens of
//! iterations). Cost ≈ 0.2–0.5 µs a pair; a hull's support scans its points.

use super::gjk::{gjk_distance, gjk_intersects};
use super::{Pose, Shape};
use glam::DVec3;

fn support(s: &Shape, p: &Pose, d: DVec3) -> DVec3 {
    p.transform_point(s.local_support(p.rotation.conjugate() * d))
}

pub(crate) fn size(s: &Shape) -> f64 {
    match *s {
        Shape::Sphere { radius } => radius,
        Shape::Capsule { half_height, radius } | Shape::Cylinder { half_height, radius } => {
            half_height + radius
        }
        Shape::Cuboid { half_extents: e } => e[0].max(e[1]).max(e[2]),
        Shape::ConvexHull(ref h) => h.points().iter().map(|p| p.length()).fold(0.0, f64::max),
        Shape::Mesh(ref m) => m.vertices().iter().map(|p| p.length()).fold(0.0, f64::max),
    }
}

/// The distance between two placed convex shapes by GJK (0 when they touch or overlap).
pub(crate) fn distance(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> f64 {
    gjk_distance(|d| support(a, pa, d), |d| support(b, pb, d), pa.translation - pb.translation)
}

/// Whether two placed convex shapes touch or overlap, by GJK.
pub(crate) fn intersects(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> bool {
    let eps = 1e-12 * (1.0 + size(a) + size(b));
    gjk_intersects(|d| support(a, pa, d), |d| support(b, pb, d), pa.translation - pb.translation, eps)
}
