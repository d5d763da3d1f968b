//! Kinodynamic planning's problem, options and results, and the checks of a query; the
//! planners over a [`Simulator`] are control-based RRT and EST in `tree.rs` and SST (Stable
//! Sparse RRT, asymptotically near-optimal) in `sst.rs`; [`super::plan`] dispatches.
//!
//! **RRT** (LaValle & Kuffner 2001): sample a state (the goal with probability goal bias),
//! find the nearest node, restore its saved simulator state, try `controls` random controls
//! each for a random whole number of steps in [min_steps, max_steps], and keep the
//! propagation whose end is nearest the sample. **EST** (Hsu et al. 2002): pick a node with
//! probability ∝ 1 / (1 + its neighbours within `range`), aim for a state drawn near it (or
//! the goal), and propagate towards it the same way. Both stop when a node lies within the
//! goal tolerance; otherwise they report the node nearest the goal (`approximate`).
//!
//! The solution is the sequence of edges (control, steps, tail) and the states they reach;
//! [`replay`] runs it again from the start and reproduces the states bit for bit when the
//! planner restored each node's saved state (`restore = true`, the default). Cost per
//! iteration: one nearest-neighbour query and `controls` propagations (each up to
//! max_steps simulator steps and validity checks).
//!
//! Every result reports its trajectory's cost under [`KinoOptions::objective`] (its duration
//! by default) and the best cost over time ([`KinoResult::best_costs`]); RRT and EST return
//! their first trajectory, SST improves it until the time or iteration limit, or until the
//! cost meets [`KinoOptions::cost_threshold`].

use super::propagate::{advance, Edge};
use super::Simulator;
use crate::nn::NnKind;
use crate::sample::{
    AnyEngine, AnySource, EngineKind, PointSource, SamplerKind, SourceOptions, SpaceSampler,
};
use crate::space::Space;
use crate::{Error, Result};

named_choice! {
    /// Which kinodynamic planner (parsed with `FromStr`, error `kinodynamic planner`).
    pub enum KinoPlannerKind("kinodynamic planner") {
        /// Control-based RRT.
        Rrt = "rrt",
        /// Control-based EST.
        Est = "est",
        /// Stable Sparse RRT (Li, Littlefield & Bekris 2016), OMPL's `ompl::control::SST`.
        Sst = "sst",
    }
}

/// The names accepted for [`KinoOptions::planner`] (those of [`KinoPlannerKind`]).
pub const KINO_PLANNER_NAMES: [&str; 3] = KinoPlannerKind::NAMES;

named_choice! {
    /// What a kinodynamic trajectory costs (parsed with `FromStr`, error `kinodynamic objective`).
    pub enum KinoObjective("kinodynamic objective") {
        /// Its duration in seconds: the sum of the edges' durations.
        Duration = "duration" | "time",
        /// The summed distances between consecutive tree states in the space's metric
        /// (OMPL's `PathLengthOptimizationObjective` on a control planner's states).
        Length = "length" | "pathlength",
    }
}

impl KinoObjective {
    /// The cost of an edge from `a` to `b` that took `duration` seconds.
    pub fn edge_cost<S: Space>(self, space: &S, a: &[f64], b: &[f64], duration: f64) -> f64 {
        match self {
            KinoObjective::Duration => duration,
            KinoObjective::Length => space.distance(a, b),
        }
    }
}

const CONTROL_SEED_MIX: u64 = 0xD1B5_4A32_D192_ED03;
const CHOICE_SEED_MIX: u64 = 0x9E37_79B9_7F4A_7C15;

/// A kinodynamic query: the state space (distance, sampling, bounds), the start and the goal
/// region: states within `goal_tolerance` of `goal` in the space's metric, or, when
/// `goal_coords` is not empty, in the Euclidean distance over those coordinates only (e.g.
/// the pushed box's position, whatever the robot's).
#[derive(Debug, Clone)]
pub struct KinoProblem<S> {
    /// The state space.
    pub space: S,
    /// The start state (the simulator must be in it, or restorable to it, when planning).
    pub start: Vec<f64>,
    /// Centre of the goal region.
    pub goal: Vec<f64>,
    /// Radius of the goal region (> 0).
    pub goal_tolerance: f64,
    /// The coordinates the goal region constrains; empty = the whole state.
    pub goal_coords: Vec<usize>,
}

