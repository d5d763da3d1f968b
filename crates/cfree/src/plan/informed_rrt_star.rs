//! Informed RRT* (Gammell, Srinivasa & Barfoot 2014), as OMPL's `InformedRRTstar`: RRT*
//! ([`super::rrt_star::solve_star`]) whose samples, once a solution of cost c_best exists,
//! come only from the informed set — the states that could lie on a better path.
//!
//! - Path length over R^n with the Euclidean norm (OMPL's `PathLengthDirectInfSampler`):
//!   the informed set is the prolate hyperspheroid with foci start and goal and transverse
//!   diameter c_best (+ the goal tolerance, so that paths ending anywhere in the goal ball
//!   are covered), sampled directly: a uniform point of the unit n-ball (Gaussian direction,
//!   radius u^{1/n}), scaled by the radii (c/2, √(c² − c_min²)/2, …), turned by the
//!   Householder reflection that maps the first axis onto the start → goal direction, and
//!   moved to the foci's midpoint; points outside the bounds are redrawn (up to 100 tries).
//!   While the spheroid is larger than the bounding box, the box is sampled as RRT* does.
//! - Any other space or objective (OMPL's `RejectionInfSampler`): samples of the configured
//!   source whose admissible estimate h(start, x) + h(x, goal)
//!   ([`super::Objective::heuristic`]) is not below c_best are rejected, up to 100 a
//!   iteration (the iteration is then skipped). Objectives without a heuristic (the
//!   clearance integrals, max-min clearance) reject nothing: then this is RRT*.
//!
//! As OMPL's InformedRRTstar (`setTreePruning(true)`, `setAdmissibleCostToCome(true)`), the
//! tree is pruned of the nodes that cannot improve the solution whenever the best cost has
//! improved by 5% since the last pruning (`rrt_star::prune`): with one goal state and an
//! additive objective (the same rule as the informed set's; a resumed search prunes at its
//! first improvement). New-state rejection stays off, as OMPL's InformedRRTstar sets it.
//! Cost per iteration: RRT*'s, plus O(n) per direct sample (a few draws when the spheroid
//! is cut by the bounds) or up to 100 heuristic evaluations when rejecting; each pruning
//! one heuristic a node and a rebuild of the nearest-neighbour structure.

use super::ctx::Ctx;
use super::rrt_star::{solve_star, SolutionHeuristic};
use super::{GoalRegion, Outcome, Planner, Problem};
use crate::space::{Norm, Space, Topology};
use crate::Result;

/// Samples tried per iteration before it is skipped (OMPL's `numSampleAttempts_`).
const ATTEMPTS: usize = 100;

/// Informed RRT*: the [`Planner`] registered as `informedrrtstar`.
pub(crate) struct InformedRrtStar;

impl Planner for InformedRrtStar {
    const OPTIMIZES: bool = true;
    const RESUMES: bool = true;

