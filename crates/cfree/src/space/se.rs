//! SE(2) = R² × SO(2) and SE(3) = R³ × SO(3): the rigid-body spaces, specialised.
//!
//! Both are the weighted compound with p = 2:
//! ρ = √(c_t ρ_trans² + c_r ρ_rot²), where ρ_trans is the Euclidean distance of the positions
//! and ρ_rot the SO(2) / SO(3) distance (rotation angle, in radians).
//!
//! Default weights: c_t = [`DEFAULT_TRANSLATION_WEIGHT`] = 1 and
//! c_r = [`DEFAULT_ROTATION_WEIGHT`] = 0.25, i.e. one radian counts as half a unit of length.
//! The translation weight is the larger one, as the lecture recommends: with a unit workspace
//! and rotations of up to π, an unweighted metric lets rotation dominate the nearest-neighbour
//! choice and the tree grows by spinning in place. (The scale matches OMPL's SE(2) default,
//! d_R² + 0.5 d_SO2, and its SE(3) d_R³ + d_SO3 with OMPL's half-angle SO(3) distance.)
//!
//! Coordinates: SE(2) `[x, y, θ]`; SE(3) `[x, y, z, qx, qy, qz, qw]`. Same results as
//! [`super::Compound`] of the parts (tested), without the virtual calls.

use super::real::check_box;
use super::so2::{angle_distance, So2};
use super::so3::{check_quaternion, normalize, quaternion_angle, shoemake, slerp};
use super::{check_finite, Metric, Space};
use crate::{Error, Result};

/// Default weight c_t on squared translation distance.
pub const DEFAULT_TRANSLATION_WEIGHT: f64 = 1.0;
/// Default weight c_r on squared rotation distance (radians²).
pub const DEFAULT_ROTATION_WEIGHT: f64 = 0.25;

fn check_weights(wt: f64, wr: f64) -> Result<()> {
    for (name, w) in [("translation weight", wt), ("rotation weight", wr)] {
        if !(w >= 0.0 && w.is_finite()) {
            return Err(Error::invalid(name, w, "weights must be finite and ≥ 0"));
        }
    }
    Ok(())
}

fn fixed<const N: usize>(what: &str, v: &[f64]) -> Result<[f64; N]> {
    v.try_into().map_err(|_| Error::invalid(what, v.len(), format!("need exactly {N} values")))
}

/// Planar rigid-body poses `[x, y, θ]`, position bounded by a box.
#[derive(Debug, Clone, PartialEq)]
pub struct Se2 {
    lower: [f64; 2],
    upper: [f64; 2],
    wt: f64,
    wr: f64,
}

impl Se2 {
    /// SE(2) with positions in `[lower, upper]` (2 values each) and the default weights.
    pub fn new(lower: &[f64], upper: &[f64]) -> Result<Self> {
        Self::with_weights(lower, upper, DEFAULT_TRANSLATION_WEIGHT, DEFAULT_ROTATION_WEIGHT)
    }

    /// SE(2) with explicit weights c_t (translation) and c_r (rotation).
    pub fn with_weights(lower: &[f64], upper: &[f64], wt: f64, wr: f64) -> Result<Self> {
        let lower = fixed::<2>("lower bounds of SE(2)", lower)?;
        let upper = fixed::<2>("upper bounds of SE(2)", upper)?;
        check_box(&lower, &upper)?;
        check_weights(wt, wr)?;
        Ok(Se2 { lower, upper, wt, wr })
    }

    /// The weights (c_t, c_r).
    pub fn weights(&self) -> (f64, f64) {
        (self.wt, self.wr)
    }

    /// Position bounds (lower, upper).
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        (self.lower, self.upper)
    }
}

impl Metric for Se2 {
    fn topology(&self) -> super::Topology {
        super::Topology::Product {
            parts: vec![
                (super::Topology::Real { len: 2, norm: super::Norm::L2 }, self.wt),
                (super::Topology::Angle, self.wr),
            ],
            p: 2.0,
        }
    }

