//! The infrastructure every planner shares: the sampler and the engine for other random
//! choices, the motion validator, counters and termination. (What happens to a found path
//! is in `finish.rs`.) Cost: the checks it counts; one clock read every 16 iterations.

use super::goal::GoalRegion;
use super::{PlanOptions, Problem};
use crate::local::{steer, CertifiedValidator, Clearance, Known, MotionValidator};
use crate::nn::AnyNearestNeighbors;
use crate::sample::{AnyEngine, AnySource, Engine, SamplerKind, SourceOptions, SpaceSampler, ValidSampler};
use crate::space::Space;
use crate::{Error, Result};
use std::time::Instant;

/// A seed for the planner's own engine, decorrelated from the sampler's.
const CHOICE_SEED_MIX: u64 = 0x9E37_79B9_7F4A_7C15;

/// A seed for the second tree's stream of a sequence ([`Ctx::sample_for`]).
const STREAM_SEED_MIX: u64 = 0xD1B5_4A32_D192_ED03;

/// Stream `stream` of the configured point source for the `query`-th query (sequences
/// continue from `drawn`), as a set of `n` points where the source needs its size
/// (Hammersley). Stream 0 is the planner's sampler; stream 1 is the second tree's of a
/// bidirectional planner ([`Ctx::split_streams`]), scrambled by another seed.
fn stream_source(
    opts: &PlanOptions,
    dim: usize,
    query: u64,
    drawn: u64,
    stream: u64,
    n: u64,
) -> Result<AnySource> {
    let seed = if stream == 0 { opts.seed } else { opts.seed ^ STREAM_SEED_MIX.wrapping_mul(stream) };
    AnySource::from_kinds(
        opts.sampler,
        opts.rng,
        dim,
        SourceOptions {
            seed: seed.wrapping_add(query.wrapping_mul(CHOICE_SEED_MIX)),
            n,
            start: drawn,
            scramble: !opts.deterministic,
            scramble_seed: Some(seed),
        },
    )
}

/// A batch checker for the states of a motion, row after row: one bool per row.
pub(crate) type BatchCheck<'o> = Box<dyn FnMut(&[f64], &mut [bool]) + 'o>;

pub(crate) struct Ctx<'o, S: Space + Clone, V> {
    pub space: S,
    pub opts: &'o PlanOptions,
    pub sampler: SpaceSampler<S, AnySource>,
    /// The second tree's own stream of a quasi-random sequence ([`Ctx::sample_for`]); `None`
    /// for an engine, whose independent draws both trees share.
    second: Option<SpaceSampler<S, AnySource>>,
    /// The query's index (see [`Ctx::resume`]), for [`Ctx::split_streams`].
    query: u64,
    pub rng: AnyEngine,
    pub validator: MotionValidator<S>,
    is_valid: V,
    /// A batch checker for whole motions (see [`super::plan_batched`]).
    pub batch: Option<BatchCheck<'o>>,
    /// The certified validator and its clearance query: when set, every motion check is
    /// certified (see [`super::plan_with_clearance`]).
    pub cert: Option<(CertifiedValidator<S>, Box<dyn Clearance + 'o>)>,
    /// A clearance query for the objective when validation is discrete (with certified
    /// validation the objective uses `cert`'s).
    pub objective_clearance: Option<Box<dyn Clearance + 'o>>,
    /// The best cost over time (see [`super::PlanResult::best_costs`]).
    pub best_costs: Vec<(f64, usize, f64)>,
    pub range: f64,
    pub goal_bias: f64,
    pub nn_queries: u64,
    pub state_checks: u64,
    pub iterations: usize,
    pub drawn: u64,
    started: Instant,
    deadline: Option<Instant>,
    /// The end of the whole time limit: the planner's `deadline`, or later by the share an
    /// optimising planner leaves to simplification ([`SIMPLIFY_TIME_SHARE`]).
    limit_deadline: Option<Instant>,
    /// Set once the stop hook asked to stop, or a motion check ran past the deadline.
    stopped: bool,
    /// Whether motion checks poll the deadline (off for the final re-check of a found path,
    /// which must run to completion).
    pub poll_deadline: bool,
    /// Set once [`Ctx::room_for`] refused (the vertex limit).
    pub vertex_limit_reached: bool,
    /// States checked in motions since the run began, for polling the clock every
    /// [`MOTION_POLL_CHECKS`] of them (across motions: no clock read per short motion).
    motion_states: u32,
    /// The goal states known so far: the goal, the valid ones of several goal states, the
    /// samples a predicate region's sampler gave ([`Ctx::new_goal_sample`]).
    pub goal_states: Vec<Vec<f64>>,
    /// Goal states drawn from a predicate region's sampler.
    pub goal_samples: usize,
    /// The valid-state sampler [`PlanOptions::valid_sampler`] asks for.
    valid_sampler: Option<ValidSampler>,
    /// A retained search to continue ([`super::Session`]): a resuming planner takes it.
    pub warm: Option<super::warm::Warm<S>>,
    /// Whether a resuming planner leaves its search in [`Ctx::retained`].
    pub retain: bool,
    /// The search a resuming planner leaves when [`Ctx::retain`] asks.
    pub retained: Option<super::warm::Warm<S>>,
}

