//! Geometric paths and the operations OMPL users call on them (OMPL's `PathGeometric` and
//! `PathSimplifier`), over any [`Space`]:
//!
//! - measures: [`Path::length`] (sum of the metric's distances), [`Path::smoothness`] (OMPL's:
//!   Σ (2·(π − ∠)/(a + b))² over consecutive segment pairs, the angle from the generalised
//!   law of cosines on the metric's distances, 0 for a straight path), [`Path::clearance`]
//!   (the smallest clearance of the states, from a clearance function);
//! - re-sampling: [`Path::interpolate`] (OMPL's `interpolate(count)`: states spread by
//!   segment length), [`Path::interpolate_step`] (consecutive states at most a step apart),
//!   [`Path::subdivide`];
//! - simplification, every change validated by a [`PathValidator`] (discrete or certified,
//!   see `crate::local`): [`Path::reduce_vertices`], [`Path::shortcut`] (partial shortcuts:
//!   between random points anywhere along the path, within a range of each other),
//!   [`Path::collapse_close_vertices`], [`Path::smooth_bspline`], and [`Path::simplify`] /
//!   [`Path::simplify_max`], OMPL's `simplify` sequence repeated while it still shortens;
//! - OMPL's newer operations: [`Path::rope_shortcut`] (RRT-Rope's deterministic shortening)
//!   and [`Path::perturb`] (random local moves kept when they lower an additive motion cost:
//!   for objectives other than length);
//! - [`Path::check`] and [`Path::check_and_repair`] (OMPL's: an invalid interior state is
//!   replaced by a valid one sampled near it).
//!
//! Contracts: an operation never makes a path longer (each one compares the length before
//! and after and keeps the old path when the new one is not shorter; `perturb` under a cost
//! other than length: never costlier) and never makes it
//! invalid (every motion it introduces is checked by the validator, every new state too);
//! the first and last states never change. Every random choice comes from the engine passed
//! in: same seed, same path. Costs: reduce_vertices and shortcut O(n) motion checks for n
//! states; collapse_close_vertices O(n²) distances plus O(n) checks of O(n²) scans;
//! smooth_bspline two motion checks per state per pass (the path doubles each pass).
//!
//! | file | what |
//! |---|---|
//! | `validator.rs` | [`PathValidator`]: the discrete and certified validators for paths |
//! | `simplifier.rs` | the simplification operations |
//! | `rope.rs` | [`Path::rope_shortcut`], [`Path::perturb`] |
//! | `repair.rs` | [`Path::check`], [`Path::check_and_repair`] |

mod repair;
mod rope;
mod simplifier;
mod validator;

pub use rope::{DEFAULT_ROPE_DELTA_FRACTION, DEFAULT_ROPE_EQUIVALENCE};
pub use validator::{CertifiedPathValidator, DiscretePathValidator, PathValidator};

use crate::space::Space;
use crate::{Error, Result};

/// A sequence of states of a space, stored flat with stride `dim`.
#[derive(Debug, Clone, PartialEq)]
pub struct Path<S> {
    space: S,
    states: Vec<f64>,
    dim: usize,
}

impl<S: Space> Path<S> {
    /// A path from states stored flat (`states.len()` a multiple of the space's dimension,
    /// every state well formed for the space: finite, of unit norm where a quaternion is).
    /// Errors name `path`, the offending state and why.
    pub fn new(space: S, states: Vec<f64>) -> Result<Self> {
        let dim = space.dim();
        if dim == 0 {
            return Err(Error::invalid("path", space.name(), "the space has dimension 0"));
        }
        if !states.len().is_multiple_of(dim) {
            return Err(Error::invalid(
                "path",
                states.len(),
                format!("values do not split into states of dimension {dim}"),
            ));
        }
        for (i, q) in states.chunks_exact(dim).enumerate() {
            if let Some(x) = q.iter().find(|x| !x.is_finite()) {
                return Err(Error::invalid(format!("path state {i}"), x, "coordinates must be finite"));
            }
            space
                .check(q)
                .map_err(|e| Error::invalid(format!("path state {i}"), format!("{q:?}"), e.to_string()))?;
        }
        Ok(Path { space, states, dim })
    }

    /// A path from a list of states ([`Path::new`]'s checks).
    pub fn from_states(space: S, states: &[Vec<f64>]) -> Result<Self> {
        let dim = space.dim();
        if let Some((i, q)) = states.iter().enumerate().find(|(_, q)| q.len() != dim) {
            return Err(Error::invalid(
                format!("path state {i}"),
                format!("{q:?}"),
                format!("has {} coordinates, the space {} needs {dim}", q.len(), space.name()),
            ));
        }
        Path::new(space, states.concat())
    }

    /// The space.
    pub fn space(&self) -> &S {
        &self.space
    }

    /// The state dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of states.
    pub fn len(&self) -> usize {
        self.states.len() / self.dim
    }

    /// Whether the path has no state.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }

    /// State `i` (panics when out of range, as slice indexing does).
    pub fn state(&self, i: usize) -> &[f64] {
        &self.states[i * self.dim..(i + 1) * self.dim]
    }

    /// The states, flat with stride [`Path::dim`].
    pub fn flat(&self) -> &[f64] {
        &self.states
    }

    /// The states, flat, by value.
    pub fn into_flat(self) -> Vec<f64> {
        self.states
    }

    /// The states as a list.
    pub fn to_states(&self) -> Vec<Vec<f64>> {
        self.states.chunks_exact(self.dim).map(<[f64]>::to_vec).collect()
    }