    fn dim(&self) -> usize {
        3
    }

    // Always inlined: the kd-tree calls it per candidate from its AVX2 build, which LLVM
    // otherwise leaves as a call.
    #[inline(always)]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        let dx = a[0] - b[0];
        let dy = a[1] - b[1];
        let dr = angle_distance(a[2], b[2]);
        (self.wt * (dx * dx + dy * dy) + self.wr * dr * dr).sqrt()
    }

    #[inline(always)]
    fn distance_within(&self, a: &[f64], b: &[f64], limit: f64) -> Option<f64> {
        let dx = a[0] - b[0];
        let dy = a[1] - b[1];
        if super::beyond(self.wt * (dx * dx + dy * dy), limit) {
            return None;
        }
        let d = self.distance(a, b);
        (d <= limit).then_some(d)
    }
}

impl Space for Se2 {
    fn unit_dim(&self) -> usize {
        3
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        out[0] = a[0] + t * (b[0] - a[0]);
        out[1] = a[1] + t * (b[1] - a[1]);
        So2.interpolate(&a[2..3], &b[2..3], t, &mut out[2..3]);
    }

    fn map_unit(&self, u: &[f64], out: &mut [f64]) {
        for i in 0..2 {
            out[i] = self.lower[i] + u[i] * (self.upper[i] - self.lower[i]);
        }
        So2.map_unit(&u[2..3], &mut out[2..3]);
    }

    fn enforce_bounds(&self, q: &mut [f64]) {
        for i in 0..2 {
            q[i] = q[i].clamp(self.lower[i], self.upper[i]);
        }
        So2.enforce_bounds(&mut q[2..3]);
    }

    fn satisfies_bounds(&self, q: &[f64]) -> bool {
        (0..2).all(|i| q[i] >= self.lower[i] && q[i] <= self.upper[i]) && So2.satisfies_bounds(&q[2..3])
    }

    fn max_extent(&self) -> f64 {
        let dx = self.upper[0] - self.lower[0];
        let dy = self.upper[1] - self.lower[1];
        let pi = std::f64::consts::PI;
        (self.wt * (dx * dx + dy * dy) + self.wr * pi * pi).sqrt()
    }

    /// The larger of the translation over the bounds' diagonal and the turn over π (OMPL's
    /// SE(2): R² and SO(2) components, each at its own resolution).
    fn extent_fraction(&self, a: &[f64], b: &[f64]) -> f64 {
        let (ex, ey) = (self.upper[0] - self.lower[0], self.upper[1] - self.lower[1]);
        let (dx, dy) = (a[0] - b[0], a[1] - b[1]);
        let t = ((dx * dx + dy * dy) / (ex * ex + ey * ey)).sqrt();
        t.max(angle_distance(a[2], b[2]) / std::f64::consts::PI)
    }

    fn name(&self) -> String {
        "SE(2)".into()
    }

    fn boxed_clone(&self) -> Box<dyn Space> {
        Box::new(self.clone())
    }
}

/// Spatial rigid-body poses `[x, y, z, qx, qy, qz, qw]`, position bounded by a box.
#[derive(Debug, Clone, PartialEq)]
pub struct Se3 {
    lower: [f64; 3],
    upper: [f64; 3],
    wt: f64,
    wr: f64,
}

impl Se3 {
    /// SE(3) with positions in `[lower, upper]` (3 values each) and the default weights.
    pub fn new(lower: &[f64], upper: &[f64]) -> Result<Self> {
        Self::with_weights(lower, upper, DEFAULT_TRANSLATION_WEIGHT, DEFAULT_ROTATION_WEIGHT)
    }

