//! KPIECE1 (Şucan & Kavraki 2009), in the form of OMPL's geometric `KPIECE1`, OMPL's default
//! planner for geometric problems. A grid is laid over a low-dimensional projection of the
//! state ([`Projection`]: 20 cells across each projected coordinate's bounds, as OMPL's
//! default projections). A cell with all its 2k axis neighbours present is *interior*, else
//! *exterior*; each iteration picks the most important exterior cell with probability
//! max(0.9, the exterior fraction) ([`BORDER_FRACTION`]), else the most important interior
//! one (importance = score / ((neighbours + 1) · coverage · selections)), a motion in it
//! (half-normal over the cell's motions, favouring recent ones), and a state near it (each
//! coordinate within ±`range` times its part's share of the metric, inside the bounds:
//! [`NearBox`]; the goal itself with probability `goal_bias`, 0.05). The
//! motion is walked at the validation resolution; when it collides, the valid part is kept
//! if it is more than [`MIN_VALID_PATH_FRACTION`] of it (0.2), and a failed expansion
//! multiplies the cell's score by [`FAILED_EXPANSION_SCORE_FACTOR`] (0.5). A new cell's score
//! is (1 + ln iteration) / (1 + its distance to the goal). Stops at the first state in the
//! goal region.
//!
//! Cost per iteration: one heap top, one near sample ([`NearBox`]: OMPL's compound
//! `sampleUniformNear`), one motion walk (a partial motion's kept part is validated again only
//! where the walk does not validate it: [`keep_motion`]'s rule), one hash lookup and
//! O(log cells) heap updates; no nearest-neighbour queries at all (`nn` is not used).
//! Memory: the motions and one entry per cell. The grid is in `kpiece_grid`.

use super::ctx::Ctx;
use super::kpiece_grid::{Grid, Projection};
use super::near::{sample_near, NearBox};
use super::{Outcome, Planner, PlannerData, Problem};
use crate::local::Known;
use crate::space::{Space, Topology};
use crate::Result;

/// Least fraction of exterior-cell selections (OMPL's `border_fraction`).
pub const BORDER_FRACTION: f64 = 0.9;
/// Score factor of a cell whose expansion failed (OMPL's `failed_expansion_score_factor`).
pub const FAILED_EXPANSION_SCORE_FACTOR: f64 = 0.5;
/// Valid fraction of a colliding motion above which its valid part is kept (OMPL's
/// `min_valid_path_fraction`).
pub const MIN_VALID_PATH_FRACTION: f64 = 0.2;

/// A standard normal from two uniforms of the planner's engine (Box–Muller).
fn gaussian<S: Space + Clone, V: FnMut(&[f64]) -> bool>(ctx: &mut Ctx<'_, S, V>) -> f64 {
    let u1 = 1.0 - ctx.unit();
    let u2 = ctx.unit();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// OMPL's `halfNormalInt(0, n − 1)`: an index in [0, n) drawn from a half-normal peaked at
/// n − 1 (σ = n / 3), so that recent motions of a cell are expanded most.
pub(crate) fn half_normal_index<S: Space + Clone, V: FnMut(&[f64]) -> bool>(
    ctx: &mut Ctx<'_, S, V>,
    n: usize,
) -> usize {
    let mean = n as f64;
    let mut v = mean + gaussian(ctx) * mean / 3.0;
    if v > mean {
        v = 2.0 * mean - v;
    }
    let r = v.clamp(0.0, mean);
    (r as usize).min(n - 1)
}

/// How much of the motion `from` → `to` to keep: `Some(true)` all of it, `Some(false)` its
/// valid part (written to `last`, more than `min_fraction` of it), `None` nothing.
///
/// The valid part is `Ctx::last_valid`'s walk from `from`: states j/n of the way, n the
/// motion's segment count at the validation resolution, all valid up to `last` at k/n.
/// Whether that walk validates the motion `from` → `last` (the rule, `prefix_walked`):
/// - **discrete validation, a space whose topology has no opaque part** (real vectors,
///   angles, quaternions and their products): interpolation is the library's geodesic and the
///   extent fraction scales linearly along it, so `from` → `last` is the walked prefix and
///   its own segment count is ⌈k·x/n⌉ = k (x ∈ (n − 1, n] the motion's fractional count): the
///   motion validator — and the final re-check of a path — would test the very states the
///   walk tested (up to rounding). `last` is kept without a second walk, as OMPL does; the
///   second walk was up to half of KPIECE1's checks.
/// - **an opaque space** (car spaces, user spaces): its interpolation `from` → `last` need
///   not follow the walked curve, so the kept part is validated again by the configured
///   validator.
/// - **certified validation**: the whole motion is certified first; a partial one is
///   certified again from `from` to `last` (the walk only checked states), so a kept motion
///   stays certified.
pub(crate) fn keep_motion<S, V>(
    ctx: &mut Ctx<'_, S, V>,
    from: &[f64],
    to: &[f64],
    last: &mut [f64],
    min_fraction: f64,
    prefix_walked: bool,
) -> Option<bool>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let t = if ctx.cert.is_some() {
        if ctx.motion(from, to) {
            return Some(true);
        }
        if ctx.out_of_time() {
            return None;
        }
        ctx.last_valid(from, to, last).1
    } else {
        let (ok, t) = ctx.last_valid(from, to, last);
        if ok {
            return Some(true);
        }
        if prefix_walked {
            return (t > min_fraction).then_some(false);
        }
        t
    };
    (t > min_fraction && ctx.motion_known(from, last, Known::Both)).then_some(false)
}

