//! What the kinodynamic tree planners (control RRT, EST, SST) do the same way: count and
//! judge states (bounds, then the user's check), watch the deadline and the stop handle,
//! draw goal-biased targets, and try `controls` random controls from a node, keeping the
//! propagation that ends nearest the target.
//!
//! Cost: nothing beyond what the planners did inline (the state check is one bounds test and
//! one call of the user's check; a control try is one [`propagate`]).

use super::planner::{sources, KinoOptions, KinoProblem};
use super::propagate::{propagate, PropagateOptions, Propagated};
use super::{ControlSpace, Simulator};
use crate::sample::{AnyEngine, AnySource, Engine, SpaceSampler};
use crate::space::Space;
use crate::{Error, Result};
use std::time::Instant;

/// Iterations between two reads of the clock.
const CLOCK_POLL_ITERATIONS: usize = 16;

/// One planner run's shared state: the clock, the counters and the random sources.
pub(super) struct Run<S: Space, V> {
    pub space: S,
    pub dim: usize,
    pub started: Instant,
    pub deadline: Instant,
    /// States judged (bounds and the user's check).
    pub checks: u64,
    pub propagations: u64,
    pub sim_steps: u64,
    /// The state sampler (targets).
    pub sampler: SpaceSampler<S, AnySource>,
    /// The planner's own choices (goal bias, steps, node picks).
    pub rng: AnyEngine,
    pub popts: PropagateOptions,
    is_valid: V,
    controls: ControlSpace,
    control_source: AnySource,
    u: Vec<f64>,
}

impl<S: Space + Clone, V: FnMut(&[f64]) -> bool> Run<S, V> {
    /// Starts the clock and the sources, and checks the start state (an error when it is
    /// invalid). `contact_tolerance` is the propagation's (SST keeps whole steps: `None`).
    pub fn begin<Sim: Simulator + ?Sized>(
        problem: &KinoProblem<S>,
        sim: &Sim,
        is_valid: V,
        opts: &KinoOptions,
        contact_tolerance: Option<f64>,
    ) -> Result<Self> {
        let space = problem.space.clone();
        let started = Instant::now();
        let deadline = started + std::time::Duration::from_secs_f64(opts.time_limit.min(1e9));
        let controls = sim.control_space().clone();
        let m = controls.dim();
        let (sampler, control_source, rng) = sources(&space, m, opts)?;
        let mut run = Run {
            dim: space.dim(),
            space,
            started,
            deadline,
            checks: 0,
            propagations: 0,
            sim_steps: 0,
            sampler,
            rng,
            popts: PropagateOptions {
                dt: opts.step,
                contact_tolerance,
                record: opts.record,
                deadline: Some(deadline),
            },
            is_valid,
            controls,
            control_source,
            u: vec![0.0; m],
        };
        if !run.valid(&problem.start) {
            return Err(Error::invalid("start", format!("{:?}", problem.start), "is not a valid state"));
        }
        Ok(run)
    }

    /// Whether `x` is inside the bounds and valid (counted in [`Run::checks`]).
    pub fn valid(&mut self, x: &[f64]) -> bool {
        self.checks += 1;
        self.space.satisfies_bounds(x) && (self.is_valid)(x)
    }

    /// Whether the run must end before iteration `iterations + 1`: the deadline (read every
    /// 16 iterations) or the stop handle (every [`crate::plan::STOP_POLL_ITERATIONS`]).
    pub fn should_stop(&self, iterations: usize, opts: &KinoOptions) -> bool {
        (iterations.is_multiple_of(CLOCK_POLL_ITERATIONS) && Instant::now() >= self.deadline)
            || (iterations.is_multiple_of(crate::plan::STOP_POLL_ITERATIONS)
                && opts.stop.as_ref().is_some_and(|h| h.stop()))
    }

    /// The goal as a target: the goal state, or with goal coordinates a sample with them set.
    pub fn aim_at_goal(&mut self, problem: &KinoProblem<S>, target: &mut [f64]) {
        if problem.goal_coords.is_empty() {
            target.copy_from_slice(&problem.goal);
        } else {
            self.sampler.sample(target);
            for &i in &problem.goal_coords {
                target[i] = problem.goal[i];
            }
        }
    }

    /// A goal-biased target: the goal with probability `goal_bias`, else a sample.
    pub fn target(&mut self, problem: &KinoProblem<S>, goal_bias: f64, target: &mut [f64]) {
        if self.rng.next_unit() < goal_bias {
            self.aim_at_goal(problem, target);
        } else {
            self.sampler.sample(target);
        }
    }

    /// Tries `opts.controls` random controls, each held for a random whole number of steps in
    /// [min_steps, max_steps] from `from` (a saved state; `None` continues from where the
    /// simulator is), and returns the propagation that `keep(propagated, steps asked)`
    /// accepts and whose end is nearest `target`, with its distance. A simulator that fails
    /// to restore or step rejects that try.
    pub fn best_control<Sim: Simulator + ?Sized>(
        &mut self,
        sim: &mut Sim,
        from: Option<&Sim::Saved>,
        target: &[f64],
        opts: &KinoOptions,
        keep: impl Fn(&Propagated<Sim::Saved>, usize) -> bool,
    ) -> Option<(f64, Propagated<Sim::Saved>)> {
        let mut chosen: Option<(f64, Propagated<Sim::Saved>)> = None;
        for _ in 0..opts.controls {
            self.controls.sample(&mut self.control_source, &mut self.u);
            let span = opts.max_steps - opts.min_steps + 1;
            let steps = opts.min_steps + ((self.rng.next_unit() * span as f64) as usize).min(span - 1);
            self.propagations += 1;
            let (space, is_valid, checks) = (&self.space, &mut self.is_valid, &mut self.checks);
            let mut valid = |x: &[f64]| {
                *checks += 1;
                space.satisfies_bounds(x) && is_valid(x)
            };
            let Ok(p) = propagate(sim, from, &self.u, steps, &self.popts, &mut valid) else {
                continue;
            };
            self.sim_steps += p.sim_steps;
            if !keep(&p, steps) {
                continue;
            }
            let d = self.space.distance(&p.end, target);
            if chosen.as_ref().is_none_or(|(bd, _)| d < *bd) {
                chosen = Some((d, p));
            }
        }
        chosen
    }
}
