//! SO(2): planar rotations as an angle θ ∈ [−π, π).
//!
//! ρ(θ1, θ2) = min(|θ1 − θ2|, 2π − |θ1 − θ2|) (computed after reducing the difference mod 2π,
//! so any finite angles are accepted). Interpolation takes the short way round and wraps the
//! result; for antipodal angles (ρ = π) it turns counter-clockwise. O(1).

use super::{check_finite, Metric, Space};
use crate::Result;
use std::f64::consts::{PI, TAU};

/// Wraps an angle into [−π, π).
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    if (-PI..PI).contains(&a) {
        return a; // already canonical (and exactly itself, which the remainder may not give)
    }
    let w = (a + PI).rem_euclid(TAU) - PI;
    // rem_euclid can return TAU itself for tiny negative inputs after rounding.
    if w >= PI {
        w - TAU
    } else {
        w
    }
}

/// The signed shortest rotation from `a` to `b`, in [−π, π).
#[inline]
pub fn angle_diff(a: f64, b: f64) -> f64 {
    wrap_angle(b - a)
}

/// Distance between two angles on the circle.
#[inline(always)]
pub fn angle_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).abs();
    // The remainder only for differences beyond a full turn (same values as always taking it).
    let d = if d < TAU { d } else { d.rem_euclid(TAU) };
    d.min(TAU - d)
}

/// The rotation group of the plane, one angle in [−π, π).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct So2;

impl So2 {
    /// SO(2).
    pub fn new() -> Self {
        So2
    }
}

impl Metric for So2 {
    fn topology(&self) -> super::Topology {
        super::Topology::Angle
    }

    fn dim(&self) -> usize {
        1
    }

    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        angle_distance(a[0], b[0])
    }

    fn check(&self, q: &[f64]) -> Result<()> {
        check_finite(1, q)
    }
}

impl Space for So2 {
    fn unit_dim(&self) -> usize {
        1
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        let d = angle_diff(a[0], b[0]);
        // Antipodal: angle_diff gives −π; turn the positive way so t ↦ γ(t) is continuous in b.
        let d = if d == -PI { PI } else { d };
        out[0] = wrap_angle(a[0] + t * d);
    }

    fn map_unit(&self, u: &[f64], out: &mut [f64]) {
        out[0] = -PI + TAU * u[0];
    }

    fn enforce_bounds(&self, q: &mut [f64]) {
        q[0] = wrap_angle(q[0]);
    }

    fn satisfies_bounds(&self, q: &[f64]) -> bool {
        (-PI..=PI).contains(&q[0])
    }

    fn max_extent(&self) -> f64 {
        PI
    }

    fn name(&self) -> String {
        "SO(2)".into()
    }

    fn boxed_clone(&self) -> Box<dyn Space> {
        Box::new(*self)
    }
}
