//! R^n inside an axis-aligned box, with the L1, L2, L∞ or a general Lp metric (p ≥ 1).
//!
//! ρ(x, x') = (Σ |x_i − x'_i|^p)^{1/p}; p = 1, 2 and ∞ have their own branch-free loops, the
//! general p calls `powf` per coordinate. Interpolation is the straight segment, which is a
//! constant-speed geodesic for every Lp norm.

use super::{check_finite, Metric, Space};
use crate::{Error, Result};

/// Which Lp norm measures distance in a [`RealVector`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Norm {
    /// Manhattan: Σ |Δ_i|.
    L1,
    /// Euclidean: √(Σ Δ_i²).
    L2,
    /// Chebyshev: max |Δ_i|.
    LInf,
    /// General (Σ |Δ_i|^p)^{1/p}, p > 1 finite.
    Lp(f64),
}

impl Norm {
    /// The norm for exponent `p` ≥ 1 (`f64::INFINITY` for L∞).
    pub fn from_p(p: f64) -> Result<Norm> {
        if p.is_nan() || p < 1.0 {
            return Err(Error::invalid("p", p, "the Lp exponent must be ≥ 1 (or inf)"));
        }
        Ok(if p == 1.0 {
            Norm::L1
        } else if p == 2.0 {
            Norm::L2
        } else if p.is_infinite() {
            Norm::LInf
        } else {
            Norm::Lp(p)
        })
    }

    /// The exponent p (∞ for L∞).
    pub fn p(&self) -> f64 {
        match *self {
            Norm::L1 => 1.0,
            Norm::L2 => 2.0,
            Norm::LInf => f64::INFINITY,
            Norm::Lp(p) => p,
        }
    }

    /// The norm of the difference `a − b`.
    #[inline]
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        debug_assert_eq!(a.len(), b.len());
        match *self {
            Norm::L2 => {
                let mut s = 0.0;
                for (x, y) in a.iter().zip(b) {
                    let d = x - y;
                    s += d * d;
                }
                if s.is_finite() {
                    s.sqrt()
                } else {
                    scaled_l2(a, b)
                }
            }
            Norm::L1 => a.iter().zip(b).map(|(x, y)| (x - y).abs()).sum(),
            Norm::LInf => a.iter().zip(b).fold(0.0, |m, (x, y)| f64::max(m, (x - y).abs())),
            Norm::Lp(p) => a.iter().zip(b).map(|(x, y)| (x - y).abs().powf(p)).sum::<f64>().powf(1.0 / p),
        }
    }
}

/// The Euclidean norm of `a − b` without overflow, for differences beyond ~1e154.
#[cold]
fn scaled_l2(a: &[f64], b: &[f64]) -> f64 {
    let m = a.iter().zip(b).fold(0.0, |m, (x, y)| f64::max(m, (x - y).abs()));
    if !m.is_finite() || m == 0.0 {
        return m;
    }
    m * a.iter().zip(b).map(|(x, y)| ((x - y) / m).powi(2)).sum::<f64>().sqrt()
}

/// R^n restricted to the box `[lower, upper]`, measured with an Lp [`Norm`].
#[derive(Debug, Clone, PartialEq)]
pub struct RealVector {
    lower: Vec<f64>,
    upper: Vec<f64>,
    norm: Norm,
}

impl RealVector {
    /// R^n in `[lower, upper]` with exponent `p` (1, 2, any p > 1, or `f64::INFINITY`).
    ///
    /// Errors when the bounds differ in length, are empty, not finite, or inverted
    /// (`lower[i] > upper[i]`), or when p < 1.
    pub fn new(lower: &[f64], upper: &[f64], p: f64) -> Result<Self> {
        check_box(lower, upper)?;
        Ok(RealVector { lower: lower.to_vec(), upper: upper.to_vec(), norm: Norm::from_p(p)? })
    }

    /// The unit cube [0, 1]^n with the Euclidean metric.
    pub fn unit_cube(n: usize) -> Result<Self> {
        Self::new(&vec![0.0; n], &vec![1.0; n], 2.0)
    }

    /// Lower corner of the box.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper corner of the box.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// The norm in use.
    pub fn norm(&self) -> Norm {
        self.norm
    }
}

/// Validates a bounding box given as two corner lists.
pub(crate) fn check_box(lower: &[f64], upper: &[f64]) -> Result<()> {
    if lower.is_empty() {
        return Err(Error::invalid("bounds", "[]", "need at least one dimension"));
    }
    if lower.len() != upper.len() {
        return Err(Error::invalid(
            "bounds",
            format!("{} lower, {} upper", lower.len(), upper.len()),
            "lower and upper must have the same length",
        ));
    }
    for (i, (&l, &u)) in lower.iter().zip(upper).enumerate() {
        if !l.is_finite() {
            return Err(Error::invalid(format!("lower[{i}]"), l, "bounds must be finite"));
        }
        if !u.is_finite() {
            return Err(Error::invalid(format!("upper[{i}]"), u, "bounds must be finite"));
        }
        if l > u {
            return Err(Error::invalid(
                format!("bounds[{i}]"),
                format!("[{l}, {u}]"),
                "lower must not exceed upper",
            ));
        }
    }
    Ok(())
}

impl Metric for RealVector {
    fn topology(&self) -> super::Topology {
        super::Topology::Real { len: self.lower.len(), norm: self.norm }
    }

    fn dim(&self) -> usize {
        self.lower.len()
    }

    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.norm.distance(a, b)
    }

    fn check(&self, q: &[f64]) -> Result<()> {
        check_finite(self.dim(), q)
    }
}

impl Space for RealVector {
    fn unit_dim(&self) -> usize {
        self.lower.len()
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
            *o = x + t * (y - x);
        }
    }

    fn map_unit(&self, u: &[f64], out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.lower[i] + u[i] * (self.upper[i] - self.lower[i]);
        }
    }

    fn enforce_bounds(&self, q: &mut [f64]) {
        for (i, x) in q.iter_mut().enumerate() {
            *x = x.clamp(self.lower[i], self.upper[i]);
        }
    }

    fn satisfies_bounds(&self, q: &[f64]) -> bool {
        q.iter().enumerate().all(|(i, &x)| x >= self.lower[i] && x <= self.upper[i])
    }

    fn max_extent(&self) -> f64 {
        self.norm.distance(&self.lower, &self.upper)
    }

    fn name(&self) -> String {
        let n = match self.norm {
            Norm::L1 => "L1".to_string(),
            Norm::L2 => "L2".to_string(),
            Norm::LInf => "Linf".to_string(),
            Norm::Lp(p) => format!("L{p}"),
        };
        format!("R^{}({n})", self.dim())
    }

    fn boxed_clone(&self) -> Box<dyn Space> {
        Box::new(self.clone())
    }
}
