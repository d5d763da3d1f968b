//! RRT (LaValle 1998), as in the lecture: sample q_rand (the goal itself with probability
//! `goal_bias`), find the nearest tree node q_near, steer at most `range` towards q_rand,
//! add q_new when the motion q_near → q_new is valid, stop when q_new is within d_goal of the
//! goal (`Problem::goal_tolerance`; with 0 the goal-biased extension must reach the goal).
//! Cost per iteration: one sample, one nearest query, one motion check.
//!
//! [`Tree`] is shared by the tree planners: a nearest-neighbour structure whose ids index
//! the parent array.

use super::ctx::Ctx;
use super::{Outcome, Planner, PlannerData, Problem};
use crate::nn::{AnyNearestNeighbors, NearestNeighbors};
use crate::space::Space;
use crate::Result;

/// A tree of states: ids are the nearest-neighbour structure's, `parent[root] = root`.
pub(crate) struct Tree<S: Space + Clone> {
    pub nn: AnyNearestNeighbors<S>,
    pub parent: Vec<usize>,
}

impl<S: Space + Clone> Tree<S> {
    pub fn new(nn: AnyNearestNeighbors<S>, root: &[f64]) -> Result<Self> {
        let mut t = Tree { nn, parent: vec![] };
        t.nn.add(root)?;
        t.parent.push(0);
        Ok(t)
    }

    /// A tree from its nodes and parents (a retained search).
    pub fn from_parts((nn, parent): (AnyNearestNeighbors<S>, Vec<usize>)) -> Self {
        Tree { nn, parent }
    }

    /// The nodes and parents (to retain the search).
    pub fn into_parts(self) -> (AnyNearestNeighbors<S>, Vec<usize>) {
        (self.nn, self.parent)
    }

    /// Adds another root (a forest: the goal tree of several goal states).
    pub fn add_root(&mut self, q: &[f64]) -> Result<usize> {
        let id = self.nn.add(q)?;
        self.parent.push(id);
        Ok(id)
    }

    pub fn add(&mut self, q: &[f64], parent: usize) -> Result<usize> {
        let id = self.nn.add(q)?;
        debug_assert_eq!(id, self.parent.len());
        self.parent.push(parent);
        Ok(id)
    }

    /// Nodes in the tree.
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    pub fn point(&self, id: usize) -> &[f64] {
        self.nn.point(id).expect("tree nodes are never removed")
    }

    /// The nearest node to `q` (the tree is never empty).
    pub fn nearest(&self, q: &[f64]) -> Result<usize> {
        Ok(self.nn.nearest(q)?.expect("trees are never empty").id)
    }

    /// The states from the root to `id`.
    pub fn path_from_root(&self, mut id: usize) -> Vec<Vec<f64>> {
        let mut out = vec![self.point(id).to_vec()];
        while self.parent[id] != id {
            id = self.parent[id];
            out.push(self.point(id).to_vec());
        }
        out.reverse();
        out
    }

    /// Vertices and parent → child edges, appended to `data` (indices offset by what is
    /// already there).
    pub fn append_to(&self, data: &mut PlannerData) {
        let d = self.nn.dim();
        let base = data.vertices.len() / d.max(1);
        for id in 0..self.parent.len() {
            data.vertices.extend_from_slice(self.point(id));
            if self.parent[id] != id {
                data.edges.push([base + self.parent[id], base + id]);
            }
        }
    }
}

/// One RRT step: a goal state (with probability `goal_bias`, when the goal can be sampled)
/// or a sample (of the valid-state sampler, when the options name one) into `q_rand`, the
/// nearest node, a step of at most `range` towards it into `q_new`; the nearest node's id
/// when the motion is valid. Shared by RRT and RRT*.
pub(crate) fn grow_step<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    tree: &Tree<S>,
    problem: &Problem<S>,
    q_rand: &mut [f64],
    q_new: &mut [f64],
) -> Result<Option<usize>>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    if !(ctx.unit() < ctx.goal_bias && ctx.sample_goal(problem, q_rand)) {
        ctx.sample_target(0, q_rand);
    }
    ctx.nn_queries += 1;
    let near = tree.nearest(q_rand)?;
    let q_near = tree.point(near);
    ctx.steer(q_near, q_rand, q_new);
    Ok(ctx.motion(q_near, q_new).then_some(near))
}

/// RRT: the [`Planner`] registered as `rrt`.
pub(crate) struct Rrt;

impl Planner for Rrt {
    const GOAL_REGIONS: bool = true;
    const VALID_SAMPLER: bool = true;
    const RESUMES: bool = true;
    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let mut tree = match ctx.take_trees(1) {
            Some(w) => Tree::from_parts(w.trees.into_iter().next().expect("one tree")),
            None => Tree::new(ctx.new_nn(), &problem.start)?,
        };
        let d = ctx.space.dim();
        let (mut q_rand, mut q_new) = (vec![0.0; d], vec![0.0; d]);
        let mut found = None;
        if problem.in_goal(&problem.start) {
            found = Some(0);
        }
        while found.is_none() && ctx.room_for(tree.len()) && ctx.next_iteration() {
            let Some(near) = grow_step(ctx, &tree, problem, &mut q_rand, &mut q_new)? else { continue };
            let id = tree.add(&q_new, near)?;
            if problem.in_goal(&q_new) {
                found = Some(id);
            }
        }
        let mut data = PlannerData::default();
        tree.append_to(&mut data);
        let out = Outcome { path: found.map(|id| tree.path_from_root(id)), data, nn: tree.nn.name() };
        ctx.keep_trees(vec![tree.into_parts()], vec![], 0);
        Ok(out)
    }
}
