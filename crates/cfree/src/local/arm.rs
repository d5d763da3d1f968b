//! The arm's clearance query as the certified validator's [`Clearance`]: `robot` sits below
//! `local` in the crate's layering, so the impl lives here, on [`ArmClearance`]'s own
//! `clearance_of` and `motion_bound_of` (see `robot/clearance.rs` for what they compute and
//! cost).

use super::Clearance;
use crate::robot::ArmClearance;

impl Clearance for ArmClearance<'_> {
    fn clearance(&mut self, q: &[f64], enough: f64) -> f64 {
        self.clearance_of(q, enough)
    }

    fn motion_bound(&self, a: &[f64], b: &[f64]) -> f64 {
        self.motion_bound_of(a, b)
    }
}

/// A borrowed clearance, so that its caller reads [`ArmClearance::queries`] after a plan.
impl Clearance for &mut ArmClearance<'_> {
    fn clearance(&mut self, q: &[f64], enough: f64) -> f64 {
        self.clearance_of(q, enough)
    }

    fn motion_bound(&self, a: &[f64], b: &[f64]) -> f64 {
        self.motion_bound_of(a, b)
    }
}
