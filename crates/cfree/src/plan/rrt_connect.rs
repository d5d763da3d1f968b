//! RRT-Connect (Kuffner & LaValle 2000): two trees, rooted at the start and the goal, take
//! turns — one extends one step (at most `range`) towards a sample, the other then greedily
//! connects towards the new state until it reaches it or is trapped. Motions of the goal
//! tree are validated in the direction the path will travel them (child → parent), which
//! matters for asymmetric spaces (Dubins). With a quasi-random sequence each tree samples
//! from its own stream ([`super::ctx::Ctx::sample_for`]). Cost per iteration: one sample, two nearest
//! queries (the connect phase reuses the node it just added, which is provably the nearest)
//! and one motion check per extension step. With a goal tolerance > 0 the search also ends
//! when the start tree adds a node within the tolerance of the goal (a goal region, as
//! RRT and EST treat it), not only when the trees meet. Several goal states root the goal
//! tree at each (valid) one; a goal region is sampled for roots, a first one before the
//! search and a new one whenever the goal tree has grown past twice the goal samples drawn
//! (OMPL's `RRTConnect`); a region without a sampler is refused (OMPL refuses it too).

use super::ctx::Ctx;
use super::goal::{GoalRegion, FIRST_GOAL_TRIES};
use super::rrt::Tree;
use super::{Outcome, Planner, PlannerData, Problem};
use crate::local::Known;
use crate::space::Space;
use crate::{Error, Result};

/// What one step of a tree towards a target did.
pub(super) enum Step {
    /// The motion was invalid (or refused): nothing was added.
    Trapped,
    /// A node was added short of the target.
    Advanced(usize),
    /// A node was added at the target.
    Reached(usize),
}

/// The connect phase of the bidirectional planners (RRT-Connect, BiTRRT): `tb` takes steps
/// (`step`, which adds them) towards `ta`'s new node `new_id` until it reaches it, is
/// trapped, the deadline passes (polled every 64 steps: a connect can take millions of
/// steps with a tiny range) or the vertex limit is hit. Returns the path, start to goal:
/// root_a … new node, then the twin's ancestors … root_b (reversed when `a` is the goal
/// tree, `a == 1`); or, with a goal region (`region`) and `tb` the start tree, the path to
/// the first of its nodes in the goal.
#[allow(clippy::too_many_arguments)]
pub(super) fn connect<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    problem: &Problem<S>,
    ta: &Tree<S>,
    tb: &mut Tree<S>,
    a: usize,
    new_id: usize,
    region: bool,
    mut step: impl FnMut(&mut Ctx<'_, S, V>, &mut Tree<S>) -> Result<Step>,
) -> Result<Option<Vec<Vec<f64>>>>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let mut steps = 0u32;
    loop {
        steps = steps.wrapping_add(1);
        if (steps.is_multiple_of(64) && ctx.out_of_time()) || !ctx.room_for(ta.len() + tb.len()) {
            return Ok(None);
        }
        match step(ctx, tb)? {
            Step::Trapped => return Ok(None),
            Step::Advanced(id) => {
                if region && a == 1 && problem.in_goal(tb.point(id)) {
                    return Ok(Some(tb.path_from_root(id)));
                }
            }
            Step::Reached(id_b) => {
                let mut pa = ta.path_from_root(new_id);
                let mut pb = tb.path_from_root(tb.parent[id_b]);
                pb.reverse();
                pa.extend(pb);
                if a == 1 {
                    pa.reverse();
                }
                return Ok(Some(pa));
            }
        }
    }
}

/// One step of at most `range` from the tree node nearest `target`. `known_nearest` skips the
/// query when the caller knows the answer: while connecting, the node just added is
/// strictly the nearest to the target (it lies `range` closer along the geodesic from the
/// previous nearest), so the query would return it anyway.
fn extend<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    tree: &mut Tree<S>,
    reversed: bool,
    target: &[f64],
    buf: &mut [f64],
    from: &mut [f64],
    known_nearest: Option<usize>,
) -> Result<Step>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let near = match known_nearest {
        Some(id) => id,
        None => {
            ctx.nn_queries += 1;
            tree.nearest(target)?
        }
    };
    from.copy_from_slice(tree.point(near));
    ctx.steer(from, target, buf);
    // The node `from` is valid; the new state `buf` is checked first, then the interior.
    let ok = if reversed { ctx.motion_known(buf, from, Known::End) } else { ctx.motion(from, buf) };
    if !ok {
        return Ok(Step::Trapped);
    }
    let id = tree.add(buf, near)?;
    Ok(if buf == target { Step::Reached(id) } else { Step::Advanced(id) })
}

/// RRT-Connect: the [`Planner`] registered as `rrtconnect`.
pub(crate) struct RrtConnect;

