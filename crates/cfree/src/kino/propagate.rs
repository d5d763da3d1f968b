//! Propagation with validity along the way: hold a control for up to n steps of Δt, check
//! every step's state, and stop at the last valid one. With a contact tolerance ε the time
//! of first contact t_c inside the failing step is located by bisection (restore the step's
//! start, simulate τ, test), so the edge ends within ε of the contact. Cost: n steps and n
//! checks; on a collision k more steps (re-simulation to the last valid step), or with ε,
//! one save per step and log2(Δt / ε) bisection steps. A simulator whose saves are cheap
//! ([`Simulator::cheap_save`], an ODE's) is saved before every step instead, and a collision
//! restores the last valid step (no re-simulation).

use super::Simulator;
use crate::{Error, Result};

/// A control held for `steps` steps of Δt and then `tail` seconds more (0 ≤ tail < Δt, non-zero
/// only when the edge was cut at a located contact). Replaying an edge takes exactly the same
/// steps, so it reproduces the same states bit for bit.
#[derive(Debug, Clone, PartialEq)]
pub struct Edge {
    /// The control.
    pub control: Vec<f64>,
    /// Whole steps of Δt.
    pub steps: usize,
    /// Extra time after the whole steps, in [0, Δt).
    pub tail: f64,
}

impl Edge {
    /// The edge's duration for step `dt`.
    pub fn duration(&self, dt: f64) -> f64 {
        self.steps as f64 * dt + self.tail
    }
}

/// What [`propagate`] produced.
#[derive(Debug, Clone)]
pub struct Propagated<T> {
    /// The edge that was kept (its control, whole steps and tail).
    pub edge: Edge,
    /// The last valid state.
    pub end: Vec<f64>,
    /// The simulator saved at `end`.
    pub saved: T,
    /// The time after the edge's start at which the first invalid state was found (the
    /// located contact t_c when a tolerance was given), or `None` when every step was valid.
    pub contact: Option<f64>,
    /// Every valid step's state, flat (with `record`), `end` last.
    pub trajectory: Vec<f64>,
    /// Simulator steps taken (including re-simulation and bisection).
    pub sim_steps: u64,
}

/// How to propagate.
#[derive(Debug, Clone, Copy)]
pub struct PropagateOptions {
    /// Δt of one step.
    pub dt: f64,
    /// Locate the first contact to this tolerance by bisection; `None` keeps whole steps.
    pub contact_tolerance: Option<f64>,
    /// Keep every step's state in [`Propagated::trajectory`].
    pub record: bool,
    /// Stop holding the control at this instant (polled every [`DEADLINE_POLL_STEPS`] steps
    /// and in the contact bisection): the edge ends at the last step taken, as if `steps`
    /// had been that many.
    pub deadline: Option<std::time::Instant>,
}

/// Simulator steps between two reads of the clock.
pub const DEADLINE_POLL_STEPS: usize = 256;

/// Checks a contact tolerance ε against the step Δt: finite, > 0 and at least the float
/// spacing of Δt (4 ulps), below which bisecting [0, Δt] cannot narrow the interval.
pub fn check_contact_tolerance(eps: f64, dt: f64) -> Result<()> {
    if !(eps > 0.0 && eps.is_finite()) {
        return Err(Error::invalid("contact tolerance", eps, "must be finite and > 0"));
    }
    let spacing = 4.0 * f64::EPSILON * dt.abs();
    if eps < spacing {
        return Err(Error::invalid(
            "contact tolerance",
            eps,
            format!(
                "is below the float spacing {spacing:e} of the time step {dt}: bisection cannot reach it"
            ),
        ));
    }
    Ok(())
}

/// Advances `sim` along `edge` (apply, then the edge's steps), as [`propagate`] did.
pub fn advance<Sim: Simulator + ?Sized>(sim: &mut Sim, edge: &Edge, dt: f64) -> Result<()> {
    sim.apply(&edge.control)?;
    for _ in 0..edge.steps {
        sim.step(dt)?;
    }
    if edge.tail > 0.0 {
        sim.step(edge.tail)?;
    }
    Ok(())
}