/// The share of a finite time limit an optimising planner (one that runs to its deadline)
/// leaves to [`PlanOptions::simplify`], so that planning and simplifying together hold the
/// limit. First-solution planners leave the simplifier whatever time they did not use.
pub(crate) const SIMPLIFY_TIME_SHARE: f64 = 0.1;

/// Validity checks between two polls of the clock (and stop hook) inside one motion check.
const MOTION_POLL_CHECKS: u32 = 1024;

/// The shortest extension step, as a fraction of the space's extent: a range below it is an
/// error naming `range` (steps near the float spacing of the coordinates do not move).
pub(crate) const MIN_RANGE_FRACTION: f64 = 1e-12;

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
        let goals: Vec<&Vec<f64>> = match &problem.goal_region {
            GoalRegion::Ball => vec![&problem.goal],
            GoalRegion::States(v) if v.is_empty() => {
                return Err(Error::invalid("goal", "[]", "needs at least one goal state"));
            }
            GoalRegion::States(v) => v.iter().collect(),
            GoalRegion::Predicate(_) => {
                if problem.goal_tolerance != 0.0 {
                    return Err(Error::invalid(
                        "goal tolerance",
                        problem.goal_tolerance,
                        "must be 0 with a goal predicate (the predicate decides what is in the goal)",
                    ));
                }
                vec![]
            }
        };
        let ends = std::iter::once(("start", &problem.start)).chain(goals.iter().map(|g| ("goal", *g)));
        for (what, q) in ends {
            space.check(q).map_err(|e| Error::invalid(what, format!("{q:?}"), e.to_string()))?;
            // OMPL reports "invalid start" for a state outside the bounds; planning from it
            // would return a path that leaves the space (issue #28).
            if !space.satisfies_bounds(q) {
                return Err(Error::invalid(
                    what,
                    format!("{q:?}"),
                    format!(
                        "is outside the bounds of {} (coordinates within the bounds, angles in [−π, π])",
                        space.name()
                    ),
                ));
            }
        }
        if !(problem.goal_tolerance >= 0.0 && problem.goal_tolerance.is_finite()) {
            return Err(Error::invalid("goal tolerance", problem.goal_tolerance, "must be finite and ≥ 0"));
        }
        if !(opts.range >= 0.0 && opts.range.is_finite()) {
            return Err(Error::invalid("range", opts.range, "must be finite and ≥ 0"));
        }
        if opts.range > 0.0 && opts.range < MIN_RANGE_FRACTION * space.max_extent() {
            return Err(Error::invalid(
                "range",
                opts.range,
                format!(
                    "is below {MIN_RANGE_FRACTION:e} of the space's extent {}: a step would not move",
                    space.max_extent()
                ),
            ));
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
        let source = stream_source(opts, space.unit_dim(), query, drawn, 0, opts.max_iterations as u64)?;
        let sampler = SpaceSampler::new(space.clone(), source)?;
        let rng = AnyEngine::from_kind(opts.rng, (opts.seed ^ CHOICE_SEED_MIX).wrapping_add(query));
        if !is_valid(&problem.start) {
            return Err(Error::invalid(
                "start",
                format!("{:?}", problem.start),
                "the start state is in collision",
            ));
        }
        if matches!(problem.goal_region, GoalRegion::Ball)
            && problem.goal_tolerance == 0.0
            && !is_valid(&problem.goal)
        {
            return Err(Error::invalid(
                "goal",
                format!("{:?}", problem.goal),
                "the goal state is in collision",
            ));
        }
        let mut state_checks = 2;
        // Several exact goal states: those in collision are skipped (OMPL's `nextGoal` skips
        // them too), all of them in collision is an error.
        let goal_states: Vec<Vec<f64>> = match &problem.goal_region {
            GoalRegion::States(v) if problem.goal_tolerance == 0.0 => {
                state_checks = 1 + v.len() as u64;
                let ok: Vec<Vec<f64>> = v.iter().filter(|g| is_valid(g)).cloned().collect();
                if ok.is_empty() {
                    return Err(Error::invalid("goal", format!("{v:?}"), "every goal state is in collision"));
                }
                ok
            }
            GoalRegion::States(v) => v.clone(),
            GoalRegion::Ball => vec![problem.goal.clone()],
            GoalRegion::Predicate(_) => vec![],
        };
        // OMPL: the goal bias needs a goal it can sample; otherwise it is off.
        let goal_bias = if problem.goal_region.sampleable() { goal_bias } else { 0.0 };
        let range = if opts.range > 0.0 { opts.range } else { 0.2 * space.max_extent() };
        let now = Instant::now();
        let secs = |t: f64| std::time::Duration::from_secs_f64(t.min(1e9));
        let limit_deadline = opts.time_limit.is_finite().then(|| now + secs(opts.time_limit));
        let planner_share =
            if opts.simplify && opts.planner.optimizes() { 1.0 - SIMPLIFY_TIME_SHARE } else { 1.0 };
        let deadline = opts.time_limit.is_finite().then(|| now + secs(opts.time_limit * planner_share));
        Ok(Ctx {
            space,
            opts,
            sampler,
            second: None,
            query,
            rng,
            validator,
            is_valid,
            batch: None,
            cert: None,
            objective_clearance: None,
            best_costs: vec![],
            range,
            goal_bias,
            nn_queries: 0,
            state_checks,
            iterations: 0,
            drawn: 0,
            started: Instant::now(),
            deadline,
            limit_deadline,
            stopped: false,
            poll_deadline: true,
            vertex_limit_reached: false,
            motion_states: 0,
            goal_states,
            goal_samples: 0,
            valid_sampler: opts.valid_sampler.map(|k| ValidSampler::new(k, &problem.space)),
            warm: None,
            retain: false,
            retained: None,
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

    /// Whether a planner holding `vertices` vertices may go on ([`PlanOptions::max_vertices`]);
    /// false (and recorded) once it reached the limit.
    pub fn room_for(&mut self, vertices: usize) -> bool {
        if self.opts.max_vertices > 0 && vertices >= self.opts.max_vertices {
            self.vertex_limit_reached = true;
            return false;
        }
        true
    }

    /// Hands the rest of the time limit to post-processing (simplification): the deadline
    /// becomes the end of the whole limit and a stop the planner's own deadline caused is
    /// lifted. The deadline, or `Err(())` when nothing is left: the limit has passed or the
    /// stop hook asks to stop.
    pub(crate) fn begin_post_processing(&mut self) -> std::result::Result<Option<Instant>, ()> {
        if self.opts.stop.as_ref().is_some_and(|h| h.stop()) {
            return Err(());
        }
        if self.limit_deadline.is_some_and(|d| Instant::now() >= d) {
            return Err(());
        }
        self.deadline = self.limit_deadline;
        self.stopped = false;
        Ok(self.deadline)
    }

    /// Whether the time limit has passed (or the stop hook asked to stop).
    pub fn out_of_time(&self) -> bool {
        self.stopped || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// One sample of the configured source (the user's sampler when the options give one).
    pub fn sample(&mut self, out: &mut [f64]) {
        self.drawn += 1;
        match &self.opts.state_sampler {
            Some(f) => (f.0)(out),
            None => self.sampler.sample(out),
        }
    }

    /// A valid state for tree `tree` (0 or 1; a roadmap's milestones: 0) into `out`, from the
    /// valid-state sampler the options ask for (its uniform draws from the tree's stream);
    /// without one, one sample checked once (PRM's milestones as they always were).
    pub fn sample_valid(&mut self, tree: usize, out: &mut [f64]) -> bool {
        if self.valid_sampler.is_none() {
            self.sample_for(tree, out);
            return self.valid(out);
        }
        self.draw_valid(tree, out)
    }

    /// A target for tree `tree` of the RRT family: a state of the valid-state sampler when
    /// the options ask for one (a plain sample when it fails), else a plain sample.
    pub fn sample_target(&mut self, tree: usize, out: &mut [f64]) {
        if self.valid_sampler.is_none() || !self.draw_valid(tree, out) {
            self.sample_for(tree, out);
        }
    }

    fn draw_valid(&mut self, tree: usize, out: &mut [f64]) -> bool {
        let Some(vs) = self.valid_sampler else { return false };
        let Ctx { space, opts, sampler, second, drawn, rng, is_valid, state_checks, .. } = self;
        let mut uniform = |q: &mut [f64]| {
            *drawn += 1;
            match (&opts.state_sampler, second.as_mut(), tree) {
                (Some(f), _, _) => (f.0)(q),
                (None, Some(s), 1) => s.sample(q),
                _ => sampler.sample(q),
            }
        };
        let mut valid = |q: &[f64]| {
            *state_checks += 1;
            is_valid(q)
        };
        vs.sample(&*space, &mut uniform, rng, &mut valid, out)
    }

    /// A goal state into `out` for the goal bias: one of the goal states known (chosen by
    /// the planner's engine when there are several), or a new sample of a predicate
    /// region's sampler; false when the goal cannot be sampled.
    pub fn sample_goal(&mut self, problem: &Problem<S>, out: &mut [f64]) -> bool {
        match &problem.goal_region {
            GoalRegion::Predicate(p) => match &p.sampler {
                Some(f) => f(out) && self.space.check(out).is_ok() && self.space.satisfies_bounds(out),
                None => false,
            },
            _ => {
                let n = self.goal_states.len();
                let i = if n > 1 { ((self.unit() * n as f64) as usize).min(n - 1) } else { 0 };
                match self.goal_states.get(i) {
                    Some(g) => {
                        out.copy_from_slice(g);
                        true
                    }
                    None => false,
                }
            }
        }
    }

    /// Draws a new goal state from a predicate region's sampler (OMPL's `nextGoal`): kept in
    /// [`Ctx::goal_states`] and written into `out` when it is well formed, in the bounds, in
    /// the goal and valid. False otherwise, and for goals without a sampler.
    pub fn new_goal_sample(&mut self, problem: &Problem<S>, out: &mut [f64]) -> bool {
        let GoalRegion::Predicate(p) = &problem.goal_region else { return false };
        let Some(f) = &p.sampler else { return false };
        self.goal_samples += 1;
        let ok = f(out)
            && self.space.check(out).is_ok()
            && self.space.satisfies_bounds(out)
            && problem.in_goal(out)
            && self.valid(out);
        if ok {
            self.goal_states.push(out.to_vec());
        }
        ok
    }

    /// Gives the second tree of a bidirectional planner its own stream of a quasi-random
    /// sequence, for [`Ctx::sample_for`]: dealt out alternately, a sequence's points are not
    /// uniform for either tree (the base-2 first coordinate of Halton and Sobol alternates
    /// between the halves [0, ½) and [½, 1), so each tree would sample one half only).
    /// The second stream is scrambled by another seed (plain: the same points); a Hammersley
    /// set, whose size must be known, has half the iteration limit in each stream, so that
    /// each sweeps its first coordinate across the whole space. An engine's independent
    /// draws need no split: both trees share them as they come.
    pub fn split_streams(&mut self) -> Result<()> {
        if self.opts.sampler == SamplerKind::Random || self.second.is_some() {
            return Ok(());
        }
        let (dim, n) = (self.space.unit_dim(), (self.opts.max_iterations as u64).div_ceil(2));
        let first = stream_source(self.opts, dim, self.query, self.drawn, 0, n)?;
        let second = stream_source(self.opts, dim, self.query, self.drawn, 1, n)?;
        self.sampler = SpaceSampler::new(self.space.clone(), first)?;
        self.second = Some(SpaceSampler::new(self.space.clone(), second)?);
        Ok(())
    }

    /// A sample for tree `tree` (0 or 1) of a bidirectional planner: from the tree's own
    /// stream once [`Ctx::split_streams`] made them, else [`Ctx::sample`].
    pub fn sample_for(&mut self, tree: usize, out: &mut [f64]) {
        match (&mut self.second, tree) {
            (Some(s), 1) => {
                self.drawn += 1;
                s.sample(out);
            }
            _ => self.sample(out),
        }
    }

    /// A uniform number in [0, 1) from the planner's engine.
    pub fn unit(&mut self) -> f64 {
        self.rng.next_unit()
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
    /// While [`Ctx::poll_deadline`], a check past the time limit ends the motion as invalid
    /// and stops the planner.
    pub fn motion_known(&mut self, a: &[f64], b: &[f64], known: Known) -> bool {
        if self.cert.is_some() {
            return self.certified_motion(a, b, known);
        }
        if !self.poll_deadline {
            return match &mut self.batch {
                Some(batch) => self.validator.check_batch_known(a, b, known, batch.as_mut()),
                None => self.validator.check_known(a, b, known, &mut self.is_valid),
            };
        }
        self.timed_motion(a, b, known)
    }

    /// A certified motion check; while [`Ctx::poll_deadline`], the clock is polled every
    /// [`CERT_POLL_QUERIES`] clearance queries and a check past the time limit ends the motion
    /// as invalid and stops the planner.
    fn certified_motion(&mut self, a: &[f64], b: &[f64], known: Known) -> bool {
        // A stopped planner's remaining checks fail fast, but the final re-check (which turns
        // polling off) runs whatever stopped the planner.
        if self.poll_deadline && self.stopped {
            return false;
        }
        let deadline = if self.poll_deadline { self.deadline } else { None };
        let Some((v, c)) = &mut self.cert else { return false };
        let mut timed = TimedClearance { inner: c.as_mut(), deadline, queries: 0, late: false };
        let ok = v.check_known(a, b, known, &mut timed);
        if timed.late {
            self.stopped = true;
            return false;
        }
        ok
    }

    /// [`Ctx::motion_known`] polling the clock every [`MOTION_POLL_CHECKS`] states (a
    /// batch: before each chunk); the stop hook keeps its poll between iterations.
    fn timed_motion(&mut self, a: &[f64], b: &[f64], known: Known) -> bool {
        if self.stopped {
            return false;
        }
        let deadline = self.deadline;
        let mut late = false;
        let poll = || deadline.is_some_and(|d| Instant::now() >= d);
        let ok = match &mut self.batch {
            Some(batch) => self.validator.check_batch_known(a, b, known, &mut |states, out| {
                if late || poll() {
                    late = true;
                    out.fill(false);
                } else {
                    batch(states, out)
                }
            }),
            None => {
                let (is_valid, n) = (&mut self.is_valid, &mut self.motion_states);
                self.validator.check_known(a, b, known, &mut |q| {
                    *n = n.wrapping_add(1);
                    if n.is_multiple_of(MOTION_POLL_CHECKS) && poll() {
                        late = true;
                        return false;
                    }
                    is_valid(q)
                })
            }
        };
        if late {
            self.stopped = true;
        }
        ok
    }

    /// Walks the motion a → b (a known valid) state by state at the validation resolution,
    /// as OMPL's `checkMotion(a, b, lastValid)`: `(true, 1.0)` when every state is valid, else
    /// `(false, t)` with `last` the last valid state, at fraction t (0: a itself). The states
    /// are checked one by one (counted; the clock polled as in [`Ctx::motion`]), never
    /// certified: a caller keeping `last` validates a → `last` with [`Ctx::motion_known`].
    pub fn last_valid(&mut self, a: &[f64], b: &[f64], last: &mut [f64]) -> (bool, f64) {
        if self.stopped {
            last.copy_from_slice(a);
            return (false, 0.0);
        }
        let (deadline, poll_deadline) = (self.deadline, self.poll_deadline);
        let mut late = false;
        let (is_valid, n) = (&mut self.is_valid, &mut self.motion_states);
        let out = self.validator.last_valid(
            a,
            b,
            &mut |q| {
                *n = n.wrapping_add(1);
                if poll_deadline
                    && n.is_multiple_of(MOTION_POLL_CHECKS)
                    && deadline.is_some_and(|d| Instant::now() >= d)
                {
                    late = true;
                    return false;
                }
                is_valid(q)
            },
            last,
        );
        if late {
            self.stopped = true;
            return (false, 0.0);
        }
        out
    }

    /// The state at most `range` from `from` towards `to`.
    pub fn steer(&self, from: &[f64], to: &[f64], out: &mut [f64]) {
        steer(&self.space, from, to, self.range, out);
    }

    pub fn checks(&self) -> u64 {
        self.state_checks + self.validator.checks() + self.cert.as_ref().map_or(0, |(v, _)| v.queries())
    }

    /// Checks the objective and the threshold before planning: the objective's numbers,
    /// a clearance query where the objective needs one, a finite threshold.
    pub fn check_objective(&self) -> Result<()> {
        let o = &self.opts.objective;
        o.validate()?;
        if o.needs_clearance() && self.cert.is_none() && self.objective_clearance.is_none() {
            return Err(Error::invalid(
                "objective",
                o.name(),
                "needs a clearance query (plan_with_clearance, or a scene; Python: clearance=)",
            ));
        }
        if let Some(t) = self.opts.cost_threshold {
            if t.is_nan() {
                return Err(Error::invalid("cost threshold", t, "must be a number"));
            }
        }
        Ok(())
    }

    /// The internal cost of the motion a → b under the objective
    /// ([`super::objective::Objective`]: smaller is better).
    pub fn motion_cost(&mut self, a: &[f64], b: &[f64]) -> f64 {
        let o = &self.opts.objective;
        if o.is_length() {
            return self.space.distance(a, b);
        }
        self.with_env(|o, env| o.motion(env, a, b))
    }

    /// The internal cost of a path under the objective.
    pub fn path_cost(&mut self, path: &[Vec<f64>]) -> f64 {
        self.with_env(|o, env| o.path(env, path))
    }

    fn with_env<T>(
        &mut self,
        f: impl FnOnce(&super::Objective, &mut super::objective::CostEnv<'_, S>) -> T,
    ) -> T {
        let o = &self.opts.objective;
        let source: Option<&mut (dyn Clearance + 'o)> = match (&mut self.cert, &mut self.objective_clearance)
        {
            (Some((_, c)), _) => Some(c.as_mut()),
            (None, Some(c)) => Some(c.as_mut()),
            (None, None) => None,
        };
        match source {
            Some(c) => {
                let mut clr = |q: &[f64]| c.clearance(q, f64::INFINITY);
                let mut env = super::objective::CostEnv {
                    space: &self.space,
                    resolution: self.opts.resolution,
                    clearance: Some(&mut clr),
                };
                f(o, &mut env)
            }
            None => {
                let mut env = super::objective::CostEnv {
                    space: &self.space,
                    resolution: self.opts.resolution,
                    clearance: None,
                };
                f(o, &mut env)
            }
        }
    }

    /// Records a new best solution of internal cost `cost` (time, iterations, OMPL's value);
    /// true when it meets the cost threshold (the planner stops then).
    pub fn improved(&mut self, cost: f64) -> bool {
        let o = &self.opts.objective;
        self.best_costs.push((self.elapsed(), self.iterations, o.value(cost)));
        o.satisfies(cost, self.opts.cost_threshold)
    }

    /// [`Ctx::improved`] for a solution whose path `path` gives (called only when the options
    /// have an intermediate-solution callback, [`PlanOptions::on_solution`]); true also when
    /// the callback asks to stop (the planner stops as at the threshold).
    pub fn improved_with(&mut self, cost: f64, path: impl FnOnce() -> Vec<Vec<f64>>) -> bool {
        let met = self.improved(cost);
        if let Some(hook) = self.opts.on_solution.clone() {
            if !(hook.0)(&path(), self.opts.objective.value(cost)) {
                self.stopped = true;
                return true;
            }
        }
        met
    }

    /// The retained trees to continue (`(nodes, parents)` each), when there are `n` of them.
    pub(crate) fn take_trees(&mut self, n: usize) -> Option<super::warm::WarmTrees<S>> {
        match self.warm.take() {
            Some(super::warm::Warm::Trees(w)) if w.trees.len() == n => Some(w),
            _ => None,
        }
    }

    /// Leaves trees (`(nodes, parents)` each) for a [`super::Session`], when
    /// [`Ctx::retain`] asks.
    pub(crate) fn keep_trees(
        &mut self,
        trees: Vec<(AnyNearestNeighbors<S>, Vec<usize>)>,
        aux: Vec<Vec<f64>>,
        turn: usize,
    ) {
        if self.retain {
            self.retained = Some(super::warm::Warm::Trees(super::warm::WarmTrees { trees, aux, turn }));
        }
    }

    /// Seconds since the context was made.
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }
}

/// How many clearance queries a certified check makes between polls of the clock.
const CERT_POLL_QUERIES: u64 = 64;

/// A clearance query that reports collision once its deadline has passed (polled every
/// [`CERT_POLL_QUERIES`] queries), so that a certified check ends soon after the time limit.
struct TimedClearance<'a> {
    inner: &'a mut dyn Clearance,
    deadline: Option<Instant>,
    queries: u64,
    late: bool,
}

impl Clearance for TimedClearance<'_> {
    fn clearance(&mut self, q: &[f64], enough: f64) -> f64 {
        self.queries += 1;
        if self.late
            || (self.queries.is_multiple_of(CERT_POLL_QUERIES)
                && self.deadline.is_some_and(|d| Instant::now() >= d))
        {
            self.late = true;
            return -1.0;
        }
        self.inner.clearance(q, enough)
    }

    fn motion_bound(&self, a: &[f64], b: &[f64]) -> f64 {
        self.inner.motion_bound(a, b)
    }
}
