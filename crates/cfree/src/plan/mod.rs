//! Sampling-based planners over any space, sampler, engine and nearest-neighbour structure.
//!
//! [`plan`] runs the planner [`PlanOptions::planner`] (a [`PlannerKind`], parsed from one of
//! [`PLANNER_NAMES`] at the edges) on a [`Problem`] with a validity callback, then
//! post-processes the path (shortcutting,
//! optional re-interpolation at the validation resolution), re-checks every segment with the
//! motion validator (a path the validator rejects is never reported) and returns a
//! [`PlanResult`] with the statistics and the planner's tree or roadmap ([`PlannerData`]).
//!
//! | name | planner | stops at |
//! |---|---|---|
//! | `rrt` | RRT (LaValle 1998): range, goal bias, goal tolerance d_goal | first solution |
//! | `rrtconnect` | RRT-Connect (Kuffner & LaValle 2000), two trees | first solution |
//! | `est` | EST (Hsu et al. 1997): expand from sparse nodes | first solution |
//! | `prm` | PRM (Kavraki et al. 1996), k-nearest or radius, roadmap reusable ([`Roadmap`]) | first solution |
//! | `lazyprm` | Lazy PRM (Bohlin & Kavraki 2000): edges checked only on candidate paths | first solution |
//! | `rrtstar` | RRT* (Karaman & Frazzoli 2011), k-nearest rewiring | time / iteration limit |
//! | `prmstar` | PRM*, k = e(1 + 1/d) log n | time / iteration limit |
//! | `kpiece` | KPIECE1 (Şucan & Kavraki 2009): a grid on a projection, exterior cells first (OMPL's default) | first solution |
//! | `bitrrt` | BiTRRT (Devaurs et al. 2013): two trees, transition test and frontier control | first solution |
//! | `lbkpiece` | LBKPIECE1: two KPIECE grids, motions validated lazily on connection | first solution |
//! | `informedrrtstar` | Informed RRT* (Gammell et al. 2014): RRT* sampling the informed set | time / iteration limit |
//! | `fmt` | FMT* (Janson et al. 2015): one batch of samples, lazy dynamic programming | first solution (the cost threshold: more batches) |
//! | `bitstar` | BIT* (Gammell et al. 2015): batches of informed samples, edge queue ordered by heuristic | time / iteration limit |
//! | `aorrtc` | AORRTC (Wilson et al. 2025): RRT-Connect, then cost-bounded informed RRT-Connect searches | time / iteration limit |
//!
//! The optimising planners (`rrtstar`, `prmstar`, `informedrrtstar`) minimise
//! [`PlanOptions::objective`] ([`Objective`]: path length by default, clearance, max-min
//! clearance, mechanical work, a state-cost integral, weighted sums; OMPL's definitions) and
//! stop early at the first solution whose cost meets [`PlanOptions::cost_threshold`] (none by
//! default: they run to the limit). The others return their first path, as OMPL's
//! non-optimising planners do whatever the objective: its cost under the objective is
//! reported ([`PlanResult::cost`]) with whether it meets the threshold
//! ([`PlanResult::threshold_met`]).
//!
//! Every random choice (samples, goal bias, node selection, shortcuts) flows from engines
//! seeded by [`PlanOptions::seed`]: the same seed gives the same path bit for bit on the
//! same build, unless a time limit cuts the run short. A quasi-random sampler is randomised
//! by the seed too (scrambled), unless [`PlanOptions::deterministic`] asks for the plain
//! sequence. Costs are documented per planner.
//!
//! Goals ([`goal`]): one state ± tolerance, several goal states, or a predicate region with
//! an optional distance and sampler ([`Problem::goal_region`]). Samples may come from a
//! user's [`StateSampler`] and pass through one of OMPL's valid-state samplers
//! ([`PlanOptions::valid_sampler`], [`crate::sample::valid`]).
//!
//! Each planner is one file: a unit type implementing `Planner` (its `solve` over the
//! shared `Ctx`, its default goal bias), registered by one line in `planners!` below,
//! which gives its [`PlannerKind`] variant, its name and its dispatch.

