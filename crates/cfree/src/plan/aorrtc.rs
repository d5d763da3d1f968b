//! AORRTC (Wilson, Thomason, Kingston & Gammell 2025, "AORRTC: almost-surely asymptotically
//! optimal planning with RRT-Connect"; VAMP's `AORRTC`), the AO-x meta-algorithm over
//! RRT-Connect: RRT-Connect ([`super::rrt_connect`]) finds a first path, which is shortcut
//! ([`super::simplify`]); then, until a limit or [`super::PlanOptions::cost_threshold`],
//! fresh cost-bounded bidirectional searches run with the bound c_best = the best cost so
//! far, each new path shortcut and kept when cheaper (every improvement recorded in
//! [`super::PlanResult::best_costs`]).
//!
//! One search (AOX-RRTC): two trees, the start tree (cost from the start) and the goal tree
//! rooted at every goal state (cost to the goal), take turns. A sample x comes from the
//! informed set of c_best (the prolate hyperspheroid for path length in R^n with one goal
//! state, as Informed RRT*; otherwise rejection against h(start, x) + h(x, goal) < c_best,
//! 100 tries, with [`super::Objective::heuristic`]); it is given a sampled cost bound
//! c_rand = ĝ + u · max(c_best − ĝ − ĥ, 0) (ĝ, ĥ the heuristics from the tree's root and to
//! the other's). The tree extends (one `range` step) from the node nearest to (x, c_rand) in
//! the cost-augmented metric √(ρ² + Δcost²) among the nodes n with cost(n) + h(n, x) ≤ c_rand
//! (the root always qualifies); new nodes that cannot beat c_best (cost + h to the other
//! root ≥ c_best) are dropped. Then the other tree's node nearest in the same sense under
//! the bound c_best − cost(new) is connected to in `range` steps, each validated and added;
//! reaching it closes a path of cost below c_best (start-tree nodes inside a goal region
//! close one too). The cost-augmented nearest neighbour comes from k-nearest queries in the
//! space, k doubling from 16 until the k-th is farther than the best augmented distance
//! (exact), or up to 512 (then the best qualifying node among those, else the root: VAMP
//! searches the cost-augmented metric itself).
//!
//! Not in this version: VAMP's cost-bound resampling of a better parent for each new node
//! (`cost_bound_resample`) and its dynamic-domain option. Costs are those of the objective
//! (additive ones only: `maxminclearance` is refused by name). Cost per iteration: one
//! sample (≤ 100 heuristic evaluations when rejecting), two cost-augmented nearest queries,
//! a motion check per step, plus one shortcut pass per path found.

use super::ctx::Ctx;
use super::goal::GoalRegion;
use super::informed_rrt_star::Spheroid;
use super::rrt::Tree;
use super::rrt_connect::RrtConnect;
use super::{simplify, Outcome, Planner, PlannerData, Problem};
use crate::local::Known;
use crate::nn::NearestNeighbors;
use crate::space::{Norm, Space, Topology};
use crate::Result;

/// Informed samples tried per iteration before it is skipped.
const ATTEMPTS: usize = 100;

/// The first k of a cost-augmented nearest query.
const FIRST_K: usize = 16;

/// The largest k of a cost-augmented nearest query: past it the best qualifying node found
/// is taken (or the root), which bounds an iteration's cost on large trees.
const MAX_K: usize = 512;

/// AORRTC: the [`Planner`] registered as `aorrtc`.
pub(crate) struct Aorrtc;

impl Planner for Aorrtc {
    const GOAL_REGIONS: bool = true;
    const OPTIMIZES: bool = true;

    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        ctx.opts.objective.require_additive("aorrtc", "rrtstar or informedrrtstar")?;
        let first = RrtConnect::solve(ctx, problem)?;
        let Some(path) = first.path.clone() else { return Ok(first) };
        let (mut path, mut best) = shorten(ctx, path);
        let mut out = Outcome { path: None, data: first.data, nn: first.nn };
        if ctx.improved(best) || path.len() <= 2 {
            out.path = Some(path);
            return Ok(out);
        }
        let mut s = Searcher::new(ctx, problem);
        if s.goals.is_empty() {
            out.path = Some(path);
            return Ok(out);
        }
        loop {
            let (found, data, limited) = s.search(ctx, problem, best)?;
            out.data = data;
            if let Some(p) = found {
                let (p, c) = shorten(ctx, p);
                if c < best {
                    best = c;
                    path = p;
                    if ctx.improved(best) {
                        break;
                    }
                }
            }
            if limited || ctx.out_of_time() {
                break;
            }
        }
        out.path = Some(path);
        Ok(out)
    }
}

/// The path shortcut (kept when its cost does not rise) and its internal cost.
fn shorten<S, V>(ctx: &mut Ctx<'_, S, V>, path: Vec<Vec<f64>>) -> (Vec<Vec<f64>>, f64)
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let cost = ctx.path_cost(&path);
    if path.len() <= 2 {
        return (path, cost);
    }
    let short = simplify::shortcut(ctx, path.clone());
    let c = ctx.path_cost(&short);
    if c <= cost {
        (short, c)
    } else {
        (path, cost)
    }
}

