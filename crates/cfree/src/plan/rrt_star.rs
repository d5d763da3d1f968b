//! RRT* (Karaman & Frazzoli 2011), k-nearest form as in OMPL's `RRTstar`: extend like RRT,
//! then among the k = ⌈1.1 · e (1 + 1/d) ln n⌉ nearest nodes choose the parent that gives the
//! new node the lowest cost (candidates tried in order of cost, the first valid motion
//! wins), and rewire each neighbour through the new node when that is cheaper and valid,
//! propagating the cost change to its subtree. Costs are those of
//! [`super::PlanOptions::objective`] (path length by default; costs combine by `+`, or by
//! `max` of the internal cost for max-min clearance). Runs until the iteration or time
//! limit, or until the best path into the goal region meets
//! [`super::PlanOptions::cost_threshold`], and returns the best path; every improvement of
//! the best cost is recorded ([`super::PlanResult::best_costs`]). Cost per iteration: one
//! nearest and one k-nearest query, up to 2k motion checks (most rejected by cost first),
//! and k motion costs (for length: k distances; for an integral objective: k · (n + 1)
//! state costs).
//!
//! [`solve_star`] is shared with Informed RRT*, which only changes how samples are drawn.

mod prune;

use super::ctx::Ctx;
use super::rrt::Tree;
use super::{Outcome, Planner, PlannerData, Problem};
use crate::local::Known;
use crate::nn::NearestNeighbors;
use crate::space::Space;
use crate::Result;
use std::cmp::Ordering;

/// RRT*: the [`Planner`] registered as `rrtstar`.
pub(crate) struct RrtStar;

impl Planner for RrtStar {
    const GOAL_REGIONS: bool = true;
    const VALID_SAMPLER: bool = true;
    const OPTIMIZES: bool = true;
    const RESUMES: bool = true;

    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        solve_star(
            ctx,
            problem,
            &mut |ctx, _best, q| {
                ctx.sample_target(0, q);
                true
            },
            None,
        )
    }
}

/// A sample source for [`solve_star`]: fills the state given the best internal cost so
/// far (+∞ before the first solution); false skips the iteration (no sample accepted).
pub(crate) type StarSampler<'a, S, V> = dyn FnMut(&mut Ctx<'_, S, V>, f64, &mut [f64]) -> bool + 'a;

/// An admissible estimate of the cost of the best path through a state (OMPL's
/// `solutionHeuristic` with an admissible cost-to-come): given, the tree is pruned of the
/// nodes it shows cannot improve the solution ([`prune`]).
pub(crate) type SolutionHeuristic<'a> = dyn Fn(&[f64]) -> f64 + 'a;

/// RRT* with `sample` drawing the non-goal samples (the goal is drawn with the goal bias),
/// pruning the tree by `heuristic` when given.
pub(crate) fn solve_star<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    problem: &Problem<S>,
    sample: &mut StarSampler<'_, S, V>,
    heuristic: Option<&SolutionHeuristic<'_>>,
) -> Result<Outcome>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let obj = ctx.opts.objective.clone();
    if let Some(w) = ctx.take_trees(1) {
        return resume_star(ctx, problem, sample, heuristic, w);
    }
    let tree = Tree::new(ctx.new_nn(), &problem.start)?;
    // The cost of the motion from each node's parent (for max-combined objectives, whose
    // subtree costs are recomputed rather than shifted).
    let (cost, edge) = (vec![obj.identity()], vec![obj.identity()]);
    let children: Vec<Vec<usize>> = vec![vec![]];
    let star = StarTree { tree, cost, edge, children, goals: vec![] };
    grow_star(ctx, problem, sample, heuristic, star, true)
}

/// An RRT* tree: the nodes, their costs from the start, the costs of the motions from their
/// parents, their children, the nodes in the goal region.
struct StarTree<S: Space + Clone> {
    tree: Tree<S>,
    cost: Vec<f64>,
    edge: Vec<f64>,
    children: Vec<Vec<usize>>,
    goals: Vec<usize>,
}