mod aorrtc;
mod bit_star;
mod bitrrt;
mod ctx;
pub(crate) mod est;
mod finish;
mod fmt;
pub mod goal;
mod graph;
mod informed_rrt_star;
mod kpiece;
mod kpiece_grid;
mod lbkpiece;
pub(crate) mod near;
pub mod objective;
pub mod path;
mod prm;
mod rrt;
mod rrt_connect;
mod rrt_star;
pub mod session;
mod simplify;
mod warm;

pub use goal::{GoalPredicate, GoalRegion};
pub use objective::{motion_cost, path_cost, Objective, StateCost};
pub use path::{
    CertifiedPathValidator, DiscretePathValidator, Path, PathValidator, DEFAULT_ROPE_DELTA_FRACTION,
    DEFAULT_ROPE_EQUIVALENCE,
};
pub use prm::Roadmap;
pub use rrt_connect::{
    RrtConnectOptions, RrtConnectSettings, DOMAIN_ALPHA, DOMAIN_MIN_RADIUS, DOMAIN_RADIUS,
};
pub use session::{Search, Session};
pub use simplify::{interpolate_path, path_length};

use crate::local::{CertifiedValidator, Clearance};
use crate::nn::NnKind;
use crate::sample::{EngineKind, SamplerKind, ValidSamplerKind};
use crate::space::Space;
use crate::Result;
use ctx::Ctx;

/// A planner over the shared [`Ctx`]: what each planner's file implements.
pub(crate) trait Planner {
    /// Probability of steering towards the goal when [`PlanOptions::goal_bias`] is `None`
    /// (OMPL's default for the planner; 0.05 unless the planner says otherwise).
    const GOAL_BIAS: f64 = 0.05;

    /// Whether the planner takes a goal given by a predicate ([`GoalRegion::Predicate`]);
    /// one that does not is refused such a goal by name (goal states are taken by all).
    const GOAL_REGIONS: bool = false;

    /// Whether the planner draws its samples through [`PlanOptions::valid_sampler`]; one
    /// that does not is refused a valid-state sampler by name.
    const VALID_SAMPLER: bool = false;

    /// Whether the planner optimises the objective ([`PlannerKind::optimizes`]).
    const OPTIMIZES: bool = false;

    /// Whether the planner draws its samples in batches of [`PlanOptions::samples`]; one
    /// that does not is refused that option by name.
    const BATCH: bool = false;

    /// Whether the planner continues a retained search ([`Session`]: it takes `Ctx::warm`
    /// and leaves its search in `Ctx::retained` when `Ctx::retain` asks); one that does not
    /// is refused by name when asked to continue.
    const RESUMES: bool = false;

    /// Runs the planner until it solves `problem` or a limit stops it.
    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool;
}

/// A planner's [`Planner`] consts, read through [`PlannerKind`].
struct Traits {
    optimizes: bool,
    goal_bias: f64,
    valid_sampler: bool,
    goal_regions: bool,
    batch: bool,
    resumes: bool,
}

impl Traits {
    fn of<P: Planner>() -> Self {
        Traits {
            optimizes: P::OPTIMIZES,
            goal_bias: P::GOAL_BIAS,
            valid_sampler: P::VALID_SAMPLER,
            goal_regions: P::GOAL_REGIONS,
            batch: P::BATCH,
            resumes: P::RESUMES,
        }
    }
}

impl PlannerKind {
    /// Whether the planner optimises [`PlanOptions::objective`] (runs to the limit or the
    /// cost threshold) rather than stopping at its first solution.
    pub fn optimizes(self) -> bool {
        self.traits().optimizes
    }

    /// The goal bias the planner takes when the options give none.
    pub fn default_goal_bias(self) -> f64 {
        self.traits().goal_bias
    }

