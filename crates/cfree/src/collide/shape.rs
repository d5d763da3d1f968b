//! The primitive shapes, each in its own frame (see the module conventions).

use crate::{Error, Result};

/// A solid 3D primitive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A ball of the given radius, centred on the origin.
    Sphere {
        /// Radius ≥ 0.
        radius: f64,
    },
    /// Points within `radius` of the segment (0, 0, ±half_height).
    Capsule {
        /// Half the length of the axis segment, ≥ 0.
        half_height: f64,
        /// Radius ≥ 0.
        radius: f64,
    },
    /// A solid circular cylinder: radius `radius` about the z axis, z ∈ [−half_height,
    /// half_height] (FCL / coal convention; parry's cylinder is along y).
    Cylinder {
        /// Half the height, ≥ 0.
        half_height: f64,
        /// Radius ≥ 0.
        radius: f64,
    },
    /// An axis-aligned box centred on the origin.
    Cuboid {
        /// Half the side lengths along x, y, z, each ≥ 0.
        half_extents: [f64; 3],
    },
}

fn dimension(what: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(what, v, "must be finite and ≥ 0"))
    }
}

impl Shape {
    /// A sphere.
    pub fn sphere(radius: f64) -> Result<Self> {
        Ok(Shape::Sphere { radius: dimension("sphere radius", radius)? })
    }

    /// A capsule along z.
    pub fn capsule(half_height: f64, radius: f64) -> Result<Self> {
        Ok(Shape::Capsule {
            half_height: dimension("capsule half_height", half_height)?,
            radius: dimension("capsule radius", radius)?,
        })
    }

    /// A cylinder along z.
    pub fn cylinder(half_height: f64, radius: f64) -> Result<Self> {
        Ok(Shape::Cylinder {
            half_height: dimension("cylinder half_height", half_height)?,
            radius: dimension("cylinder radius", radius)?,
        })
    }

    /// The point of the shape (in its own frame) farthest along `d` (any non-zero vector):
    /// the support function that GJK needs.
    pub fn local_support(&self, d: glam::DVec3) -> glam::DVec3 {
        use glam::DVec3;
        let unit = |v: DVec3| {
            let l = v.length();
            if l > 0.0 {
                v / l
            } else {
                DVec3::X
            }
        };
        match *self {
            Shape::Sphere { radius } => unit(d) * radius,
            Shape::Capsule { half_height, radius } => {
                DVec3::new(0.0, 0.0, half_height.copysign(d.z)) + unit(d) * radius
            }
            Shape::Cylinder { half_height, radius } => {
                let r = (d.x * d.x + d.y * d.y).sqrt();
                let (x, y) = if r > 0.0 { (d.x / r * radius, d.y / r * radius) } else { (radius, 0.0) };
                DVec3::new(x, y, half_height.copysign(d.z))
            }
            Shape::Cuboid { half_extents: e } => {
                DVec3::new(e[0].copysign(d.x), e[1].copysign(d.y), e[2].copysign(d.z))
            }
        }
    }

    /// A box.
    pub fn cuboid(half_extents: [f64; 3]) -> Result<Self> {
        for (k, v) in half_extents.iter().enumerate() {
            dimension(&format!("cuboid half_extents[{k}]"), *v)?;
        }
        Ok(Shape::Cuboid { half_extents })
    }

    /// A short name, for messages.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Sphere { .. } => "sphere",
            Shape::Capsule { .. } => "capsule",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Cuboid { .. } => "cuboid",
        }
    }
}
