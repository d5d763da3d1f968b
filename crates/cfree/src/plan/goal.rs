//! Goals beyond one state ± tolerance, in OMPL's terms: several goal states (OMPL's
//! `GoalStates`: any reached ends the search, the distance to the goal is the least over the
//! states), and a goal region given by a predicate (OMPL's `GoalRegion::isSatisfied`) with an
//! optional distance-to-goal (`distanceGoal`) and an optional sampler of goal states
//! (`GoalSampleableRegion::sampleGoal`, drawn as OMPL's `GoalLazySamples` draws: a few at a
//! time, as the planner asks).
//!
//! [`GoalRegion`] is a field of [`super::Problem`]; [`GoalRegion::Ball`] (the default) is the
//! goal state ± `goal_tolerance` every planner has always taken, so `Problem::new`,
//! `problem.goal` and `problem.in_goal` keep their meaning. Planners use the goal's predicate
//! for termination and its samples for the goal bias (no sampler: no bias, as OMPL);
//! bidirectional planners root the goal side at goal states and refuse a region they cannot
//! sample. Cost: a goal test is one distance per goal state, or one call of the predicate.

use std::sync::Arc;

/// Whether a state is in the goal region (OMPL's `isSatisfied`).
pub type GoalPredicateFn = Arc<dyn Fn(&[f64]) -> bool + Send + Sync>;
/// A distance from a state to the goal region, 0 inside (OMPL's `distanceGoal`).
pub type GoalDistanceFn = Arc<dyn Fn(&[f64]) -> f64 + Send + Sync>;
/// Writes a goal state into its argument; false when it has none to give (OMPL's
/// `sampleGoal`; the sampler's randomness is its own, seed it for repeatable runs).
pub type GoalSamplerFn = Arc<dyn Fn(&mut [f64]) -> bool + Send + Sync>;

/// Goal samples a roadmap planner draws from a [`GoalPredicate`]'s sampler by default
/// (OMPL's `maxSampleCount`).
pub const DEFAULT_MAX_GOAL_SAMPLES: usize = 10;

/// Tries a planner makes for its first goal sample before it gives up (a bidirectional
/// planner then reports an error naming `goal`).
pub const FIRST_GOAL_TRIES: usize = 100;

/// A goal region given by a predicate, with an optional distance and sampler.
#[derive(Clone)]
pub struct GoalPredicate {
    /// Whether a state is a goal state.
    pub satisfied: GoalPredicateFn,
    /// How far a state is from the goal (0 inside); `None`: unknown.
    pub distance: Option<GoalDistanceFn>,
    /// A sampler of goal states; `None`: the region cannot be sampled (no goal bias, and
    /// bidirectional planners refuse it).
    pub sampler: Option<GoalSamplerFn>,
    /// The most goal states a roadmap planner draws from the sampler
    /// ([`DEFAULT_MAX_GOAL_SAMPLES`]).
    pub max_samples: usize,
}

impl GoalPredicate {
    /// A region given by its predicate alone.
    pub fn new(satisfied: impl Fn(&[f64]) -> bool + Send + Sync + 'static) -> Self {
        GoalPredicate {
            satisfied: Arc::new(satisfied),
            distance: None,
            sampler: None,
            max_samples: DEFAULT_MAX_GOAL_SAMPLES,
        }
    }

    /// The region with a distance to the goal.
    pub fn with_distance(mut self, distance: impl Fn(&[f64]) -> f64 + Send + Sync + 'static) -> Self {
        self.distance = Some(Arc::new(distance));
        self
    }

    /// The region with a sampler of goal states (a sampleable goal region).
    pub fn with_sampler(mut self, sampler: impl Fn(&mut [f64]) -> bool + Send + Sync + 'static) -> Self {
        self.sampler = Some(Arc::new(sampler));
        self
    }
}

impl std::fmt::Debug for GoalPredicate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GoalPredicate")
            .field("distance", &self.distance.is_some())
            .field("sampler", &self.sampler.is_some())
            .field("max_samples", &self.max_samples)
            .finish()
    }
}

/// What the goal of a [`super::Problem`] is.
#[derive(Debug, Clone, Default)]
pub enum GoalRegion {
    /// `problem.goal` ± `problem.goal_tolerance` (OMPL's `GoalState` with its threshold).
    #[default]
    Ball,
    /// Several goal states, each ± `problem.goal_tolerance` (OMPL's `GoalStates`);
    /// `problem.goal` is the first of them.
    States(Vec<Vec<f64>>),
    /// A region given by a predicate (OMPL's `GoalRegion` / `GoalSampleableRegion`);
    /// `problem.goal` is empty and `problem.goal_tolerance` must be 0.
    Predicate(GoalPredicate),
}

impl GoalRegion {
    /// Whether goal states can be drawn from it (a ball, states, or a predicate with a
    /// sampler): what the goal bias and the bidirectional planners need.
    pub fn sampleable(&self) -> bool {
        match self {
            GoalRegion::Predicate(p) => p.sampler.is_some(),
            _ => true,
        }
    }

    /// A short name for error messages.
    pub fn label(&self) -> &'static str {
        match self {
            GoalRegion::Ball => "a goal state",
            GoalRegion::States(_) => "several goal states",
            GoalRegion::Predicate(p) if p.sampler.is_some() => "a sampleable goal region",
            GoalRegion::Predicate(_) => "a goal region without a sampler",
        }
    }
}

#[cfg(test)]
#[path = "goal_tests.rs"]
mod tests;