/// Continues a retained RRT* tree (its costs and motion costs kept; children and goal nodes
/// recomputed).
fn resume_star<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    problem: &Problem<S>,
    sample: &mut StarSampler<'_, S, V>,
    heuristic: Option<&SolutionHeuristic<'_>>,
    w: super::warm::WarmTrees<S>,
) -> Result<Outcome>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let tree = Tree::from_parts(w.trees.into_iter().next().expect("one tree"));
    let mut aux = w.aux.into_iter();
    let (cost, edge) = (aux.next().unwrap_or_default(), aux.next().unwrap_or_default());
    let mut children = vec![vec![]; tree.len()];
    for (id, &p) in tree.parent.iter().enumerate() {
        if p != id {
            children[p].push(id);
        }
    }
    let goals = (0..tree.len()).filter(|&id| problem.in_goal(tree.point(id))).collect();
    grow_star(ctx, problem, sample, heuristic, StarTree { tree, cost, edge, children, goals }, false)
}

fn grow_star<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    problem: &Problem<S>,
    sample: &mut StarSampler<'_, S, V>,
    heuristic: Option<&SolutionHeuristic<'_>>,
    mut star: StarTree<S>,
    fresh: bool,
) -> Result<Outcome>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let obj = ctx.opts.objective.clone();
    let (additive, length) = (obj.is_additive(), obj.is_length());
    let symmetric = ctx.space.is_symmetric();
    let reuse_reverse = !length && symmetric;
    let mut best_cost = star.goals.iter().map(|&g| star.cost[g]).fold(obj.infinite(), f64::min);
    // The best cost at the last pruning (+∞: not pruned yet, also after a resume).
    let mut pruned_cost = obj.infinite();
    if fresh && problem.in_goal(&problem.start) {
        star.goals.push(0);
        best_cost = star.cost[0];
        if ctx.improved_with(best_cost, || vec![problem.start.clone()]) {
            return finish_star(ctx, star);
        }
    }
    let d = ctx.space.dim();
    let k_rrt = k_rrt(d);
    let range = ctx.range;
    let (mut q_rand, mut q_new) = (vec![0.0; d], vec![0.0; d]);
    // Per neighbour: cost through it, id, motion cost, and whether its motion was found
    // valid (1) or invalid (−1) while choosing the parent (0: not checked).
    let mut cands: Vec<(f64, usize, f64, i8)> = Vec::new();
    while ctx.room_for(star.tree.len()) && ctx.next_iteration() {
        // A goal state with the goal bias (when the goal can be sampled), else a sample.
        let goal = ctx.unit() < ctx.goal_bias && ctx.sample_goal(problem, &mut q_rand);
        if !goal && !sample(ctx, best_cost, &mut q_rand) {
            continue;
        }
        ctx.nn_queries += 1;
        let tree = &star.tree;
        let near = tree.nearest(&q_rand)?;
        let q_near = tree.point(near).to_vec();
        ctx.steer(&q_near, &q_rand, &mut q_new);
        if !ctx.motion(&q_near, &q_new) {
            continue;
        }
        ctx.nn_queries += 1; // the k-nearest query below
        let n = tree.parent.len() as f64;
        let k = (k_rrt * (n + 1.0).ln()).ceil() as usize;
        let nbh = tree.nn.k_nearest(&q_new, k.max(1))?;
        // The candidates: the neighbours within `range` (OMPL's k-nearest RRT* connects no
        // farther) and the nearest node, whose motion is known valid; by cost through them.
        cands.clear();
        for nb in nbh.iter().filter(|nb| nb.id == near || nb.distance < range) {
            let m = ctx.motion_cost(tree.point(nb.id), &q_new);
            cands.push((obj.combine(star.cost[nb.id], m), nb.id, m, 0));
        }
        cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let near_edge = match cands.iter().find(|c| c.1 == near) {
            Some(c) if !length => c.2,
            _ => ctx.motion_cost(&q_near, &q_new),
        };
        // Delayed collision checking: in order of cost, the first valid motion wins (the
        // nearest node's, known valid, bounds the search).
        let mut best = (obj.combine(star.cost[near], near_edge), near, near_edge);
        for c in cands.iter_mut() {
            if c.0.partial_cmp(&best.0) != Some(Ordering::Less) {
                break;
            }
            let from = tree.point(c.1).to_vec();
            // q_new passed the motion check above: only the interior is new.
            if ctx.motion_known(&from, &q_new, Known::Both) {
                c.3 = 1;
                best = (c.0, c.1, c.2);
                break;
            }
            c.3 = -1;
        }
        let new_id = star.tree.add(&q_new, best.1)?;
        star.cost.push(best.0);
        star.edge.push(best.2);
        star.children.push(vec![]);
        star.children[best.1].push(new_id);
        let mut changed = false;
        // Rewire; a motion found invalid above is not checked again (a symmetric space).
        for &(_, id, m, checked) in &cands {
            if id == best.1 {
                continue;
            }
            let dd = if reuse_reverse { m } else { ctx.motion_cost(&q_new, star.tree.point(id)) };
            let through = obj.combine(best.0, dd);
            // Only when strictly cheaper, NaN never (a cost callable gone wrong): rewiring on a
            // NaN could make a node its own ancestor, and the cost walk below loop forever.
            if through.partial_cmp(&star.cost[id]) != Some(Ordering::Less) || (symmetric && checked == -1) {
                continue;
            }
            if !ctx.motion_known(&q_new, star.tree.point(id), Known::Both) {
                continue;
            }
            let old = star.tree.parent[id];
            star.children[old].retain(|&c| c != id);
            star.children[new_id].push(id);
            star.tree.parent[id] = new_id;
            star.edge[id] = dd;
            changed = true;
            if additive {
                let delta = star.cost[id] - through;
                let mut stack = vec![id];
                while let Some(v) = stack.pop() {
                    star.cost[v] -= delta;
                    stack.extend_from_slice(&star.children[v]);
                }
            } else {
                star.cost[id] = through;
                let mut stack = star.children[id].clone();
                while let Some(v) = stack.pop() {
                    star.cost[v] = obj.combine(star.cost[star.tree.parent[v]], star.edge[v]);
                    stack.extend_from_slice(&star.children[v]);
                }
            }
        }
        if problem.in_goal(&q_new) {
            star.goals.push(new_id);
            changed = true;
        }
        if changed && !star.goals.is_empty() {
            let now = star.goals.iter().map(|&g| star.cost[g]).fold(obj.infinite(), f64::min);
            if now < best_cost {
                best_cost = now;
                let best_goal = star.goals.iter().copied().find(|&g| star.cost[g] == now);
                let best_path = || best_goal.map(|g| star.tree.path_from_root(g)).unwrap_or_default();
                if ctx.improved_with(best_cost, best_path) {
                    break;
                }
                if let (Some(h), Some(g)) = (heuristic, best_goal) {
                    if prune::due(pruned_cost, best_cost) {
                        // OMPL keeps a node unless the best cost is better than its heuristic.
                        prune::prune(&mut star, ctx.new_nn(), g, &|q| h(q) <= best_cost)?;
                        pruned_cost = best_cost;
                    }
                }
            }
        }
    }
    finish_star(ctx, star)
}

