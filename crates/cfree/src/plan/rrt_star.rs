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

use super::ctx::Ctx;
use super::rrt::Tree;
use super::{Outcome, Planner, PlannerData, Problem};
use crate::local::Known;
use crate::nn::NearestNeighbors;
use crate::space::Space;
use crate::Result;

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
        solve_star(ctx, problem, &mut |ctx, _best, q| {
            ctx.sample_target(0, q);
            true
        })
    }
}

/// A sample source for [`solve_star`]: fills the state given the best internal cost so
/// far (+∞ before the first solution); false skips the iteration (no sample accepted).
pub(crate) type StarSampler<'a, S, V> = dyn FnMut(&mut Ctx<'_, S, V>, f64, &mut [f64]) -> bool + 'a;

/// RRT* with `sample` drawing the non-goal samples (the goal is drawn with the goal bias).
pub(crate) fn solve_star<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    problem: &Problem<S>,
    sample: &mut StarSampler<'_, S, V>,
) -> Result<Outcome>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let obj = ctx.opts.objective.clone();
    if let Some(w) = ctx.take_trees(1) {
        return resume_star(ctx, problem, sample, w);
    }
    let tree = Tree::new(ctx.new_nn(), &problem.start)?;
    // The cost of the motion from each node's parent (for max-combined objectives, whose
    // subtree costs are recomputed rather than shifted).
    let (cost, edge) = (vec![obj.identity()], vec![obj.identity()]);
    let children: Vec<Vec<usize>> = vec![vec![]];
    grow_star(ctx, problem, sample, StarTree { tree, cost, edge, children, goals: vec![] }, true)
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
    grow_star(ctx, problem, sample, StarTree { tree, cost, edge, children, goals }, false)
}

fn grow_star<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    problem: &Problem<S>,
    sample: &mut StarSampler<'_, S, V>,
    star: StarTree<S>,
    fresh: bool,
) -> Result<Outcome>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let obj = ctx.opts.objective.clone();
    let (additive, length) = (obj.is_additive(), obj.is_length());
    let reuse_reverse = !length && ctx.space.is_symmetric();
    let StarTree { mut tree, mut cost, mut edge, mut children, mut goals } = star;
    let mut best_cost = goals.iter().map(|&g| cost[g]).fold(obj.infinite(), f64::min);
    if fresh && problem.in_goal(&problem.start) {
        goals.push(0);
        best_cost = cost[0];
        if ctx.improved_with(best_cost, || vec![problem.start.clone()]) {
            return finish_star(ctx, tree, cost, edge, &goals);
        }
    }
    let d = ctx.space.dim();
    let k_rrt = 1.1 * std::f64::consts::E * (1.0 + 1.0 / d as f64);
    let (mut q_rand, mut q_new) = (vec![0.0; d], vec![0.0; d]);
    while ctx.room_for(tree.len()) && ctx.next_iteration() {
        // A goal state with the goal bias (when the goal can be sampled), else a sample.
        let goal = ctx.unit() < ctx.goal_bias && ctx.sample_goal(problem, &mut q_rand);
        if !goal && !sample(ctx, best_cost, &mut q_rand) {
            continue;
        }
        ctx.nn_queries += 1;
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
        // Choose the parent: candidates by cost through them, the first valid wins; the
        // nearest node is known valid.
        let mut cands: Vec<(f64, usize, f64)> = Vec::with_capacity(nbh.len());
        for nb in &nbh {
            let m = ctx.motion_cost(tree.point(nb.id), &q_new);
            cands.push((obj.combine(cost[nb.id], m), nb.id, m));
        }
        cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let near_edge = match cands.iter().find(|c| c.1 == near) {
            Some(c) if !length => c.2,
            _ => ctx.motion_cost(&q_near, &q_new),
        };
        let mut best = (obj.combine(cost[near], near_edge), near, near_edge);
        for &(c, id, m) in &cands {
            if c >= best.0 {
                break;
            }
            let from = tree.point(id).to_vec();
            // q_new passed the motion check above: only the interior is new.
            if ctx.motion_known(&from, &q_new, Known::Both) {
                best = (c, id, m);
                break;
            }
        }
        let new_id = tree.add(&q_new, best.1)?;
        cost.push(best.0);
        edge.push(best.2);
        children.push(vec![]);
        children[best.1].push(new_id);
        let mut changed = false;
        // Rewire.
        for &(_, id, m) in &cands {
            if id == best.1 {
                continue;
            }
            let dd = if reuse_reverse { m } else { ctx.motion_cost(&q_new, tree.point(id)) };
            let through = obj.combine(best.0, dd);
            if through < cost[id] && ctx.motion_known(&q_new, tree.point(id), Known::Both) {
                let old = tree.parent[id];
                children[old].retain(|&c| c != id);
                children[new_id].push(id);
                tree.parent[id] = new_id;
                edge[id] = dd;
                changed = true;
                if additive {
                    let delta = cost[id] - through;
                    let mut stack = vec![id];
                    while let Some(v) = stack.pop() {
                        cost[v] -= delta;
                        stack.extend_from_slice(&children[v]);
                    }
                } else {
                    cost[id] = through;
                    let mut stack = children[id].clone();
                    while let Some(v) = stack.pop() {
                        cost[v] = obj.combine(cost[tree.parent[v]], edge[v]);
                        stack.extend_from_slice(&children[v]);
                    }
                }
            }
        }
        if problem.in_goal(&q_new) {
            goals.push(new_id);
            changed = true;
        }
        if changed && !goals.is_empty() {
            let now = goals.iter().map(|&g| cost[g]).fold(obj.infinite(), f64::min);
            if now < best_cost {
                best_cost = now;
                let best_path = || match goals.iter().find(|&&g| cost[g] == now) {
                    Some(&g) => tree.path_from_root(g),
                    None => vec![],
                };
                if ctx.improved_with(best_cost, best_path) {
                    break;
                }
            }
        }
    }
    finish_star(ctx, tree, cost, edge, &goals)
}

/// The best path into the goal region; the tree kept for a [`super::Session`] when asked.
fn finish_star<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    tree: Tree<S>,
    cost: Vec<f64>,
    edge: Vec<f64>,
    goals: &[usize],
) -> Result<Outcome>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let best = goals.iter().copied().min_by(|&a, &b| cost[a].total_cmp(&cost[b]).then(a.cmp(&b)));
    let mut data = PlannerData::default();
    tree.append_to(&mut data);
    let out = Outcome { path: best.map(|id| tree.path_from_root(id)), data, nn: tree.nn.name() };
    ctx.keep_trees(vec![tree.into_parts()], vec![cost, edge], 0);
    Ok(out)
}
