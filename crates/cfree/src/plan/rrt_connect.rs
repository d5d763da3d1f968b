//! RRT-Connect: two trees, rooted at the start and the goal, take turns — one extends one
//! step (at most `range`) towards a sample, the other then greedily connects towards the new
//! state until it reaches it or is trapped. A path is reported only after every segment has
//! been re-checked by the motion validator. Cost per iteration: one sample, one nearest
//! query and one motion check per extension step. Same seed, same path (bit for bit).

use crate::local::{steer, MotionValidator};
use crate::nn::{AnyNearestNeighbors, NearestNeighbors};
use crate::sample::{PointSource, SpaceSampler};
use crate::space::Space;
use crate::{Error, Result};

/// Parameters of [`rrt_connect`].
#[derive(Debug, Clone)]
pub struct RrtConnectParams {
    /// Longest extension step; 0 picks 20% of the space's extent (OMPL's default).
    pub range: f64,
    /// Validation resolution as a fraction of the space's extent (OMPL: 0.01).
    pub resolution: f64,
    /// Give up after this many iterations.
    pub max_iterations: usize,
    /// Nearest-neighbour structure: "linear", "kdtree" or "gnat".
    pub nn: String,
}

impl Default for RrtConnectParams {
    fn default() -> Self {
        RrtConnectParams { range: 0.0, resolution: 0.01, max_iterations: 100_000, nn: "kdtree".into() }
    }
}

/// A solved query: the path and the counters that explain its cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The states from start to goal, flat with stride `dim`.
    pub path: Vec<f64>,
    /// Dimension of the states.
    pub dim: usize,
    /// Iterations run.
    pub iterations: usize,
    /// Vertices in both trees.
    pub vertices: usize,
    /// State validity checks (motion validation included).
    pub checks: u64,
    /// Nearest-neighbour queries.
    pub nn_queries: u64,
    /// Path length in the space's metric.
    pub length: f64,
}

struct Tree<S: Space + Clone> {
    nn: AnyNearestNeighbors<S>,
    parent: Vec<usize>,
}

enum Step {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

struct Ctx<'a, S: Space + Clone, V> {
    space: &'a S,
    validator: MotionValidator<S>,
    is_valid: V,
    range: f64,
    nn_queries: u64,
    buf: Vec<f64>,
}

impl<S: Space + Clone, V: FnMut(&[f64]) -> bool> Ctx<'_, S, V> {
    fn extend(&mut self, tree: &mut Tree<S>, target: &[f64]) -> Result<Step> {
        self.nn_queries += 1;
        let near = tree.nn.nearest(target)?.expect("trees are never empty");
        let from = tree.nn.point(near.id).expect("stored").to_vec();
        steer(self.space, &from, target, self.range, &mut self.buf);
        let q = self.buf.clone();
        if !self.validator.check(&from, &q, &mut self.is_valid) {
            return Ok(Step::Trapped);
        }
        let id = tree.nn.add(&q)?;
        tree.parent.push(near.id);
        Ok(if q == target { Step::Reached(id) } else { Step::Advanced(id) })
    }
}

fn chain<S: Space + Clone>(t: &Tree<S>, mut id: usize, out: &mut Vec<Vec<f64>>) {
    loop {
        out.push(t.nn.point(id).expect("stored").to_vec());
        if id == 0 {
            break;
        }
        id = t.parent[id];
    }
}

/// Plans from `start` to `goal` in `space`, drawing samples from `source`; `is_valid` says
/// whether a state is collision-free. `Ok(None)` when no path was found within the limit.
pub fn rrt_connect<S, P, V>(
    space: S,
    source: P,
    start: &[f64],
    goal: &[f64],
    mut is_valid: V,
    params: &RrtConnectParams,
) -> Result<Option<Solution>>
where
    S: Space + Clone,
    P: PointSource,
    V: FnMut(&[f64]) -> bool,
{
    space.check(start).map_err(|e| Error::invalid("start", format!("{start:?}"), e.to_string()))?;
    space.check(goal).map_err(|e| Error::invalid("goal", format!("{goal:?}"), e.to_string()))?;
    if !is_valid(start) {
        return Err(Error::invalid("start", format!("{start:?}"), "the start state is in collision"));
    }
    if !is_valid(goal) {
        return Err(Error::invalid("goal", format!("{goal:?}"), "the goal state is in collision"));
    }
    if !(params.range >= 0.0 && params.range.is_finite()) {
        return Err(Error::invalid("range", params.range, "must be finite and ≥ 0"));
    }
    let range = if params.range > 0.0 { params.range } else { 0.2 * space.max_extent() };
    let validator = MotionValidator::new(space.clone(), params.resolution)?;
    let mut sampler = SpaceSampler::new(space.clone(), source)?;
    let mut trees = [
        Tree { nn: AnyNearestNeighbors::new(&params.nn, space.clone())?, parent: vec![0] },
        Tree { nn: AnyNearestNeighbors::new(&params.nn, space.clone())?, parent: vec![0] },
    ];
    trees[0].nn.add(start)?;
    trees[1].nn.add(goal)?;
    let d = space.dim();
    let mut ctx =
        Ctx { space: &space, validator, is_valid: &mut is_valid, range, nn_queries: 0, buf: vec![0.0; d] };
    let mut q_rand = vec![0.0; d];
    for it in 0..params.max_iterations {
        let (a, b) = if it % 2 == 0 { (0, 1) } else { (1, 0) };
        sampler.sample(&mut q_rand);
        let new_id = match ctx.extend(&mut trees[a], &q_rand)? {
            Step::Trapped => continue,
            Step::Advanced(id) | Step::Reached(id) => id,
        };
        let q_new = trees[a].nn.point(new_id).expect("stored").to_vec();
        loop {
            match ctx.extend(&mut trees[b], &q_new)? {
                Step::Trapped => break,
                Step::Advanced(_) => continue,
                Step::Reached(id_b) => {
                    // Path: root_a … q_new, then q_new's twin's parents … root_b.
                    let (mut pa, mut pb) = (vec![], vec![]);
                    chain(&trees[a], new_id, &mut pa);
                    chain(&trees[b], trees[b].parent[id_b], &mut pb);
                    pa.reverse();
                    pa.extend(pb);
                    if a == 1 {
                        pa.reverse();
                    }
                    for w in pa.windows(2) {
                        if !ctx.validator.check(&w[0], &w[1], &mut ctx.is_valid) {
                            return Err(Error::invalid(
                                "path",
                                "a segment",
                                "failed its final validity re-check",
                            ));
                        }
                    }
                    let length = pa.windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
                    return Ok(Some(Solution {
                        path: pa.concat(),
                        dim: d,
                        iterations: it + 1,
                        vertices: trees[0].nn.len() + trees[1].nn.len(),
                        checks: ctx.validator.checks() + 2,
                        nn_queries: ctx.nn_queries,
                        length,
                    }));
                }
            }
        }
    }
    Ok(None)
}
