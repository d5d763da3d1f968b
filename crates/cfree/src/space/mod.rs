//! Configuration spaces: topology, metric, geodesic interpolation, uniform sampling, bounds.
//!
//! A [`Space`] is what every other layer asks about configurations. Configurations are
//! `&[f64]` views of length [`Metric::dim`]; containers keep them in one flat `Vec<f64>` with
//! stride `dim`.
//!
//! | space | coordinates | metric ρ | `max_extent` |
//! |---|---|---|---|
//! | [`RealVector`] | `x_1 … x_n` in a box | Lp norm of the difference, p ∈ [1, ∞] | Lp norm of the box diagonal |
//! | [`So2`] | `θ` in [−π, π) | min(\|θ1 − θ2\|, 2π − \|θ1 − θ2\|) | π |
//! | [`So3`] | unit quaternion `x y z w` | rotation angle of q1⁻¹q2, in [0, π] (q ≡ −q) | π |
//! | [`Compound`] | the parts' coordinates, concatenated | (Σ c_i ρ_i^p)^{1/p} | same formula over the parts' extents |
//! | [`Se2`] | `x y θ` | √(c_t (Δx² + Δy²) + c_r ρ_SO2²) | |
//! | [`Se3`] | `x y z qx qy qz qw` | √(c_t \|Δp\|² + c_r ρ_SO3²) | |
//! | [`DubinsSpace`], [`ReedsSheppSpace`] ([`car`]) | `x y θ` | shortest car path length for turning radius ρ (Dubins: not symmetric) | box diagonal + π ρ |
//!
//! Sampling goes through the unit cube: [`Space::map_unit`] maps a point of [0, 1)^k
//! (k = [`Space::unit_dim`]) to a configuration, uniformly for the space's natural measure.
//! That is how any random engine *or* quasi-random sequence drives any space (see
//! [`crate::sample`]): low-discrepancy points stay well spread after the map (Shoemake's map
//! for SO(3) is measure-preserving).
//!
//! Every metric here satisfies the metric axioms; the property tests check them with an
//! absolute tolerance of 1e-9 on the triangle inequality. Cost: one distance is O(dim) with
//! no allocation and no branch on the part type for the named spaces ([`Se2`], [`Se3`]);
//! [`Compound`] pays one virtual call per part.

mod any;
pub mod car;
mod compound;
mod real;
mod se;
mod so2;
mod so3;

pub use any::AnySpace;
pub use car::{DubinsSpace, ReedsSheppSpace};
pub use compound::Compound;
pub(crate) use real::check_box;
pub use real::{Norm, RealVector};
pub use se::{Se2, Se3, DEFAULT_ROTATION_WEIGHT, DEFAULT_TRANSLATION_WEIGHT};
pub use so2::angle_distance;
pub use so2::{wrap_angle, So2};
pub use so3::quaternion_angle;
pub use so3::{So3, QUATERNION_NORM_TOLERANCE};

use crate::{Error, Result};

/// A distance on configurations of a fixed dimension: all a nearest-neighbour structure needs.
///
/// Every [`Space`] is a metric; a user-supplied distance implements only this trait (see
/// [`FnMetric`]). `topology` tells structures that prune by coordinates (the kd-tree) how the
/// distance is built; the default, [`Topology::Opaque`], says "only call `distance`".
pub trait Metric: Send + Sync {
    /// Number of coordinates of a configuration.
    fn dim(&self) -> usize;

    /// The distance ρ(a, b).
    fn distance(&self, a: &[f64], b: &[f64]) -> f64;

    /// `Some(ρ(a, b))`, bit-identical to [`Metric::distance`], when ρ(a, b) ≤ `limit`;
    /// `None` when it is certainly larger. Metrics made of parts stop as soon as the parts
    /// summed so far exceed the limit (SE(3) skips its rotation angle for most rejected
    /// points), which is what nearest-neighbour scans want.
    #[inline]
    fn distance_within(&self, a: &[f64], b: &[f64], limit: f64) -> Option<f64> {
        let d = self.distance(a, b);
        (d <= limit).then_some(d)
    }

