//! SO(3): 3D rotations as unit quaternions `[x, y, z, w]` (scalar last, as OMPL, glam and
//! Eigen's coefficient order).
//!
//! - Distance: the rotation angle of q1⁻¹ q2, in [0, π]. q and −q are the same rotation.
//!   Computed as 4·atan2(|q1 − s q2|, |q1 + s q2|) with s = sign(q1·q2), which is accurate for
//!   both tiny and large angles (acos of the dot product loses half the digits near 0).
//!   Note OMPL's `SO3StateSpace::distance` returns half this angle.
//! - Interpolation: slerp along the shorter arc (the sign of `b` is flipped when q1·q2 < 0),
//!   with normalised lerp when the angle is below 1e-9.
//! - Uniform sampling: Shoemake's map from [0, 1)^3, which preserves the Haar measure, so
//!   quasi-random points stay low-discrepancy on SO(3).
//! - Bounds: unit norm within [`QUATERNION_NORM_TOLERANCE`]; `enforce_bounds` renormalises.

use super::{check_finite, Metric, Space};
use crate::{Error, Result};
use std::f64::consts::TAU;

/// How far |q| may be from 1 before a quaternion is rejected as input.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// The rotation group of space, as unit quaternions `[x, y, z, w]`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct So3;

impl So3 {
    /// SO(3).
    pub fn new() -> Self {
        So3
    }
}

#[inline]
fn dot4(a: &[f64], b: &[f64]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// Rotation angle between two unit quaternions, in [0, π].
#[inline]
pub fn quaternion_angle(a: &[f64], b: &[f64]) -> f64 {
    let s = if dot4(a, b) < 0.0 { -1.0 } else { 1.0 };
    let mut dm = 0.0;
    let mut dp = 0.0;
    for i in 0..4 {
        let m = a[i] - s * b[i];
        let p = a[i] + s * b[i];
        dm += m * m;
        dp += p * p;
    }
    4.0 * dm.sqrt().atan2(dp.sqrt())
}

/// Shoemake's uniform map from [0, 1)^3 to unit quaternions `[x, y, z, w]`.
#[inline]
pub fn shoemake(u: &[f64], out: &mut [f64]) {
    let s1 = (1.0 - u[0]).sqrt();
    let s2 = u[0].sqrt();
    let (a1, a2) = (TAU * u[1], TAU * u[2]);
    out[0] = s1 * a1.sin();
    out[1] = s1 * a1.cos();
    out[2] = s2 * a2.sin();
    out[3] = s2 * a2.cos();
}

/// Slerp between unit quaternions along the shorter arc.
pub fn slerp(a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
    let s = if dot4(a, b) < 0.0 { -1.0 } else { 1.0 };
    // Half of the angle between a and s·b on S^3.
    let theta = quaternion_angle(a, b) / 2.0;
    if theta < 1e-9 {
        for i in 0..4 {
            out[i] = a[i] + t * (s * b[i] - a[i]);
        }
        normalize(out);
        return;
    }
    let sin = theta.sin();
    let wa = ((1.0 - t) * theta).sin() / sin;
    let wb = s * (t * theta).sin() / sin;
    for i in 0..4 {
        out[i] = wa * a[i] + wb * b[i];
    }
}

/// Scales `q` to unit norm; the zero quaternion becomes the identity.
pub fn normalize(q: &mut [f64]) {
    let n = dot4(q, q).sqrt();
    if n > 0.0 && n.is_finite() {
        for x in q.iter_mut().take(4) {
            *x /= n;
        }
    } else {
        q[..4].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
    }
}

/// Checks that the quaternion at `q[..4]` is finite and of unit norm within tolerance.
pub(crate) fn check_quaternion(q: &[f64], offset: usize) -> Result<()> {
    let n = dot4(q, q).sqrt();
    if (n - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
        return Err(Error::invalid(
            format!("quaternion q[{}..{}]", offset, offset + 4),
            format!("{:?} (norm {n})", &q[..4]),
            format!("must have unit norm within {QUATERNION_NORM_TOLERANCE}"),
        ));
    }
    Ok(())
}

impl Metric for So3 {
    fn topology(&self) -> super::Topology {
        super::Topology::Quaternion
    }

    fn dim(&self) -> usize {
        4
    }

    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        quaternion_angle(a, b)
    }

    fn check(&self, q: &[f64]) -> Result<()> {
        check_finite(4, q)?;
        check_quaternion(q, 0)
    }
}

impl Space for So3 {
    fn unit_dim(&self) -> usize {
        3
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        slerp(a, b, t, out);
    }

    fn map_unit(&self, u: &[f64], out: &mut [f64]) {
        shoemake(u, out);
    }

    fn enforce_bounds(&self, q: &mut [f64]) {
        normalize(q);
    }

    fn satisfies_bounds(&self, q: &[f64]) -> bool {
        (dot4(q, q).sqrt() - 1.0).abs() <= QUATERNION_NORM_TOLERANCE
    }

    fn max_extent(&self) -> f64 {
        std::f64::consts::PI
    }

    fn name(&self) -> String {
        "SO(3)".into()
    }

    fn boxed_clone(&self) -> Box<dyn Space> {
        Box::new(*self)
    }
}
