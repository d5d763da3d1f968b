//! Optimisation objectives: what the optimising planners (RRT*, Informed RRT*, PRM*)
//! minimise, what every [`super::PlanResult`] reports as the path's cost, and the cost
//! threshold that stops an optimising planner early ([`super::PlanOptions::cost_threshold`]).
//!
//! Each objective is defined as OMPL 2.0's counterpart, so costs compare one to one:
//!
//! | [`Objective`] | name | OMPL | motion cost a → b |
//! |---|---|---|---|
//! | `PathLength` (default) | `length` | `PathLengthOptimizationObjective` | ρ(a, b) |
//! | `Clearance` | `clearance` | the OptimalPlanning demo's `ClearanceObjective` (a `StateCostIntegralObjective` with interpolation) | trapezoidal integral of c(q) = 1 / (clearance(q) + `f64::MIN_POSITIVE`) over n segments |
//! | `MaxMinClearance` | `maxminclearance` | `MaximizeMinClearanceObjective` (a `MinimaxObjective`) | the least clearance of the n + 1 states; costs combine by `min`, larger is better |
//! | `MechanicalWork` | `work` | `MechanicalWorkOptimizationObjective` | max(U(b) − U(a), 0) + w · ρ(a, b), w = 1e-5 |
//! | `StateCost` | `statecost` | `StateCostIntegralObjective(si, true)` with a user `stateCost` | trapezoidal integral of the user's c(q) over n segments |
//! | `Weighted` | `weighted` | `MultiOptimizationObjective` | Σ w_i · motion cost_i |
//!
//! n is OMPL's `validSegmentCount`: ⌈[`Space::extent_fraction`]`(a, b)` / resolution⌉ (at
//! least 1), the count the discrete motion validator uses. The trapezoid between
//! consecutive states x, y is ½ ρ(x, y) (c(x) + c(y)), as OMPL's. A path's cost combines its
//! motions' costs from the identity (0; +∞ clearance for `MaxMinClearance`). OMPL's
//! `MechanicalWorkOptimizationObjective` has the state cost 1 everywhere (so only
//! w · length accrues) unless a subclass overrides it: here `potential` plays that part.
//!
//! Costs are handled inside the planners as "internal" numbers where smaller is better and
//! motions combine by `+` (by `max` for `MaxMinClearance`, whose internal cost is −clearance);
//! [`Objective::value`] turns them into OMPL's values, which is what results report.
//!
//! Cost: length is one distance per motion; the integral objectives are n + 1 state costs
//! per motion (clearance: n + 1 clearance queries, far more than a validity check), which the
//! planners pay for every candidate parent and every rewiring they consider.

use crate::space::Space;
use crate::{Error, Result};
use std::sync::Arc;

/// A shared function of a state.
pub type StateFn = Arc<dyn Fn(&[f64]) -> f64 + Send + Sync>;

/// A clearance function borrowed for one evaluation: the exact clearance of a state.
pub type ClearanceFn<'a> = &'a mut dyn FnMut(&[f64]) -> f64;

/// A state cost function c(q) (a user's cost, or a potential for mechanical work).
#[derive(Clone)]
pub struct StateCost(pub StateFn);

impl StateCost {
    /// A state cost around `f`.
    pub fn new(f: impl Fn(&[f64]) -> f64 + Send + Sync + 'static) -> Self {
        StateCost(Arc::new(f))
    }
}

impl std::fmt::Debug for StateCost {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("StateCost")
    }
}

/// OMPL's default path-length weight of `MechanicalWorkOptimizationObjective`.
pub const WORK_LENGTH_WEIGHT: f64 = 1e-5;

/// What a plan optimises (see the module doc for each definition).
#[derive(Debug, Clone, Default)]
pub enum Objective {
    /// Path length in the space's metric (OMPL's default).
    #[default]
    PathLength,
    /// The integral of 1 / (clearance + ε) along the path (needs a clearance query).
    Clearance,
    /// Maximise the least clearance along the path (needs a clearance query).
    MaxMinClearance,
    /// Mechanical work: the rises of a potential U plus `length_weight` × length.
    MechanicalWork {
        /// The potential U (OMPL's overridden `stateCost`); `None` = OMPL's constant 1.
        potential: Option<StateCost>,
        /// The weight of path length (OMPL: 1e-5).
        length_weight: f64,
    },
    /// The integral of a user state cost along the path.
    StateCost(StateCost),
    /// A weighted sum of objectives (OMPL's `MultiOptimizationObjective`).
    Weighted(Vec<(Objective, f64)>),
}

