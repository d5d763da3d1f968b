//! Weighted compound of any spaces: C = X_1 × … × X_k with
//! ρ(q, q') = (Σ c_i ρ_i(q_i, q'_i)^p)^{1/p}, weights c_i ≥ 0, p ∈ [1, ∞]
//! (p = ∞ gives max_i c_i ρ_i).
//!
//! A weighted Lp combination of metrics is a metric (Minkowski's inequality), and
//! interpolating every part along its own geodesic at the same t is a constant-speed geodesic
//! of the compound: ρ(q, γ(t)) = t ρ(q, q'). Coordinates are the parts' coordinates in order.
//! Cost: one virtual call per part per distance; use [`super::Se2`] / [`super::Se3`] for the
//! common rigid-body spaces, which are specialised.

use super::{Metric, Space};
use crate::{Error, Result};

/// One factor of a [`Compound`] space with its weight.
#[derive(Debug, Clone)]
struct Part {
    space: Box<dyn Space>,
    weight: f64,
    offset: usize,
    unit_offset: usize,
}

/// A weighted product of spaces.
#[derive(Debug, Clone)]
pub struct Compound {
    parts: Vec<Part>,
    p: f64,
    dim: usize,
    unit_dim: usize,
}

impl Compound {
    /// The product of `parts` (space, weight c_i ≥ 0) under exponent `p` ≥ 1 (or ∞).
    pub fn new(parts: Vec<(Box<dyn Space>, f64)>, p: f64) -> Result<Self> {
        if parts.is_empty() {
            return Err(Error::invalid("parts", "[]", "a compound needs at least one part"));
        }
        if p.is_nan() || p < 1.0 {
            return Err(Error::invalid("p", p, "the compound exponent must be ≥ 1 (or inf)"));
        }
        let mut out = Vec::with_capacity(parts.len());
        let (mut dim, mut unit_dim) = (0, 0);
        for (i, (space, weight)) in parts.into_iter().enumerate() {
            if !(weight >= 0.0 && weight.is_finite()) {
                return Err(Error::invalid(format!("weight[{i}]"), weight, "weights must be finite and ≥ 0"));
            }
            let (d, u) = (space.dim(), space.unit_dim());
            out.push(Part { space, weight, offset: dim, unit_offset: unit_dim });
            dim += d;
            unit_dim += u;
        }
        Ok(Compound { parts: out, p, dim, unit_dim })
    }

    /// Number of parts.
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// Whether there are no parts (never true for a constructed compound).
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// The exponent p.
    pub fn p(&self) -> f64 {
        self.p
    }

    /// Part `i`: its space, weight, and coordinate offset.
    pub fn part(&self, i: usize) -> (&dyn Space, f64, usize) {
        let p = &self.parts[i];
        (p.space.as_ref(), p.weight, p.offset)
    }

    fn combine(&self, values: impl Iterator<Item = (f64, f64)>) -> f64 {
        if self.p == 2.0 {
            values.map(|(c, d)| c * d * d).sum::<f64>().sqrt()
        } else if self.p == 1.0 {
            values.map(|(c, d)| c * d).sum()
        } else if self.p.is_infinite() {
            values.fold(0.0, |m, (c, d)| f64::max(m, c * d))
        } else {
            values.map(|(c, d)| c * d.powf(self.p)).sum::<f64>().powf(1.0 / self.p)
        }
    }
}

impl Metric for Compound {
    fn topology(&self) -> super::Topology {
        super::Topology::Product {
            parts: self.parts.iter().map(|p| (p.space.topology(), p.weight)).collect(),
            p: self.p,
        }
    }

    fn dim(&self) -> usize {
        self.dim
    }

    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.combine(self.parts.iter().map(|p| {
            let r = p.offset..p.offset + p.space.dim();
            (p.weight, p.space.distance(&a[r.clone()], &b[r]))
        }))
    }

    fn check(&self, q: &[f64]) -> Result<()> {
        super::check_finite(self.dim, q)?;
        for p in &self.parts {
            p.space.check(&q[p.offset..p.offset + p.space.dim()]).map_err(|e| match e {
                Error::Invalid { what, value, why } => {
                    Error::Invalid { what: format!("{what} of part at offset {}", p.offset), value, why }
                }
                other => other,
            })?;
        }
        Ok(())
    }
}

impl Space for Compound {
    fn unit_dim(&self) -> usize {
        self.unit_dim
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for p in &self.parts {
            let r = p.offset..p.offset + p.space.dim();
            p.space.interpolate(&a[r.clone()], &b[r.clone()], t, &mut out[r]);
        }
    }

    fn map_unit(&self, u: &[f64], out: &mut [f64]) {
        for p in &self.parts {
            let r = p.offset..p.offset + p.space.dim();
            let ru = p.unit_offset..p.unit_offset + p.space.unit_dim();
            p.space.map_unit(&u[ru], &mut out[r]);
        }
    }

    fn enforce_bounds(&self, q: &mut [f64]) {
        for p in &self.parts {
            p.space.enforce_bounds(&mut q[p.offset..p.offset + p.space.dim()]);
        }
    }

    fn satisfies_bounds(&self, q: &[f64]) -> bool {
        self.parts.iter().all(|p| p.space.satisfies_bounds(&q[p.offset..p.offset + p.space.dim()]))
    }

    fn max_extent(&self) -> f64 {
        self.combine(self.parts.iter().map(|p| (p.weight, p.space.max_extent())))
    }

    /// The largest over the parts (each part's own fraction), as OMPL's compound spaces.
    fn extent_fraction(&self, a: &[f64], b: &[f64]) -> f64 {
        self.parts
            .iter()
            .map(|p| {
                let r = p.offset..p.offset + p.space.dim();
                p.space.extent_fraction(&a[r.clone()], &b[r])
            })
            .fold(0.0, f64::max)
    }

    fn name(&self) -> String {
        let parts: Vec<String> =
            self.parts.iter().map(|p| format!("{}·{}", p.weight, p.space.name())).collect();
        format!("Compound[{}; p={}]", parts.join(" × "), self.p)
    }

    fn boxed_clone(&self) -> Box<dyn Space> {
        Box::new(self.clone())
    }
}
