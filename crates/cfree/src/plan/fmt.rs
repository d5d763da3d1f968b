//! FMT* (Janson, Schmerling, Clark & Pavone 2015), as OMPL's `geometric::FMT`: draw a batch
//! of n valid samples ([`super::PlanOptions::samples`]; 0 = OMPL's `num_samples`, 1000;
//! never more than the iteration limit allows), then grow one tree from the start by a
//! "lazy dynamic programming" over them: pop the cheapest open node z (a min-heap on cost
//! under [`super::PlanOptions::objective`]); for every unvisited neighbour x of z, pick among
//! x's *open* neighbours the one y giving x the least cost, and check only that one motion
//! y → x (the lazy step: when it collides, x stays unvisited for now); nodes connected in
//! this round open after it, z closes. The search ends when a node in the goal region is
//! popped (the cheapest goal node of the tree: the path's cost is optimal over the samples'
//! graph up to the lazy step), or fails when no node is open.
//!
//! Neighbours are OMPL's default k-nearest, k = ⌈(2 · 1.1)^d · (e / d) · ln n⌉ (1.1 is
//! OMPL's radius multiplier, d the sampling dimension); [`super::PlanOptions::k`] > 0 fixes
//! k, [`super::PlanOptions::radius`] > 0 takes the r-disc of that radius instead. Each
//! node's neighbourhood is computed once, when first needed (OMPL's cache).
//!
//! When the search fails (OMPL's `extendedFMT`, on by default): one more valid sample is
//! drawn, its closed neighbours reopen, and the search goes on, until it reaches the goal
//! or a limit stops it. With a [`super::PlanOptions::cost_threshold`] the first path's cost
//! is recorded and, while the threshold is not met, the sample set grows by another batch
//! and the search is run again over all the samples (an improvement is recorded only when
//! the cost drops); without one, FMT* stops at its first path (OMPL's FMT* does).
//!
//! Goals: every known goal state is a sample (a region's sampler gives one first); any
//! node inside the goal region ends the search. The range option is not used (FMT* does
//! not steer); samples come from the valid-state sampler when the options name one.
//! Cost: n samples (one validity check each), one k-nearest query per expanded or examined
//! node, ≤ k motion costs per examined node, and about one motion check per node connected.

use super::ctx::Ctx;
use super::goal::{GoalRegion, FIRST_GOAL_TRIES};
use super::graph::Entry;
use super::{Outcome, Planner, PlannerData, Problem};
use crate::local::Known;
use crate::nn::{AnyNearestNeighbors, NearestNeighbors};
use crate::space::Space;
use crate::Result;
use std::collections::BinaryHeap;

/// OMPL's default batch (`num_samples`).
pub(crate) const DEFAULT_SAMPLES: usize = 1000;

/// OMPL's `radius_multiplier`.
const RADIUS_MULTIPLIER: f64 = 1.1;

/// FMT*: the [`Planner`] registered as `fmt`.
pub(crate) struct Fmt;

impl Planner for Fmt {
    const GOAL_REGIONS: bool = true;
    const VALID_SAMPLER: bool = true;
    const OPTIMIZES: bool = true;
    const BATCH: bool = true;

    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let batch = if ctx.opts.samples > 0 { ctx.opts.samples } else { DEFAULT_SAMPLES };
        let mut g = Samples::new(ctx, problem)?;
        let mut best: Option<(f64, Vec<Vec<f64>>)> = None;
        let mut target = batch;
        let mut search = Search::default();
        if problem.in_goal(&problem.start) {
            ctx.improved(ctx.opts.objective.identity());
            return Ok(g.outcome(&search, Some(vec![problem.start.clone()])));
        }
        loop {
            let limited = !g.draw_until(ctx, problem, target)?;
            let found = search.run(ctx, problem, &mut g)?;
            if let Some(goal) = found {
                let c = search.cost[goal];
                if best.as_ref().is_none_or(|b| c < b.0) {
                    best = Some((c, search.path(&g, goal)));
                    if ctx.improved(c) {
                        break;
                    }
                }
            }
            // Without a threshold FMT* stops at its path (or at a limit).
            if ctx.opts.cost_threshold.is_none() || limited || best.is_none() || ctx.out_of_time() {
                break;
            }
            target = g.len() + batch;
            // The new batch joins the old samples' neighbourhoods (and k grows with n).
            g.forget_neighbourhoods();
        }
        Ok(g.outcome(&search, best.map(|b| b.1)))
    }
}