    /// Whether the planner takes a valid-state sampler ([`PlanOptions::valid_sampler`]).
    pub fn takes_valid_sampler(self) -> bool {
        self.traits().valid_sampler
    }

    /// Whether the planner takes a goal region given by a predicate.
    pub fn takes_goal_regions(self) -> bool {
        self.traits().goal_regions
    }

    /// Whether the planner samples in batches ([`PlanOptions::samples`]).
    pub fn takes_samples(self) -> bool {
        self.traits().batch
    }

    /// Whether the planner can continue a retained search ([`Session::solve`] again).
    pub fn resumes(self) -> bool {
        self.traits().resumes
    }
}

/// The planner registry: one line per planner (variant = name => the type implementing
/// [`Planner`]) gives [`PlannerKind`], its names and the dispatch in [`run`].
macro_rules! planners {
    ($( $(#[$m:meta])* $V:ident = $name:literal $(| $alias:literal)* => $P:ty ),+ $(,)?) => {
        named_choice! {
            /// Which planner: the typed choice behind [`PLANNER_NAMES`] (parsed with
            /// `FromStr`, error `planner`).
            pub enum PlannerKind("planner") {
                $( $(#[$m])* $V = $name $(| $alias)* ),+
            }
        }

        impl PlannerKind {
            /// The planner's [`Planner`] consts.
            fn traits(self) -> Traits {
                match self {
                    $( PlannerKind::$V => Traits::of::<$P>() ),+
                }
            }
        }

        fn solve<S, V>(kind: PlannerKind, ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
        where
            S: Space + Clone,
            V: FnMut(&[f64]) -> bool,
        {
            match kind {
                $( PlannerKind::$V => <$P as Planner>::solve(ctx, problem) ),+
            }
        }
    };
}

planners! {
    /// RRT
    Rrt = "rrt" => rrt::Rrt,
    /// RRT-Connect
    RrtConnect = "rrtconnect" => rrt_connect::RrtConnect,
    /// EST
    Est = "est" => est::Est,
    /// PRM
    Prm = "prm" => prm::Prm,
    /// Lazy PRM
    LazyPrm = "lazyprm" => prm::LazyPrm,
    /// RRT*
    RrtStar = "rrtstar" => rrt_star::RrtStar,
    /// PRM*
    PrmStar = "prmstar" => prm::PrmStar,
    /// KPIECE1
    Kpiece = "kpiece" | "kpiece1" => kpiece::Kpiece,
    /// BiTRRT
    BiTrrt = "bitrrt" => bitrrt::BiTrrt,
    /// LBKPIECE1
    LbKpiece = "lbkpiece" | "lbkpiece1" => lbkpiece::LbKpiece,
    /// Informed RRT*
    InformedRrtStar = "informedrrtstar" => informed_rrt_star::InformedRrtStar,
    /// FMT*
    Fmt = "fmt" | "fmtstar" => fmt::Fmt,
    /// BIT*
    BitStar = "bitstar" => bit_star::BitStar,
    /// AORRTC
    Aorrtc = "aorrtc" => aorrtc::Aorrtc,
}

named_choice! {
    /// How motions are validated ([`PlanOptions::validation`]).
    pub enum Validation("validation") {
        /// OMPL's: states every [`PlanOptions::resolution`] along the motion; whatever lies
        /// between them is assumed free.
        Discrete = "discrete",
        /// Every state on the motion proven free by clearance queries
        /// ([`crate::local::CertifiedValidator`]); needs a [`Clearance`]
        /// ([`plan_with_clearance`], or a scene's).
        Certified = "certified",
    }
}

/// The names accepted for [`PlanOptions::planner`] (those of [`PlannerKind`]).
pub const PLANNER_NAMES: [&str; PlannerKind::NAMES.len()] = PlannerKind::NAMES;

/// A planning query: a space, a start and a goal region (the ball of radius
/// `goal_tolerance` around `goal`, in the space's metric; 0 = exactly the goal state; or, by
/// [`Problem::goal_region`], several goal states or a predicate, see [`goal`]).
#[derive(Debug, Clone)]
pub struct Problem<S> {
    /// The configuration space.
    pub space: S,
    /// The start configuration.
    pub start: Vec<f64>,
    /// The goal configuration (the centre of the goal region).
    pub goal: Vec<f64>,
    /// Radius d_goal of the goal region; 0 asks for the goal state itself.
    pub goal_tolerance: f64,
    /// What the goal is: [`GoalRegion::Ball`] (the default: `goal` ± `goal_tolerance`),
    /// several goal states, or a predicate region.
    pub goal_region: GoalRegion,
}

impl<S: Space> Problem<S> {
    /// A query from `start` to exactly `goal`.
    pub fn new(space: S, start: &[f64], goal: &[f64]) -> Self {
        Problem {
            space,
            start: start.to_vec(),
            goal: goal.to_vec(),
            goal_tolerance: 0.0,
            goal_region: GoalRegion::Ball,
        }
    }

    /// A query from `start` to any of `goals` (OMPL's `GoalStates`); `problem.goal` is the
    /// first. An empty list is an error naming `goal` when planning.
    pub fn with_goal_states(space: S, start: &[f64], goals: &[Vec<f64>]) -> Self {
        let first = goals.first().cloned().unwrap_or_default();
        Problem {
            space,
            start: start.to_vec(),
            goal: first,
            goal_tolerance: 0.0,
            goal_region: GoalRegion::States(goals.to_vec()),
        }
    }

    /// A query from `start` to the region `region` (OMPL's `GoalRegion`, or
    /// `GoalSampleableRegion` with a sampler); `problem.goal` is empty.
    pub fn with_goal_predicate(space: S, start: &[f64], region: GoalPredicate) -> Self {
        Problem {
            space,
            start: start.to_vec(),
            goal: vec![],
            goal_tolerance: 0.0,
            goal_region: GoalRegion::Predicate(region),
        }
    }

    /// Whether `q` lies in the goal region.
    pub fn in_goal(&self, q: &[f64]) -> bool {
        match &self.goal_region {
            GoalRegion::Ball => {
                q == self.goal.as_slice() || self.space.distance(q, &self.goal) <= self.goal_tolerance
            }
            GoalRegion::States(goals) => {
                goals.iter().any(|g| q == g.as_slice() || self.space.distance(q, g) <= self.goal_tolerance)
            }
            GoalRegion::Predicate(p) => (p.satisfied)(q),
        }
    }

    /// The distance from `q` to the goal (OMPL's `distanceGoal`): to the goal state, the
    /// least to the goal states, or the predicate region's own distance (`None` when it has
    /// none).
    pub fn goal_distance(&self, q: &[f64]) -> Option<f64> {
        match &self.goal_region {
            GoalRegion::Ball => Some(self.space.distance(q, &self.goal)),
            GoalRegion::States(goals) => {
                goals.iter().map(|g| self.space.distance(q, g)).min_by(f64::total_cmp)
            }
            GoalRegion::Predicate(p) => p.distance.as_ref().map(|d| d(q)),
        }
    }
}

/// How to plan: the planner, its sources of randomness, its structure and limits.
#[derive(Debug, Clone)]
pub struct PlanOptions {
    /// The planner.
    pub planner: PlannerKind,
    /// Sample source: `random`, `halton`, `hammersley` or `sobol`.
    pub sampler: SamplerKind,
    /// Engine for `random` samples and for every other random choice of the planner.
    pub rng: EngineKind,
    /// Nearest-neighbour structure: `linear`, `kdtree` or `gnat`.
    pub nn: NnKind,
    /// Seed of every engine, and of the scramble of a quasi-random sampler.
    pub seed: u64,
    /// Take the plain quasi-random sequence (`halton`, `hammersley`, `sobol`), the same for
    /// every seed, instead of the default: a sequence randomised by the seed (see
    /// [`crate::sample::SourceOptions::scramble`]). Engines ignore it.
    pub deterministic: bool,
    /// Wall-clock limit in seconds (`f64::INFINITY` for none).
    pub time_limit: f64,
    /// Iteration limit (samples drawn).
    pub max_iterations: usize,
    /// Vertex limit of the tree(s) or roadmap, a bound on the planner's memory (a roadmap
    /// otherwise grows until the time limit, megabytes a second); 0 = none. Reaching it ends
    /// the run as a limit does ([`PlanResult::vertex_limit_reached`]).
    pub max_vertices: usize,
    /// Longest extension step of the tree planners; 0 picks 20% of the space's extent
    /// (OMPL's default).
    pub range: f64,
    /// Probability of steering towards the goal instead of a sample (RRT, EST, RRT*);
    /// `None` takes the planner's default, OMPL's: 0.05 for RRT and RRT*, 0.5 for EST.
    pub goal_bias: Option<f64>,
    /// Motion validation resolution, a fraction of the space's extent (OMPL: 0.01); also the
    /// spacing of `interpolate`.
    pub resolution: f64,
    /// How motions are validated: [`Validation::Discrete`] (the default for [`plan`], whose
    /// boolean checker cannot certify) or [`Validation::Certified`] (scenes' default; needs
    /// [`plan_with_clearance`]).
    pub validation: Validation,
    /// The largest gap between the states discrete validation checks, in the metric's units
    /// (0 = none: [`PlanOptions::resolution`] of the extent alone). Scenes set it from their
    /// robot's and obstacles' sizes (issue #22).
    pub max_step: f64,
    /// Roadmap neighbours (PRM, Lazy PRM); 0 = 10, OMPL's default. PRM* and RRT* pick
    /// k = e(1 + 1/d) log n themselves.
    pub k: usize,
    /// Connection radius for PRM and Lazy PRM instead of k nearest (0 = use k).
    pub radius: f64,
    /// Shorten the path as OMPL's `simplifySolution` does ([`Path::simplify_max`]: reduce
    /// vertices, collapse close vertices, partial shortcuts, B-spline smoothing, repeated
    /// while it helps), every change validated as the planner's motions are. It runs in the
    /// time the planner left of `time_limit` (an optimising planner leaves 10% of it), so
    /// the limit holds; a late path is simplified less, never made invalid. The final
    /// re-check of the returned path runs after it, to completion.
    pub simplify: bool,
    /// Re-interpolate the returned path at the validation resolution.
    pub interpolate: bool,
    /// Asked between iterations (every [`STOP_POLL_ITERATIONS`]) whether to stop now; planning
    /// then ends as if the time limit had passed (the Python binding stops on Ctrl-C this way).
    pub stop: Option<StopHook>,
    /// A valid-state sampler (OMPL's: `uniform`, `obstacle`, `gaussian`, `bridge`; see
    /// [`crate::sample::valid`]) for the planners' samples: PRM's milestones and the RRT
    /// family's targets; `None`: the planner's own (one state of [`PlanOptions::sampler`],
    /// checked by PRM).
    pub valid_sampler: Option<ValidSamplerKind>,
    /// A user's state sampler, drawn instead of [`PlanOptions::sampler`] (its randomness is
    /// its own; a valid-state sampler draws its uniform states from it).
    pub state_sampler: Option<StateSampler>,
    /// What the optimising planners minimise and results report as `cost` (default: path
    /// length). The clearance objectives need a clearance query ([`plan_with_clearance`],
    /// a scene's).
    pub objective: Objective,
    /// Stop an optimising planner at the first solution whose cost (OMPL's value of the
    /// objective) is ≤ this (≥ for `maxminclearance`); `None` = run to the limit (OMPL's
    /// default threshold for path length, 0, is never met either).
    pub cost_threshold: Option<f64>,
    /// Samples per batch of the batch planners (FMT*: its batch, OMPL's `num_samples`, 1000;
    /// BIT*: per batch, OMPL's `samples_per_batch`, 100); 0 = the planner's default. Other
    /// planners refuse a value > 0 by name.
    pub samples: usize,
    /// Called with the path (its states as the planner holds them, before simplification)
    /// and its cost (OMPL's value of the objective) each time an optimising planner improves
    /// its best solution, and once when a first-solution planner finds its path (OMPL's
    /// intermediate-solution callback); returning false stops the planner as a time limit does.
    pub on_solution: Option<SolutionHook>,
    /// RRT-Connect's optional mechanisms (straight motion first, dynamic domain, tree
    /// balance, equal connect steps): unset ones by [`RrtConnectOptions::resolve`]'s rule.
    pub rrtc: RrtConnectOptions,
}

/// The function behind a [`SolutionHook`]: (path, cost) → whether to go on.
pub type SolutionFn = std::sync::Arc<dyn Fn(&[Vec<f64>], f64) -> bool + Send + Sync>;

/// An intermediate-solution callback ([`PlanOptions::on_solution`]).
#[derive(Clone)]
pub struct SolutionHook(pub SolutionFn);

impl SolutionHook {
    /// A hook around `f`.
    pub fn new(f: impl Fn(&[Vec<f64>], f64) -> bool + Send + Sync + 'static) -> Self {
        SolutionHook(std::sync::Arc::new(f))
    }
}

impl std::fmt::Debug for SolutionHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("SolutionHook")
    }
}

/// The function behind a [`StateSampler`].
pub type StateSamplerFn = std::sync::Arc<dyn Fn(&mut [f64]) + Send + Sync>;

/// A user's state sampler: writes one state of the space into its argument.
#[derive(Clone)]
pub struct StateSampler(pub StateSamplerFn);

impl StateSampler {
    /// A sampler around `f`.
    pub fn new(f: impl Fn(&mut [f64]) + Send + Sync + 'static) -> Self {
        StateSampler(std::sync::Arc::new(f))
    }
}

impl std::fmt::Debug for StateSampler {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("StateSampler")
    }
}

/// Iterations between two calls of a [`StopHook`].
pub const STOP_POLL_ITERATIONS: usize = 256;

/// A stop request: a function that says whether planning should stop now (Ctrl-C, a GUI's
/// cancel button, another thread's flag). It is called on the planning thread.
#[derive(Clone)]
pub struct StopHook(pub std::sync::Arc<dyn Fn() -> bool + Send + Sync>);

impl StopHook {
    /// A hook around `f`.
    pub fn new(f: impl Fn() -> bool + Send + Sync + 'static) -> Self {
        StopHook(std::sync::Arc::new(f))
    }

    /// Whether to stop now.
    pub fn stop(&self) -> bool {
        (self.0)()
    }
}

impl std::fmt::Debug for StopHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("StopHook")
    }
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            planner: PlannerKind::RrtConnect,
            sampler: SamplerKind::Random,
            rng: EngineKind::Pcg64,
            nn: NnKind::KdTree,
            seed: 0,
            deterministic: false,
            time_limit: f64::INFINITY,
            max_iterations: 200_000,
            max_vertices: 0,
            range: 0.0,
            goal_bias: None,
            resolution: 0.01,
            validation: Validation::Discrete,
            max_step: 0.0,
            k: 0,
            radius: 0.0,
            simplify: false,
            interpolate: false,
            stop: None,
            valid_sampler: None,
            state_sampler: None,
            objective: Objective::PathLength,
            cost_threshold: None,
            samples: 0,
            on_solution: None,
            rrtc: RrtConnectOptions::default(),
        }
    }
}

