//! LBKPIECE1, lazy bidirectional KPIECE (Şucan & Kavraki 2009), in the form of OMPL's
//! geometric `LBKPIECE1`: two KPIECE grids ([`super::kpiece_grid::Grid`], the same projection,
//! exterior-cell preference and half-normal motion choice), rooted at the start and the goal,
//! take turns. The tree picks a motion and adds a state near it (KPIECE1's
//! [`super::kpiece::NearBox`]: OMPL's compound `sampleUniformNear`, inside the bounds)
//! **without checking it**; when the new state's cell holds motions of the other
//! tree, one of them (uniformly) is joined to it and both trees' paths to the junction are
//! validated lazily, from the root: a motion found invalid is removed with its subtree, and
//! its valid part is put back when it is more than [`MIN_VALID_PATH_FRACTION`] (0.5) of it.
//! The first pair of valid paths is the solution. With a goal tolerance > 0 the search also
//! ends when the start tree adds a state in the goal region whose path validates. Goal-tree
//! motions of an asymmetric space (Dubins) are validated in the direction the path travels
//! them, whole (no valid part is kept there). Goal bias 0 by default (OMPL's has none); a
//! `goal_bias` > 0 makes the start tree add the goal state itself with that probability (its
//! cell is the goal tree's root's: a connection attempt follows).
//!
//! Unlike the other planners, the planner data holds unchecked states (lazy: only the
//! solution's motions are ever validated). Cost per iteration: one heap top, one near
//! sample, one hash lookup, and motion checks only on connection attempts; no
//! nearest-neighbour queries.

use super::ctx::Ctx;
use super::kpiece::{half_normal_index, keep_motion, prefix_walked, BORDER_FRACTION};
use super::kpiece_grid::{Grid, Key, Projection};
use super::near::{sample_near, NearBox};
use super::{Outcome, Planner, PlannerData, Problem};
use crate::local::Known;
use crate::space::Space;
use crate::{Error, Result};

/// Valid fraction of a colliding motion above which its valid part is kept (OMPL's
/// LBKPIECE1 default `min_valid_path_fraction`).
pub const MIN_VALID_PATH_FRACTION: f64 = 0.5;

struct Motion {
    parent: Option<usize>,
    children: Vec<usize>,
    valid: bool,
    tree: usize,
    key: Key,
    alive: bool,
}

struct Lazy<'p> {
    d: usize,
    states: Vec<f64>,
    motions: Vec<Motion>,
    grids: [Grid; 2],
    proj: &'p Projection,
    iterations: [f64; 2],
    live: usize,
    symmetric: bool,
    walked: bool,
    chain_buf: Vec<usize>,
    from: Vec<f64>,
    to: Vec<f64>,
}

impl Lazy<'_> {
    fn state(&self, m: usize) -> &[f64] {
        &self.states[m * self.d..(m + 1) * self.d]
    }

    fn add(&mut self, q: &[f64], parent: Option<usize>, tree: usize, valid: bool) -> usize {
        let id = self.motions.len();
        let key = self.proj.key(q);
        self.states.extend_from_slice(q);
        self.motions.push(Motion { parent, children: vec![], valid, tree, key, alive: true });
        if let Some(p) = parent {
            self.motions[p].children.push(id);
        }
        self.grids[tree].add_motion(key, id, self.iterations[tree], 0.0);
        self.live += 1;
        id
    }

    /// Removes `m` and its subtree from their grid (OMPL's `removeMotion`).
    fn remove(&mut self, m: usize) {
        if let Some(p) = self.motions[m].parent {
            self.motions[p].children.retain(|&c| c != m);
        }
        let mut stack = vec![m];
        while let Some(x) = stack.pop() {
            let (tree, key) = (self.motions[x].tree, self.motions[x].key);
            self.grids[tree].remove_motion(key, x);
            self.motions[x].alive = false;
            self.live -= 1;
            stack.append(&mut self.motions[x].children);
        }
    }

    /// The motions from the root of `m`'s tree to `m`.
    fn chain(&self, mut m: usize) -> Vec<usize> {
        let mut out = vec![m];
        while let Some(p) = self.motions[m].parent {
            out.push(p);
            m = p;
        }
        out.reverse();
        out
    }

    /// OMPL's `isPathValid`: validates the unchecked motions from the root to `m`; the first
    /// invalid one is removed with its subtree (its valid part put back when long enough).
    fn path_valid<S, V>(&mut self, ctx: &mut Ctx<'_, S, V>, m: usize, last: &mut [f64]) -> bool
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        // The chain root first, in a buffer kept across calls (a chain and two state copies
        // were allocated per motion on every connection attempt).
        let mut chain = std::mem::take(&mut self.chain_buf);
        chain.clear();
        let mut at = Some(m);
        while let Some(x) = at {
            chain.push(x);
            at = self.motions[x].parent;
        }
        let (mut from, mut to) = (std::mem::take(&mut self.from), std::mem::take(&mut self.to));
        let mut ok = true;
        for &x in chain.iter().rev() {
            if self.motions[x].valid {
                continue;
            }
            let Some(p) = self.motions[x].parent else { continue };
            from.clear();
            from.extend_from_slice(self.state(p));
            to.clear();
            to.extend_from_slice(self.state(x));
            let tree = self.motions[x].tree;
            let kept = if tree == 1 && !self.symmetric {
                ctx.motion_known(&to, &from, Known::End).then_some(true)
            } else {
                keep_motion(ctx, &from, &to, last, MIN_VALID_PATH_FRACTION, self.walked)
            };
            if kept == Some(true) {
                self.motions[x].valid = true;
                continue;
            }
            self.remove(x);
            if kept == Some(false) {
                self.add(last, Some(p), tree, true);
            }
            ok = false;
            break;
        }
        (self.chain_buf, self.from, self.to) = (chain, from, to);
        ok
    }

    fn states_of(&self, chain: &[usize]) -> Vec<Vec<f64>> {
        chain.iter().map(|&m| self.state(m).to_vec()).collect()
    }
}

