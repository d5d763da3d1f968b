//! BiTRRT, bidirectional transition-based RRT (Devaurs, Siméon & Cortés 2013), in the form of
//! OMPL's geometric `BiTRRT` under the path-length objective (cfree's only one here: every
//! state cost is 0). Two trees, rooted at the start and the goal, take turns: the tree extends
//! one step (at most `range`) from its node nearest a sample, and the other tree then tries
//! to connect to the new node, step by step, when its nearest node lies within the
//! connection range (10 × the validation step, OMPL's `connectionRange_`). A step is added
//! when its motion is valid (goal-tree motions validated in the direction the path travels
//! them, as RRT-Connect), passes the **transition test** (motion cost c = its length; kept
//! when c < 10⁻⁴ or e^(−c/T) > ½, else rejected and the temperature T, initially
//! [`INIT_TEMPERATURE`], raised by e^0.1; with no state costs the cost range is 0 and T never
//! drops) and the **minimum expansion control** (a step no longer than the frontier threshold,
//! 1% of the extent, is a refinement, refused once refinements exceed
//! [`FRONTIER_NODE_RATIO`] of the frontier steps). The default range is OMPL's for cost
//! planners: 0.175 × 0.2 × the extent. Goal bias 0 by default (OMPL's BiTRRT has none: a tree
//! grows from the goal); a `goal_bias` > 0 makes the start tree extend towards the goal state
//! with that probability. With a goal tolerance > 0 the search also ends when the
//! start tree adds a node in the goal region. With a quasi-random sequence each tree draws
//! from its own stream ([`super::ctx::Ctx::sample_for`]).
//!
//! Cost per iteration: one sample, two nearest queries, one motion check per step (a
//! connect chains its steps from the node it just added, without queries).

use super::ctx::Ctx;
use super::rrt::Tree;
use super::rrt_connect::{connect, Step};
use super::{Outcome, Planner, PlannerData, Problem};
use crate::local::Known;
use crate::space::Space;
use crate::Result;

/// Initial temperature of the transition test (OMPL's `init_temperature`).
pub const INIT_TEMPERATURE: f64 = 100.0;
/// Largest ratio of refinement to frontier steps (OMPL's `frontier_node_ratio`).
pub const FRONTIER_NODE_RATIO: f64 = 0.1;
/// The frontier threshold as a fraction of the space's extent (OMPL's default).
pub const FRONTIER_THRESHOLD_FRACTION: f64 = 0.01;
/// The default range as a fraction of the usual 0.2 × extent (OMPL's
/// `COST_MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION`).
pub const COST_RANGE_FACTOR: f64 = 0.175;
/// Connection range in validation steps (OMPL: 10 × the longest valid segment).
pub const CONNECTION_STEPS: f64 = 10.0;
/// The temperature's growth after a failed transition test: e^0.1 (OMPL's
/// `temp_change_factor` 0.1).
const TEMP_CHANGE: f64 = 1.105_170_918_075_647_7;

/// The transition test and expansion control's state.
struct Trrt {
    temp: f64,
    frontier: f64,
    nonfrontier: f64,
    threshold: f64,
}

impl Trrt {
    /// OMPL's `transitionTest` for a motion of cost `cost` (no state costs: the cost range
    /// is 0, so a success leaves the temperature as it is).
    fn transition(&mut self, cost: f64) -> bool {
        if cost < 1e-4 || (-cost / self.temp).exp() > 0.5 {
            return true;
        }
        self.temp *= TEMP_CHANGE;
        false
    }

    /// OMPL's `minExpansionControl` for a step of length `d`.
    fn expansion(&mut self, d: f64) -> bool {
        if d > self.threshold {
            self.frontier += 1.0;
            return true;
        }
        if self.nonfrontier / self.frontier > FRONTIER_NODE_RATIO {
            return false;
        }
        self.nonfrontier += 1.0;
        true
    }
}

/// One step from node `near` of `tree` towards `target` (at most `range`): added when valid
/// and accepted by the transition test and the expansion control.
#[allow(clippy::too_many_arguments)]
fn extend<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    trrt: &mut Trrt,
    tree: &mut Tree<S>,
    reversed: bool,
    near: usize,
    target: &[f64],
    buf: &mut [f64],
    from: &mut [f64],
) -> Result<Step>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    from.copy_from_slice(tree.point(near));
    ctx.steer(from, target, buf);
    let reach = *buf == *target;
    let d = ctx.space.distance(from, buf);
    let ok = if reversed { ctx.motion_known(buf, from, Known::End) } else { ctx.motion(from, buf) };
    if !(ok && trrt.transition(d) && trrt.expansion(d)) {
        return Ok(Step::Trapped);
    }
    let id = tree.add(buf, near)?;
    Ok(if reach { Step::Reached(id) } else { Step::Advanced(id) })
}

