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
//!
//! Four mechanisms of VAMP's RRT-Connect (Thomason et al. 2024, `rrtc.hh`), each an option
//! of [`RrtConnectOptions`] that works in every space: the straight motion start → goal
//! first, a dynamic domain per node, tree balance and connecting in equal steps.

use super::ctx::Ctx;
use super::goal::{GoalRegion, FIRST_GOAL_TRIES};
use super::rrt::Tree;
use super::{Outcome, Planner, PlannerData, Problem};
use crate::local::{steer, Known};
use crate::nn::NearestNeighbors;
use crate::space::Space;
use crate::{Error, Result};

/// The initial radius of a node's dynamic domain after its first failed extension, in
/// units of the range (VAMP: 4 with range 1).
pub const DOMAIN_RADIUS: f64 = 4.0;
/// The smallest radius a dynamic domain shrinks to, in units of the range (VAMP: 1).
pub const DOMAIN_MIN_RADIUS: f64 = 1.0;
/// The factor by which an extension grows (1 + α) or shrinks (1 − α) its node's domain
/// (VAMP: α = 1e-4).
pub const DOMAIN_ALPHA: f64 = 1e-4;

/// Mechanisms of RRT-Connect beyond the plain algorithm (from VAMP's `rrtc.hh`), each
/// `None` (the default: chosen by the rule of [`RrtConnectOptions::resolve`]), or on or off.
/// Each changes the search, so the paths, but never the validity of what is returned.
/// Other planners ignore them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RrtConnectOptions {
    /// Check the straight motion start → goal (to each root of the goal tree) before any
    /// tree grows, and return it when it is valid. Costs one motion check per goal root,
    /// at most distance / resolution states each (a blocked one usually fails on its
    /// first chunk); saves the whole search when the way is free.
    pub straight_first: Option<bool>,
    /// Dynamic domain (Yershova et al. 2005, VAMP's form): a node whose extension failed
    /// gets a radius ([`DOMAIN_RADIUS`] × range, then shrunk by 1 − [`DOMAIN_ALPHA`] per
    /// failure down to [`DOMAIN_MIN_RADIUS`] × range; a success grows it by 1 + α); a
    /// sample farther than its nearest node's radius is dropped after the nearest query,
    /// before any motion check (the iteration still counts). Costs one f64 per node;
    /// saves the motion checks of samples that would extend a node at the obstacles
    /// outwards into them — most of them in a cluttered, high-dimensional space.
    pub dynamic_domain: Option<bool>,
    /// Tree balance (VAMP's `balance`, `tree_ratio` 1): the trees alternate, except that
    /// the smaller one keeps extending while the other has at least twice its nodes.
    /// Costs nothing; keeps a trapped tree from growing alone.
    pub balance: Option<bool>,
    /// Connect in equal steps: the connecting tree covers the distance d to the new node
    /// in ⌈d / range⌉ equal steps instead of steps of `range` and a shorter last one (the
    /// same number of motion checks, no sliver of a last step). Costs nothing.
    pub equal_steps: Option<bool>,
}

/// [`RrtConnectOptions`] with every choice made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RrtConnectSettings {
    /// See [`RrtConnectOptions::straight_first`].
    pub straight_first: bool,
    /// See [`RrtConnectOptions::dynamic_domain`].
    pub dynamic_domain: bool,
    /// See [`RrtConnectOptions::balance`].
    pub balance: bool,
    /// See [`RrtConnectOptions::equal_steps`].
    pub equal_steps: bool,
}

impl RrtConnectOptions {
    /// Every mechanism off: the plain algorithm (OMPL's `RRTConnect`).
    pub const PLAIN: Self = Self {
        straight_first: Some(false),
        dynamic_domain: Some(false),
        balance: Some(false),
        equal_steps: Some(false),
    };
    /// Every mechanism on (VAMP's defaults).
    pub const ALL: Self = Self {
        straight_first: Some(true),
        dynamic_domain: Some(true),
        balance: Some(true),
        equal_steps: Some(true),
    };