impl<S: Space> KinoProblem<S> {
    /// A query whose goal region is the ball of radius `tolerance` about `goal`.
    pub fn new(space: S, start: &[f64], goal: &[f64], tolerance: f64) -> Self {
        KinoProblem {
            space,
            start: start.to_vec(),
            goal: goal.to_vec(),
            goal_tolerance: tolerance,
            goal_coords: vec![],
        }
    }

    /// The same query with the goal region over `coords` only.
    pub fn with_goal_coords(mut self, coords: &[usize]) -> Self {
        self.goal_coords = coords.to_vec();
        self
    }

    /// Distance from `x` to the goal's centre as the goal region measures it.
    pub fn goal_distance(&self, x: &[f64]) -> f64 {
        if self.goal_coords.is_empty() {
            self.space.distance(x, &self.goal)
        } else {
            self.goal_coords.iter().map(|&i| (x[i] - self.goal[i]).powi(2)).sum::<f64>().sqrt()
        }
    }
}

/// Options of [`super::plan`].
#[derive(Debug, Clone)]
pub struct KinoOptions {
    /// `rrt` or `est`.
    pub planner: KinoPlannerKind,
    /// State sampler (`random`, `halton`, `sobol`, …).
    pub sampler: SamplerKind,
    /// Engine of the random sampler and of every other random choice.
    pub rng: EngineKind,
    /// Sampler of controls (`random` or a sequence over the control box).
    pub control_sampler: SamplerKind,
    /// Nearest-neighbour structure.
    pub nn: NnKind,
    /// Seed of every engine.
    pub seed: u64,
    /// Wall-clock limit in seconds.
    pub time_limit: f64,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Probability of aiming at the goal; default 0.05, as OMPL's control planners.
    pub goal_bias: Option<f64>,
    /// Controls tried per expansion (the lecture: "usually several control inputs are tested").
    pub controls: usize,
    /// Δt of one step.
    pub step: f64,
    /// Fewest whole steps an edge may have.
    pub min_steps: usize,
    /// Most steps a control is held.
    pub max_steps: usize,
    /// Locate contacts to this tolerance by bisection and keep the valid part of the
    /// failing step; `None` keeps whole steps only (OMPL's behaviour).
    pub contact_tolerance: Option<f64>,
    /// Restore the nearest node's saved state before propagating (the lecture's restarts).
    /// `false` propagates from wherever the simulator was left: edges then do not replay.
    pub restore: bool,
    /// Keep every step's state of each edge (for drawing; costs memory).
    pub record: bool,
    /// EST's near-sampling range; 0 = 0.2 × the space's extent (OMPL's default).
    pub range: f64,
    /// EST's projection: the state coordinates its density grid bins; empty = the first two.
    pub projection: Vec<usize>,
    /// EST's grid cell size along each projected coordinate; 0 = 1/30 of the space's extent.
    pub cell: f64,
    /// Asked every [`crate::plan::STOP_POLL_ITERATIONS`] iterations whether to stop now.
    pub stop: Option<crate::plan::StopHook>,
    /// What a trajectory costs ([`KinoResult::cost`], what SST minimises).
    pub objective: KinoObjective,
    /// Stop SST at the first trajectory whose cost is ≤ this; `None` = run to the limit. RRT
    /// and EST return their first trajectory and report whether it meets it.
    pub cost_threshold: Option<f64>,
    /// SST's selection radius δ_BN: expand the cheapest active node within it of the sample;
    /// `None` = 0.2 (OMPL's default). Refused by RRT and EST.
    pub selection_radius: Option<f64>,
    /// SST's pruning radius δ_s: one active node per witness ball of this radius; `None` =
    /// 0.1 (OMPL's default). Refused by RRT and EST.
    pub pruning_radius: Option<f64>,
}

impl Default for KinoOptions {
    fn default() -> Self {
        KinoOptions {
            planner: KinoPlannerKind::Rrt,
            sampler: SamplerKind::Random,
            rng: EngineKind::Pcg64,
            control_sampler: SamplerKind::Random,
            nn: NnKind::KdTree,
            seed: 1,
            time_limit: 10.0,
            max_iterations: 100_000,
            goal_bias: None,
            controls: 4,
            step: 0.1,
            min_steps: 1,
            max_steps: 10,
            contact_tolerance: None,
            restore: true,
            record: true,
            range: 0.0,
            projection: vec![],
            cell: 0.0,
            stop: None,
            objective: KinoObjective::Duration,
            cost_threshold: None,
            selection_radius: None,
            pruning_radius: None,
        }
    }
}