    fn solve<S, V>(ctx: &mut Ctx<'_, S, V>, problem: &Problem<S>) -> Result<Outcome>
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let obj = ctx.opts.objective.clone();
        let d = ctx.space.dim();
        let euclidean = matches!(ctx.space.topology(), Topology::Real { norm: Norm::L2, .. })
            && ctx.space.unit_dim() == d;
        // The informed set is that of one goal state; with several, or a region, every sample
        // is kept (plain RRT*).
        let one_goal = ctx.goal_states.len() == 1 && !matches!(problem.goal_region, GoalRegion::Predicate(_));
        let direct = (obj.is_length() && euclidean && one_goal)
            .then(|| Spheroid::new(&ctx.space, &problem.start, &problem.goal));
        let tol = problem.goal_tolerance;
        let (start, goal) = (problem.start.clone(), problem.goal.clone());
        let space = ctx.space.clone();
        // h(start, x) combined with h(x, goal), the latter less the goal tolerance (a lower
        // bound for paths ending anywhere in the goal ball; with a tolerance, only length's
        // is known).
        let h_obj = obj.clone();
        let heuristic = move |q: &[f64]| {
            let to_go = if h_obj.is_length() {
                (space.distance(q, &goal) - tol).max(0.0)
            } else if tol == 0.0 {
                h_obj.heuristic(&space, q, &goal)
            } else {
                h_obj.identity()
            };
            h_obj.combine(h_obj.heuristic(&space, &start, q), to_go)
        };
        let mut tmp = vec![0.0; d];
        let sampler = &mut |ctx: &mut Ctx<'_, S, V>, best: f64, q: &mut [f64]| {
            if !best.is_finite() || !one_goal {
                ctx.sample(q);
                return true;
            }
            if let Some(phs) = &direct {
                if phs.sample(ctx, best + tol, q, &mut tmp) {
                    return true;
                }
                ctx.sample(q);
                return true;
            }
            for _ in 0..ATTEMPTS {
                ctx.sample(q);
                if heuristic(q) < best {
                    return true;
                }
            }
            false
        };
        // Pruning needs the informed set of one goal state, and an additive objective (the
        // max-combined ones have no heuristic).
        let prune = one_goal && obj.is_additive();
        solve_star(ctx, problem, sampler, prune.then_some(&heuristic as &SolutionHeuristic<'_>))
    }
}

/// The prolate hyperspheroid of start and goal in R^n (shared with AORRTC).
pub(crate) struct Spheroid {
    centre: Vec<f64>,
    /// Unit start → goal direction.
    axis: Vec<f64>,
    c_min: f64,
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl Spheroid {
    pub(crate) fn new<S: Space>(space: &S, start: &[f64], goal: &[f64]) -> Self {
        let d = start.len();
        let (mut lower, mut upper) = (vec![0.0; d], vec![0.0; d]);
        space.map_unit(&vec![0.0; d], &mut lower);
        space.map_unit(&vec![1.0; d], &mut upper);
        let c_min = start.iter().zip(goal).map(|(a, b)| (b - a) * (b - a)).sum::<f64>().sqrt();
        let axis = if c_min > 0.0 {
            start.iter().zip(goal).map(|(a, b)| (b - a) / c_min).collect()
        } else {
            let mut e = vec![0.0; d];
            e[0] = 1.0;
            e
        };
        let centre = start.iter().zip(goal).map(|(a, b)| 0.5 * (a + b)).collect();
        Spheroid { centre, axis, c_min, lower, upper }
    }

    /// A uniform sample of the spheroid of transverse diameter `c` within the bounds into
    /// `q`; false when it is larger than the box (sample the box instead) or every try fell
    /// outside the bounds.
    pub(crate) fn sample<S, V>(&self, ctx: &mut Ctx<'_, S, V>, c: f64, q: &mut [f64], x: &mut [f64]) -> bool
    where
        S: Space + Clone,
        V: FnMut(&[f64]) -> bool,
    {
        let d = q.len();
        let r1 = 0.5 * c;
        let r2 = 0.5 * (c * c - self.c_min * self.c_min).max(0.0).sqrt();
        // Volumes: unit-ball volume · r1 · r2^(d−1) against the box's.
        let ball = std::f64::consts::PI.powf(d as f64 / 2.0) / gamma_half(d + 2);
        let phs = ball * r1 * r2.powi(d as i32 - 1);
        let boxv: f64 = self.lower.iter().zip(&self.upper).map(|(l, u)| u - l).product();
        if phs.partial_cmp(&boxv) != Some(std::cmp::Ordering::Less) {
            return false;
        }
        for _ in 0..ATTEMPTS {
            // A uniform point of the unit ball.
            let mut norm2 = 0.0;
            for xi in x.iter_mut() {
                *xi = gaussian(ctx);
                norm2 += *xi * *xi;
            }
            let radius = ctx.unit().powf(1.0 / d as f64) / norm2.sqrt().max(f64::MIN_POSITIVE);
            for (i, xi) in x.iter_mut().enumerate() {
                *xi *= radius * if i == 0 { r1 } else { r2 };
            }
            // Householder: H e1 = axis, H = I − 2 v vᵀ / (vᵀ v), v = e1 − axis.
            let mut vv = 0.0;
            let mut vx = 0.0;
            for i in 0..d {
                let vi = if i == 0 { 1.0 } else { 0.0 } - self.axis[i];
                vv += vi * vi;
                vx += vi * x[i];
            }
            for i in 0..d {
                let vi = if i == 0 { 1.0 } else { 0.0 } - self.axis[i];
                let hx = if vv > 1e-300 { x[i] - 2.0 * vi * vx / vv } else { x[i] };
                q[i] = self.centre[i] + hx;
            }
            if ctx.space.satisfies_bounds(q) {
                ctx.drawn += 1;
                return true;
            }
        }
        false
    }
}

/// Γ(k / 2).
fn gamma_half(k: usize) -> f64 {
    // Γ(1/2) = √π, Γ(1) = 1, Γ(x + 1) = x Γ(x).
    let (mut g, mut x) = if k.is_multiple_of(2) { (1.0, 1.0) } else { (std::f64::consts::PI.sqrt(), 0.5) };
    while x < k as f64 / 2.0 {
        g *= x;
        x += 1.0;
    }
    g
}

/// A standard normal draw from the planner's engine (Box–Muller).
fn gaussian<S: Space + Clone, V: FnMut(&[f64]) -> bool>(ctx: &mut Ctx<'_, S, V>) -> f64 {
    let u1 = 1.0 - ctx.unit();
    let u2 = ctx.unit();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::gamma_half;

    #[test]
    fn gamma_half_matches_known_values() {
        let pi = std::f64::consts::PI;
        for (k, g) in
            [(1, pi.sqrt()), (2, 1.0), (3, 0.5 * pi.sqrt()), (4, 1.0), (5, 0.75 * pi.sqrt()), (6, 2.0)]
        {
            assert!((gamma_half(k) - g).abs() < 1e-12, "{k}");
        }
        // The unit-disc area and the unit-ball volume.
        assert!((pi / gamma_half(4) - pi).abs() < 1e-12);
        assert!((pi.powf(1.5) / gamma_half(5) - 4.0 / 3.0 * pi).abs() < 1e-12);
    }
}