    /// Sum of the distances between consecutive states (0 for fewer than two).
    pub fn length(&self) -> f64 {
        length_of(&self.space, &self.states, self.dim)
    }

    /// OMPL's smoothness: for each pair of consecutive segments of lengths a and b whose
    /// ends are c apart, the outside angle θ = π − acos((a² + b² − c²) / 2ab) normalised by
    /// the segments, (2θ / (a + b))², summed (pairs with a degenerate angle, cos ∉ (−1, 1),
    /// count 0). Lower is smoother; a straight path has 0.
    pub fn smoothness(&self) -> f64 {
        let n = self.len();
        if n < 3 {
            return 0.0;
        }
        let mut s = 0.0;
        let mut a = self.space.distance(self.state(0), self.state(1));
        for i in 2..n {
            let b = self.space.distance(self.state(i - 1), self.state(i));
            let c = self.space.distance(self.state(i - 2), self.state(i));
            let cos = (a * a + b * b - c * c) / (2.0 * a * b);
            if cos > -1.0 && cos < 1.0 {
                let angle = std::f64::consts::PI - cos.acos();
                let k = 2.0 * angle / (a + b);
                s += k * k;
            }
            a = b;
        }
        s
    }

    /// The smallest `clearance(q)` over the states (OMPL's `PathGeometric::clearance`; +∞ for
    /// an empty path). `clearance` is the user's: a scene's distance to the obstacles, say.
    pub fn clearance(&self, mut clearance: impl FnMut(&[f64]) -> f64) -> f64 {
        self.states.chunks_exact(self.dim).map(&mut clearance).fold(f64::INFINITY, f64::min)
    }

    /// Reverses the path in place.
    pub fn reverse(&mut self) {
        let d = self.dim;
        let n = self.len();
        for i in 0..n / 2 {
            for k in 0..d {
                self.states.swap(i * d + k, (n - 1 - i) * d + k);
            }
        }
    }

    /// Adds states along the segments so that the path has `count` states, spread in
    /// proportion to the segments' lengths (OMPL's `interpolate(count)`); nothing happens
    /// when the path already has `count` states or more, or fewer than two. Existing
    /// states are kept; the geometry does not change.
    pub fn interpolate(&mut self, count: usize) {
        let n = self.len();
        if count <= n || n < 2 {
            return;
        }
        let d = self.dim;
        let mut remaining = self.length();
        let mut left = count as i64;
        let mut out = Vec::with_capacity(count * d);
        let mut q = vec![0.0; d];
        let n1 = n - 1;
        for i in 0..n1 {
            let (a, b) = (self.state(i), self.state(i + 1));
            out.extend_from_slice(a);
            let max_new = left + i as i64 - n as i64;
            if max_new > 0 {
                let seg = self.space.distance(a, b);
                let mut ns = if i + 1 == n1 {
                    max_new + 2
                } else if remaining > 0.0 {
                    (0.5 + left as f64 * seg / remaining).floor() as i64 + 1
                } else {
                    1
                };
                if ns > 2 {
                    ns = (ns - 2).min(max_new);
                    for j in 1..=ns {
                        self.space.interpolate(a, b, j as f64 / (ns + 1) as f64, &mut q);
                        out.extend_from_slice(&q);
                    }
                } else {
                    ns = 0;
                }
                left -= ns + 1;
                remaining -= seg;
            } else {
                left -= 1;
            }
        }
        out.extend_from_slice(self.state(n1));
        self.states = out;
    }

    /// Adds states along the segments so that consecutive states are at most `step` apart
    /// (each segment cut into ⌈length / step⌉ equal pieces; at most 2^20 per segment).
    /// Errors name `step` unless it is finite and > 0.
    pub fn interpolate_step(&mut self, step: f64) -> Result<()> {
        if !(step > 0.0 && step.is_finite()) {
            return Err(Error::invalid("step", step, "must be finite and > 0"));
        }
        let n = self.len();
        if n < 2 {
            return Ok(());
        }
        let d = self.dim;
        let mut out = Vec::with_capacity(self.states.len());
        let mut q = vec![0.0; d];
        for i in 0..n - 1 {
            let (a, b) = (self.state(i), self.state(i + 1));
            out.extend_from_slice(a);
            let pieces = ((self.space.distance(a, b) / step).ceil() as usize).clamp(1, 1 << 20);
            for j in 1..pieces {
                self.space.interpolate(a, b, j as f64 / pieces as f64, &mut q);
                out.extend_from_slice(&q);
            }
        }
        out.extend_from_slice(self.state(n - 1));
        self.states = out;
        Ok(())
    }

    /// Adds the midpoint of every segment (OMPL's `subdivide`).
    pub fn subdivide(&mut self) {
        let n = self.len();
        if n < 2 {
            return;
        }
        let d = self.dim;
        let mut out = Vec::with_capacity((2 * n - 1) * d);
        let mut q = vec![0.0; d];
        for i in 0..n - 1 {
            out.extend_from_slice(self.state(i));
            self.space.interpolate(self.state(i), self.state(i + 1), 0.5, &mut q);
            out.extend_from_slice(&q);
        }
        out.extend_from_slice(self.state(n - 1));
        self.states = out;
    }
}

/// Sum of the distances between consecutive states of a flat list.
pub(crate) fn length_of<S: Space + ?Sized>(space: &S, states: &[f64], dim: usize) -> f64 {
    let n = states.len() / dim.max(1);
    (1..n).map(|i| space.distance(&states[(i - 1) * dim..i * dim], &states[i * dim..(i + 1) * dim])).sum()
}

#[cfg(test)]
mod tests;