/// The names [`Objective`]'s `FromStr` accepts.
pub const OBJECTIVE_NAMES: [&str; 5] = ["length", "clearance", "maxminclearance", "work", "statecost"];

impl std::str::FromStr for Objective {
    type Err = Error;

    /// `length` (`pathlength`), `clearance` (`pathclearance`), `maxminclearance`
    /// (`maximizeminclearance`), `work` (`mechanicalwork`); read without case, `-` or `_`.
    /// `statecost` needs a function: it is refused here ([`Objective::StateCost`]).
    fn from_str(s: &str) -> Result<Self> {
        Ok(match crate::names::normalize(s).as_str() {
            "length" | "pathlength" => Objective::PathLength,
            "clearance" | "pathclearance" => Objective::Clearance,
            "maxminclearance" | "maximizeminclearance" => Objective::MaxMinClearance,
            "work" | "mechanicalwork" => {
                Objective::MechanicalWork { potential: None, length_weight: WORK_LENGTH_WEIGHT }
            }
            "statecost" | "statecostintegral" => {
                return Err(Error::invalid(
                    "objective",
                    s,
                    "statecost needs a state cost function (Objective::StateCost; Python: state_cost=)",
                ))
            }
            _ => {
                return Err(Error::UnknownName {
                    what: "objective".into(),
                    name: s.into(),
                    expected: OBJECTIVE_NAMES.join(", "),
                })
            }
        })
    }
}

/// What evaluating an objective needs besides the states: the space, the resolution that
/// sets the segment count n, and a clearance function (exact clearance of a state).
pub(crate) struct CostEnv<'a, S> {
    pub space: &'a S,
    pub resolution: f64,
    pub clearance: Option<ClearanceFn<'a>>,
}

impl<S: Space> CostEnv<'_, S> {
    fn clearance(&mut self, q: &[f64]) -> f64 {
        match &mut self.clearance {
            Some(c) => c(q),
            None => f64::NAN,
        }
    }

    /// OMPL's `validSegmentCount`: ⌈extent fraction / resolution⌉, at least 1.
    fn segments(&self, a: &[f64], b: &[f64]) -> usize {
        let x = self.space.extent_fraction(a, b) / self.resolution;
        if x.is_finite() {
            (x.ceil() as usize).max(1)
        } else {
            1
        }
    }
}

impl Objective {
    /// The objective's name (`weighted(1*length + 0.5*clearance)` for a sum).
    pub fn name(&self) -> String {
        match self {
            Objective::PathLength => "length".into(),
            Objective::Clearance => "clearance".into(),
            Objective::MaxMinClearance => "maxminclearance".into(),
            Objective::MechanicalWork { .. } => "work".into(),
            Objective::StateCost(_) => "statecost".into(),
            Objective::Weighted(parts) => {
                let p: Vec<String> = parts.iter().map(|(o, w)| format!("{w}*{}", o.name())).collect();
                format!("weighted({})", p.join(" + "))
            }
        }
    }

    /// Whether this is plain path length (the planners then keep their distance arithmetic).
    pub fn is_length(&self) -> bool {
        matches!(self, Objective::PathLength)
    }

    /// Whether evaluating it needs a clearance query.
    pub fn needs_clearance(&self) -> bool {
        match self {
            Objective::Clearance | Objective::MaxMinClearance => true,
            Objective::Weighted(parts) => parts.iter().any(|(o, _)| o.needs_clearance()),
            _ => false,
        }
    }

    /// Whether costs combine by `+` (all but `MaxMinClearance`, which combines by `min`).
    pub fn is_additive(&self) -> bool {
        !matches!(self, Objective::MaxMinClearance)
    }

    /// `Ok` when [`Objective::is_additive`]; else an error naming the objective, that
    /// `planner` needs costs that add up along the path, and the planners to use `instead`.
    pub fn require_additive(&self, planner: &str, instead: &str) -> crate::Result<()> {
        if self.is_additive() {
            return Ok(());
        }
        Err(crate::Error::invalid(
            "objective",
            self.name(),
            format!(
                "{planner} bounds path costs that add up along the path (use {instead} for maxminclearance)"
            ),
        ))
    }