/// The sample set: the start (id 0), the goal states and the valid samples, in one
/// nearest-neighbour structure, with their neighbourhoods once computed.
struct Samples<S: Space + Clone> {
    nn: AnyNearestNeighbors<S>,
    in_goal: Vec<bool>,
    nbrs: Vec<Option<Vec<usize>>>,
    /// The sampling dimension d of OMPL's k.
    d: f64,
}

impl<S: Space + Clone> Samples<S> {
    fn new<V: FnMut(&[f64]) -> bool>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Self> {
        let mut s =
            Samples { nn: ctx.new_nn(), in_goal: vec![], nbrs: vec![], d: ctx.space.unit_dim() as f64 };
        s.push(problem, &problem.start)?;
        if let GoalRegion::Predicate(p) = &problem.goal_region {
            if p.sampler.is_some() {
                let mut q = vec![0.0; ctx.space.dim()];
                // A first goal sample (kept in ctx.goal_states below).
                let _ = (0..FIRST_GOAL_TRIES).any(|_| ctx.new_goal_sample(problem, &mut q));
            }
        }
        for goal in ctx.goal_states.clone() {
            // Exact goal states were checked by Ctx; with a tolerance each is checked here.
            if problem.goal_tolerance == 0.0 || ctx.valid(&goal) {
                s.push(problem, &goal)?;
            }
        }
        Ok(s)
    }

    fn len(&self) -> usize {
        self.in_goal.len()
    }

    fn point(&self, id: usize) -> &[f64] {
        self.nn.point(id).expect("samples are never removed")
    }

    fn push(&mut self, problem: &Problem<S>, q: &[f64]) -> Result<usize> {
        let id = self.nn.add(q)?;
        debug_assert_eq!(id, self.in_goal.len());
        self.in_goal.push(problem.in_goal(q));
        self.nbrs.push(None);
        Ok(id)
    }

    /// Draws valid samples until the set holds `target`; false when a limit stopped it.
    fn draw_until<V: FnMut(&[f64]) -> bool>(
        &mut self,
        ctx: &mut Ctx<'_, S, V>,
        problem: &Problem<S>,
        target: usize,
    ) -> Result<bool> {
        let mut q = vec![0.0; ctx.space.dim()];
        while self.len() < target {
            if !ctx.room_for(self.len()) || !ctx.next_iteration() {
                return Ok(false);
            }
            if ctx.sample_valid(0, &mut q) {
                self.push(problem, &q)?;
            }
        }
        Ok(true)
    }

    /// Drops every cached neighbourhood: after a new batch they are computed again.
    fn forget_neighbourhoods(&mut self) {
        self.nbrs.iter_mut().for_each(|n| *n = None);
    }

    /// The neighbours of `id` (computed once, OMPL's k or the options' k or radius).
    fn neighbours<V: FnMut(&[f64]) -> bool>(
        &mut self,
        ctx: &mut Ctx<'_, S, V>,
        id: usize,
    ) -> Result<&[usize]> {
        if self.nbrs[id].is_none() {
            ctx.nn_queries += 1;
            let q = self.point(id).to_vec();
            let found = if ctx.opts.radius > 0.0 {
                self.nn.within_radius(&q, ctx.opts.radius)?
            } else {
                let k = if ctx.opts.k > 0 {
                    ctx.opts.k
                } else {
                    let n = self.len().max(2) as f64;
                    ((2.0 * RADIUS_MULTIPLIER).powf(self.d) * (std::f64::consts::E / self.d) * n.ln()).ceil()
                        as usize
                };
                self.nn.k_nearest(&q, k.max(1) + 1)?
            };
            self.nbrs[id] = Some(found.into_iter().map(|n| n.id).filter(|&n| n != id).collect());
        }
        Ok(self.nbrs[id].as_deref().unwrap_or(&[]))
    }