/// BiTRRT: the [`Planner`] registered as `bitrrt`.
pub(crate) struct BiTrrt;

impl Planner for BiTrrt {
    /// None, as OMPL's: a tree grows from the goal instead.
    const GOAL_BIAS: f64 = 0.0;

    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        // Rooted at the goal state, or at every valid one of several (RRT-Connect's rule).
        let goal_tree = super::rrt_connect::goal_tree(ctx, problem)?;
        if ctx.opts.range <= 0.0 {
            ctx.range *= COST_RANGE_FACTOR;
        }
        let extent = ctx.space.max_extent();
        let mut trrt = Trrt {
            temp: INIT_TEMPERATURE,
            frontier: 1.0,
            nonfrontier: 1.0,
            threshold: FRONTIER_THRESHOLD_FRACTION * extent,
        };
        let connection_range = CONNECTION_STEPS * ctx.validator.step();
        let mut trees = [Tree::new(ctx.new_nn(), &problem.start)?, goal_tree];
        ctx.split_streams()?;
        let d = ctx.space.dim();
        let (mut q_rand, mut buf, mut from, mut q_new) =
            (vec![0.0; d], vec![0.0; d], vec![0.0; d], vec![0.0; d]);
        let mut found = None;
        if problem.start == problem.goal {
            found = Some(vec![problem.start.clone(), problem.goal.clone()]);
        }
        let region = problem.goal_tolerance > 0.0;
        let mut it = 0usize;
        while found.is_none() && ctx.room_for(trees[0].len() + trees[1].len()) && ctx.next_iteration() {
            let (a, b) = if it.is_multiple_of(2) { (0, 1) } else { (1, 0) };
            it += 1;
            if a == 0
                && ctx.goal_bias > 0.0
                && ctx.unit() < ctx.goal_bias
                && ctx.sample_goal(problem, &mut q_rand)
            {
            } else {
                ctx.sample_for(a, &mut q_rand);
            }
            let (x, y) = trees.split_at_mut(1);
            let (ta, tb) = if a == 0 { (&mut x[0], &mut y[0]) } else { (&mut y[0], &mut x[0]) };
            ctx.nn_queries += 1;
            let near = ta.nearest(&q_rand)?;
            let new_id = match extend(ctx, &mut trrt, ta, a == 1, near, &q_rand, &mut buf, &mut from)? {
                Step::Trapped => continue,
                Step::Advanced(id) | Step::Reached(id) => id,
            };
            if region && a == 0 && problem.in_goal(ta.point(new_id)) {
                found = Some(ta.path_from_root(new_id));
                break;
            }
            // Connect the other tree to the new node, if it comes within the connection range.
            q_new.copy_from_slice(ta.point(new_id));
            ctx.nn_queries += 1;
            let mut near = tb.nearest(&q_new)?;
            if ctx.space.distance(tb.point(near), &q_new) > connection_range {
                continue;
            }
            found = connect(ctx, problem, ta, tb, a, new_id, region, |ctx, tb| {
                let s = extend(ctx, &mut trrt, tb, b == 1, near, &q_new, &mut buf, &mut from)?;
                if let Step::Advanced(id) = s {
                    near = id;
                }
                Ok(s)
            })?;
        }
        let mut data = PlannerData::default();
        trees[0].append_to(&mut data);
        trees[1].append_to(&mut data);
        Ok(Outcome { path: found, data, nn: trees[0].nn.name() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transition_test_and_expansion_control_follow_ompl() {
        let mut t = Trrt { temp: INIT_TEMPERATURE, frontier: 1.0, nonfrontier: 1.0, threshold: 0.01 };
        // Short motions always pass; e^(−c/100) > ½ for c < 100 ln 2 ≈ 69.3.
        assert!(t.transition(1e-5) && t.transition(69.0));
        assert!(!t.transition(70.0));
        assert!((t.temp - INIT_TEMPERATURE * TEMP_CHANGE).abs() < 1e-9);
        // Refinement steps wait for frontier steps: 1 / 1 > 0.1.
        assert!(!t.expansion(0.005));
        for _ in 0..9 {
            assert!(t.expansion(0.02));
        }
        assert!(t.expansion(0.005), "1 / 10 ≤ 0.1");
        assert!(!t.expansion(0.005), "2 / 10 > 0.1");
    }
}
