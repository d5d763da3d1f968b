//! 3D shapes that are mirror-symmetric about the z = 0 plane, seen as planar shapes: their
//! cross-section at z = 0. Two convex bodies symmetric about a plane intersect exactly when
//! their cross-sections do (if p lies in both, so does its mirror image, hence the midpoint,
//! which is in the plane), so a planar scene of prisms and balls centred on the plane —
//! the way scenes describe 2D worlds — can be answered by the planar kernels exactly and
//! several times faster than by the 3D ones.
//!
//! Symmetric: a sphere, capsule, cylinder or box whose pose turns about z only and has
//! z = 0; a convex hull whose points come in mirror pairs (a prism). Meshes are not
//! converted. Cost: O(n log n) for a hull, once.

use super::{Pose, Shape};
use crate::collide::{Pose as Pose3, Shape as Shape3};
use glam::{DVec2, DVec3};

/// The planar pose of a 3D pose that turns about z only and lies in z = 0.
pub fn planar_pose(p: &Pose3) -> Option<Pose> {
    let (r, t) = (p.rotation, p.translation);
    if r.x != 0.0 || r.y != 0.0 || t.z != 0.0 || !p.is_finite() {
        return None;
    }
    let theta = 2.0 * r.z.atan2(r.w);
    let (s, c) = theta.sin_cos();
    Some(Pose { rotation: DVec2::new(c, s), translation: DVec2::new(t.x, t.y) })
}

/// The cross-section at z = 0 of a 3D shape placed at `pose`, when both are symmetric
/// about that plane (see the module doc); None otherwise.
pub fn section(shape: &Shape3, pose: &Pose3) -> Option<(Shape, Pose)> {
    let p = planar_pose(pose)?;
    let s = match shape {
        Shape3::Sphere { radius } => Shape::Circle { radius: *radius },
        Shape3::Capsule { radius, .. } | Shape3::Cylinder { radius, .. } => Shape::Circle { radius: *radius },
        Shape3::Cuboid { half_extents } => {
            Shape::Rectangle { half_extents: [half_extents[0], half_extents[1]] }
        }
        Shape3::ConvexHull(h) => {
            let pts = h.points();
            // Symmetric about z = 0: every corner's mirror image lies in the hull (a hull with
            // faces may keep points inside a face as corners; a flat one is its points).
            let poly = h.polytope();
            let scale = pts.iter().map(|p| p.abs().max_element()).fold(1.0, f64::max);
            let inside = |p: DVec3| {
                poly.faces
                    .iter()
                    .zip(&poly.normals)
                    .all(|(f, n)| n.dot(p - pts[f[0] as usize]) <= 1e-9 * scale)
            };
            let mirrored = if poly.faces.is_empty() {
                pts.iter().all(|q| pts.iter().any(|m| m.x == q.x && m.y == q.y && m.z == -q.z))
            } else {
                pts.iter().all(|q| inside(DVec3::new(q.x, q.y, -q.z)))
            };
            if !mirrored {
                return None;
            }
            let h = super::shape::hull(pts.iter().map(|q| DVec2::new(q.x, q.y)).collect());
            if h.len() < 3 {
                return None;
            }
            Shape::ConvexPolygon(h.into())
        }
        Shape3::Mesh(_) => return None,
    };
    Some((s, p))
}