    /// The samples and the tree's edges, and the path.
    fn outcome(&self, search: &Search, path: Option<Vec<Vec<f64>>>) -> Outcome {
        let mut data = PlannerData::default();
        for id in 0..self.len() {
            data.vertices.extend_from_slice(self.point(id));
        }
        for (id, &p) in search.parent.iter().enumerate() {
            if p != usize::MAX && p != id {
                data.edges.push([p, id]);
            }
        }
        Outcome { path, data, nn: self.nn.name() }
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Mark {
    Unvisited,
    Open,
    Closed,
}

/// One FMT* search over the samples.
#[derive(Default)]
struct Search {
    cost: Vec<f64>,
    parent: Vec<usize>,
    mark: Vec<Mark>,
    open: BinaryHeap<Entry>,
}

impl Search {
    fn grow(&mut self, n: usize, inf: f64) {
        self.cost.resize(n, inf);
        self.parent.resize(n, usize::MAX);
        self.mark.resize(n, Mark::Unvisited);
    }

    /// Runs the search from the start; the goal node reached, or `None`.
    fn run<S, V>(
        &mut self,
        ctx: &mut Ctx<'_, S, V>,
        problem: &Problem<S>,
        g: &mut Samples<S>,
    ) -> Result<Option<usize>>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let obj = ctx.opts.objective.clone();
        *self = Search::default();
        self.grow(g.len(), obj.infinite());
        self.cost[0] = obj.identity();
        self.parent[0] = 0;
        self.mark[0] = Mark::Open;
        self.open.push(Entry(self.cost[0], 0));
        let mut fresh: Vec<usize> = vec![];
        loop {
            if ctx.out_of_time() {
                return Ok(None);
            }
            let Some(Entry(_, z)) = self.open.pop() else {
                // Extended FMT*: one more sample, its closed neighbours reopened.
                if !self.extend(ctx, problem, g)? {
                    return Ok(None);
                }
                continue;
            };
            if self.mark[z] != Mark::Open {
                continue;
            }
            if g.in_goal[z] {
                return Ok(Some(z));
            }
            let nz = g.neighbours(ctx, z)?.to_vec();
            fresh.clear();
            for x in nz {
                if self.mark[x] != Mark::Unvisited {
                    continue;
                }
                // One node can have hundreds of neighbours in high dimension (k grows as
                // 2.2^d), each a k-nearest query and a motion check: the clock is read per
                // neighbour, so the time limit holds (a few ns against µs of work).
                if ctx.out_of_time() {
                    return Ok(None);
                }
                // The open neighbour giving x the least cost; only its motion is checked.
                let nx = g.neighbours(ctx, x)?.to_vec();
                let mut best: Option<(f64, usize)> = None;
                for y in nx {
                    if self.mark[y] != Mark::Open {
                        continue;
                    }
                    let c = obj.combine(self.cost[y], ctx.motion_cost(g.point(y), g.point(x)));
                    if best.is_none_or(|b| c < b.0 || (c == b.0 && y < b.1)) {
                        best = Some((c, y));
                    }
                }
                let Some((c, y)) = best else { continue };
                if ctx.motion_known(g.point(y), g.point(x), Known::Both) {
                    self.cost[x] = c;
                    self.parent[x] = y;
                    fresh.push(x);
                }
            }
            for &x in &fresh {
                self.mark[x] = Mark::Open;
                self.open.push(Entry(self.cost[x], x));
            }
            self.mark[z] = Mark::Closed;
        }
    }

    /// Draws samples until one has a closed neighbour to reopen (false at a limit); the new
    /// sample joins the neighbourhoods of its neighbours.
    fn extend<S, V>(
        &mut self,
        ctx: &mut Ctx<'_, S, V>,
        problem: &Problem<S>,
        g: &mut Samples<S>,
    ) -> Result<bool>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let mut q = vec![0.0; ctx.space.dim()];
        loop {
            if !ctx.room_for(g.len()) || !ctx.next_iteration() || ctx.out_of_time() {
                return Ok(false);
            }
            if !ctx.sample_valid(0, &mut q) {
                continue;
            }
            let x = g.push(problem, &q)?;
            self.grow(g.len(), ctx.opts.objective.infinite());
            let nx = g.neighbours(ctx, x)?.to_vec();
            let mut reopened = false;
            for y in nx {
                if let Some(list) = g.nbrs[y].as_mut() {
                    list.push(x);
                }
                if self.mark[y] == Mark::Closed {
                    self.mark[y] = Mark::Open;
                    self.open.push(Entry(self.cost[y], y));
                    reopened = true;
                }
            }
            if reopened {
                return Ok(true);
            }
        }
    }

