//! What happens to a planner's result before [`super::plan`] returns it: the path is
//! shortened by shortcutting (when asked), re-interpolated at the validation resolution (when
//! asked), re-checked end to end by the motion validator (a path it rejects is an error,
//! never a result), and the statistics are filled in. Cost: the shortcutting's O(n) motion
//! checks per pass for n waypoints, then one motion check per segment.

use super::ctx::Ctx;
use super::{simplify, Outcome, PlanResult, Problem};
use crate::space::Space;
use crate::{Error, Result};

/// Simplifies, re-interpolates and re-checks the path of `out`, and fills in the statistics.
pub(crate) fn finish<S, V>(mut ctx: Ctx<'_, S, V>, problem: &Problem<S>, out: Outcome) -> Result<PlanResult>
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    let d = ctx.space.dim();
    let mut result = PlanResult {
        solved: false,
        path: vec![],
        dim: d,
        length: f64::INFINITY,
        raw_length: f64::INFINITY,
        time: 0.0,
        iterations: ctx.iterations,
        vertices: out.data.vertices.len() / d.max(1),
        vertex_limit_reached: ctx.vertex_limit_reached,
        checks: 0,
        nn_queries: ctx.nn_queries,
        planner: ctx.opts.planner.name(),
        nn: out.nn,
        validation: if ctx.cert.is_some() {
            super::Validation::Certified
        } else {
            super::Validation::Discrete
        },
        data: out.data,
        cost: ctx.opts.objective.value(ctx.opts.objective.infinite()),
        raw_cost: ctx.opts.objective.value(ctx.opts.objective.infinite()),
        threshold_met: false,
        best_costs: vec![],
    };
    if let Some(mut path) = out.path {
        result.raw_length = simplify::path_length(&ctx.space, &path);
        let raw_cost = ctx.path_cost(&path);
        if ctx.best_costs.is_empty() {
            // A first-solution planner: its one solution, found about now.
            ctx.improved_with(raw_cost, || path.clone());
        }
        if ctx.opts.simplify && path.len() > 2 {
            let shorter = simplify::shortcut(&mut ctx, path.clone());
            // Shortcutting shortens; under another objective it is kept only when the cost
            // does not get worse.
            if ctx.opts.objective.is_length() || ctx.path_cost(&shorter) <= raw_cost {
                path = shorter;
            }
        }
        if ctx.opts.interpolate {
            path = simplify::interpolate_path(&ctx.space, &path, ctx.validator.step());
        }
        let ends_ok = path.first().is_some_and(|s| *s == problem.start)
            && path.last().is_some_and(|g| problem.in_goal(g));
        // The re-check runs to completion: a deadline must not turn a found path into an error.
        ctx.poll_deadline = false;
        let motions_ok = path.windows(2).all(|w| ctx.motion(&w[0], &w[1]));
        if !(ends_ok && motions_ok) {
            return Err(Error::invalid(
                "path",
                ctx.opts.planner.name(),
                "failed its final validity re-check",
            ));
        }
        result.solved = true;
        result.length = simplify::path_length(&ctx.space, &path);
        let o = &ctx.opts.objective;
        result.raw_cost = o.value(raw_cost);
        let cost = if o.is_length() { result.length } else { ctx.path_cost(&path) };
        let o = &ctx.opts.objective;
        result.threshold_met =
            o.satisfies(raw_cost, ctx.opts.cost_threshold) || o.satisfies(cost, ctx.opts.cost_threshold);
        result.cost = ctx.opts.objective.value(cost);
        result.path = path.concat();
    }
    result.best_costs = std::mem::take(&mut ctx.best_costs);
    result.checks = ctx.checks();
    result.time = ctx.elapsed();
    Ok(result)
}
