//! Planner objects, as OMPL's `SimpleSetup` / `Planner` are used in scripted experiments:
//! set a problem up once, solve, solve again to continue the search, clear it, keep a
//! roadmap across queries, read the planner data and the progress (best cost over time).
//!
//! - [`Search`] is the retained search alone: the planner's tree(s) or roadmap, the count of
//!   solves (each solve's engines are seeded by it, and sequences continue where the last
//!   solve stopped, so `solve(); solve()` is one deterministic sequence for a seed, and
//!   [`Search::clear`] then a solve equals a fresh search's first solve, which equals
//!   [`super::plan`]), cumulative iterations, time and best costs. Its `plan*` methods are
//!   [`super::plan`]'s with the search continued.
//! - [`Session`] holds a [`Problem`], [`PlanOptions`] and a [`Search`]: `solve(is_valid,
//!   time_limit)`, `clear()`, `clear_query()`, `set_start_goal(..)`.
//!
//! Which planners continue ([`PlannerKind::resumes`]): `rrt`, `rrtconnect`, `est`,
//! `rrtstar`, `informedrrtstar` (their trees, with RRT*'s costs and EST's density counts)
//! and the roadmap planners `prm`, `lazyprm`, `prmstar` (their roadmap: a new start and
//! goal on the same roadmap, [`Search::clear_query`], is OMPL's multi-query PRM). Asking any
//! other planner to continue is an error naming it (never a silent restart); so is asking a
//! tree search to continue from another start or goal (a tree is rooted at its query).
//!
//! Cost: a continued solve costs what the planner's iterations cost; nothing is copied
//! between solves (the trees and their nearest-neighbour structures are moved in and out),
//! except the planner data handed out in each [`PlanResult`].

use super::ctx::Ctx;
use super::warm::Warm;
use super::{PlanOptions, PlanResult, PlannerData, PlannerKind, Problem, Validation};
use crate::local::{CertifiedValidator, Clearance};
use crate::space::Space;
use crate::{Error, Result};

/// The planners that continue a search, for error messages.
const RESUMING: &str = "rrt, rrtconnect, est, rrtstar, informedrrtstar, prm, lazyprm, prmstar";

/// A retained search: what a planner built, the solves so far, cumulative progress.
pub struct Search<S: Space + Clone> {
    warm: Option<Warm<S>>,
    /// The planner whose search is held (None: nothing held).
    planner: Option<PlannerKind>,
    /// The start and goal a held tree search is rooted at.
    query: Option<(Vec<f64>, Vec<f64>)>,
    solves: u64,
    drawn: u64,
    iterations: usize,
    time: f64,
    best_costs: Vec<(f64, usize, f64)>,
    data: PlannerData,
    dim: usize,
}

impl<S: Space + Clone> Default for Search<S> {
    fn default() -> Self {
        Search {
            warm: None,
            planner: None,
            query: None,
            solves: 0,
            drawn: 0,
            iterations: 0,
            time: 0.0,
            best_costs: vec![],
            data: PlannerData::default(),
            dim: 0,
        }
    }
}

impl<S: Space + Clone> Search<S> {
    /// An empty search.
    pub fn new() -> Self {
        Self::default()
    }

    /// [`super::plan`], continuing this search (the first solve, or the first after
    /// [`Search::clear`], is exactly [`super::plan`]'s). Errors as [`super::plan`]'s, and
    /// (named `planner`) a planner that cannot continue a search, or another planner than
    /// the one that built it; (named `start` / `goal`) a tree search asked to continue from
    /// another query.
    pub fn plan<V>(&mut self, problem: &Problem<S>, is_valid: V, opts: &PlanOptions) -> Result<PlanResult>
    where
        V: FnMut(&[f64]) -> bool,
    {
        self.check(problem, opts)?;
        let ctx = Ctx::resume(problem, is_valid, opts, self.solves, self.drawn)?;
        self.run(ctx, problem)
    }

