//! Rigid poses of the plane: a rotation stored as (cos θ, sin θ) and a translation,
//! x ↦ R x + t. Composition and inversion are a handful of multiplications; no
//! trigonometry after construction.

use crate::{Error, Result};
use glam::DVec2;

/// A rigid transformation of the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// (cos θ, sin θ) of the rotation angle θ.
    pub rotation: DVec2,
    /// The translation.
    pub translation: DVec2,
}

impl Pose {
    /// The identity.
    pub const IDENTITY: Pose = Pose { rotation: DVec2::X, translation: DVec2::ZERO };

    /// The pose that rotates by `theta` (radians, counter-clockwise) and then translates by
    /// (x, y).
    pub fn new(x: f64, y: f64, theta: f64) -> Self {
        // Within 2 ulp of libm's, for a third of the cost (see `crate::fastmath`).
        let (s, c) = crate::fastmath::sin_cos(theta);
        Pose { rotation: DVec2::new(c, s), translation: DVec2::new(x, y) }
    }

    /// A pure translation.
    pub fn from_translation(t: [f64; 2]) -> Self {
        Pose { rotation: DVec2::X, translation: DVec2::from_array(t) }
    }

    /// The pose of an SE(2) configuration `[x, y, θ]`; errors unless it has 3 finite values.
    pub fn from_se2(q: &[f64]) -> Result<Self> {
        crate::space::check_finite(3, q)?;
        Ok(Pose::new(q[0], q[1], q[2]))
    }

    /// The rotation angle in (−π, π].
    pub fn angle(&self) -> f64 {
        self.rotation.y.atan2(self.rotation.x)
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.rotation.is_finite() && self.translation.is_finite()
    }

    /// Errors, naming `what`, unless the pose is finite.
    pub(crate) fn check(&self, what: &str) -> Result<()> {
        if self.is_finite() {
            Ok(())
        } else {
            Err(Error::invalid(what, format!("{self:?}"), "poses must be finite"))
        }
    }

    /// The image of a direction (rotation only).
    #[inline]
    pub fn rotate(&self, v: DVec2) -> DVec2 {
        self.rotation.rotate(v)
    }

    /// The image of a point.
    #[inline]
    pub fn transform_point(&self, p: DVec2) -> DVec2 {
        self.rotation.rotate(p) + self.translation
    }

    /// A world point in this pose's frame: R⁻¹ (p − t).
    #[inline]
    pub fn inv_mul_point(&self, p: DVec2) -> DVec2 {
        let r = DVec2::new(self.rotation.x, -self.rotation.y);
        r.rotate(p - self.translation)
    }

    /// The composition self · other (apply `other`, then `self`).
    #[inline]
    pub fn mul(&self, other: &Pose) -> Pose {
        Pose {
            rotation: self.rotation.rotate(other.rotation),
            translation: self.transform_point(other.translation),
        }
    }

    /// The pose of `other` seen from this one: self⁻¹ · other.
    #[inline]
    pub fn inv_mul(&self, other: &Pose) -> Pose {
        let r = DVec2::new(self.rotation.x, -self.rotation.y);
        Pose {
            rotation: r.rotate(other.rotation),
            translation: r.rotate(other.translation - self.translation),
        }
    }
}