    /// The choices, the unset ones by the default rule: **every mechanism on, in every
    /// space.** Measured (bench/results/mbm-2026-12-18e.md): on the arms they cut the
    /// checked states ~3× and the mean planning time 3–6× (Panda, UR5, Fetch); on the
    /// SE(2) scenes (narrow passage, maze, bug trap; 100 seeds) the median iterations and
    /// checks move within ±8%, both ways, the times within the noise. The dynamic domain is what
    /// differs most between the two: its radii are multiples of the range, and a range of
    /// 0.2 × the extent (the default) gives radii of 0.8 × the extent, which drop few
    /// samples, while an arm's range of 1 rad in a space of extent ~10 drops most.
    pub fn resolve(&self) -> RrtConnectSettings {
        RrtConnectSettings {
            straight_first: self.straight_first.unwrap_or(true),
            dynamic_domain: self.dynamic_domain.unwrap_or(true),
            balance: self.balance.unwrap_or(true),
            equal_steps: self.equal_steps.unwrap_or(true),
        }
    }
}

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

/// One step of at most `range` from node `near` towards `target`.
#[allow(clippy::too_many_arguments)]
fn extend_from<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    tree: &mut Tree<S>,
    reversed: bool,
    target: &[f64],
    buf: &mut [f64],
    from: &mut [f64],
    near: usize,
    range: f64,
) -> Result<Step>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    from.copy_from_slice(tree.point(near));
    steer(&ctx.space, from, target, range, buf);
    // The node `from` is valid; the new state `buf` is checked first, then the interior.
    let ok = if reversed { ctx.motion_known(buf, from, Known::End) } else { ctx.motion(from, buf) };
    if !ok {
        return Ok(Step::Trapped);
    }
    let id = tree.add(buf, near)?;
    Ok(if buf == target { Step::Reached(id) } else { Step::Advanced(id) })
}

/// The dynamic domains of one tree's nodes (∞: none yet), grown lazily to the tree's size.
struct Domains(Vec<f64>);

impl Domains {
    /// Node `id`'s radius (the tree has `len` nodes).
    fn get(&mut self, id: usize, len: usize) -> &mut f64 {
        if self.0.len() < len {
            self.0.resize(len, f64::INFINITY);
        }
        &mut self.0[id]
    }