    /// Checks a configuration supplied from outside: dimension, finite coordinates, and the
    /// space's own constraints (unit quaternions). The error names the coordinate and value.
    fn check(&self, q: &[f64]) -> Result<()> {
        check_finite(self.dim(), q)
    }

    /// How the distance is composed from the coordinates.
    fn topology(&self) -> Topology {
        Topology::Opaque { len: self.dim() }
    }

    /// Whether ρ(a, b) = ρ(b, a) (and the metric axioms hold). `false` for Dubins: then the
    /// structures that prune by the triangle inequality are not exact, and
    /// [`crate::nn::AnyNearestNeighbors::new`] gives the linear scan instead.
    fn is_symmetric(&self) -> bool {
        true
    }
}

/// How a metric is built from coordinate blocks, so that structures which prune by
/// coordinate ranges (the kd-tree) can bound distances to a box of configurations.
#[derive(Debug, Clone, PartialEq)]
pub enum Topology {
    /// `len` coordinates of R^n under an Lp norm.
    Real {
        /// Number of coordinates.
        len: usize,
        /// The norm.
        norm: Norm,
    },
    /// One SO(2) angle, ρ = min(|Δ|, 2π − |Δ|).
    Angle,
    /// A unit quaternion `x y z w` (4 coordinates), ρ = rotation angle, q ≡ −q.
    Quaternion,
    /// The weighted product (Σ c_i ρ_i^p)^{1/p} of consecutive parts.
    Product {
        /// Each part's topology and weight c_i.
        parts: Vec<(Topology, f64)>,
        /// The exponent p ∈ [1, ∞].
        p: f64,
    },
    /// Nothing is known but the distance itself.
    Opaque {
        /// Number of coordinates.
        len: usize,
    },
}

impl Topology {
    /// Number of coordinates this topology covers.
    pub fn len(&self) -> usize {
        match self {
            Topology::Real { len, .. } | Topology::Opaque { len } => *len,
            Topology::Angle => 1,
            Topology::Quaternion => 4,
            Topology::Product { parts, .. } => parts.iter().map(|(t, _)| t.len()).sum(),
        }
    }

    /// Whether it covers no coordinates.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether any part is opaque.
    pub fn has_opaque(&self) -> bool {
        match self {
            Topology::Opaque { .. } => true,
            Topology::Product { parts, .. } => parts.iter().any(|(t, _)| t.has_opaque()),
            _ => false,
        }
    }
}

/// A user-supplied distance function on `dim` coordinates (checked for finiteness only).
/// It must be a metric for GNAT's pruning to be exact.
pub struct FnMetric<F> {
    dim: usize,
    f: F,
}

impl<F: Fn(&[f64], &[f64]) -> f64 + Send + Sync> FnMetric<F> {
    /// Wraps `f` as a metric on `dim`-coordinate configurations.
    pub fn new(dim: usize, f: F) -> Self {
        FnMetric { dim, f }
    }
}

impl<F> std::fmt::Debug for FnMetric<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "FnMetric {{ dim: {} }}", self.dim)
    }
}

impl<F: Fn(&[f64], &[f64]) -> f64 + Send + Sync> Metric for FnMetric<F> {
    fn dim(&self) -> usize {
        self.dim
    }

    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        (self.f)(a, b)
    }
}

/// A configuration space: a [`Metric`] with bounds, geodesic interpolation and sampling.
///
/// Implementations must make `distance` a metric (ρ ≥ 0, ρ(a, a) = 0, symmetric, triangle
/// inequality) and `interpolate` a constant-speed geodesic: ρ(a, γ(t)) = t ρ(a, b).
pub trait Space: Metric + std::fmt::Debug {
    /// Number of unit-interval numbers [`Space::map_unit`] consumes (4-coordinate SO(3)
    /// needs 3).
    fn unit_dim(&self) -> usize;

