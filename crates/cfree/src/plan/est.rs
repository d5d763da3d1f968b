//! EST, expansive-space trees (Hsu, Latombe & Motwani 1997), in the form of OMPL's `EST`:
//! each node is weighted 1 / (1 + its neighbours within `range / 3`), a node is drawn with
//! probability proportional to its weight (sparse regions grow), a *valid* state is drawn
//! near it (OMPL's valid-state sampler over `sampleUniformNear`: each coordinate within
//! ±`range`, from the planner's engine, up to [`NEAR_ATTEMPTS`] tries; for spaces with
//! quaternions or opaque metrics a random direction from the sampler and a random distance
//! up to `range`, uniform in volume) or, with probability `goal_bias`, the goal. A drawn
//! state with n > 0 tree nodes within `range / 3` is then **rejected with probability
//! 1 − 1/n** (OMPL's density rejection: without it the tree fills explored regions and
//! grows ~20× the nodes before it crosses a narrow passage); a kept one's motion is checked
//! and the new node's neighbours' weights updated. Weighted draws use a Fenwick tree:
//! O(log n) a draw and an update. Cost per iteration: one to [`NEAR_ATTEMPTS`] state
//! checks, one radius query, one motion check for the states that are kept.

use super::ctx::Ctx;
use super::near::{sample_near, NearBox};
use super::rrt::Tree;
use super::{Outcome, Planner, PlannerData, Problem};
use crate::nn::NearestNeighbors;
use crate::space::Space;
use crate::Result;

/// Tries for a valid state near the drawn node (OMPL's valid-state sampler's default).
pub const NEAR_ATTEMPTS: usize = 100;

/// Prefix sums over node weights (Fenwick 1994).
#[derive(Debug, Default)]
pub(crate) struct Fenwick {
    tree: Vec<f64>,
    w: Vec<f64>,
}

impl Fenwick {
    pub fn push(&mut self, w: f64) {
        // Node j covers (j − lowbit(j), j]: its value is w plus the earlier elements there.
        let j = self.tree.len() + 1;
        let lo = j - (j & j.wrapping_neg());
        let v = w + self.prefix(j - 1) - self.prefix(lo);
        self.tree.push(v);
        self.w.push(w);
    }

    /// Sum of the first `i` weights.
    fn prefix(&self, mut i: usize) -> f64 {
        let mut s = 0.0;
        while i > 0 {
            s += self.tree[i - 1];
            i -= i & i.wrapping_neg();
        }
        s
    }

    pub fn set(&mut self, i: usize, w: f64) {
        let delta = w - self.w[i];
        self.w[i] = w;
        let mut j = i + 1;
        while j <= self.tree.len() {
            self.tree[j - 1] += delta;
            j += j & j.wrapping_neg();
        }
    }

    pub fn total(&self) -> f64 {
        self.w.iter().sum()
    }

    /// The first index whose prefix sum exceeds `x` ∈ [0, total).
    pub fn find(&self, mut x: f64) -> usize {
        let n = self.tree.len();
        let mut pos = 0;
        let mut step = n.next_power_of_two();
        while step > 0 {
            let next = pos + step;
            if next <= n && self.tree[next - 1] <= x {
                pos = next;
                x -= self.tree[next - 1];
            }
            step >>= 1;
        }
        pos.min(n - 1)
    }
}

/// EST: the [`Planner`] registered as `est`.
pub(crate) struct Est;

