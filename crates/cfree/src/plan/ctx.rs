//! The infrastructure every planner shares: the sampler and the engine for other random
//! choices, the motion validator, counters and termination. (What happens to a found path
//! is in `finish.rs`.) Cost: the checks it counts; one clock read every 16 iterations.

use super::{PlanOptions, Problem};
use crate::local::{steer, CertifiedValidator, Clearance, Known, MotionValidator};
use crate::nn::AnyNearestNeighbors;
use crate::sample::{AnyEngine, AnySource, Engine, SourceOptions, SpaceSampler};
use crate::space::Space;
use crate::{Error, Result};
use std::time::Instant;

/// A seed for the planner's own engine, decorrelated from the sampler's.
const CHOICE_SEED_MIX: u64 = 0x9E37_79B9_7F4A_7C15;

/// A batch checker for the states of a motion, row after row: one bool per row.
pub(crate) type BatchCheck<'o> = Box<dyn FnMut(&[f64], &mut [bool]) + 'o>;

pub(crate) struct Ctx<'o, S: Space + Clone, V> {
    pub space: S,
    pub opts: &'o PlanOptions,
    pub sampler: SpaceSampler<S, AnySource>,
    pub rng: AnyEngine,
    pub validator: MotionValidator<S>,
    is_valid: V,
    /// A batch checker for whole motions (see [`super::plan_batched`]).
    pub batch: Option<BatchCheck<'o>>,
    /// The certified validator and its clearance query: when set, every motion check is
    /// certified (see [`super::plan_with_clearance`]).
    pub cert: Option<(CertifiedValidator<S>, Box<dyn Clearance + 'o>)>,
    pub range: f64,
    pub goal_bias: f64,
    pub nn_queries: u64,
    pub state_checks: u64,
    pub iterations: usize,
    pub drawn: u64,
    started: Instant,
    deadline: Option<Instant>,
    /// Set once the stop hook asked to stop.
    stopped: bool,
}

impl<'o, S: Space + Clone, V: FnMut(&[f64]) -> bool> Ctx<'o, S, V> {
    pub fn new(problem: &Problem<S>, is_valid: V, opts: &'o PlanOptions) -> Result<Self> {
        Self::resume(problem, is_valid, opts, 0, 0)
    }

    /// A context for the `query`-th query of a reused roadmap whose sequences have already
    /// given `drawn` samples: engines are re-seeded per query, sequences continue.
    pub fn resume(
        problem: &Problem<S>,
        mut is_valid: V,
        opts: &'o PlanOptions,
        query: u64,
        drawn: u64,
    ) -> Result<Self> {
        let space = problem.space.clone();
        for (what, q) in [("start", &problem.start), ("goal", &problem.goal)] {
            space.check(q).map_err(|e| Error::invalid(what, format!("{q:?}"), e.to_string()))?;
        }
        if !(problem.goal_tolerance >= 0.0 && problem.goal_tolerance.is_finite()) {
            return Err(Error::invalid("goal tolerance", problem.goal_tolerance, "must be finite and ≥ 0"));
        }
        if !(opts.range >= 0.0 && opts.range.is_finite()) {
            return Err(Error::invalid("range", opts.range, "must be finite and ≥ 0"));
        }
        let goal_bias = opts.goal_bias.unwrap_or(opts.planner.default_goal_bias());
        if !(0.0..=1.0).contains(&goal_bias) {
            return Err(Error::invalid("goal bias", goal_bias, "must be a probability in [0, 1]"));
        }
        if opts.time_limit.is_nan() || opts.time_limit <= 0.0 {
            return Err(Error::invalid("time limit", opts.time_limit, "must be > 0 seconds"));
        }
        if !(opts.radius >= 0.0 && opts.radius.is_finite()) {
            return Err(Error::invalid("radius", opts.radius, "must be finite and ≥ 0"));
        }
        if opts.max_iterations == 0 {
            return Err(Error::invalid("max iterations", 0, "must be ≥ 1"));
        }
        if !(opts.max_step >= 0.0 && opts.max_step.is_finite()) {
            return Err(Error::invalid("max step", opts.max_step, "must be finite and ≥ 0 (0 = no cap)"));
        }
        let mut validator = MotionValidator::new(space.clone(), opts.resolution)?;
        validator.cap_step(opts.max_step);
        let source = AnySource::from_kinds(
            opts.sampler,
            opts.rng,
            space.unit_dim(),
            SourceOptions {
                seed: opts.seed.wrapping_add(query.wrapping_mul(CHOICE_SEED_MIX)),
                n: opts.max_iterations as u64,
                start: drawn,
                scramble: !opts.deterministic,
                scramble_seed: Some(opts.seed),
            },
        )?;
        let sampler = SpaceSampler::new(space.clone(), source)?;
        let rng = AnyEngine::from_kind(opts.rng, (opts.seed ^ CHOICE_SEED_MIX).wrapping_add(query));
        if !is_valid(&problem.start) {
            return Err(Error::invalid(
                "start",
                format!("{:?}", problem.start),
                "the start state is in collision",
            ));
        }
        if problem.goal_tolerance == 0.0 && !is_valid(&problem.goal) {
            return Err(Error::invalid(
                "goal",
                format!("{:?}", problem.goal),
                "the goal state is in collision",
            ));
        }
        let range = if opts.range > 0.0 { opts.range } else { 0.2 * space.max_extent() };
        let deadline = if opts.time_limit.is_finite() {
            Some(Instant::now() + std::time::Duration::from_secs_f64(opts.time_limit.min(1e9)))
        } else {
            None
        };
        Ok(Ctx {
            space,
            opts,
            sampler,
            rng,
            validator,
            is_valid,
            batch: None,
            cert: None,
            range,
            goal_bias,
            nn_queries: 0,
            state_checks: 2,
            iterations: 0,
            drawn: 0,
            started: Instant::now(),
            deadline,
            stopped: false,
        })
    }

