//! Path post-processing for [`super::plan`]: length, re-interpolation, and the default
//! simplification — [`super::Path::simplify_max`] (OMPL's `simplifySolution`) validated by
//! the planner's own motion checks (discrete or certified, counted in the result's checks).
//! Cost: that of `simplify_max`, O(n) motion checks per step for n states (see `path`).

use super::ctx::Ctx;
use super::path::{Path, PathValidator};
use crate::local::Known;
use crate::sample::AnyEngine;
use crate::space::Space;

/// Mixed into the seed of the simplifier's own engine (decorrelated from the planner's).
const SIMPLIFY_SEED_MIX: u64 = 0xD1B5_4A32_D192_ED03;

/// Sum of the distances between consecutive states.
pub fn path_length<S: Space + ?Sized>(space: &S, path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum()
}

/// The path with states inserted so that consecutive states are at most `step` apart
/// (along each segment's geodesic); waypoints are kept.
pub fn interpolate_path<S: Space + ?Sized>(space: &S, path: &[Vec<f64>], step: f64) -> Vec<Vec<f64>> {
    let Some(first) = path.first() else { return vec![] };
    let mut out = vec![first.clone()];
    for w in path.windows(2) {
        let d = space.distance(&w[0], &w[1]);
        let n = if step > 0.0 { ((d / step).ceil() as usize).clamp(1, 1 << 20) } else { 1 };
        for i in 1..n {
            let mut q = vec![0.0; w[0].len()];
            space.interpolate(&w[0], &w[1], i as f64 / n as f64, &mut q);
            out.push(q);
        }
        out.push(w[1].clone());
    }
    out
}

/// The planner's context as a [`PathValidator`]: its state checker and its motion checks.
struct CtxValidator<'c, 'o, S: Space + Clone, V> {
    ctx: &'c mut Ctx<'o, S, V>,
}

impl<S: Space + Clone, V: FnMut(&[f64]) -> bool> PathValidator for CtxValidator<'_, '_, S, V> {
    fn state(&mut self, q: &[f64]) -> bool {
        self.ctx.valid(q)
    }

    fn motion(&mut self, a: &[f64], b: &[f64], known: Known) -> bool {
        self.ctx.motion_known(a, b, known)
    }
}

/// Shortens a valid path as [`Path::simplify`] does, with the planner's validation, in the
/// time the planner left of its limit: the time limit holds with `simplify` on. Every step
/// runs once at least, but a motion checked past the deadline counts as invalid (its
/// shortcut is not taken), so a late path is simplified less, never made invalid. The
/// result starts and ends at the same states and is never longer. Without a time limit
/// this is [`Path::simplify_max`] (OMPL's `simplifySolution`).
pub(crate) fn shortcut<S: Space + Clone, V: FnMut(&[f64]) -> bool>(
    ctx: &mut Ctx<'_, S, V>,
    path: Vec<Vec<f64>>,
) -> Vec<Vec<f64>> {
    let Ok(deadline) = ctx.begin_post_processing() else { return path };
    let Ok(mut p) = Path::from_states(ctx.space.clone(), &path) else { return path };
    let mut rng = AnyEngine::from_kind(ctx.opts.rng, ctx.opts.seed ^ SIMPLIFY_SEED_MIX);
    p.simplify(&mut CtxValidator { ctx: &mut *ctx }, &mut rng, deadline);
    p.to_states()
}
