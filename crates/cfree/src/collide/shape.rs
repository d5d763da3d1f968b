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
            Shape::Cuboid { .. } => "cuboid",
        }
    }
}