/// What [`super::plan`] reports.
#[derive(Debug, Clone)]
pub struct KinoResult<T> {
    /// Whether a node reached the goal region.
    pub solved: bool,
    /// Distance from the path's last state to the goal.
    pub goal_distance: f64,
    /// States along the solution: the start, then each edge's end (`edges.len() + 1`).
    pub states: Vec<Vec<f64>>,
    /// The solution's edges, start first.
    pub edges: Vec<Edge>,
    /// Saved simulator state at the start (replay from it with [`replay`]).
    pub start_saved: T,
    /// Every step's state along the solution, start first (with `record`).
    pub trajectory: Vec<Vec<f64>>,
    /// Total duration of the solution in seconds.
    pub duration: f64,
    /// The solution's cost under [`KinoOptions::objective`] (+∞ when not solved).
    pub cost: f64,
    /// Whether the cost meets [`KinoOptions::cost_threshold`] (false when none).
    pub threshold_met: bool,
    /// The best cost over time: `(seconds, iterations, cost)` each time the best solution
    /// improved (one entry for RRT and EST, which stop at their first).
    pub best_costs: Vec<(f64, usize, f64)>,
    /// Seconds spent.
    pub time: f64,
    /// Iterations run.
    pub iterations: usize,
    /// Nodes in the tree.
    pub vertices: usize,
    /// Propagations tried.
    pub propagations: u64,
    /// Simulator steps taken.
    pub sim_steps: u64,
    /// State validity checks.
    pub checks: u64,
    /// The tree: node states, parents (`usize::MAX` for the root), edges and recorded steps.
    pub tree: KinoTree,
    /// The planner's name.
    pub planner: &'static str,
    /// The nearest-neighbour structure used.
    pub nn: &'static str,
}

/// A kinodynamic tree.
#[derive(Debug, Clone, Default)]
pub struct KinoTree {
    /// Node states, flat with stride `dim`.
    pub states: Vec<f64>,
    /// Each node's parent (`usize::MAX` at the root).
    pub parents: Vec<usize>,
    /// The edge into each node (`None` at the root).
    pub edges: Vec<Option<Edge>>,
    /// Each node's recorded step states (empty at the root or without `record`).
    pub trajectories: Vec<Vec<f64>>,
    /// State dimension.
    pub dim: usize,
}

impl KinoTree {
    /// The state of node `i`.
    pub fn state(&self, i: usize) -> &[f64] {
        &self.states[i * self.dim..(i + 1) * self.dim]
    }
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.parents.len()
    }
    /// Whether the tree is empty.
    pub fn is_empty(&self) -> bool {
        self.parents.is_empty()
    }
}

/// Replays `edges` from `start` with step `dt`; returns the state after each edge.
pub fn replay<Sim: Simulator + ?Sized>(
    sim: &mut Sim,
    start: &Sim::Saved,
    edges: &[Edge],
    dt: f64,
) -> Result<Vec<Vec<f64>>> {
    sim.restore(start)?;
    let mut out = Vec::with_capacity(edges.len());
    for e in edges {
        advance(sim, e, dt)?;
        let mut x = vec![0.0; sim.state_dim()];
        sim.read_state(&mut x);
        out.push(x);
    }
    Ok(out)
}