/// The tree or roadmap a planner built, for drawing and analysis.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlannerData {
    /// Vertices, flat with stride `dim`.
    pub vertices: Vec<f64>,
    /// Edges as pairs of vertex indices (parent → child for trees).
    pub edges: Vec<[usize; 2]>,
}

/// What a planner reports.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanResult {
    /// Whether a path reaching the goal region was found.
    pub solved: bool,
    /// The path from start to goal, flat with stride `dim` (empty when not solved).
    pub path: Vec<f64>,
    /// State dimension.
    pub dim: usize,
    /// Path length after post-processing (as returned).
    pub length: f64,
    /// Path length as the planner found it, before simplification.
    pub raw_length: f64,
    /// Wall-clock seconds, post-processing included.
    pub time: f64,
    /// Iterations run (samples drawn).
    pub iterations: usize,
    /// Vertices in the tree(s) or roadmap.
    pub vertices: usize,
    /// Whether [`PlanOptions::max_vertices`] stopped the run.
    pub vertex_limit_reached: bool,
    /// State validity checks, motion validation included.
    pub checks: u64,
    /// Nearest-neighbour queries.
    pub nn_queries: u64,
    /// The name of the planner that ran.
    pub planner: &'static str,
    /// The name of the nearest-neighbour structure used (differs from the one asked for when
    /// the metric is not symmetric: the linear scan).
    pub nn: &'static str,
    /// How the returned path's motions were validated (every check of the run, the final
    /// re-check included).
    pub validation: Validation,
    /// The tree or roadmap.
    pub data: PlannerData,
    /// The returned path's cost under [`PlanOptions::objective`] (OMPL's value; +∞ when not
    /// solved, −∞ for `maxminclearance`).
    pub cost: f64,
    /// The path's cost as the planner found it, before simplification.
    pub raw_cost: f64,
    /// Whether the found path's cost meets [`PlanOptions::cost_threshold`] (false when none).
    pub threshold_met: bool,
    /// The best cost over time: `(seconds, iterations, cost)` each time the planner's best
    /// solution improved (OMPL's "best cost" progress property); a first-solution planner
    /// records its one solution.
    pub best_costs: Vec<(f64, usize, f64)>,
}

