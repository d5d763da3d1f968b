//! Detection: do two placed shapes intersect? One file per shape pair, one dispatcher.

mod capsule_capsule;
mod capsule_cuboid;
mod cuboid_cuboid;
mod sphere_capsule;
mod sphere_cuboid;
mod sphere_sphere;

pub use cuboid_cuboid::cuboid_cuboid;

use super::{Pose, Shape};
use crate::{Error, Result};

pub(crate) fn check_pose(what: &str, p: &Pose) -> Result<()> {
    if p.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(what, format!("{p:?}"), "poses must be finite"))
    }
}

/// Whether `a` at `pa` and `b` at `pb` intersect (touching counts). Errors on a non-finite
/// pose.
pub fn intersects(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> Result<bool> {
    check_pose("pose of the first shape", pa)?;
    check_pose("pose of the second shape", pb)?;
    use Shape::*;
    match (a, b) {
        (Mesh(m), Mesh(n)) => return Ok(super::mesh::mesh_mesh(m, pa, n, pb)),
        (Mesh(m), s) => return Ok(super::mesh::mesh_convex(m, pa, s, pb)),
        (s, Mesh(m)) => return Ok(super::mesh::mesh_convex(m, pb, s, pa)),
        _ => {}
    }
    if matches!(a, Cylinder { .. } | ConvexHull(_)) || matches!(b, Cylinder { .. } | ConvexHull(_)) {
        return Ok(super::convex::intersects(a, pa, b, pb));
    }
    // Primitives only from here: cloning them is a copy.
    Ok(match (a.clone(), b.clone()) {
        (Sphere { radius: r1 }, Sphere { radius: r2 }) => sphere_sphere::test(r1, pa, r2, pb),
        (Sphere { radius }, Capsule { half_height, radius: rc }) => {
            sphere_capsule::test(radius, pa, half_height, rc, pb)
        }
        (Capsule { half_height, radius: rc }, Sphere { radius }) => {
            sphere_capsule::test(radius, pb, half_height, rc, pa)
        }
        (Capsule { half_height: h1, radius: r1 }, Capsule { half_height: h2, radius: r2 }) => {
            capsule_capsule::test(h1, r1, pa, h2, r2, pb)
        }
        (Sphere { radius }, Cuboid { half_extents }) => sphere_cuboid::test(radius, pa, half_extents, pb),
        (Cuboid { half_extents }, Sphere { radius }) => sphere_cuboid::test(radius, pb, half_extents, pa),
        (Capsule { half_height, radius }, Cuboid { half_extents }) => {
            capsule_cuboid::test(half_height, radius, pa, half_extents, pb)
        }
        (Cuboid { half_extents }, Capsule { half_height, radius }) => {
            capsule_cuboid::test(half_height, radius, pb, half_extents, pa)
        }
        (Cuboid { half_extents: e1 }, Cuboid { half_extents: e2 }) => cuboid_cuboid(e1, pa, e2, pb),
        (Cylinder { .. } | ConvexHull(_) | Mesh(_), _) | (_, Cylinder { .. } | ConvexHull(_) | Mesh(_)) => {
            unreachable!("handled above")
        }
    })
}