/// LBKPIECE1: the [`Planner`] registered as `lbkpiece`.
pub(crate) struct LbKpiece;

impl Planner for LbKpiece {
    /// None, as OMPL's: a tree grows from the goal instead.
    const GOAL_BIAS: f64 = 0.0;

    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        // The goal tree's roots: the goal state, or every valid one of several.
        let mut roots = vec![];
        for g in ctx.goal_states.clone() {
            if ctx.valid(&g) {
                roots.push(g);
            }
        }
        if roots.is_empty() {
            return Err(Error::invalid(
                "goal",
                format!("{:?}", problem.goal),
                "LBKPIECE1 roots a tree at the goal state(s), which are in collision",
            ));
        }
        let d = ctx.space.dim();
        let proj = Projection::new(&ctx.space);
        let topo = ctx.space.topology();
        let near = NearBox::new(&ctx.space);
        let walked = prefix_walked(ctx, &topo);
        let mut lz = Lazy {
            d,
            states: vec![],
            motions: vec![],
            grids: [Grid::new(proj.dim()), Grid::new(proj.dim())],
            proj: &proj,
            iterations: [1.0, 1.0],
            live: 0,
            symmetric: ctx.space.is_symmetric(),
            walked,
            chain_buf: vec![],
            from: vec![],
            to: vec![],
        };
        lz.add(&problem.start, None, 0, true);
        for g in &roots {
            lz.add(g, None, 1, true);
        }
        let mut found = None;
        if problem.start == problem.goal {
            found = Some(vec![problem.start.clone(), problem.goal.clone()]);
        }
        let region = problem.goal_tolerance > 0.0;
        let (mut x, mut last, mut from) = (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
        let mut t = 1;
        while found.is_none() && ctx.room_for(lz.live) && ctx.next_iteration() {
            t = 1 - t;
            lz.iterations[t] += 1.0;
            let u = ctx.unit();
            let cell = lz.grids[t].select(u, BORDER_FRACTION);
            let n = lz.grids[t].cells[cell].motions.len();
            let existing = lz.grids[t].cells[cell].motions[half_normal_index(ctx, n)];
            from.copy_from_slice(lz.state(existing));
            if t == 0 && ctx.goal_bias > 0.0 && ctx.unit() < ctx.goal_bias && ctx.sample_goal(problem, &mut x)
            {
            } else {
                sample_near(ctx, near.as_ref(), &from, &mut x);
            }
            let m = lz.add(&x, Some(existing), t, false);
            if region && t == 0 && problem.in_goal(&x) && lz.path_valid(ctx, m, &mut last) {
                found = Some(lz.states_of(&lz.chain(m)));
                break;
            }
            if !lz.motions[m].alive {
                continue;
            }
            let Some(ocell) = lz.grids[1 - t].cell_at(&lz.motions[m].key) else { continue };
            let others = &lz.grids[1 - t].cells[ocell].motions;
            let other = others[((ctx.unit() * others.len() as f64) as usize).min(others.len() - 1)];
            let q = lz.state(other).to_vec();
            let connect = lz.add(&q, Some(m), t, false);
            if lz.path_valid(ctx, connect, &mut last) && lz.path_valid(ctx, other, &mut last) {
                // root_t … m, then other … root_(1 − t) (`connect` is `other`'s twin).
                let mut path = lz.states_of(&lz.chain(m));
                let mut rest = lz.states_of(&lz.chain(other));
                rest.reverse();
                path.extend(rest);
                if t == 1 {
                    path.reverse();
                }
                found = Some(path);
            }
        }
        let mut index = vec![usize::MAX; lz.motions.len()];
        let mut data = PlannerData::default();
        for i in (0..lz.motions.len()).filter(|&i| lz.motions[i].alive) {
            index[i] = data.vertices.len() / d.max(1);
            data.vertices.extend_from_slice(lz.state(i));
        }
        for (i, mo) in lz.motions.iter().enumerate().filter(|(_, mo)| mo.alive) {
            if let Some(p) = mo.parent {
                data.edges.push([index[p], index[i]]);
            }
        }
        Ok(Outcome { path: found, data, nn: "none" })
    }
}