impl PlanResult {
    /// The path as a list of states.
    pub fn states(&self) -> Vec<&[f64]> {
        self.path.chunks_exact(self.dim.max(1)).collect()
    }
}

/// What a planner hands back to [`plan`].
pub(crate) struct Outcome {
    pub path: Option<Vec<Vec<f64>>>,
    pub data: PlannerData,
    pub nn: &'static str,
}

/// Plans for `problem`; `is_valid(q)` says whether a state is collision-free.
///
/// Errors (named): a start or goal of the wrong length, non-finite or in collision;
/// out-of-range options; a sequence that cannot sample the space. Not finding a path within
/// the limits is not an error: `solved` is false.
pub fn plan<S, V>(problem: &Problem<S>, is_valid: V, opts: &PlanOptions) -> Result<PlanResult>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    run(Ctx::new(problem, is_valid, opts)?, problem)
}

/// [`plan`] with a batch checker for motions: `batch(states, out)` gets the states of one
/// motion row after row (`states.len() / dim` of them) and writes one validity per row into
/// `out`. `is_valid` still checks single states (samples, start, goal). The planner takes
/// the same decisions — hence the same path — as [`plan`] with the same checker; only the
/// count of checks differs (a batch checks a whole motion, without early exit).
pub fn plan_batched<'o, S, V, B>(
    problem: &Problem<S>,
    is_valid: V,
    batch: B,
    opts: &'o PlanOptions,
) -> Result<PlanResult>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
    B: FnMut(&[f64], &mut [bool]) + 'o,
{
    plan_chunked(problem, is_valid, batch, 0, opts)
}