/// A tree with the cost of each node from its root (start tree) or to it (goal tree).
struct CostTree<S: Space + Clone> {
    tree: Tree<S>,
    cost: Vec<f64>,
}

/// What every search shares: the roots, the informed sampler.
struct Searcher {
    goals: Vec<Vec<f64>>,
    spheroid: Option<Spheroid>,
}

impl Searcher {
    fn new<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Self
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let mut goals = vec![];
        for g in ctx.goal_states.clone() {
            if problem.goal_tolerance == 0.0 || ctx.valid(&g) {
                goals.push(g);
            }
        }
        let d = ctx.space.dim();
        let euclidean = matches!(ctx.space.topology(), Topology::Real { norm: Norm::L2, .. })
            && ctx.space.unit_dim() == d;
        let one_goal = goals.len() == 1 && !matches!(problem.goal_region, GoalRegion::Predicate(_));
        let spheroid = (ctx.opts.objective.is_length() && euclidean && one_goal)
            .then(|| Spheroid::new(&ctx.space, &problem.start, &goals[0]));
        Searcher { goals, spheroid }
    }

    /// The least heuristic cost from x to a goal root (less the tolerance for length).
    fn to_goal<S: Space>(&self, ctx_space: &S, obj: &super::Objective, tol: f64, x: &[f64]) -> (f64, usize) {
        let mut best = (f64::INFINITY, 0);
        for (i, g) in self.goals.iter().enumerate() {
            let h = if obj.is_length() {
                (ctx_space.distance(x, g) - tol).max(0.0)
            } else if tol == 0.0 {
                obj.heuristic(ctx_space, x, g)
            } else {
                obj.identity()
            };
            if h < best.0 {
                best = (h, i);
            }
        }
        best
    }

    /// An informed sample for the bound `c`; false when every try was rejected.
    fn sample<S, V>(
        &self,
        ctx: &mut Ctx<'_, S, V>,
        problem: &Problem<S>,
        c: f64,
        q: &mut [f64],
        tmp: &mut [f64],
    ) -> bool
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let tol = problem.goal_tolerance;
        if let Some(phs) = &self.spheroid {
            if !phs.sample(ctx, c + tol, q, tmp) {
                ctx.sample(q);
            }
            return true;
        }
        let obj = ctx.opts.objective.clone();
        for _ in 0..ATTEMPTS {
            ctx.sample(q);
            let f = obj.combine(
                obj.heuristic(&ctx.space, &problem.start, q),
                self.to_goal(&ctx.space, &obj, tol, q).0,
            );
            if f < c {
                return true;
            }
        }
        false
    }

    /// One cost-bounded search under `bound`: a path of cost below it (or `None`), the
    /// trees, and whether a limit ended it.
    #[allow(clippy::type_complexity)]
    fn search<S, V>(
        &mut self,
        ctx: &mut Ctx<'_, S, V>,
        problem: &Problem<S>,
        bound: f64,
    ) -> Result<(Option<Vec<Vec<f64>>>, PlannerData, bool)>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let obj = ctx.opts.objective.clone();
        let d = ctx.space.dim();
        let tol = problem.goal_tolerance;
        let region = tol > 0.0 || matches!(problem.goal_region, GoalRegion::Predicate(_));
        let mut goal_tree = Tree::new(ctx.new_nn(), &self.goals[0])?;
        for g in &self.goals[1..] {
            goal_tree.add_root(g)?;
        }
        let n_goals = self.goals.len();
        let mut trees = [
            CostTree { tree: Tree::new(ctx.new_nn(), &problem.start)?, cost: vec![obj.identity()] },
            CostTree { tree: goal_tree, cost: vec![obj.identity(); n_goals] },
        ];
        let (mut q, mut tmp, mut q_new, mut prev, mut next) =
            (vec![0.0; d], vec![0.0; d], vec![0.0; d], vec![0.0; d], vec![0.0; d]);
        let mut it = 0usize;
        let mut found = None;
        let mut limited = true;
        while ctx.room_for(trees[0].tree.len() + trees[1].tree.len()) && ctx.next_iteration() {
            let a = it % 2;
            it += 1;
            if !self.sample(ctx, problem, bound, &mut q, &mut tmp) {
                continue;
            }
            let h_start = obj.heuristic(&ctx.space, &problem.start, &q);
            let (h_goal, gi) = self.to_goal(&ctx.space, &obj, tol, &q);
            let (g_hat, h_hat, root) = if a == 0 { (h_start, h_goal, 0) } else { (h_goal, h_start, gi) };
            let c_rand = g_hat + ctx.unit() * (bound - g_hat - h_hat).max(0.0);
            let (x, y) = trees.split_at_mut(1);
            let (ta, tb) = if a == 0 { (&mut x[0], &mut y[0]) } else { (&mut y[0], &mut x[0]) };
            let near = nearest_bounded(ctx, ta, a == 1, &q, c_rand)?.unwrap_or(root);
            prev.copy_from_slice(ta.tree.point(near));
            ctx.steer(&prev, &q, &mut q_new);
            let ok =
                if a == 1 { ctx.motion_known(&q_new, &prev, Known::End) } else { ctx.motion(&prev, &q_new) };
            if !ok {
                continue;
            }
            let step = if a == 1 { ctx.motion_cost(&q_new, &prev) } else { ctx.motion_cost(&prev, &q_new) };
            let new_cost = obj.combine(ta.cost[near], step);
            let to_other = if a == 0 {
                h_goal_of(self, ctx, &obj, tol, &q_new)
            } else {
                obj.heuristic(&ctx.space, &problem.start, &q_new)
            };
            if obj.combine(new_cost, to_other) >= bound {
                continue;
            }
            let new_id = ta.tree.add(&q_new, near)?;
            ta.cost.push(new_cost);
            if region && a == 0 && problem.in_goal(&q_new) {
                found = Some(ta.tree.path_from_root(new_id));
                limited = false;
                break;
            }
            // Connect the other tree's best node under the remaining budget.
            let budget = bound - new_cost;
            let Some(other) = nearest_bounded(ctx, tb, a == 0, &q_new, budget)? else { continue };
            let other_q = tb.tree.point(other).to_vec();
            let h = if a == 0 {
                obj.heuristic(&ctx.space, &q_new, &other_q)
            } else {
                obj.heuristic(&ctx.space, &other_q, &q_new)
            };
            if obj.combine(obj.combine(new_cost, h), tb.cost[other]) >= bound {
                continue;
            }
            let mut last = new_id;
            let mut steps = 0u32;
            let reached = loop {
                steps = steps.wrapping_add(1);
                if (steps.is_multiple_of(64) && ctx.out_of_time())
                    || !ctx.room_for(ta.tree.len() + tb.tree.len())
                {
                    break false;
                }
                prev.copy_from_slice(ta.tree.point(last));
                ctx.steer(&prev, &other_q, &mut next);
                let ok = if a == 1 {
                    ctx.motion_known(&next, &prev, Known::End)
                } else {
                    ctx.motion(&prev, &next)
                };
                if !ok {
                    break false;
                }
                if next == other_q {
                    break true;
                }
                let c = if a == 1 { ctx.motion_cost(&next, &prev) } else { ctx.motion_cost(&prev, &next) };
                let c = obj.combine(ta.cost[last], c);
                last = ta.tree.add(&next, last)?;
                ta.cost.push(c);
            };
            if reached {
                let mut pa = ta.tree.path_from_root(last);
                let mut pb = tb.tree.path_from_root(other);
                pb.reverse();
                pa.extend(pb);
                if a == 1 {
                    pa.reverse();
                }
                found = Some(pa);
                limited = false;
                break;
            }
        }
        let mut data = PlannerData::default();
        trees[0].tree.append_to(&mut data);
        trees[1].tree.append_to(&mut data);
        Ok((found, data, limited))
    }
}