fn check_options(opts: &KinoOptions) -> Result<()> {
    if !(opts.step > 0.0 && opts.step.is_finite()) {
        return Err(Error::invalid("step", opts.step, "must be finite and > 0"));
    }
    if opts.min_steps == 0 || opts.max_steps < opts.min_steps {
        return Err(Error::invalid(
            "steps",
            format!("[{}, {}]", opts.min_steps, opts.max_steps),
            "need 1 ≤ min_steps ≤ max_steps",
        ));
    }
    if opts.controls == 0 {
        return Err(Error::invalid("controls", 0, "must be ≥ 1"));
    }
    if opts.max_iterations == 0 {
        return Err(Error::invalid("max iterations", 0, "must be ≥ 1"));
    }
    if opts.time_limit.is_nan() || opts.time_limit <= 0.0 {
        return Err(Error::invalid("time limit", opts.time_limit, "must be > 0 seconds"));
    }
    if let Some(eps) = opts.contact_tolerance {
        super::propagate::check_contact_tolerance(eps, opts.step)?;
    }
    if !(opts.cell >= 0.0 && opts.cell.is_finite()) {
        return Err(Error::invalid("cell", opts.cell, "must be finite and ≥ 0"));
    }
    if !(opts.range >= 0.0 && opts.range.is_finite()) {
        return Err(Error::invalid("range", opts.range, "must be finite and ≥ 0"));
    }
    if let Some(g) = opts.goal_bias {
        if !(0.0..=1.0).contains(&g) {
            return Err(Error::invalid("goal bias", g, "must be a probability in [0, 1]"));
        }
    }
    if let Some(t) = opts.cost_threshold {
        if t.is_nan() {
            return Err(Error::invalid("cost threshold", t, "must be a number"));
        }
    }
    if opts.planner != KinoPlannerKind::Sst {
        for (what, v) in
            [("selection radius", opts.selection_radius), ("pruning radius", opts.pruning_radius)]
        {
            if let Some(v) = v {
                return Err(Error::invalid(
                    what,
                    v,
                    format!("is an SST option; {} does not take it", opts.planner),
                ));
            }
        }
    }
    Ok(())
}

/// The checks every planner makes before planning: the options, the simulator's dimension
/// and state (the start), the start, goal, goal coordinates and tolerance.
pub(super) fn check_query<S: Space, Sim: Simulator + ?Sized>(
    problem: &KinoProblem<S>,
    sim: &Sim,
    opts: &KinoOptions,
) -> Result<()> {
    check_options(opts)?;
    let space = &problem.space;
    let dim = space.dim();
    if sim.state_dim() != dim {
        return Err(Error::invalid(
            "simulator state",
            sim.state_dim(),
            format!("the state space {} has {dim} coordinates", space.name()),
        ));
    }
    for (what, q) in [("start", &problem.start), ("goal", &problem.goal)] {
        space.check(q).map_err(|e| Error::invalid(what, format!("{q:?}"), e.to_string()))?;
    }
    if let Some(&i) = problem.goal_coords.iter().find(|&&i| i >= dim) {
        return Err(Error::invalid("goal coords", i, format!("the state has {dim} coordinates")));
    }
    if !(problem.goal_tolerance > 0.0 && problem.goal_tolerance.is_finite()) {
        return Err(Error::invalid("goal tolerance", problem.goal_tolerance, "must be finite and > 0"));
    }
    let mut here = vec![0.0; dim];
    sim.read_state(&mut here);
    if here.iter().zip(&problem.start).any(|(a, b)| (a - b).abs() > 1e-9 * (1.0 + b.abs())) {
        return Err(Error::invalid(
            "simulator state",
            format!("{here:?}"),
            format!("must be the start state {:?}", problem.start),
        ));
    }
    Ok(())
}

/// The state sampler, the control source and the engine of the other random choices, each
/// seeded from [`KinoOptions::seed`] (the same streams for every planner).
pub(super) fn sources<S: Space + Clone>(
    space: &S,
    m: usize,
    opts: &KinoOptions,
) -> Result<(SpaceSampler<S, AnySource>, AnySource, AnyEngine)> {
    let source_opts = |mix: u64| SourceOptions {
        seed: opts.seed ^ mix,
        n: opts.max_iterations as u64,
        start: 0,
        scramble: false,
        scramble_seed: None,
    };
    let sampler = SpaceSampler::new(
        space.clone(),
        AnySource::from_kinds(opts.sampler, opts.rng, space.unit_dim(), source_opts(0))?,
    )?;
    let control_source =
        AnySource::from_kinds(opts.control_sampler, opts.rng, m, source_opts(CONTROL_SEED_MIX))?;
    if let Some(d) = control_source.dim() {
        if d != m {
            return Err(Error::invalid("control sampler dimension", d, format!("the controls have {m}")));
        }
    }
    Ok((sampler, control_source, AnyEngine::from_kind(opts.rng, opts.seed ^ CHOICE_SEED_MIX)))
}
