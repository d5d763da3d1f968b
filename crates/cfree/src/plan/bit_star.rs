//! BIT* (Gammell, Srinivasa & Barfoot 2015, "Batch Informed Trees"; OMPL's
//! `geometric::BITstar`): an anytime search over an implicit random geometric graph that
//! grows in batches. Each batch adds m valid samples ([`super::PlanOptions::samples`]; 0 =
//! OMPL's `samples_per_batch`, 100) from the informed set of the best cost c_best (the
//! prolate hyperspheroid for path length in R^n with one goal state, as Informed RRT*;
//! otherwise the configured source with rejection against ĝ(x) + ĥ(x) < c_best, 100 tries a
//! sample), prunes (samples and tree vertices whose ĝ + ĥ cannot beat c_best are dropped —
//! a pruned vertex's subtree returns to the samples), and restarts the queues:
//!
//! - the vertex queue holds tree vertices to expand, ordered by g(v) + ĥ(v);
//! - the edge queue holds candidate edges (v, x) to the k nearest of v (OMPL's default
//!   k-nearest, k = ⌈e (1 + 1/d) ln n⌉ over the samples and vertices), ordered by
//!   g(v) + ĉ(v, x) + ĥ(x), ties by g(v) + ĉ(v, x).
//!
//! The search expands vertices while the best vertex value ≤ the best edge value, then
//! pops the best edge: when it could still improve the solution and the target's cost, its
//! true cost (the objective's motion cost) and its motion (the one collision check of the
//! edge) are evaluated, and the target joins the tree or is rewired (its subtree's costs
//! follow). When the best edge cannot beat c_best the batch is done. A goal vertex that
//! enters the tree, or gets cheaper, improves c_best (recorded in
//! [`super::PlanResult::best_costs`]); [`super::PlanOptions::cost_threshold`] stops the run.
//! ĝ, ĥ and ĉ are [`super::Objective::heuristic`] (path length: distances), so the search is
//! exact for any additive objective; `maxminclearance` is refused by name.
//!
//! Compared with OMPL's BITstar this version lacks: delayed rewiring and the "just in time"
//! sampling options, graph-pruning thresholds (it prunes every batch when c_best fell),
//! failure tracking of edges across batches (a rejected edge may be checked again in a later
//! batch), and the r-disc form. Goal regions given by a predicate are refused (BIT*'s
//! heuristic needs goal states). Cost per batch: m samples and validity checks, one
//! k-nearest query per expanded vertex, k heap operations each, one motion check per edge
//! popped that can still improve the tree.

use super::ctx::Ctx;
use super::informed_rrt_star::Spheroid;
use super::{Objective, Outcome, Planner, PlannerData, Problem};
use crate::local::Known;
use crate::nn::{AnyNearestNeighbors, NearestNeighbors};
use crate::space::{Norm, Space, Topology};
use crate::Result;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// OMPL's `samples_per_batch`.
pub(crate) const DEFAULT_BATCH: usize = 100;

/// Informed samples tried before the source's sample is taken as it is.
const ATTEMPTS: usize = 100;

/// BIT*: the [`Planner`] registered as `bitstar`.
pub(crate) struct BitStar;

impl Planner for BitStar {
    const OPTIMIZES: bool = true;
    const BATCH: bool = true;

    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        ctx.opts.objective.require_additive("bitstar", "rrtstar")?;
        let mut goals = vec![];
        for g in ctx.goal_states.clone() {
            if problem.goal_tolerance == 0.0 || ctx.valid(&g) {
                goals.push(g);
            }
        }
        let mut b = Bit::new(ctx, problem, goals)?;
        b.run(ctx, problem)?;
        Ok(b.outcome())
    }
}

/// A queue entry: min on (key, tie), then on ids (deterministic).
#[derive(PartialEq)]
struct Entry(f64, f64, usize, usize);

impl Eq for Entry {}

impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0)
            .then_with(|| o.1.total_cmp(&self.1))
            .then_with(|| o.2.cmp(&self.2))
            .then_with(|| o.3.cmp(&self.3))
    }
}

/// The states (tree vertices and free samples share ids), the tree and the queues.
struct Bit<S: Space + Clone> {
    obj: Objective,
    start: Vec<f64>,
    goals: Vec<Vec<f64>>,
    tol: f64,
    states: Vec<Vec<f64>>,
    /// The nearest-neighbour structure over the live states (tree vertices and samples).
    nn: AnyNearestNeighbors<S>,
    /// nn id → state id.
    nn_state: Vec<usize>,
    /// state id → nn id, `None` once pruned.
    state_nn: Vec<Option<usize>>,
    in_tree: Vec<bool>,
    in_goal: Vec<bool>,
    g: Vec<f64>,
    parent: Vec<usize>,
    children: Vec<Vec<usize>>,
    /// Whether a vertex was expanded in this batch.
    expanded: Vec<bool>,
    /// Whether a vertex was in the tree when this batch began (BIT*'s V_old: it queues
    /// edges to samples only).
    old: Vec<bool>,
    /// Live states (tree vertices and samples).
    alive: usize,
    vq: BinaryHeap<Entry>,
    eq: BinaryHeap<Entry>,
    best: f64,
    best_goal: Option<usize>,
    /// The goal vertices that joined the tree (some may have left it since).
    goal_vertices: Vec<usize>,
    spheroid: Option<Spheroid>,
    /// c_best at the last prune.
    pruned_at: f64,
    d: f64,
}