    /// SE(3) with explicit weights c_t (translation) and c_r (rotation).
    pub fn with_weights(lower: &[f64], upper: &[f64], wt: f64, wr: f64) -> Result<Self> {
        let lower = fixed::<3>("lower bounds of SE(3)", lower)?;
        let upper = fixed::<3>("upper bounds of SE(3)", upper)?;
        check_box(&lower, &upper)?;
        check_weights(wt, wr)?;
        Ok(Se3 { lower, upper, wt, wr })
    }

    /// The weights (c_t, c_r).
    pub fn weights(&self) -> (f64, f64) {
        (self.wt, self.wr)
    }

    /// Position bounds (lower, upper).
    pub fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        (self.lower, self.upper)
    }
}

impl Metric for Se3 {
    fn topology(&self) -> super::Topology {
        super::Topology::Product {
            parts: vec![
                (super::Topology::Real { len: 3, norm: super::Norm::L2 }, self.wt),
                (super::Topology::Quaternion, self.wr),
            ],
            p: 2.0,
        }
    }

    fn dim(&self) -> usize {
        7
    }

    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        let dx = a[0] - b[0];
        let dy = a[1] - b[1];
        let dz = a[2] - b[2];
        let dr = quaternion_angle(&a[3..7], &b[3..7]);
        (self.wt * (dx * dx + dy * dy + dz * dz) + self.wr * dr * dr).sqrt()
    }

    #[inline]
    fn distance_within(&self, a: &[f64], b: &[f64], limit: f64) -> Option<f64> {
        let dx = a[0] - b[0];
        let dy = a[1] - b[1];
        let dz = a[2] - b[2];
        if super::beyond(self.wt * (dx * dx + dy * dy + dz * dz), limit) {
            return None;
        }
        let d = self.distance(a, b);
        (d <= limit).then_some(d)
    }

    fn check(&self, q: &[f64]) -> Result<()> {
        check_finite(7, q)?;
        check_quaternion(&q[3..7], 3)
    }
}

impl Space for Se3 {
    fn unit_dim(&self) -> usize {
        6
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for i in 0..3 {
            out[i] = a[i] + t * (b[i] - a[i]);
        }
        slerp(&a[3..7], &b[3..7], t, &mut out[3..7]);
    }

    fn map_unit(&self, u: &[f64], out: &mut [f64]) {
        for i in 0..3 {
            out[i] = self.lower[i] + u[i] * (self.upper[i] - self.lower[i]);
        }
        shoemake(&u[3..6], &mut out[3..7]);
    }

    fn enforce_bounds(&self, q: &mut [f64]) {
        for i in 0..3 {
            q[i] = q[i].clamp(self.lower[i], self.upper[i]);
        }
        normalize(&mut q[3..7]);
    }

    fn satisfies_bounds(&self, q: &[f64]) -> bool {
        (0..3).all(|i| q[i] >= self.lower[i] && q[i] <= self.upper[i])
            && super::So3.satisfies_bounds(&q[3..7])
    }

    fn max_extent(&self) -> f64 {
        let d2: f64 = (0..3).map(|i| (self.upper[i] - self.lower[i]).powi(2)).sum();
        let pi = std::f64::consts::PI;
        (self.wt * d2 + self.wr * pi * pi).sqrt()
    }

    /// The larger of the translation over the bounds' diagonal and the rotation angle over
    /// π (OMPL's SE(3): R³ and SO(3) components, each at its own resolution; OMPL's SO(3)
    /// distance is half the angle, its extent π/2, the same fraction).
    fn extent_fraction(&self, a: &[f64], b: &[f64]) -> f64 {
        let e2: f64 = (0..3).map(|i| (self.upper[i] - self.lower[i]).powi(2)).sum();
        let d2: f64 = (0..3).map(|i| (a[i] - b[i]).powi(2)).sum();
        (d2 / e2).sqrt().max(quaternion_angle(&a[3..7], &b[3..7]) / std::f64::consts::PI)
    }

    fn name(&self) -> String {
        "SE(3)".into()
    }

    fn boxed_clone(&self) -> Box<dyn Space> {
        Box::new(self.clone())
    }
}
