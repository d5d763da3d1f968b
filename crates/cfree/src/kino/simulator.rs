//! The black box a kinodynamic planner propagates through: save a state, restore it, apply
//! a control, step Δt, read the robot's state — the lecture's "restore x_near, apply u,
//! simulate Δt, read x". [`OdeSimulator`] puts a [`System`] and an [`Integrator`] behind it
//! (a saved state is the state vector: O(n) to save or restore); a physics engine
//! (Rapier, or a Python class) fits the same interface.

use super::integrate::Scratch;
use super::{ControlSpace, Integrator, System};
use crate::space::Metric;
use crate::{Error, Result};

/// A simulator that can restart from saved states.
pub trait Simulator {
    /// A saved simulator state, enough to restart from it bit for bit.
    type Saved: Clone;

    /// Length of the state vector [`Simulator::read_state`] writes.
    fn state_dim(&self) -> usize;

    /// The controls [`Simulator::apply`] accepts.
    fn control_space(&self) -> &ControlSpace;

    /// Saves the whole simulator state.
    fn save(&self) -> Self::Saved;

    /// Puts the simulator back into a saved state.
    fn restore(&mut self, saved: &Self::Saved) -> Result<()>;

    /// Sets the control held during the following steps; errors outside the control box.
    fn apply(&mut self, u: &[f64]) -> Result<()>;

    /// Advances the simulation by `dt` > 0 seconds; errors when the state diverges.
    fn step(&mut self, dt: f64) -> Result<()>;

    /// Writes the robot's state (what the planner measures distances on).
    fn read_state(&self, out: &mut [f64]);

    /// Saves into `into`, reusing its storage where the saved state allows (the default saves
    /// anew).
    fn save_into(&self, into: &mut Self::Saved) {
        *into = self.save();
    }

    /// Whether saving costs about as little as reading the state (an ODE's state vector, not
    /// a physics world): [`super::propagate`] then saves before every step, and restores the
    /// last valid step on a collision instead of simulating the edge again.
    fn cheap_save(&self) -> bool {
        false
    }
}

/// A [`System`] integrated at a fixed step `h`: `step(dt)` takes ⌈dt / h⌉ equal sub-steps.
#[derive(Debug, Clone)]
pub struct OdeSimulator<S> {
    system: S,
    integrator: Integrator,
    h: f64,
    x: Vec<f64>,
    u: Vec<f64>,
    prepared: Vec<f64>,
    scratch: Scratch,
}

impl<S: System> OdeSimulator<S> {
    /// `system` at state `start`, integrated by `integrator` with sub-steps of at most `h`.
    pub fn new(system: S, integrator: Integrator, h: f64, start: &[f64]) -> Result<Self> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(Error::invalid("integration step", h, "must be finite and > 0"));
        }
        system
            .state_space()
            .check(start)
            .map_err(|e| Error::invalid("start", format!("{start:?}"), e.to_string()))?;
        let u = system.control_space().lower().to_vec();
        let mut prepared = vec![];
        system.prepare_control(&u, &mut prepared);
        Ok(OdeSimulator {
            system,
            integrator,
            h,
            x: start.to_vec(),
            u,
            prepared,
            scratch: Scratch::default(),
        })
    }

    /// The system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// The integrator.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// The largest sub-step.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// The current state.
    pub fn state(&self) -> &[f64] {
        &self.x
    }
}

impl<S: System> Simulator for OdeSimulator<S> {
    type Saved = Vec<f64>;

    fn state_dim(&self) -> usize {
        self.x.len()
    }

    fn control_space(&self) -> &ControlSpace {
        self.system.control_space()
    }

    fn save(&self) -> Vec<f64> {
        self.x.clone()
    }

    fn save_into(&self, into: &mut Vec<f64>) {
        into.clear();
        into.extend_from_slice(&self.x);
    }

    fn cheap_save(&self) -> bool {
        true
    }

    fn restore(&mut self, saved: &Vec<f64>) -> Result<()> {
        if saved.len() != self.x.len() || saved.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid("saved state", format!("{saved:?}"), "not a state of this system"));
        }
        self.x.copy_from_slice(saved);
        Ok(())
    }

    fn apply(&mut self, u: &[f64]) -> Result<()> {
        self.system.control_space().check(u)?;
        self.u.copy_from_slice(u);
        self.system.prepare_control(u, &mut self.prepared);
        Ok(())
    }

    fn step(&mut self, dt: f64) -> Result<()> {
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(Error::invalid("time step", dt, "must be finite and > 0"));
        }
        let n = (dt / self.h).ceil().max(1.0);
        if n > 1e9 {
            return Err(Error::invalid(
                "time step",
                dt,
                format!("needs more than 1e9 sub-steps of {}", self.h),
            ));
        }
        let sub = dt / n;
        match self.system.constant_twist(&self.prepared) {
            Some(twist) if self.integrator == Integrator::Rk4 && self.x.len() == 3 => {
                super::twist::rk4(&self.system, &mut self.x, twist, sub, n as u64)
            }
            _ => {
                for _ in 0..n as u64 {
                    self.integrator.step(&self.system, &mut self.x, &self.prepared, sub, &mut self.scratch);
                }
            }
        }
        if self.x.iter().any(|v| !v.is_finite()) {
            return Err(Error::invalid("state", format!("{:?}", self.x), "the integration diverged"));
        }
        Ok(())
    }

    fn read_state(&self, out: &mut [f64]) {
        out.copy_from_slice(&self.x);
    }
}