impl<S: Space + Clone> Bit<S> {
    fn new<V: FnMut(&[f64]) -> bool>(
        ctx: &mut Ctx<'_, S, V>,
        problem: &Problem<S>,
        goals: Vec<Vec<f64>>,
    ) -> Result<Self> {
        let d = ctx.space.dim();
        let euclidean = matches!(ctx.space.topology(), Topology::Real { norm: Norm::L2, .. })
            && ctx.space.unit_dim() == d;
        let spheroid = (ctx.opts.objective.is_length() && euclidean && goals.len() == 1)
            .then(|| Spheroid::new(&ctx.space, &problem.start, &goals[0]));
        let mut b = Bit {
            obj: ctx.opts.objective.clone(),
            start: problem.start.clone(),
            goals: goals.clone(),
            tol: problem.goal_tolerance,
            states: vec![],
            nn: ctx.new_nn(),
            nn_state: vec![],
            state_nn: vec![],
            in_tree: vec![],
            in_goal: vec![],
            g: vec![],
            parent: vec![],
            children: vec![],
            expanded: vec![],
            old: vec![],
            alive: 0,
            vq: BinaryHeap::new(),
            eq: BinaryHeap::new(),
            best: f64::INFINITY,
            best_goal: None,
            goal_vertices: vec![],
            spheroid,
            pruned_at: f64::INFINITY,
            d: ctx.space.unit_dim() as f64,
        };
        let s = b.add_state(problem, &problem.start)?;
        b.in_tree[s] = true;
        b.g[s] = b.obj.identity();
        b.parent[s] = s;
        for g in &goals {
            b.add_state(problem, g)?;
        }
        Ok(b)
    }

    fn add_state(&mut self, problem: &Problem<S>, q: &[f64]) -> Result<usize> {
        let id = self.states.len();
        let nid = self.nn.add(q)?;
        if nid >= self.nn_state.len() {
            self.nn_state.resize(nid + 1, usize::MAX);
        }
        self.nn_state[nid] = id;
        self.states.push(q.to_vec());
        self.state_nn.push(Some(nid));
        self.in_tree.push(false);
        self.in_goal.push(problem.in_goal(q));
        self.g.push(f64::INFINITY);
        self.parent.push(usize::MAX);
        self.children.push(vec![]);
        self.expanded.push(false);
        self.old.push(false);
        self.alive += 1;
        Ok(id)
    }

    fn live(&self) -> usize {
        self.alive
    }

    /// ĝ(x): the heuristic cost from the start.
    fn g_hat(&self, space: &S, x: &[f64]) -> f64 {
        self.obj.heuristic(space, &self.start, x)
    }

    /// ĥ(x): the least heuristic cost to a goal state (less the tolerance for length).
    fn h_hat(&self, space: &S, x: &[f64]) -> f64 {
        let mut best = f64::INFINITY;
        for g in &self.goals {
            let h = if self.obj.is_length() {
                (space.distance(x, g) - self.tol).max(0.0)
            } else if self.tol == 0.0 {
                self.obj.heuristic(space, x, g)
            } else {
                self.obj.identity()
            };
            best = best.min(h);
        }
        best
    }