/// OMPL's k-nearest RRT* constant for dimension `d`: k = ⌈k_rrt · ln(n + 1)⌉ neighbours with
/// k_rrt = rewire factor (1.1) · 2^(d+1) · e · (1 + 1/d) (`RRTstar::calculateRewiringLowerBounds`).
pub(crate) fn k_rrt(d: usize) -> f64 {
    let d = d.max(1) as f64;
    REWIRE_FACTOR * 2f64.powf(d + 1.0) * std::f64::consts::E * (1.0 + 1.0 / d)
}

/// OMPL's default `rewireFactor_`.
const REWIRE_FACTOR: f64 = 1.1;

/// The best path into the goal region; the tree kept for a [`super::Session`] when asked.
fn finish_star<S, V>(ctx: &mut Ctx<'_, S, V>, star: StarTree<S>) -> Result<Outcome>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let StarTree { tree, cost, edge, goals, .. } = star;
    let best = goals.iter().copied().min_by(|&a, &b| cost[a].total_cmp(&cost[b]).then(a.cmp(&b)));
    let mut data = PlannerData::default();
    tree.append_to(&mut data);
    let out = Outcome { path: best.map(|id| tree.path_from_root(id)), data, nn: tree.nn.name() };
    ctx.keep_trees(vec![tree.into_parts()], vec![cost, edge], 0);
    Ok(out)
}

#[cfg(test)]
mod tests;
