//! RRT* (Karaman & Frazzoli 2011), k-nearest form as in OMPL's `RRTstar`: extend like RRT,
//! then among the k = ⌈1.1 · e (1 + 1/d) ln n⌉ nearest nodes choose the parent that gives the
//! new node the lowest cost (candidates tried in order of cost, the first valid motion
//! wins), and rewire each neighbour through the new node when that is shorter and valid,
//! propagating the cost change to its subtree. Runs until the iteration or time limit and
//! returns the best path into the goal region. Cost per iteration: one nearest and one
//! k-nearest query, up to 2k motion checks (most rejected by cost first).

use super::ctx::Ctx;
use super::rrt::{grow_step, Tree};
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
    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let mut tree = Tree::new(ctx.new_nn(), &problem.start)?;
        let mut cost = vec![0.0f64];
        let mut children: Vec<Vec<usize>> = vec![vec![]];
        let mut goals: Vec<usize> = vec![];
        if problem.in_goal(&problem.start) {
            goals.push(0);
        }
        let d = ctx.space.dim();
        let k_rrt = 1.1 * std::f64::consts::E * (1.0 + 1.0 / d as f64);
        let (mut q_rand, mut q_new) = (vec![0.0; d], vec![0.0; d]);
        while ctx.room_for(tree.len()) && ctx.next_iteration() {
            let Some(near) = grow_step(ctx, &tree, problem, &mut q_rand, &mut q_new)? else { continue };
            let q_near = tree.point(near).to_vec();
            ctx.nn_queries += 1; // the k-nearest query below
            let n = tree.parent.len() as f64;
            let k = (k_rrt * (n + 1.0).ln()).ceil() as usize;
            let nbh = tree.nn.k_nearest(&q_new, k.max(1))?;
            // Choose the parent: candidates by cost through them, the first valid wins; the
            // nearest node is known valid.
            let mut cands: Vec<(f64, usize, f64)> = nbh
                .iter()
                .map(|nb| {
                    let dd = ctx.space.distance(tree.point(nb.id), &q_new);
                    (cost[nb.id] + dd, nb.id, dd)
                })
                .collect();
            cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let near_cost = cost[near] + ctx.space.distance(&q_near, &q_new);
            let mut best = (near_cost, near);
            for &(c, id, _) in &cands {
                if c >= best.0 {
                    break;
                }
                let from = tree.point(id).to_vec();
                // q_new passed grow_step's motion check: only the interior is new.
                if ctx.motion_known(&from, &q_new, Known::Both) {
                    best = (c, id);
                    break;
                }
            }
            let new_id = tree.add(&q_new, best.1)?;
            cost.push(best.0);
            children.push(vec![]);
            children[best.1].push(new_id);
            // Rewire.
            for &(_, id, _) in &cands {
                if id == best.1 {
                    continue;
                }
                let dd = ctx.space.distance(&q_new, tree.point(id));
                let through = best.0 + dd;
                if through < cost[id] && ctx.motion_known(&q_new, tree.point(id), Known::Both) {
                    let old = tree.parent[id];
                    children[old].retain(|&c| c != id);
                    children[new_id].push(id);
                    tree.parent[id] = new_id;
                    let delta = cost[id] - through;
                    let mut stack = vec![id];
                    while let Some(v) = stack.pop() {
                        cost[v] -= delta;
                        stack.extend_from_slice(&children[v]);
                    }
                }
            }
            if problem.in_goal(&q_new) {
                goals.push(new_id);
            }
        }
        let best = goals.iter().copied().min_by(|&a, &b| cost[a].total_cmp(&cost[b]).then(a.cmp(&b)));
        let mut data = PlannerData::default();
        tree.append_to(&mut data);
        Ok(Outcome { path: best.map(|id| tree.path_from_root(id)), data, nn: tree.nn.name() })
    }
}