/// Whether [`keep_motion`] may keep a walked prefix unchecked (its rule): discrete
/// validation over a space with no opaque part.
pub(crate) fn prefix_walked<S, V>(ctx: &Ctx<'_, S, V>, topo: &Topology) -> bool
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    ctx.cert.is_none() && !topo.has_opaque()
}

/// KPIECE1: the [`Planner`] registered as `kpiece`.
pub(crate) struct Kpiece;

impl Planner for Kpiece {
    const GOAL_REGIONS: bool = true;
    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let d = ctx.space.dim();
        let proj = Projection::new(&ctx.space);
        let topo = ctx.space.topology();
        let near = NearBox::new(&ctx.space);
        let walked = prefix_walked(ctx, &topo);
        let mut grid = Grid::new(proj.dim());
        let mut states: Vec<f64> = problem.start.clone();
        let mut parent = vec![0usize];
        grid.add_motion(proj.key(&problem.start), 0, 1.0, 1.0);
        let mut found = problem.in_goal(&problem.start).then_some(0);
        let (mut x, mut last, mut from) = (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
        while found.is_none() && ctx.room_for(parent.len()) && ctx.next_iteration() {
            let iteration = ctx.iterations as f64 + 1.0;
            let u = ctx.unit();
            let cell = grid.select(u, BORDER_FRACTION);
            let n = grid.cells[cell].motions.len();
            let existing = grid.cells[cell].motions[half_normal_index(ctx, n)];
            from.copy_from_slice(&states[existing * d..(existing + 1) * d]);
            // A goal state (the goal's samples) with probability goal_bias, when the goal can
            // be sampled; else a state near the chosen motion's.
            if !(ctx.unit() < ctx.goal_bias && ctx.sample_goal(problem, &mut x)) {
                sample_near(ctx, near.as_ref(), &from, &mut x);
            }
            let kept = match keep_motion(ctx, &from, &x, &mut last, MIN_VALID_PATH_FRACTION, walked) {
                Some(true) => &x,
                Some(false) => &last,
                None => {
                    grid.cells[cell].score *= FAILED_EXPANSION_SCORE_FACTOR;
                    grid.update(cell);
                    continue;
                }
            };
            let id = parent.len();
            states.extend_from_slice(kept);
            parent.push(existing);
            let dist = problem.goal_distance(kept).unwrap_or(1.0);
            grid.add_motion(proj.key(kept), id, iteration, dist);
            if problem.in_goal(kept) {
                found = Some(id);
            }
            grid.update(cell);
        }
        let mut data = PlannerData { vertices: states, edges: vec![] };
        data.edges.extend((1..parent.len()).map(|i| [parent[i], i]));
        let path = found.map(|mut id| {
            let mut p = vec![data.vertices[id * d..(id + 1) * d].to_vec()];
            while id != 0 {
                id = parent[id];
                p.push(data.vertices[id * d..(id + 1) * d].to_vec());
            }
            p.reverse();
            p
        });
        Ok(Outcome { path, data, nn: "none" })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::local::MotionValidator;
    use crate::plan::{plan, PlanOptions};
    use crate::space::{Compound, Metric, RealVector, Se2, So2};

    /// OMPL's compound shares: SE(2)'s position 2/3 and angle 1/3 of the range, both for
    /// cfree's default SE(2) metric and for OMPL's (p = 1, weights 1 and 0.5); a real vector
    /// all of it.
    #[test]
    fn near_box_shares_follow_the_metric_weights() {
        let se2 = NearBox::new(&Se2::new(&[-1.0, -2.0], &[1.0, 2.0]).unwrap()).unwrap();
        let ompl = Compound::new(
            vec![
                (Box::new(RealVector::new(&[-1.0, -2.0], &[1.0, 2.0], 2.0).unwrap()), 1.0),
                (Box::new(So2), 0.5),
            ],
            1.0,
        )
        .unwrap();
        let ompl = NearBox::new(&ompl).unwrap();
        for b in [&se2, &ompl] {
            for (s, want) in b.share.iter().zip([2.0 / 3.0, 2.0 / 3.0, 1.0 / 3.0]) {
                assert!((s - want).abs() < 1e-12, "{:?}", b.share);
            }
            assert_eq!((b.lo[..2].to_vec(), b.hi[..2].to_vec()), (vec![-1.0, -2.0], vec![1.0, 2.0]));
            assert!(b.lo[2] == f64::NEG_INFINITY && b.hi[2] == f64::INFINITY, "angles wrap");
        }
        assert_eq!(NearBox::new(&RealVector::unit_cube(3).unwrap()).unwrap().share, vec![1.0; 3]);
    }

    /// Near samples are uniform over the box ∩ the bounds, never clamped onto a bound: from a
    /// centre by a wall, none lands on the bound and their mean is the clipped interval's
    /// middle (clamping put ~a third of them on the bound, invalid states the lazy planner grew
    /// from).
    #[test]
    fn near_samples_stay_inside_the_bounds_uniformly() {
        let b = NearBox::new(&Se2::new(&[0.0, 0.0], &[1.0, 1.0]).unwrap()).unwrap();
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let mut unit = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let range = 0.45;
        let (h, ht) = (range * 2.0 / 3.0, range / 3.0);
        let mut out = [0.0; 3];
        for _ in 0..200 {
            let c = [unit(), unit(), 6.0 * unit() - 3.0];
            let (lo, hi) = ((c[0] - h).max(0.0), (c[0] + h).min(1.0));
            let mut mean = 0.0;
            for _ in 0..50 {
                b.sample(range, &mut unit, &c, &mut out);
                assert!(
                    out[0] >= lo
                        && out[0] <= hi
                        && out[1] >= (c[1] - h).max(0.0)
                        && out[1] <= (c[1] + h).min(1.0)
                );
                assert!(
                    out[0] != 0.0 && out[0] != 1.0 && out[1] != 0.0 && out[1] != 1.0,
                    "{out:?} on a bound"
                );
                assert!((out[2] - c[2]).abs() <= ht, "angle step {} > {ht}", (out[2] - c[2]).abs());
                mean += out[0] / 50.0;
            }
            // 50 uniform draws: the mean's standard deviation is width / √600 ≤ 0.025.
            assert!((mean - (lo + hi) / 2.0).abs() < 0.1, "mean {mean} of [{lo}, {hi}]");
        }
    }

    /// Under discrete validation a colliding motion's walked prefix is kept unchecked
    /// ([`keep_motion`]'s rule): every tree edge still passes an independent motion validator
    /// at the same resolution, the final re-check's oracle (its states are the walked ones).
    #[test]
    fn kept_prefixes_pass_an_independent_discrete_check() {
        let scene = crate::scene::Scene::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/narrow_passage.toml"
        ))
        .unwrap();
        let problem = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
        let validator = MotionValidator::new(scene.space.clone(), PlanOptions::default().resolution).unwrap();
        let d = scene.space.dim();
        for seed in 0..2 {
            let o = PlanOptions {
                planner: "kpiece".parse().unwrap(),
                seed,
                max_iterations: 2_000,
                ..Default::default()
            };
            let r = plan(&problem, |q| scene.is_valid(q), &o).unwrap();
            let v: Vec<&[f64]> = r.data.vertices.chunks_exact(d).collect();
            assert!(r.data.edges.len() > 500);
            for &[a, b] in &r.data.edges {
                assert!(
                    validator.check_known(v[a], v[b], Known::Both, &mut |q| scene.is_valid(q)),
                    "seed {seed}: edge {:?} → {:?} collides",
                    v[a],
                    v[b]
                );
            }
        }
    }
}
