//! Distance between two placed shapes: the gap when separated, 0 when they touch or
//! overlap. One file per shape pair, one dispatcher.

mod capsule_capsule;
mod capsule_cuboid;
mod cuboid_cuboid;
mod sphere_capsule;
mod sphere_cuboid;
mod sphere_sphere;

use super::intersect::check_pose;
use super::{Pose, Shape};
use crate::Result;

/// [`distance()`] when it is below `bound`, else some value ≥ `bound`: the question a
/// clearance query asks (is the gap at least `bound`, and if not, what is it). Meshes stop
/// early: node pairs `bound` apart are never descended (see `mesh/clearance.rs`); other
/// pairs are measured whole. NaN bounds count as +∞.
pub fn distance_below(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose, bound: f64) -> Result<f64> {
    check_pose("pose of the first shape", pa)?;
    check_pose("pose of the second shape", pb)?;
    use Shape::*;
    Ok(match (a, b) {
        (Mesh(m), Mesh(n)) => super::mesh::mesh_mesh_clearance(m, pa, n, pb, bound),
        (Mesh(m), s) => super::mesh::mesh_convex_clearance(m, pa, s, pb, bound),
        (s, Mesh(m)) => super::mesh::mesh_convex_clearance(m, pb, s, pa, bound),
        _ => distance(a, pa, b, pb)?,
    })
}

/// The distance between `a` at `pa` and `b` at `pb` (≥ 0).
pub fn distance(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> Result<f64> {
    check_pose("pose of the first shape", pa)?;
    check_pose("pose of the second shape", pb)?;
    use Shape::*;
    match (a, b) {
        (Mesh(m), Mesh(n)) => return Ok(super::mesh::mesh_mesh_clearance(m, pa, n, pb, f64::INFINITY)),
        (Mesh(m), s) => return Ok(super::mesh::mesh_convex_distance(m, pa, s, pb)),
        (s, Mesh(m)) => return Ok(super::mesh::mesh_convex_distance(m, pb, s, pa)),
        _ => {}
    }
    if matches!(a, Cylinder { .. } | ConvexHull(_)) || matches!(b, Cylinder { .. } | ConvexHull(_)) {
        return Ok(super::convex::distance(a, pa, b, pb).max(0.0));
    }
    let d = match (a.clone(), b.clone()) {
        (Sphere { radius: r1 }, Sphere { radius: r2 }) => sphere_sphere::distance(r1, pa, r2, pb),
        (Sphere { radius }, Capsule { half_height, radius: rc }) => {
            sphere_capsule::distance(radius, pa, half_height, rc, pb)
        }
        (Capsule { half_height, radius: rc }, Sphere { radius }) => {
            sphere_capsule::distance(radius, pb, half_height, rc, pa)
        }
        (Capsule { half_height: h1, radius: r1 }, Capsule { half_height: h2, radius: r2 }) => {
            capsule_capsule::distance(h1, r1, pa, h2, r2, pb)
        }
        (Sphere { radius }, Cuboid { half_extents }) => sphere_cuboid::distance(radius, pa, half_extents, pb),
        (Cuboid { half_extents }, Sphere { radius }) => sphere_cuboid::distance(radius, pb, half_extents, pa),
        (Capsule { half_height, radius }, Cuboid { half_extents }) => {
            capsule_cuboid::distance(half_height, radius, pa, half_extents, pb)
        }
        (Cuboid { half_extents }, Capsule { half_height, radius }) => {
            capsule_cuboid::distance(half_height, radius, pb, half_extents, pa)
        }
        (Cuboid { half_extents: e1 }, Cuboid { half_extents: e2 }) => cuboid_cuboid::distance(e1, pa, e2, pb),
        (Cylinder { .. } | ConvexHull(_) | Mesh(_), _) | (_, Cylinder { .. } | ConvexHull(_) | Mesh(_)) => {
            unreachable!("handled above")
        }
    };
    Ok(d.max(0.0))
}