    /// Records an extension of node `id` that failed (`ok` false) or succeeded.
    fn record(&mut self, id: usize, len: usize, ok: bool, range: f64) {
        let r = self.get(id, len);
        if ok {
            if r.is_finite() {
                *r *= 1.0 + DOMAIN_ALPHA;
            }
        } else if r.is_infinite() {
            *r = DOMAIN_RADIUS * range;
        } else {
            *r = (*r * (1.0 - DOMAIN_ALPHA)).max(DOMAIN_MIN_RADIUS * range);
        }
    }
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
        let set = ctx.opts.rrtc.resolve();
        let (mut trees, mut it, mut domains, fresh) = match ctx.take_trees(2) {
            Some(w) => {
                let mut t = w.trees.into_iter().map(Tree::from_parts);
                let mut aux = w.aux.into_iter().map(Domains);
                let trees = [t.next().expect("two trees"), t.next().expect("two trees")];
                let domains = [aux.next().unwrap_or(Domains(vec![])), aux.next().unwrap_or(Domains(vec![]))];
                (trees, w.turn, domains, false)
            }
            None => {
                let goal_tree = goal_tree(ctx, problem)?;
                (
                    [Tree::new(ctx.new_nn(), &problem.start)?, goal_tree],
                    0,
                    [Domains(vec![]), Domains(vec![])],
                    true,
                )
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
        if found.is_none() && fresh && set.straight_first {
            found = straight(ctx, problem, &trees[1]);
        }
        let region = problem.goal_tolerance > 0.0 || sampled_goal;
        while found.is_none() && ctx.room_for(trees[0].len() + trees[1].len()) && ctx.next_iteration() {
            if sampled_goal
                && ctx.goal_samples < trees[1].len() / 2
                && ctx.new_goal_sample(problem, &mut q_goal)
            {
                trees[1].add_root(&q_goal)?;
            }
            let a;
            (a, it) = turn(it, [trees[0].len(), trees[1].len()], set.balance);
            let b = 1 - a;
            ctx.sample_target(a, &mut q_rand);
            let (x, y) = trees.split_at_mut(1);
            let (ta, tb) = if a == 0 { (&mut x[0], &mut y[0]) } else { (&mut y[0], &mut x[0]) };
            ctx.nn_queries += 1;
            let near = ta.nn.nearest(&q_rand)?.expect("trees are never empty");
            if set.dynamic_domain && *domains[a].get(near.id, ta.len()) < near.distance {
                continue;
            }
            let range = ctx.range;
            let step = extend_from(ctx, ta, a == 1, &q_rand, &mut buf, &mut from, near.id, range)?;
            if set.dynamic_domain {
                domains[a].record(near.id, ta.len(), !matches!(step, Step::Trapped), range);
            }
            let new_id = match step {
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
                let (near, step) = match last {
                    Some(step) => step,
                    None => {
                        ctx.nn_queries += 1;
                        let n = tb.nn.nearest(&q_new)?.expect("trees are never empty");
                        (n.id, connect_step(set.equal_steps, n.distance, ctx.range))
                    }
                };
                let s = extend_from(ctx, tb, b == 1, &q_new, &mut buf, &mut from, near, step)?;
                if let Step::Advanced(id) = s {
                    last = Some((id, step));
                }
                Ok(s)
            })?;
        }
        let mut data = PlannerData::default();
        trees[0].append_to(&mut data);
        trees[1].append_to(&mut data);
        let nn = trees[0].nn.name();
        let aux = domains.into_iter().map(|d| d.0).collect();
        ctx.keep_trees(trees.into_iter().map(Tree::into_parts).collect(), aux, it);
        Ok(Outcome { path: found, data, nn })
    }
}

/// The straight motion from the start to a root of the goal tree, when one is valid (the
/// first such root, in the order they were added): the path start → root.
fn straight<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>, goal: &Tree<S>) -> Option<Vec<Vec<f64>>>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    for id in (0..goal.len()).filter(|&id| goal.parent[id] == id) {
        let root = goal.point(id);
        if ctx.motion_known(&problem.start, root, Known::Both) {
            return Some(vec![problem.start.clone(), root.to_vec()]);
        }
        if ctx.out_of_time() {
            break;
        }
    }
    None
}

/// Whose turn it is to extend (0: the start tree, 1: the goal tree) at turn counter `it`,
/// with the trees' sizes `lens`, and the next turn counter. The trees alternate (tree
/// `it % 2`); with `balance` the tree that extended last (`1 − it % 2`) goes on instead
/// while the other has at least twice its nodes. The next turn is the other tree's.
fn turn(it: usize, lens: [usize; 2], balance: bool) -> (usize, usize) {
    let mut a = it % 2;
    if balance && lens[a] >= 2 * lens[1 - a] {
        a = 1 - a;
    }
    (a, it + 1 + usize::from(a != it % 2))
}

/// The step length of a connect that covers `distance`: `range`, or with `equal` the
/// distance cut into ⌈distance / range⌉ equal steps, padded by 1e-9 of a step so that
/// rounding leaves no sliver of a last step.
fn connect_step(equal: bool, distance: f64, range: f64) -> f64 {
    if !equal || distance <= range || !distance.is_finite() {
        return range;
    }
    let n = (distance / range).ceil();
    (distance / n) * (1.0 + 1e-9)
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

#[cfg(test)]
#[path = "rrt_connect_tests.rs"]
mod tests;