/// [`plan_batched`] with every batch call given `rows` states (the last of a motion fewer):
/// for a checker of `rows` SIMD lanes, whose cost does not depend on how many are filled
/// (the arm checker, [`crate::robot::LaneChecker`]); `rows = 0` is [`plan_batched`]'s
/// chunks, doubling from one state. The same decisions as [`plan`].
pub fn plan_chunked<'o, S, V, B>(
    problem: &Problem<S>,
    is_valid: V,
    batch: B,
    rows: usize,
    opts: &'o PlanOptions,
) -> Result<PlanResult>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
    B: FnMut(&[f64], &mut [bool]) + 'o,
{
    let mut ctx = Ctx::new(problem, is_valid, opts)?;
    ctx.batch = Some(Box::new(batch));
    ctx.validator.set_batch_chunk(rows);
    run(ctx, problem)
}

/// [`plan`] with a clearance query, so that [`Validation::Certified`] (when the options ask
/// for it) proves every motion free: `clearance` gives a lower bound on the robot's distance
/// to the obstacles and a bound on how far its points move ([`Clearance`]). With
/// [`Validation::Discrete`] the clearance is not used.
pub fn plan_with_clearance<'o, S, V, C>(
    problem: &Problem<S>,
    is_valid: V,
    clearance: C,
    opts: &'o PlanOptions,
) -> Result<PlanResult>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
    C: Clearance + 'o,
{
    let mut ctx = Ctx::new(problem, is_valid, opts)?;
    if opts.validation == Validation::Certified {
        ctx.cert = Some((CertifiedValidator::new(problem.space.clone()), Box::new(clearance)));
    } else if opts.objective.needs_clearance() {
        ctx.objective_clearance = Some(Box::new(clearance));
    }
    run(ctx, problem)
}