    /// A fresh nearest-neighbour structure of the configured kind.
    pub fn new_nn(&self) -> AnyNearestNeighbors<S> {
        AnyNearestNeighbors::from_kind(self.opts.nn, self.space.clone())
    }

    /// Counts one iteration; false once the iteration or time limit is reached.
    pub fn next_iteration(&mut self) -> bool {
        if self.iterations >= self.opts.max_iterations || self.stopped {
            return false;
        }
        if let Some(hook) = &self.opts.stop {
            if self.iterations.is_multiple_of(super::STOP_POLL_ITERATIONS) && hook.stop() {
                self.stopped = true;
                return false;
            }
        }
        if let Some(d) = self.deadline {
            // The clock is read every 16 iterations: ~1 ns an iteration.
            if self.iterations.is_multiple_of(16) && Instant::now() >= d {
                return false;
            }
        }
        self.iterations += 1;
        true
    }

    /// Whether the time limit has passed (or the stop hook asked to stop).
    pub fn out_of_time(&self) -> bool {
        self.stopped || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// One sample of the configured source.
    pub fn sample(&mut self, out: &mut [f64]) {
        self.drawn += 1;
        self.sampler.sample(out);
    }

    /// A uniform number in [0, 1) from the planner's engine.
    pub fn unit(&mut self) -> f64 {
        self.rng.next_unit()
    }

    /// A uniform index in 0..n (n ≥ 1).
    pub fn index(&mut self, n: usize) -> usize {
        ((self.unit() * n as f64) as usize).min(n - 1)
    }

    /// Whether the state is valid (counted).
    pub fn valid(&mut self, q: &[f64]) -> bool {
        self.state_checks += 1;
        (self.is_valid)(q)
    }

    /// Whether the motion a → b is valid, a known valid (b first, then bisection).
    pub fn motion(&mut self, a: &[f64], b: &[f64]) -> bool {
        self.motion_known(a, b, Known::Start)
    }

    /// Whether the motion a → b is valid, the endpoints `known` names taken as valid.
    pub fn motion_known(&mut self, a: &[f64], b: &[f64], known: Known) -> bool {
        if let Some((v, c)) = &mut self.cert {
            return v.check_known(a, b, known, c.as_mut());
        }
        match &mut self.batch {
            Some(batch) => self.validator.check_batch_known(a, b, known, batch.as_mut()),
            None => self.validator.check_known(a, b, known, &mut self.is_valid),
        }
    }

    /// The state at most `range` from `from` towards `to`.
    pub fn steer(&self, from: &[f64], to: &[f64], out: &mut [f64]) {
        steer(&self.space, from, to, self.range, out);
    }

    pub fn checks(&self) -> u64 {
        self.state_checks + self.validator.checks() + self.cert.as_ref().map_or(0, |(v, _)| v.queries())
    }

    /// Seconds since the context was made.
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }
}
