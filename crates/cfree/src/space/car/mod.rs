//! Car-like configuration spaces: poses `[x, y, θ]` whose distance is the length of the
//! shortest Dubins (forward only) or Reeds–Shepp (forwards and backwards) path for a turning
//! radius ρ, and whose geodesic is that path. They are [`Space`]s, so every planner, sampler
//! and motion validator takes them, and the local planner of a planner over them is the car
//! path (as OMPL's `DubinsStateSpace` / `ReedsSheppStateSpace`).
//!
//! - Sampling is SE(2)'s: positions uniform in the box, θ uniform.
//! - `max_extent` is the box diagonal plus π ρ (a half turn), which sets the motion
//!   validator's resolution.
//! - Dubins distance is **not symmetric**; [`Metric::is_symmetric`] says so and the
//!   nearest-neighbour structures that need the metric axioms (kd-tree, GNAT) are replaced
//!   by the linear scan when chosen by name for it (see `nn::AnyNearestNeighbors::new`).
//!   Neighbour distances are measured from the stored state to the query: ρ(node, sample),
//!   the length of the path a tree would grow.
//! - Reeds–Shepp distance is a metric; the kd-tree scans it as an opaque metric, GNAT
//!   prunes with it exactly.
//!
//! Cost: one distance ≈ 40 ns (Dubins) / 0.3 µs (Reeds–Shepp); interpolation recomputes
//! the path.
//!
//! The curve maths is in [`dubins`](mod@dubins) and [`reeds_shepp`](mod@reeds_shepp) (re-exported as `cfree::local::dubins`
//! and `cfree::local::reeds_shepp`: they are also the car's local planners).

pub mod dubins;
pub mod reeds_shepp;

use super::{wrap_angle, Metric, Space, Topology};
use crate::{Error, Result};
use dubins::{dubins, DubinsPath};
use reeds_shepp::{reeds_shepp, ReedsSheppPath};
use std::f64::consts::PI;

/// The valid range of a turning radius ρ relative to the distances it turns over: the car
/// maths works on distances in units of ρ, so a distance d between positions is usable for
/// `d / ρ` in [[`MIN_NORMALISED`], [`MAX_NORMALISED`]] (or d = 0). Beyond the top, squares
/// overflow and lengths come out 0 (issue #22); below the bottom, the turn is lost in the
/// float spacing of the angles.
pub const MAX_NORMALISED: f64 = 1e9;
/// See [`MAX_NORMALISED`].
pub const MIN_NORMALISED: f64 = 1e-9;

/// Checks a turning radius for a path between the positions of poses `a` and `b`: finite,
/// positive, and with `|b − a| / radius` in [[`MIN_NORMALISED`], [`MAX_NORMALISED`]] unless the
/// positions coincide. The error names `radius`.
pub fn check_radius_for(a: &[f64], b: &[f64], radius: f64) -> Result<()> {
    if !(radius > 0.0 && radius.is_finite()) {
        return Err(Error::invalid("radius", radius, "must be finite and > 0"));
    }
    let d = (b[0] - a[0]).hypot(b[1] - a[1]);
    check_ratio(d, radius, "radius", "the distance between the poses")
}

fn check_ratio(d: f64, radius: f64, what: &str, of: &str) -> Result<()> {
    let r = d / radius;
    if d > 0.0 && !(MIN_NORMALISED..=MAX_NORMALISED).contains(&r) {
        return Err(Error::invalid(
            what,
            radius,
            format!("{of} ({d}) over the radius is {r:e}, outside [{MIN_NORMALISED:e}, {MAX_NORMALISED:e}]"),
        ));
    }
    Ok(())
}

fn checked(radius: f64, lower: &[f64], upper: &[f64], what: &str) -> Result<([f64; 2], [f64; 2])> {
    if !(radius > 0.0 && radius.is_finite()) {
        return Err(Error::invalid(format!("turning radius of {what}"), radius, "must be finite and > 0"));
    }
    let lo: [f64; 2] = lower.try_into().map_err(|_| {
        Error::invalid(format!("lower bounds of {what}"), lower.len(), "need exactly 2 values")
    })?;
    let hi: [f64; 2] = upper.try_into().map_err(|_| {
        Error::invalid(format!("upper bounds of {what}"), upper.len(), "need exactly 2 values")
    })?;
    super::check_box(&lo, &hi)?;
    let diagonal = (hi[0] - lo[0]).hypot(hi[1] - lo[1]);
    check_ratio(diagonal, radius, &format!("turning radius of {what}"), "the box diagonal")?;
    Ok((lo, hi))
}