fn run<S, V>(ctx: Ctx<'_, S, V>, problem: &Problem<S>) -> Result<PlanResult>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    run_keep(ctx, problem).0
}

/// [`run`], handing back the planner's retained search (the warm start it was given when it
/// failed before taking it) and the samples drawn, for [`Session`].
pub(crate) fn run_keep<S, V>(mut ctx: Ctx<'_, S, V>, problem: &Problem<S>) -> (Result<PlanResult>, Kept<S>)
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let checked = check_run(&ctx, problem);
    if let Err(e) = checked {
        return (Err(e), Kept { search: ctx.warm.take(), drawn: ctx.drawn });
    }
    let outcome = solve(ctx.opts.planner, &mut ctx, problem);
    let kept = Kept { search: ctx.retained.take().or_else(|| ctx.warm.take()), drawn: ctx.drawn };
    (outcome.and_then(|o| finish::finish(ctx, problem, o)), kept)
}

/// What [`run_keep`] hands back besides the result.
pub(crate) struct Kept<S: Space + Clone> {
    pub search: Option<warm::Warm<S>>,
    pub drawn: u64,
}

fn check_run<S, V>(ctx: &Ctx<'_, S, V>, problem: &Problem<S>) -> Result<()>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    if ctx.opts.validation == Validation::Certified && ctx.cert.is_none() {
        return Err(crate::Error::invalid(
            "validation",
            "certified",
            "needs a clearance query (plan_with_clearance, or a scene); a boolean checker can only be validated discretely",
        ));
    }
    if matches!(problem.goal_region, GoalRegion::Predicate(_)) && !ctx.opts.planner.takes_goal_regions() {
        return Err(crate::Error::invalid(
            "goal",
            ctx.opts.planner.name(),
            "this planner does not take a goal region given by a predicate (give goal states)",
        ));
    }
    if let (Some(v), false) = (ctx.opts.valid_sampler, ctx.opts.planner.takes_valid_sampler()) {
        return Err(crate::Error::invalid(
            "valid sampler",
            v.name(),
            format!(
                "{} draws its own states (use rrt, rrtconnect, rrtstar or the prm family)",
                ctx.opts.planner.name()
            ),
        ));
    }
    if ctx.opts.samples > 0 && !ctx.opts.planner.takes_samples() {
        return Err(crate::Error::invalid(
            "samples",
            ctx.opts.samples,
            format!("{} does not sample in batches (use fmt or bitstar)", ctx.opts.planner.name()),
        ));
    }
    ctx.check_objective()
}

#[cfg(test)]
mod objective_tests;
#[cfg(test)]
mod optimal_tests;
#[cfg(test)]
mod tests;