    /// [`super::plan_batched`], continuing this search.
    pub fn plan_batched<'o, V, B>(
        &mut self,
        problem: &Problem<S>,
        is_valid: V,
        batch: B,
        opts: &'o PlanOptions,
    ) -> Result<PlanResult>
    where
        V: FnMut(&[f64]) -> bool,
        B: FnMut(&[f64], &mut [bool]) + 'o,
    {
        // Whole motions to the batch: `plan_chunked`'s rows = 0.
        self.plan_chunked(problem, is_valid, batch, 0, opts)
    }

    /// [`super::plan_chunked`], continuing this search.
    pub fn plan_chunked<'o, V, B>(
        &mut self,
        problem: &Problem<S>,
        is_valid: V,
        batch: B,
        rows: usize,
        opts: &'o PlanOptions,
    ) -> Result<PlanResult>
    where
        V: FnMut(&[f64]) -> bool,
        B: FnMut(&[f64], &mut [bool]) + 'o,
    {
        self.check(problem, opts)?;
        let mut ctx = Ctx::resume(problem, is_valid, opts, self.solves, self.drawn)?;
        ctx.batch = Some(Box::new(batch));
        ctx.validator.set_batch_chunk(rows);
        self.run(ctx, problem)
    }

    /// [`super::plan_with_clearance`], continuing this search.
    pub fn plan_with_clearance<'o, V, C>(
        &mut self,
        problem: &Problem<S>,
        is_valid: V,
        clearance: C,
        opts: &'o PlanOptions,
    ) -> Result<PlanResult>
    where
        V: FnMut(&[f64]) -> bool,
        C: Clearance + 'o,
    {
        self.check(problem, opts)?;
        let mut ctx = Ctx::resume(problem, is_valid, opts, self.solves, self.drawn)?;
        if opts.validation == Validation::Certified {
            ctx.cert = Some((CertifiedValidator::new(problem.space.clone()), Box::new(clearance)));
        } else if opts.objective.needs_clearance() {
            ctx.objective_clearance = Some(Box::new(clearance));
        }
        self.run(ctx, problem)
    }

    fn check(&self, problem: &Problem<S>, opts: &PlanOptions) -> Result<()> {
        let Some(held) = self.planner else { return Ok(()) };
        let asked = opts.planner;
        if asked != held {
            return Err(Error::invalid(
                "planner",
                asked.name(),
                format!("the search held was built by {}: clear() it first", held.name()),
            ));
        }
        if !asked.resumes() {
            return Err(Error::invalid(
                "planner",
                asked.name(),
                format!(
                    "cannot continue a search: clear() it first (the planners that continue: {RESUMING})"
                ),
            ));
        }
        if let (Some((start, goal)), Some(Warm::Trees(_))) = (&self.query, &self.warm) {
            if *start != problem.start {
                return Err(Error::invalid(
                    "start",
                    format!("{:?}", problem.start),
                    format!("{}'s tree is rooted at {start:?}: clear_query() or clear() first", asked.name()),
                ));
            }
            if *goal != problem.goal {
                return Err(Error::invalid(
                    "goal",
                    format!("{:?}", problem.goal),
                    format!(
                        "{}'s search was for the goal {goal:?}: clear_query() or clear() first",
                        asked.name()
                    ),
                ));
            }
        }
        Ok(())
    }

    fn run<V: FnMut(&[f64]) -> bool>(
        &mut self,
        mut ctx: Ctx<'_, S, V>,
        problem: &Problem<S>,
    ) -> Result<PlanResult> {
        let planner = ctx.opts.planner;
        ctx.warm = self.warm.take();
        ctx.retain = true;
        let (result, kept) = super::run_keep(ctx, problem);
        self.warm = kept.search;
        self.drawn += kept.drawn;
        let r = result?;
        self.solves += 1;
        self.planner = Some(planner);
        self.query = Some((problem.start.clone(), problem.goal.clone()));
        let (t0, i0) = (self.time, self.iterations);
        self.best_costs.extend(r.best_costs.iter().map(|&(t, i, c)| (t0 + t, i0 + i, c)));
        self.time += r.time;
        self.iterations += r.iterations;
        self.data = r.data.clone();
        self.dim = r.dim;
        Ok(r)
    }

    /// Drops the search and every count: the next solve is a fresh search's first.
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    /// Ends the query: a roadmap is kept (the next solve may ask another start and goal on
    /// it, OMPL's `clearQuery`), a tree search (rooted at its start) is dropped; the counts
    /// go on, the best costs (a query's progress) start again.
    pub fn clear_query(&mut self) {
        if !matches!(self.warm, Some(Warm::Roadmap(_))) {
            self.warm = None;
            self.planner = None;
            self.data = PlannerData::default();
        }
        self.query = None;
        self.best_costs.clear();
    }

    /// Whether a search is held (a next solve continues it).
    pub fn holds_search(&self) -> bool {
        self.planner.is_some()
    }

    /// The planner whose search is held.
    pub fn planner(&self) -> Option<PlannerKind> {
        self.planner
    }

    /// The tree(s) or roadmap as the last solve left them.
    pub fn planner_data(&self) -> &PlannerData {
        &self.data
    }

    /// Vertices held (the last solve's tree(s) or roadmap).
    pub fn vertices(&self) -> usize {
        self.data.vertices.len() / self.dim.max(1)
    }

    /// Solves since the last [`Search::clear`].
    pub fn solves(&self) -> u64 {
        self.solves
    }

    /// Iterations over every solve since the last [`Search::clear`].
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Seconds over every solve since the last [`Search::clear`].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Samples drawn over every solve since the last [`Search::clear`].
    pub fn drawn(&self) -> u64 {
        self.drawn
    }

    /// The best cost over time of this query: `(seconds, iterations, cost)`, the seconds
    /// and iterations counted over the solves since the query began.
    pub fn best_costs(&self) -> &[(f64, usize, f64)] {
        &self.best_costs
    }
}