impl Planner for RrtConnect {
    const GOAL_REGIONS: bool = true;
    const VALID_SAMPLER: bool = true;
    const RESUMES: bool = true;
    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let d = ctx.space.dim();
        let (mut trees, mut it) = match ctx.take_trees(2) {
            Some(w) => {
                let mut t = w.trees.into_iter().map(Tree::from_parts);
                ([t.next().expect("two trees"), t.next().expect("two trees")], w.turn)
            }
            None => {
                let goal_tree = goal_tree(ctx, problem)?;
                ([Tree::new(ctx.new_nn(), &problem.start)?, goal_tree], 0)
            }
        };
        ctx.split_streams()?;
        let sampled_goal = matches!(&problem.goal_region, GoalRegion::Predicate(_));
        let mut q_goal = vec![0.0; d];
        // Scratch states, reused every iteration.
        let (mut q_rand, mut buf, mut from, mut q_new) =
            (vec![0.0; d], vec![0.0; d], vec![0.0; d], vec![0.0; d]);
        let mut found = None;
        if matches!(problem.goal_region, GoalRegion::Ball) && problem.start == problem.goal {
            found = Some(vec![problem.start.clone(), problem.goal.clone()]);
        } else if !matches!(problem.goal_region, GoalRegion::Ball) && problem.in_goal(&problem.start) {
            found = Some(vec![problem.start.clone()]);
        }
        let region = problem.goal_tolerance > 0.0 || sampled_goal;
        while found.is_none() && ctx.room_for(trees[0].len() + trees[1].len()) && ctx.next_iteration() {
            if sampled_goal
                && ctx.goal_samples < trees[1].len() / 2
                && ctx.new_goal_sample(problem, &mut q_goal)
            {
                trees[1].add_root(&q_goal)?;
            }
            let (a, b) = if it.is_multiple_of(2) { (0, 1) } else { (1, 0) };
            it += 1;
            ctx.sample_target(a, &mut q_rand);
            let (x, y) = trees.split_at_mut(1);
            let (ta, tb) = if a == 0 { (&mut x[0], &mut y[0]) } else { (&mut y[0], &mut x[0]) };
            let new_id = match extend(ctx, ta, a == 1, &q_rand, &mut buf, &mut from, None)? {
                Step::Trapped => continue,
                Step::Advanced(id) | Step::Reached(id) => id,
            };
            if region && a == 0 && problem.in_goal(ta.point(new_id)) {
                found = Some(ta.path_from_root(new_id));
                break;
            }
            q_new.copy_from_slice(ta.point(new_id));
            let mut last = None;
            found = connect(ctx, problem, ta, tb, a, new_id, region, |ctx, tb| {
                let s = extend(ctx, tb, b == 1, &q_new, &mut buf, &mut from, last)?;
                if let Step::Advanced(id) = s {
                    last = Some(id);
                }
                Ok(s)
            })?;
        }
        let mut data = PlannerData::default();
        trees[0].append_to(&mut data);
        trees[1].append_to(&mut data);
        let nn = trees[0].nn.name();
        ctx.keep_trees(trees.into_iter().map(Tree::into_parts).collect(), vec![], it);
        Ok(Outcome { path: found, data, nn })
    }
}

/// The goal tree: rooted at the goal state, at every valid goal state, or at a first sample
/// of a goal region; errors (named `goal`) when there is no valid root.
pub(crate) fn goal_tree<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Tree<S>>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    match &problem.goal_region {
        GoalRegion::Ball => {
            if !ctx.valid(&problem.goal) {
                return Err(Error::invalid(
                    "goal",
                    format!("{:?}", problem.goal),
                    "RRT-Connect roots a tree at the goal state, which is in collision",
                ));
            }
            Tree::new(ctx.new_nn(), &problem.goal)
        }
        GoalRegion::States(all) => {
            // Exact goal states were checked already; with a tolerance each root is checked here.
            let mut roots = vec![];
            for g in ctx.goal_states.clone() {
                if problem.goal_tolerance == 0.0 || ctx.valid(&g) {
                    roots.push(g);
                }
            }
            let Some((first, rest)) = roots.split_first() else {
                return Err(Error::invalid(
                    "goal",
                    format!("{all:?}"),
                    "RRT-Connect roots a tree at the goal states, which are all in collision",
                ));
            };
            let mut t = Tree::new(ctx.new_nn(), first)?;
            for g in rest {
                t.add_root(g)?;
            }
            Ok(t)
        }
        GoalRegion::Predicate(p) => {
            if p.sampler.is_none() {
                return Err(Error::invalid(
                    "goal",
                    "a goal region without a sampler",
                    "RRT-Connect roots a tree at goal states: give the region a sampler (goal_sampler), or use rrt, est, rrtstar or prm",
                ));
            }
            let mut q = vec![0.0; ctx.space.dim()];
            if !(0..FIRST_GOAL_TRIES).any(|_| ctx.new_goal_sample(problem, &mut q)) {
                return Err(Error::invalid(
                    "goal",
                    "goal sampler",
                    format!("gave no valid goal state (in the bounds, in the goal, collision-free) in {FIRST_GOAL_TRIES} tries"),
                ));
            }
            Tree::new(ctx.new_nn(), &q)
        }
    }
}