/// From `from` (restored first; `None` carries on from the simulator's current state, the
/// lecture's "no restarts"), holds `u` for up to `steps` steps while `is_valid` accepts each
/// state. A step whose state is not finite or that the simulator rejects counts as invalid.
pub fn propagate<Sim, V>(
    sim: &mut Sim,
    from: Option<&Sim::Saved>,
    u: &[f64],
    steps: usize,
    opts: &PropagateOptions,
    is_valid: &mut V,
) -> Result<Propagated<Sim::Saved>>
where
    Sim: Simulator + ?Sized,
    V: FnMut(&[f64]) -> bool,
{
    let dt = opts.dt;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(Error::invalid("time step", dt, "must be finite and > 0"));
    }
    if let Some(eps) = opts.contact_tolerance {
        check_contact_tolerance(eps, dt)?;
    }
    let late = || opts.deadline.is_some_and(|d| std::time::Instant::now() >= d);
    if let Some(s) = from {
        sim.restore(s)?;
    }
    let n = sim.state_dim();
    let mut x = vec![0.0; n];
    let mut trajectory = Vec::new();
    let start_saved = if from.is_none() { Some(sim.save()) } else { None };
    sim.apply(u)?;
    let mut sim_steps = 0u64;
    let mut ok = |sim: &mut Sim, x: &mut [f64], dt: f64| -> bool {
        if sim.step(dt).is_err() {
            return false;
        }
        sim.read_state(x);
        x.iter().all(|v| v.is_finite()) && is_valid(x)
    };
    let mut held = steps;
    // The state before the current step, kept when saving is cheap or bisection needs it.
    let keep_prev = opts.contact_tolerance.is_some() || sim.cheap_save();
    let mut prev: Option<Sim::Saved> = None;
    for k in 0..steps {
        if k > 0 && k.is_multiple_of(DEADLINE_POLL_STEPS) && late() {
            held = k;
            break;
        }
        if keep_prev {
            match prev.as_mut() {
                Some(p) => sim.save_into(p),
                None => prev = Some(sim.save()),
            }
        }
        sim_steps += 1;
        if ok(sim, &mut x, dt) {
            if opts.record {
                trajectory.extend_from_slice(&x);
            }
            continue;
        }
        // Step k + 1 failed: the edge is k whole steps (plus a located tail).
        let mut edge = Edge { control: u.to_vec(), steps: k, tail: 0.0 };
        let mut contact = k as f64 * dt + dt;
        if let (Some(eps), Some(prev)) = (opts.contact_tolerance, prev.as_ref()) {
            let (mut lo, mut hi) = (0.0, dt);
            while hi - lo > eps {
                let mid = 0.5 * (lo + hi);
                // Guards: a midpoint that no longer splits the interval, or the deadline.
                if mid <= lo || mid >= hi || late() {
                    break;
                }
                sim.restore(prev)?;
                sim.apply(u)?;
                sim_steps += 1;
                if ok(sim, &mut x, mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            sim.restore(prev)?;
            sim.apply(u)?;
            if lo > 0.0 {
                sim_steps += 1;
                if ok(sim, &mut x, lo) {
                    edge.tail = lo;
                } else {
                    sim.restore(prev)?;
                }
            }
            contact = k as f64 * dt + hi;
        } else if let Some(prev) = prev.as_ref() {
            // The last valid step, saved before the failing one.
            sim.restore(prev)?;
        } else {
            // Re-simulate to the last valid step.
            match (from, start_saved.as_ref()) {
                (Some(s), _) | (None, Some(s)) => sim.restore(s)?,
                (None, None) => unreachable!("the start is saved when not restored"),
            }
            sim.apply(u)?;
            for _ in 0..k {
                sim_steps += 1;
                sim.step(dt)?;
            }
        }
        sim.read_state(&mut x);
        if opts.record && edge.tail > 0.0 {
            trajectory.extend_from_slice(&x);
        }
        return Ok(Propagated {
            edge,
            end: x,
            saved: sim.save(),
            contact: Some(contact),
            trajectory,
            sim_steps,
        });
    }
    sim.read_state(&mut x);
    Ok(Propagated {
        edge: Edge { control: u.to_vec(), steps: held, tail: 0.0 },
        end: x,
        saved: sim.save(),
        contact: None,
        trajectory,
        sim_steps,
    })
}