/// The heuristic from x to the goal roots.
fn h_goal_of<S, V>(s: &Searcher, ctx: &Ctx<'_, S, V>, obj: &super::Objective, tol: f64, x: &[f64]) -> f64
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    s.to_goal(&ctx.space, obj, tol, x).0
}

/// The node of `t` nearest to (x, c) in the cost-augmented metric among those with
/// cost(n) + h(n, x) ≤ c (`reversed`: the goal tree, h(x, n)); `None` when none qualifies.
fn nearest_bounded<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    t: &CostTree<S>,
    reversed: bool,
    x: &[f64],
    c: f64,
) -> Result<Option<usize>>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let obj = &ctx.opts.objective;
    let mut k = FIRST_K;
    loop {
        ctx.nn_queries += 1;
        let nbh = t.tree.nn.k_nearest(x, k)?;
        let mut best: Option<(f64, usize)> = None;
        for nb in &nbh {
            let p = t.tree.point(nb.id);
            let h = if reversed { obj.heuristic(&ctx.space, x, p) } else { obj.heuristic(&ctx.space, p, x) };
            if obj.combine(t.cost[nb.id], h) > c {
                continue;
            }
            let dc = t.cost[nb.id] - c;
            let aug = (nb.distance * nb.distance + dc * dc).sqrt();
            if best.is_none_or(|b| aug < b.0) {
                best = Some((aug, nb.id));
            }
        }
        let exhausted = nbh.len() < k;
        let far_enough = match (best, nbh.last()) {
            (Some(b), Some(l)) => l.distance >= b.0,
            _ => false,
        };
        if exhausted || far_enough || k >= MAX_K {
            return Ok(best.map(|b| b.1));
        }
        k *= 2;
    }
}

#[cfg(test)]
mod tests {
    use super::super::optimal_tests::*;

    #[test]
    fn aorrtc_meets_the_common_contract() {
        common_contract("aorrtc");
    }
}