/// A problem, options and a retained [`Search`]: OMPL's `SimpleSetup` with its planner.
pub struct Session<S: Space + Clone> {
    problem: Problem<S>,
    opts: PlanOptions,
    search: Search<S>,
}

impl<S: Space + Clone> Session<S> {
    /// A session for `problem` planned with `opts` (nothing runs yet).
    pub fn new(problem: Problem<S>, opts: PlanOptions) -> Self {
        Session { problem, opts, search: Search::new() }
    }

    /// Runs the planner for at most `time_limit` seconds (this solve's; `f64::INFINITY`
    /// for the options' own), continuing the search held. Errors: [`Search::plan`]'s.
    pub fn solve<V: FnMut(&[f64]) -> bool>(&mut self, is_valid: V, time_limit: f64) -> Result<PlanResult> {
        let opts = self.opts_for(time_limit);
        self.search.plan(&self.problem, is_valid, &opts)
    }

    /// [`Session::solve`] with a clearance query ([`super::plan_with_clearance`]).
    pub fn solve_with_clearance<V, C>(
        &mut self,
        is_valid: V,
        clearance: C,
        time_limit: f64,
    ) -> Result<PlanResult>
    where
        V: FnMut(&[f64]) -> bool,
        C: Clearance,
    {
        let opts = self.opts_for(time_limit);
        self.search.plan_with_clearance(&self.problem, is_valid, clearance, &opts)
    }

    fn opts_for(&self, time_limit: f64) -> PlanOptions {
        let mut o = self.opts.clone();
        if !time_limit.is_infinite() || time_limit.is_sign_negative() {
            o.time_limit = time_limit;
        }
        o
    }

    /// Drops the search ([`Search::clear`]).
    pub fn clear(&mut self) {
        self.search.clear();
    }

    /// Ends the query, keeping a roadmap ([`Search::clear_query`]).
    pub fn clear_query(&mut self) {
        self.search.clear_query();
    }

    /// A new start and goal (the goal state, tolerance kept; several goal states or a
    /// region are set through [`Session::set_problem`]): a new query, as
    /// [`Session::clear_query`] begins one.
    pub fn set_start_goal(&mut self, start: &[f64], goal: &[f64]) {
        self.problem.start = start.to_vec();
        self.problem.goal = goal.to_vec();
        self.problem.goal_region = super::GoalRegion::Ball;
        self.search.clear_query();
    }

    /// A new problem on the same space and world: a new query ([`Session::clear_query`]).
    pub fn set_problem(&mut self, problem: Problem<S>) {
        self.problem = problem;
        self.search.clear_query();
    }

    /// The problem.
    pub fn problem(&self) -> &Problem<S> {
        &self.problem
    }

    /// The options.
    pub fn options(&self) -> &PlanOptions {
        &self.opts
    }

    /// The options, to change between solves (another planner needs a [`Session::clear`]).
    pub fn options_mut(&mut self) -> &mut PlanOptions {
        &mut self.opts
    }

    /// The retained search: planner data, counts, best costs.
    pub fn search(&self) -> &Search<S> {
        &self.search
    }
}

#[cfg(test)]
#[path = "session_tests.rs"]
mod tests;