    fn run<V: FnMut(&[f64]) -> bool>(&mut self, ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<()> {
        if problem.in_goal(&problem.start) {
            self.best = self.obj.identity();
            self.best_goal = Some(0);
            ctx.improved(self.best);
            return Ok(());
        }
        let m = if ctx.opts.samples > 0 { ctx.opts.samples } else { DEFAULT_BATCH };
        let mut q = vec![0.0; ctx.space.dim()];
        let mut tmp = vec![0.0; ctx.space.dim()];
        loop {
            // A new batch: prune, sample, restart the queues.
            if self.best < self.pruned_at {
                self.prune(ctx);
                self.pruned_at = self.best;
            }
            let mut added = 0;
            while added < m {
                if !ctx.room_for(self.live()) || !ctx.next_iteration() {
                    return Ok(());
                }
                if self.sample(ctx, &mut q, &mut tmp) && ctx.valid(&q) {
                    self.add_state(problem, &q)?;
                    added += 1;
                }
            }
            self.vq.clear();
            self.eq.clear();
            for v in 0..self.states.len() {
                self.expanded[v] = false;
                self.old[v] = self.in_tree[v];
                if self.in_tree[v] && self.state_nn[v].is_some() {
                    self.push_vertex(ctx, v);
                }
            }
            if self.search(ctx)? {
                return Ok(());
            }
            if ctx.out_of_time() {
                return Ok(());
            }
        }
    }

    fn push_vertex<V: FnMut(&[f64]) -> bool>(&mut self, ctx: &Ctx<'_, S, V>, v: usize) {
        let key = self.obj.combine(self.g[v], self.h_hat(&ctx.space, &self.states[v]));
        self.vq.push(Entry(key, self.g[v], v, v));
    }

    /// A sample of the informed set (the source's own sample when informed sampling fails).
    fn sample<V: FnMut(&[f64]) -> bool>(
        &self,
        ctx: &mut Ctx<'_, S, V>,
        q: &mut [f64],
        tmp: &mut [f64],
    ) -> bool {
        if !self.best.is_finite() {
            ctx.sample(q);
            return true;
        }
        if let Some(phs) = &self.spheroid {
            if !phs.sample(ctx, self.best + self.tol, q, tmp) {
                ctx.sample(q);
            }
            return true;
        }
        for _ in 0..ATTEMPTS {
            ctx.sample(q);
            if self.obj.combine(self.g_hat(&ctx.space, q), self.h_hat(&ctx.space, q)) < self.best {
                return true;
            }
        }
        false
    }

    /// Drops the samples and vertices that cannot beat c_best: a vertex's subtree returns
    /// to the samples (kept when it can still help).
    fn prune<V: FnMut(&[f64]) -> bool>(&mut self, ctx: &mut Ctx<'_, S, V>) {
        let n = self.states.len();
        // The best path is never pruned (rounding could put its states on the bound).
        let mut keep = vec![false; n];
        if let Some(mut id) = self.best_goal {
            keep[id] = true;
            while self.parent[id] != id {
                id = self.parent[id];
                keep[id] = true;
            }
        }
        for x in 0..n {
            if self.state_nn[x].is_none() || keep[x] || self.goals.iter().any(|g| *g == self.states[x]) {
                continue;
            }
            let f = self
                .obj
                .combine(self.g_hat(&ctx.space, &self.states[x]), self.h_hat(&ctx.space, &self.states[x]));
            if f >= self.best {
                self.kill(x);
            }
        }
        // Vertices whose own cost cannot beat c_best leave the tree (their subtrees with them).
        for x in 0..n {
            if self.in_tree[x] && !keep[x] {
                let f = self.obj.combine(self.g[x], self.h_hat(&ctx.space, &self.states[x]));
                if f > self.best {
                    self.detach(x);
                }
            }
        }
    }

    fn kill(&mut self, x: usize) {
        if self.in_tree[x] {
            self.detach(x);
        }
        if let Some(nid) = self.state_nn[x].take() {
            let _ = self.nn.remove(nid);
            self.alive -= 1;
        }
    }

    /// Removes x and its subtree from the tree (they become samples again).
    fn detach(&mut self, x: usize) {
        let p = self.parent[x];
        if p != usize::MAX && p != x {
            self.children[p].retain(|&c| c != x);
        }
        let mut stack = vec![x];
        while let Some(v) = stack.pop() {
            stack.extend(std::mem::take(&mut self.children[v]));
            self.in_tree[v] = false;
            self.g[v] = f64::INFINITY;
            self.parent[v] = usize::MAX;
            if self.best_goal == Some(v) {
                self.best_goal = None;
            }
        }
    }

    /// Processes the queues of one batch; true when the threshold was met.
    fn search<V: FnMut(&[f64]) -> bool>(&mut self, ctx: &mut Ctx<'_, S, V>) -> Result<bool> {
        let mut polls = 0u32;
        loop {
            polls = polls.wrapping_add(1);
            if polls.is_multiple_of(16) && ctx.out_of_time() {
                return Ok(false);
            }
            // Expand while the best vertex is no worse than the best edge.
            while let (Some(v), e) = (self.vq.peek(), self.eq.peek()) {
                if e.is_some_and(|e| e.0 < v.0) {
                    break;
                }
                if v.0 >= self.best && e.is_none() {
                    // No vertex left can lead to a better path in this batch.
                    return Ok(false);
                }
                let Some(Entry(_, _, v, _)) = self.vq.pop() else { break };
                if !self.in_tree[v] || self.expanded[v] {
                    continue;
                }
                self.expand(ctx, v)?;
            }
            let Some(Entry(key, _, v, x)) = self.eq.pop() else { return Ok(false) };
            if key >= self.best {
                // Nothing left in this batch can improve the solution.
                return Ok(false);
            }
            if !self.in_tree[v] || self.state_nn[x].is_none() || self.state_nn[v].is_none() {
                continue;
            }
            let (sv, sx) = (self.states[v].clone(), self.states[x].clone());
            let c_hat = self.obj.heuristic(&ctx.space, &sv, &sx);
            if self.obj.combine(self.g[v], c_hat) >= self.g[x] {
                continue;
            }
            let c = ctx.motion_cost(&sv, &sx);
            let through = self.obj.combine(self.g[v], c);
            if self.obj.combine(through, self.h_hat(&ctx.space, &sx)) >= self.best || through >= self.g[x] {
                continue;
            }
            if !ctx.motion_known(&sv, &sx, Known::Both) {
                continue;
            }
            self.connect(ctx, v, x, through);
            // A goal vertex joined, or a rewiring made one cheaper.
            {
                let now = self.goal_cost();
                if now.0 < self.best {
                    self.best = now.0;
                    self.best_goal = now.1;
                    if ctx.improved(self.best) {
                        return Ok(true);
                    }
                }
            }
        }
    }

    /// The cheapest goal vertex in the tree.
    fn goal_cost(&self) -> (f64, Option<usize>) {
        let mut best = (f64::INFINITY, None);
        for &x in &self.goal_vertices {
            if self.in_tree[x] && (self.g[x] < best.0 || (self.g[x] == best.0 && Some(x) < best.1)) {
                best = (self.g[x], Some(x));
            }
        }
        best
    }

    /// x joins the tree under v (or is rewired there), its subtree's costs following.
    fn connect<V: FnMut(&[f64]) -> bool>(&mut self, ctx: &mut Ctx<'_, S, V>, v: usize, x: usize, cost: f64) {
        let was = self.in_tree[x];
        if self.in_goal[x] && !self.goal_vertices.contains(&x) {
            self.goal_vertices.push(x);
        }
        if was {
            let p = self.parent[x];
            self.children[p].retain(|&c| c != x);
        }
        self.parent[x] = v;
        self.children[v].push(x);
        self.in_tree[x] = true;
        let old = self.g[x];
        self.g[x] = cost;
        if was {
            let delta = old - cost;
            let mut stack = self.children[x].clone();
            while let Some(c) = stack.pop() {
                self.g[c] -= delta;
                stack.extend_from_slice(&self.children[c]);
            }
        }
        // x is (re-)queued for expansion in this batch.
        self.expanded[x] = false;
        self.push_vertex(ctx, x);
    }

    /// Queues the edges from v to its k nearest states that could improve them.
    fn expand<V: FnMut(&[f64]) -> bool>(&mut self, ctx: &mut Ctx<'_, S, V>, v: usize) -> Result<()> {
        self.expanded[v] = true;
        let n = self.live().max(2) as f64;
        let k = ((std::f64::consts::E * (1.0 + 1.0 / self.d)) * n.ln()).ceil() as usize;
        ctx.nn_queries += 1;
        let sv = self.states[v].clone();
        let nbh = self.nn.k_nearest(&sv, k.max(1) + 1)?;
        for nb in nbh {
            let x = self.nn_state[nb.id];
            if x == v || x == 0 || (self.old[v] && self.in_tree[x]) {
                continue;
            }
            let sx = &self.states[x];
            let c_hat = self.obj.heuristic(&ctx.space, &sv, sx);
            let gv = self.obj.combine(self.g[v], c_hat);
            if gv >= self.g[x] {
                continue;
            }
            let key = self.obj.combine(gv, self.h_hat(&ctx.space, sx));
            if key < self.best {
                self.eq.push(Entry(key, gv, v, x));
            }
        }
        Ok(())
    }

    fn outcome(&self) -> Outcome {
        let path = self.best_goal.map(|mut id| {
            let mut out = vec![self.states[id].clone()];
            while self.parent[id] != id {
                id = self.parent[id];
                out.push(self.states[id].clone());
            }
            out.reverse();
            out
        });
        let mut data = PlannerData::default();
        let mut index = vec![usize::MAX; self.states.len()];
        for (x, q) in self.states.iter().enumerate() {
            if self.state_nn[x].is_some() || self.in_tree[x] {
                index[x] = data.vertices.len() / q.len().max(1);
                data.vertices.extend_from_slice(q);
            }
        }
        for x in 0..self.states.len() {
            let p = self.parent[x];
            if self.in_tree[x]
                && p != x
                && p != usize::MAX
                && index[p] != usize::MAX
                && index[x] != usize::MAX
            {
                data.edges.push([index[p], index[x]]);
            }
        }
        Outcome { path, data, nn: self.nn.name() }
    }
}

#[cfg(test)]
mod tests {
    use super::super::optimal_tests::*;

    #[test]
    fn bitstar_meets_the_common_contract() {
        common_contract("bitstar");
    }
}
