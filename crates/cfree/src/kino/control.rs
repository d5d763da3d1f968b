//! Control spaces: a box of R^m that controls are sampled from (by any engine or sequence of
//! [`crate::sample`], through the unit cube) and checked against. Cost: O(m) a sample or check.

use crate::sample::PointSource;
use crate::{Error, Result};

/// Bounded controls u ∈ [lower, upper] ⊂ R^m.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlSpace {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl ControlSpace {
    /// The box [lower, upper]; each bound finite and lower ≤ upper (equal bounds fix a control).
    pub fn new(lower: &[f64], upper: &[f64]) -> Result<Self> {
        if lower.is_empty() {
            return Err(Error::invalid("control bounds", "[]", "need at least one control"));
        }
        if lower.len() != upper.len() {
            return Err(Error::invalid(
                "control bounds",
                format!("{} lower, {} upper", lower.len(), upper.len()),
                "lower and upper must have the same length",
            ));
        }
        for (i, (&l, &u)) in lower.iter().zip(upper).enumerate() {
            if !l.is_finite() || !u.is_finite() {
                return Err(Error::invalid(
                    format!("control bounds[{i}]"),
                    format!("[{l}, {u}]"),
                    "must be finite",
                ));
            }
            if l > u {
                return Err(Error::invalid(
                    format!("control bounds[{i}]"),
                    format!("[{l}, {u}]"),
                    "lower must be ≤ upper",
                ));
            }
        }
        Ok(ControlSpace { lower: lower.to_vec(), upper: upper.to_vec() })
    }

    /// Number of controls m.
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// Lower bounds.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// An error naming the first coordinate of `u` that is not finite or outside the box.
    pub fn check(&self, u: &[f64]) -> Result<()> {
        if u.len() != self.dim() {
            return Err(Error::invalid(
                "control",
                format!("{u:?}"),
                format!("expected {} values", self.dim()),
            ));
        }
        for (i, &x) in u.iter().enumerate() {
            if !(x >= self.lower[i] && x <= self.upper[i]) {
                return Err(Error::invalid(
                    format!("control[{i}]"),
                    x,
                    format!("must lie in [{}, {}]", self.lower[i], self.upper[i]),
                ));
            }
        }
        Ok(())
    }

    /// Maps a point of the unit cube to a control (coordinate-wise affine).
    pub fn map_unit(&self, unit: &[f64], out: &mut [f64]) {
        for i in 0..self.dim() {
            out[i] = self.lower[i] + unit[i] * (self.upper[i] - self.lower[i]);
        }
    }

    /// Draws a control from `source` (an engine or a sequence with dimension m).
    pub fn sample<P: PointSource + ?Sized>(&self, source: &mut P, out: &mut [f64]) {
        let mut unit = [0.0; 16];
        let m = self.dim();
        if m <= unit.len() {
            source.next_point(&mut unit[..m]);
            self.map_unit(&unit[..m], out);
        } else {
            let mut unit = vec![0.0; m];
            source.next_point(&mut unit);
            self.map_unit(&unit, out);
        }
    }
}