    /// The point a fraction `t` ∈ [0, 1] of the way along the geodesic from `a` to `b`.
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]);

    /// Maps `u` ∈ [0, 1)^unit_dim to a configuration; uniform `u` gives uniform samples.
    fn map_unit(&self, u: &[f64], out: &mut [f64]);

    /// Brings `q` back into range: clamps bounded coordinates, wraps angles, renormalises
    /// quaternions.
    fn enforce_bounds(&self, q: &mut [f64]);

    /// Whether `q` lies within the bounds (angles in [−π, π], quaternions of unit norm).
    fn satisfies_bounds(&self, q: &[f64]) -> bool;

    /// The largest distance between two configurations of the space (or its bounded box).
    fn max_extent(&self) -> f64;

    /// How long the motion a → b is as a fraction of the extent, the largest over the space's
    /// components: OMPL's rule for the states a discrete check needs (a compound state space
    /// counts each component's distance over that component's own extent, and takes the
    /// largest count), so that a rotation is checked at the rotation's resolution whatever
    /// the weights. The default, for spaces of one component: `distance / max_extent`.
    fn extent_fraction(&self, a: &[f64], b: &[f64]) -> f64 {
        self.distance(a, b) / self.max_extent()
    }

    /// A short human-readable description, e.g. `R^3(L2)` or `SE(2)`.
    fn name(&self) -> String;

    /// A copy behind a box, so compounds and planners can own spaces of any type.
    fn boxed_clone(&self) -> Box<dyn Space>;
}

impl Clone for Box<dyn Space> {
    fn clone(&self) -> Self {
        self.boxed_clone()
    }
}

/// A boxed space is a space, so generic code (`SpaceSampler<S>`, planners) takes spaces
/// chosen at run time.
impl Metric for Box<dyn Space> {
    fn dim(&self) -> usize {
        self.as_ref().dim()
    }

    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.as_ref().distance(a, b)
    }

    fn distance_within(&self, a: &[f64], b: &[f64], limit: f64) -> Option<f64> {
        self.as_ref().distance_within(a, b, limit)
    }

    fn check(&self, q: &[f64]) -> Result<()> {
        self.as_ref().check(q)
    }

    fn topology(&self) -> Topology {
        self.as_ref().topology()
    }

    fn is_symmetric(&self) -> bool {
        self.as_ref().is_symmetric()
    }
}

impl Space for Box<dyn Space> {
    fn unit_dim(&self) -> usize {
        self.as_ref().unit_dim()
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        self.as_ref().interpolate(a, b, t, out)
    }

    fn map_unit(&self, u: &[f64], out: &mut [f64]) {
        self.as_ref().map_unit(u, out)
    }

    fn enforce_bounds(&self, q: &mut [f64]) {
        self.as_ref().enforce_bounds(q)
    }

    fn satisfies_bounds(&self, q: &[f64]) -> bool {
        self.as_ref().satisfies_bounds(q)
    }

    fn max_extent(&self) -> f64 {
        self.as_ref().max_extent()
    }

    fn extent_fraction(&self, a: &[f64], b: &[f64]) -> f64 {
        self.as_ref().extent_fraction(a, b)
    }

    fn name(&self) -> String {
        self.as_ref().name()
    }

    fn boxed_clone(&self) -> Box<dyn Space> {
        self.as_ref().boxed_clone()
    }
}

/// Whether a partial sum `part` of squared terms already puts a distance beyond `limit`
/// (with a margin, so that rounding never rejects a distance equal to the limit).
#[inline]
pub(crate) fn beyond(part: f64, limit: f64) -> bool {
    part > limit * limit * (1.0 + 1e-12) + 1e-300
}

/// Checks the length of `q` and that every coordinate is finite.
#[inline]
pub fn check_finite(dim: usize, q: &[f64]) -> Result<()> {
    // One pass without early exit on the valid path (every query and every checked state
    // comes through here); the error is built out of line.
    if q.len() == dim && q.iter().fold(true, |ok, v| ok & v.is_finite()) {
        return Ok(());
    }
    finite_error(dim, q)
}

#[cold]
#[inline(never)]
fn finite_error(dim: usize, q: &[f64]) -> Result<()> {
    if q.len() != dim {
        return Err(Error::invalid(
            "configuration length",
            q.len(),
            format!("the space has dimension {dim}"),
        ));
    }
    if let Some((i, v)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::invalid(format!("coordinate q[{i}]"), v, "coordinates must be finite"));
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests;