    /// Checks the objective's numbers: weights finite and ≥ 0, a non-empty sum, and no
    /// `maxminclearance` inside a sum (its costs do not add up: OMPL would add them anyway).
    pub fn validate(&self) -> Result<()> {
        match self {
            Objective::MechanicalWork { length_weight, .. }
                if !(length_weight.is_finite() && *length_weight >= 0.0) =>
            {
                Err(Error::invalid("objective.work.length_weight", length_weight, "must be finite and ≥ 0"))
            }
            Objective::Weighted(parts) => {
                if parts.is_empty() {
                    return Err(Error::invalid(
                        "objective",
                        "weighted([])",
                        "a weighted sum needs at least one objective",
                    ));
                }
                for (o, w) in parts {
                    if !(w.is_finite() && *w >= 0.0) {
                        return Err(Error::invalid(
                            format!("objective weight of {}", o.name()),
                            w,
                            "must be finite and ≥ 0",
                        ));
                    }
                    if !o.is_additive() {
                        return Err(Error::invalid(
                            "objective",
                            self.name(),
                            "maxminclearance cannot be weighted: its costs combine by min, not by sum",
                        ));
                    }
                    o.validate()?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// The identity cost, internal (0; −∞ for `MaxMinClearance`: +∞ clearance).
    pub fn identity(&self) -> f64 {
        if self.is_additive() {
            0.0
        } else {
            f64::NEG_INFINITY
        }
    }

    /// The cost of no solution, internal (+∞).
    pub fn infinite(&self) -> f64 {
        f64::INFINITY
    }

    /// Two internal costs combined (a path's motions in a row).
    pub fn combine(&self, a: f64, b: f64) -> f64 {
        if self.is_additive() {
            a + b
        } else {
            a.max(b)
        }
    }

    /// OMPL's value of an internal cost (what results report).
    pub fn value(&self, internal: f64) -> f64 {
        if self.is_additive() {
            internal
        } else {
            -internal
        }
    }

    /// The internal cost of an OMPL value (a threshold).
    pub fn internal(&self, value: f64) -> f64 {
        self.value(value)
    }

    /// OMPL's state cost c(q), as OMPL defines it (`length`: 0, OMPL's identity; `work`:
    /// the potential, or 1; `maxminclearance`: the clearance).
    pub(crate) fn state_cost<S: Space>(&self, env: &mut CostEnv<'_, S>, q: &[f64]) -> f64 {
        match self {
            Objective::PathLength => 0.0,
            Objective::Clearance => 1.0 / (env.clearance(q) + f64::MIN_POSITIVE),
            Objective::MaxMinClearance => env.clearance(q),
            Objective::MechanicalWork { potential, .. } => potential.as_ref().map_or(1.0, |p| (p.0)(q)),
            Objective::StateCost(f) => (f.0)(q),
            Objective::Weighted(parts) => parts.iter().map(|(o, w)| w * o.state_cost(env, q)).sum(),
        }
    }

    /// The internal cost of the motion a → b.
    pub(crate) fn motion<S: Space>(&self, env: &mut CostEnv<'_, S>, a: &[f64], b: &[f64]) -> f64 {
        match self {
            Objective::PathLength => env.space.distance(a, b),
            Objective::Clearance | Objective::StateCost(_) => self.integral(env, a, b),
            Objective::MaxMinClearance => {
                // OMPL's MinimaxObjective: the worst state cost over the n + 1 states.
                let n = env.segments(a, b);
                let mut worst = env.clearance(a).min(env.clearance(b));
                let mut q = vec![0.0; a.len()];
                for j in 1..n {
                    env.space.interpolate(a, b, j as f64 / n as f64, &mut q);
                    worst = worst.min(env.clearance(&q));
                }
                -worst
            }
            Objective::MechanicalWork { length_weight, .. } => {
                let rise = (self.state_cost(env, b) - self.state_cost(env, a)).max(0.0);
                rise + length_weight * env.space.distance(a, b)
            }
            Objective::Weighted(parts) => parts.iter().map(|(o, w)| w * o.value(o.motion(env, a, b))).sum(),
        }
    }

    /// OMPL's `StateCostIntegralObjective::motionCost` with interpolation: trapezoids over
    /// the n segments of a → b.
    fn integral<S: Space>(&self, env: &mut CostEnv<'_, S>, a: &[f64], b: &[f64]) -> f64 {
        let n = env.segments(a, b);
        let mut prev = a.to_vec();
        let mut prev_cost = self.state_cost(env, a);
        let mut next = vec![0.0; a.len()];
        let mut total = 0.0;
        for j in 1..n {
            env.space.interpolate(a, b, j as f64 / n as f64, &mut next);
            let c = self.state_cost(env, &next);
            total += 0.5 * env.space.distance(&prev, &next) * (prev_cost + c);
            std::mem::swap(&mut prev, &mut next);
            prev_cost = c;
        }
        total + 0.5 * env.space.distance(&prev, b) * (prev_cost + self.state_cost(env, b))
    }

    /// The internal cost of a path (its motions combined from the identity).
    pub(crate) fn path<S: Space>(&self, env: &mut CostEnv<'_, S>, path: &[Vec<f64>]) -> f64 {
        path.windows(2).fold(self.identity(), |c, w| self.combine(c, self.motion(env, &w[0], &w[1])))
    }

    /// An admissible estimate (a lower bound, internal) of the cost of any motion from a to
    /// b: OMPL's `motionCostHeuristic` (length: ρ(a, b); work: w · ρ; a sum: the weighted
    /// sum of its parts' bounds; the integrals and max-min: the identity, no information).
    pub fn heuristic<S: Space>(&self, space: &S, a: &[f64], b: &[f64]) -> f64 {
        match self {
            Objective::PathLength => space.distance(a, b),
            Objective::MechanicalWork { length_weight, .. } => length_weight * space.distance(a, b),
            Objective::Weighted(parts) => parts.iter().map(|(o, w)| w * o.heuristic(space, a, b)).sum(),
            _ => self.identity(),
        }
    }

    /// Whether an internal cost meets the threshold given as an OMPL value (`None`: never).
    pub fn satisfies(&self, internal: f64, threshold: Option<f64>) -> bool {
        threshold.is_some_and(|t| internal <= self.internal(t))
    }
}

/// A path's cost under `objective` as OMPL's value, with `clearance` the exact clearance of a
/// state (needed by the clearance objectives; `None` gives NaN for them) and `resolution`
/// the fraction of the extent that sets the segment count (OMPL: 0.01).
pub fn path_cost<'a, S: Space>(
    objective: &Objective,
    space: &'a S,
    resolution: f64,
    clearance: Option<ClearanceFn<'a>>,
    path: &[Vec<f64>],
) -> f64 {
    let mut env = CostEnv { space, resolution, clearance };
    objective.value(objective.path(&mut env, path))
}

/// The cost of the motion a → b under an additive `objective` (length, clearance, state
/// cost, mechanical work, their weighted sums), OMPL's value, with `clearance` and
/// `resolution` as for [`path_cost`]: what [`super::Path::perturb`] compares. `None` for
/// max-min clearance, whose path cost is not a sum of motion costs.
pub fn motion_cost<'a, S: Space>(
    objective: &Objective,
    space: &'a S,
    resolution: f64,
    clearance: Option<ClearanceFn<'a>>,
    a: &[f64],
    b: &[f64],
) -> Option<f64> {
    if !objective.is_additive() {
        return None;
    }
    let mut env = CostEnv { space, resolution, clearance };
    Some(objective.value(objective.motion(&mut env, a, b)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::{Metric, RealVector};

    fn square() -> RealVector {
        RealVector::new(&[0.0, 0.0], &[1.0, 1.0], 2.0).unwrap()
    }

    fn path() -> Vec<Vec<f64>> {
        vec![vec![0.1, 0.1], vec![0.1, 0.5], vec![0.7, 0.5]]
    }

    /// Clearance of a point to the wall x = 0: its x coordinate.
    fn wall(q: &[f64]) -> f64 {
        q[0]
    }

    #[test]
    fn length_is_the_sum_of_distances() {
        let c = path_cost(&Objective::PathLength, &square(), 0.01, None, &path());
        assert!((c - 1.0).abs() < 1e-12, "{c}");
    }

    #[test]
    fn clearance_integral_equals_its_closed_form() {
        // First motion: x = 0.1 throughout, c = 1/0.1 = 10, length 0.4 → 4 exactly.
        // Second: x from 0.1 to 0.7 at y = 0.5; n = ⌈0.6 / (0.01·√2)⌉ = 43 trapezoids of
        // 1/x, against the closed form ln 7 (the trapezoid rule is within 1e-3 here).
        let mut w = wall;
        let c = path_cost(&Objective::Clearance, &square(), 0.01, Some(&mut w), &path());
        let n = (0.6f64 / (0.01 * 2f64.sqrt())).ceil() as usize;
        assert_eq!(n, 43);
        let h = 0.6 / n as f64;
        let mut trap = 0.0;
        for j in 0..n {
            let (x0, x1) = (0.1 + h * j as f64, 0.1 + h * (j + 1) as f64);
            trap += 0.5 * h * (1.0 / x0 + 1.0 / x1);
        }
        assert!((c - (4.0 + trap)).abs() < 1e-9, "{c} vs {}", 4.0 + trap);
        assert!((c - (4.0 + 7f64.ln())).abs() < 2e-3);
    }

    #[test]
    fn max_min_clearance_is_the_least_clearance() {
        let mut w = wall;
        let c = path_cost(&Objective::MaxMinClearance, &square(), 0.01, Some(&mut w), &path());
        assert!((c - 0.1).abs() < 1e-12, "{c}");
        // Better is larger: internal costs are negated.
        let o = Objective::MaxMinClearance;
        assert!(o.internal(0.3) < o.internal(0.1));
        assert!(o.satisfies(o.internal(0.3), Some(0.2)) && !o.satisfies(o.internal(0.1), Some(0.2)));
        // One state: OMPL's identity, +∞ clearance.
        let c1 = path_cost(&o, &square(), 0.01, Some(&mut w), &path()[..1]);
        assert_eq!(c1, f64::INFINITY);
    }

    #[test]
    fn work_accrues_rises_of_the_potential_and_weighted_length() {
        let up =
            Objective::MechanicalWork { potential: Some(StateCost::new(|q| 2.0 * q[1])), length_weight: 0.5 };
        // Rises: 2·0.4 = 0.8 on the first motion, 0 on the flat one; length 1.0 · 0.5.
        let c = path_cost(&up, &square(), 0.01, None, &path());
        assert!((c - 1.3).abs() < 1e-12, "{c}");
        // Going down costs only the length term.
        let mut back = path();
        back.reverse();
        let c = path_cost(&up, &square(), 0.01, None, &back);
        assert!((c - 0.5).abs() < 1e-12, "{c}");
        // OMPL's own (state cost 1): w · length.
        let ompl: Objective = "mechanicalwork".parse().unwrap();
        let c = path_cost(&ompl, &square(), 0.01, None, &path());
        assert!((c - 1e-5).abs() < 1e-15, "{c}");
    }

    #[test]
    fn state_cost_integral_of_a_linear_cost_is_exact() {
        // c(q) = y: the trapezoid rule is exact for a linear integrand. First motion:
        // ∫ y dy from 0.1 to 0.5 = 0.12; second: y = 0.5 over 0.6 → 0.3.
        let o = Objective::StateCost(StateCost::new(|q| q[1]));
        let c = path_cost(&o, &square(), 0.01, None, &path());
        assert!((c - 0.42).abs() < 1e-12, "{c}");
    }

    #[test]
    fn weighted_sum_is_the_sum_of_weighted_costs() {
        let mut w = wall;
        let o = Objective::Weighted(vec![(Objective::PathLength, 2.0), (Objective::Clearance, 0.5)]);
        let cl = path_cost(&Objective::Clearance, &square(), 0.01, Some(&mut w), &path());
        let c = path_cost(&o, &square(), 0.01, Some(&mut w), &path());
        assert!((c - (2.0 + 0.5 * cl)).abs() < 1e-9, "{c}");
        assert!(o.needs_clearance() && o.validate().is_ok());
        assert_eq!(o.name(), "weighted(2*length + 0.5*clearance)");
        let bad = Objective::Weighted(vec![(Objective::MaxMinClearance, 1.0)]);
        assert!(bad.validate().unwrap_err().to_string().contains("maxminclearance"));
        let neg = Objective::Weighted(vec![(Objective::PathLength, -1.0)]);
        assert!(neg.validate().unwrap_err().to_string().contains("weight"));
    }

    #[test]
    fn names_parse_as_ompl_spells_them() {
        for (s, n) in [
            ("PathLength", "length"),
            ("path_clearance", "clearance"),
            ("MaximizeMinClearance", "maxminclearance"),
            ("work", "work"),
        ] {
            assert_eq!(s.parse::<Objective>().unwrap().name(), n);
        }
        assert!("statecost".parse::<Objective>().unwrap_err().to_string().contains("state cost function"));
        assert!("speed".parse::<Objective>().unwrap_err().to_string().contains("length, clearance"));
    }

    #[test]
    fn heuristics_are_lower_bounds() {
        let s = square();
        let (a, b) = ([0.1, 0.1], [0.7, 0.5]);
        let o = Objective::Weighted(vec![(Objective::PathLength, 2.0), (Objective::Clearance, 1.0)]);
        assert!((o.heuristic(&s, &a, &b) - 2.0 * s.distance(&a, &b)).abs() < 1e-12);
        assert_eq!(Objective::Clearance.heuristic(&s, &a, &b), 0.0);
        assert_eq!(Objective::MaxMinClearance.heuristic(&s, &a, &b), f64::NEG_INFINITY);
    }
}
