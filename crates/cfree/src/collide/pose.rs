//! Rigid poses: a unit quaternion and a translation, x ↦ R x + t.

use crate::{Error, Result};
use glam::{DQuat, DVec3};

/// A rigid transformation of 3D space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// The rotation (unit quaternion).
    pub rotation: DQuat,
    /// The translation.
    pub translation: DVec3,
}

impl Pose {
    /// The identity.
    pub const IDENTITY: Pose = Pose { rotation: DQuat::IDENTITY, translation: DVec3::ZERO };

    /// A pure translation.
    pub fn from_translation(t: [f64; 3]) -> Self {
        Pose { rotation: DQuat::IDENTITY, translation: DVec3::from_array(t) }
    }

    /// The pose of an SE(3) configuration `[x, y, z, qx, qy, qz, qw]`; the quaternion must be
    /// finite and of unit norm within 1e-6 (it is renormalised).
    pub fn from_se3(q: &[f64]) -> Result<Self> {
        crate::space::check_finite(7, q)?;
        let rot = DQuat::from_xyzw(q[3], q[4], q[5], q[6]);
        let n = rot.length();
        if (n - 1.0).abs() > crate::space::QUATERNION_NORM_TOLERANCE {
            return Err(Error::invalid(
                "pose quaternion",
                format!("{:?} (norm {n})", &q[3..7]),
                "must have unit norm",
            ));
        }
        Ok(Pose { rotation: rot / n, translation: DVec3::new(q[0], q[1], q[2]) })
    }

    /// A planar pose `[x, y, θ]` (rotation about z).
    pub fn from_se2(q: &[f64]) -> Result<Self> {
        crate::space::check_finite(3, q)?;
        Ok(Pose { rotation: DQuat::from_rotation_z(q[2]), translation: DVec3::new(q[0], q[1], 0.0) })
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.rotation.is_finite() && self.translation.is_finite()
    }

    /// The image of a point.
    #[inline]
    pub fn transform_point(&self, p: DVec3) -> DVec3 {
        self.rotation * p + self.translation
    }

    /// The composition self · other (apply `other`, then `self`).
    #[inline]
    pub fn mul(&self, other: &Pose) -> Pose {
        Pose {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// A world point in this pose's frame: R⁻¹ (p − t).
    #[inline]
    pub fn inv_mul_point(&self, p: DVec3) -> DVec3 {
        self.rotation.conjugate() * (p - self.translation)
    }

    /// The pose of `other` seen from this one: self⁻¹ · other.
    #[inline]
    pub fn inv_mul(&self, other: &Pose) -> Pose {
        let inv = self.rotation.conjugate();
        Pose { rotation: inv * other.rotation, translation: inv * (other.translation - self.translation) }
    }
}