macro_rules! car_space {
    ($name:ident, $label:literal, $path:ident, $ty:ty, $symmetric:expr, $doc:literal) => {
        #[doc = $doc]
        #[derive(Debug, Clone, PartialEq)]
        pub struct $name {
            radius: f64,
            lower: [f64; 2],
            upper: [f64; 2],
        }

        impl $name {
            /// The space of poses with positions in `[lower, upper]` (2 values each) for a car
            /// with turning radius `radius` (> 0, and the box diagonal over it in
            /// [[`MIN_NORMALISED`], [`MAX_NORMALISED`]]).
            pub fn new(radius: f64, lower: &[f64], upper: &[f64]) -> Result<Self> {
                let (lower, upper) = checked(radius, lower, upper, $label)?;
                Ok($name { radius, lower, upper })
            }

            /// The turning radius.
            pub fn radius(&self) -> f64 {
                self.radius
            }

            /// Position bounds (lower, upper).
            pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
                (self.lower, self.upper)
            }

            /// The shortest path from `a` to `b`.
            pub fn path(&self, a: &[f64], b: &[f64]) -> $ty {
                $path(a, b, self.radius)
            }
        }

        impl Metric for $name {
            fn dim(&self) -> usize {
                3
            }

            #[inline]
            fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
                $path(a, b, self.radius).length()
            }

            #[inline]
            fn distance_within(&self, a: &[f64], b: &[f64], limit: f64) -> Option<f64> {
                // Every car path is at least as long as the straight line.
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                if super::beyond(dx * dx + dy * dy, limit) {
                    return None;
                }
                let d = self.distance(a, b);
                (d <= limit).then_some(d)
            }

            fn topology(&self) -> Topology {
                Topology::Opaque { len: 3 }
            }

            fn is_symmetric(&self) -> bool {
                $symmetric
            }
        }

        impl Space for $name {
            fn unit_dim(&self) -> usize {
                3
            }

            fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
                if t >= 1.0 {
                    out.copy_from_slice(b);
                } else {
                    self.path(a, b).state_at(a, t, out);
                }
            }

            fn map_unit(&self, u: &[f64], out: &mut [f64]) {
                for i in 0..2 {
                    out[i] = self.lower[i] + u[i] * (self.upper[i] - self.lower[i]);
                }
                out[2] = -PI + u[2] * 2.0 * PI;
            }

            fn enforce_bounds(&self, q: &mut [f64]) {
                for i in 0..2 {
                    q[i] = q[i].clamp(self.lower[i], self.upper[i]);
                }
                q[2] = wrap_angle(q[2]);
            }

            fn satisfies_bounds(&self, q: &[f64]) -> bool {
                (0..2).all(|i| q[i] >= self.lower[i] && q[i] <= self.upper[i]) && (-PI..=PI).contains(&q[2])
            }

            fn max_extent(&self) -> f64 {
                let dx = self.upper[0] - self.lower[0];
                let dy = self.upper[1] - self.lower[1];
                (dx * dx + dy * dy).sqrt() + PI * self.radius
            }

            fn name(&self) -> String {
                format!("{}(r={})", $label, self.radius)
            }

            fn boxed_clone(&self) -> Box<dyn Space> {
                Box::new(self.clone())
            }
        }
    };
}

car_space!(
    DubinsSpace,
    "Dubins",
    dubins,
    DubinsPath,
    false,
    "Poses `[x, y, θ]` of a forward-only car; distance = Dubins path length (not symmetric)."
);
car_space!(
    ReedsSheppSpace,
    "ReedsShepp",
    reeds_shepp,
    ReedsSheppPath,
    true,
    "Poses `[x, y, θ]` of a car that also reverses; distance = Reeds–Shepp path length."
);