    /// The states from the start to `id`.
    fn path<S: Space + Clone>(&self, g: &Samples<S>, mut id: usize) -> Vec<Vec<f64>> {
        let mut out = vec![g.point(id).to_vec()];
        while self.parent[id] != id {
            id = self.parent[id];
            out.push(g.point(id).to_vec());
        }
        out.reverse();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::optimal_tests::*;

    #[test]
    fn fmt_meets_the_common_contract() {
        common_contract("fmt");
    }

    /// With a threshold the later batches improve the path (they once never joined the
    /// first batch's cached neighbourhoods, so the cost stayed at the first path's).
    #[test]
    fn later_batches_improve_the_path_to_the_threshold() {
        use super::super::{plan, PlanOptions, PlannerKind, Problem};
        use crate::space::RealVector;
        let problem = Problem::new(RealVector::unit_cube(2).unwrap(), &[0.1, 0.5], &[0.9, 0.5]);
        let threshold = 1.03 * box_optimum();
        let o = PlanOptions {
            planner: PlannerKind::Fmt,
            samples: 100,
            seed: 3,
            cost_threshold: Some(threshold),
            max_iterations: 50_000,
            time_limit: 30.0,
            ..Default::default()
        };
        let r = plan(&problem, square_obstacle, &o).unwrap();
        assert!(
            r.threshold_met && r.raw_cost <= threshold,
            "{} > {threshold}: {:?}",
            r.raw_cost,
            r.best_costs
        );
        assert!(r.best_costs.len() >= 2, "{:?}", r.best_costs);
        assert!(r.best_costs.windows(2).all(|w| w[1].2 < w[0].2), "{:?}", r.best_costs);
    }

    /// In 7 dimensions a node has ~670 neighbours (k grows as 2.2^d), each a k-nearest
    /// query and a motion check: the search reads the clock per neighbour, so the time
    /// limit holds. Without that read this run took 0.54–0.95 s against its 0.1 s limit (the
    /// rest of a node's neighbourhood: its k-nearest queries; the Panda ran 0.5 s against a
    /// 0.2 s limit); with it, 0.10 s. The margin, 0.3 s, is one k-nearest query and one
    /// motion many times over, so a loaded machine cannot break it.
    #[test]
    fn the_time_limit_holds_inside_a_large_neighbourhood() {
        use super::super::{plan, PlanOptions, PlannerKind, Problem};
        use crate::space::RealVector;
        use std::time::Instant;
        let dim = 7;
        let (start, mut goal) = (vec![0.1; dim], vec![0.1; dim]);
        goal[0] = 0.9;
        let problem = Problem::new(RealVector::unit_cube(dim).unwrap(), &start, &goal);
        let limit = 0.1;
        let o = PlanOptions {
            planner: PlannerKind::Fmt,
            seed: 1,
            max_iterations: usize::MAX,
            time_limit: limit,
            ..Default::default()
        };
        // A wall x0 ∈ [0.5, 0.6] nobody passes: the search runs to the limit.
        let t0 = Instant::now();
        let r = plan(&problem, |q: &[f64]| !(0.5..=0.6).contains(&q[0]), &o).unwrap();
        let took = t0.elapsed().as_secs_f64();
        assert!(!r.solved);
        assert!(took <= limit + 0.3, "{took} s against a {limit} s limit");
    }
}