impl Planner for Est {
    /// OMPL's EST default.
    const GOAL_BIAS: f64 = 0.5;
    const GOAL_REGIONS: bool = true;
    const RESUMES: bool = true;
    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        if ctx.opts.state_sampler.is_some() {
            return Err(crate::Error::invalid(
                "sampler",
                "a user state sampler",
                "est draws its states near tree nodes (OMPL's sampleUniformNear), not from a state sampler",
            ));
        }
        let (mut tree, mut neighbours) = match ctx.take_trees(1) {
            Some(w) => {
                let counts = w.aux.into_iter().next().unwrap_or_default();
                (
                    Tree::from_parts(w.trees.into_iter().next().expect("one tree")),
                    counts.into_iter().map(|c| c as usize).collect(),
                )
            }
            None => (Tree::new(ctx.new_nn(), &problem.start)?, vec![0usize]),
        };
        let mut weights = Fenwick::default();
        for &n in &neighbours {
            weights.push(1.0 / (1.0 + n as f64));
        }
        let radius = ctx.range / 3.0;
        let d = ctx.space.dim();
        let (mut q_new, mut q_from) = (vec![0.0; d], vec![0.0; d]);
        let mut found = problem.in_goal(&problem.start).then_some(0);
        let mut total = weights.total();
        let near = NearBox::new(&ctx.space);
        while found.is_none() && ctx.room_for(tree.len()) && ctx.next_iteration() {
            let pick = weights.find(ctx.unit() * total);
            q_from.copy_from_slice(tree.point(pick));
            let near = if ctx.unit() < ctx.goal_bias && ctx.sample_goal(problem, &mut q_new) {
                ctx.nn_queries += 1;
                tree.nn.within_radius_unsorted(&q_new, radius)?
            } else {
                let mut ok = false;
                for _ in 0..NEAR_ATTEMPTS {
                    sample_near(ctx, near.as_ref(), &q_from, &mut q_new);
                    if ctx.valid(&q_new) {
                        ok = true;
                        break;
                    }
                }
                if !ok {
                    continue;
                }
                // Density rejection: a state with n > 0 neighbours is rejected when u < 1 − 1/n,
                // which needs n > 1/(1 − u): the query stops once it has found more than that
                // (with one to spare, so rounding cannot turn a kept state into a rejected one).
                let u = ctx.unit();
                let max = (1.0 / (1.0 - u)).min(1e15) as usize + 1;
                ctx.nn_queries += 1;
                let Some(near) = tree.nn.within_radius_at_most(&q_new, radius, max)? else {
                    continue;
                };
                if !near.is_empty() && u < 1.0 - 1.0 / near.len() as f64 {
                    continue;
                }
                near
            };
            if !ctx.motion(&q_from, &q_new) {
                continue;
            }
            let id = tree.add(&q_new, pick)?;
            neighbours.push(near.len());
            weights.push(1.0 / (1.0 + near.len() as f64));
            for n in near {
                neighbours[n.id] += 1;
                weights.set(n.id, 1.0 / (1.0 + neighbours[n.id] as f64));
            }
            // Recomputed exactly now and then, so rounding in the running sum cannot drift.
            total = if id % 1024 == 0 { weights.total() } else { weights.tree_total() };
            if problem.in_goal(&q_new) {
                found = Some(id);
            }
        }
        let mut data = PlannerData::default();
        tree.append_to(&mut data);
        let out = Outcome { path: found.map(|id| tree.path_from_root(id)), data, nn: tree.nn.name() };
        ctx.keep_trees(vec![tree.into_parts()], vec![neighbours.iter().map(|&n| n as f64).collect()], 0);
        Ok(out)
    }
}

impl Fenwick {
    /// The total from the tree's prefix sums (O(log n)).
    pub fn tree_total(&self) -> f64 {
        self.prefix(self.tree.len())
    }
}

#[cfg(test)]
mod tests {
    use super::Fenwick;

    #[test]
    fn fenwick_draws_by_weight() {
        let mut f = Fenwick::default();
        let w = [0.5, 2.0, 0.0, 1.5, 1.0];
        for x in w {
            f.push(x);
        }
        f.set(0, 1.0); // weights now 1, 2, 0, 1.5, 1 — total 5.5
        assert!((f.total() - 5.5).abs() < 1e-12 && (f.tree_total() - 5.5).abs() < 1e-12);
        // Boundaries of the cumulative sums 1, 3, 3, 4.5, 5.5.
        for (x, want) in [(0.0, 0), (0.99, 0), (1.0, 1), (2.99, 1), (3.0, 3), (4.49, 3), (4.5, 4), (5.49, 4)]
        {
            assert_eq!(f.find(x), want, "x = {x}");
        }
        // Empirical frequencies follow the weights.
        let mut counts = [0usize; 5];
        for i in 0..55_000 {
            counts[f.find((i as f64 + 0.5) / 10_000.0)] += 1;
        }
        assert_eq!(counts, [10_000, 20_000, 0, 15_000, 10_000]);
    }
}
