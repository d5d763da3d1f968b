//! Distance lower bounds from a box of configurations, for the kd-tree's pruning, built from
//! a metric's [`Topology`].
//!
//! For a box B (per-coordinate intervals of *canonical* coordinates: angles wrapped into
//! [−π, π), quaternions flipped to w ≥ 0) and a query q, `lower_bound` returns a value
//! ≤ ρ(q, x) for every x ∈ B:
//! - R^n with Lp: the Lp norm of the per-coordinate gaps to the box;
//! - SO(2): 0 if q's angle lies in the interval, else the circular distance to the nearer end
//!   (the nearest point of an arc to a point outside it is an endpoint);
//! - SO(3): with c the Euclidean distance from ±q to the box (the smaller), the rotation angle
//!   is at least 4·asin(c/2) (chord c between unit quaternions at angle φ is 2 sin(φ/2), and
//!   the rotation angle is 2φ), minus 4e-6 for quaternions normalised only to 1e-6;
//! - products: the same weighted Lp combination of the parts' bounds (monotone in each).
//!
//! `scale` gives each coordinate's contribution to distance per unit of spread, which picks
//! the split coordinate. Cost O(dim) per bound.

use crate::space::{angle_distance, wrap_angle, Norm, Topology};

#[derive(Debug, Clone)]
enum Block {
    Real { off: usize, len: usize, norm: Norm },
    Angle { off: usize },
    Quat { off: usize },
    Product { parts: Vec<(Block, f64)>, p: f64 },
}

/// A compiled topology: bounds, canonical coordinates, split scales.
#[derive(Debug, Clone)]
pub(crate) struct Bounder {
    root: Option<Block>,
    /// Per-coordinate scale for choosing split coordinates.
    pub scale: Vec<f64>,
    angles: Vec<usize>,
    quats: Vec<usize>,
    /// For weighted-L2 products of R^n (L2) and angle blocks (SE(2), R^n × SO(2)^k, …): the
    /// bound squared is Σ w_i g_i² over coordinates, computed in one flat loop.
    flat: Option<Vec<(usize, bool, f64)>>,
    /// Whether the coordinates are (x, y, θ) with only θ an angle (SE(2)'s layout): their
    /// canonical coordinates are written out, not copied and wrapped in a loop (~70
    /// instructions a kd-tree query).
    xy_theta: bool,
}

/// Flattens a product of L2 blocks and angles under p = 2 into (coordinate, is_angle, w).
fn flatten(b: &Block, w: f64, out: &mut Vec<(usize, bool, f64)>) -> bool {
    match b {
        Block::Real { off, len, norm: Norm::L2 } => {
            out.extend((*off..off + len).map(|i| (i, false, w)));
            true
        }
        Block::Angle { off } => {
            out.push((*off, true, w));
            true
        }
        Block::Product { parts, p } if *p == 2.0 => parts.iter().all(|(b, pw)| flatten(b, w * pw, out)),
        _ => false,
    }
}

/// The circular distance of canonical angles (both in [−π, π)): no remainder needed.
#[inline(always)]
pub(crate) fn canonical_angle_distance(a: f64, b: f64) -> f64 {
    // Branch-free (a minimum, not a jump: the comparison is a coin toss for random pairs);
    // the same value as choosing by d > π, since d ≤ π ⇒ d ≤ τ − d.
    let d = (a - b).abs();
    let e = std::f64::consts::TAU - d;
    if e < d {
        e
    } else {
        d
    }
}

fn compile(
    t: &Topology,
    off: usize,
    factor: f64,
    scale: &mut [f64],
    angles: &mut Vec<usize>,
    quats: &mut Vec<usize>,
) -> Block {
    match t {
        Topology::Real { len, norm } => {
            scale[off..off + len].fill(factor);
            Block::Real { off, len: *len, norm: *norm }
        }
        Topology::Angle => {
            scale[off] = factor;
            angles.push(off);
            Block::Angle { off }
        }
        Topology::Quaternion => {
            scale[off..off + 4].fill(2.0 * factor);
            quats.push(off);
            Block::Quat { off }
        }
        Topology::Product { parts, p } => {
            let mut o = off;
            let mut out = Vec::with_capacity(parts.len());
            for (part, w) in parts {
                let f = if p.is_infinite() { *w } else { w.powf(1.0 / p) };
                out.push((compile(part, o, factor * f, scale, angles, quats), *w));
                o += part.len();
            }
            Block::Product { parts: out, p: *p }
        }
        Topology::Opaque { .. } => unreachable!("opaque topologies are not compiled"),
    }
}

impl Bounder {
    /// Compiles `t`; `None` bounds (an opaque part) mean no pruning is possible.
    pub fn new(t: &Topology) -> Self {
        let n = t.len();
        let (mut scale, mut angles, mut quats) = (vec![1.0; n], vec![], vec![]);
        let root = (!t.has_opaque()).then(|| compile(t, 0, 1.0, &mut scale, &mut angles, &mut quats));
        let flat = root.as_ref().and_then(|b| {
            let mut f = vec![];
            (matches!(b, Block::Product { .. }) && flatten(b, 1.0, &mut f)).then_some(f)
        });
        let xy_theta = n == 3 && angles == [2] && quats.is_empty();
        Bounder { root, scale, angles, quats, flat, xy_theta }
    }

    /// For a weighted-L2 product of L2 reals and angles: per coordinate, its weight and
    /// whether it is an angle (ρ² = Σ w_k g_k², g_k the coordinate's gap or circular gap).
    pub fn flat_weights(&self) -> Option<(Vec<f64>, Vec<bool>)> {
        let flat = self.flat.as_ref()?;
        let n = self.scale.len();
        let (mut w, mut a) = (vec![0.0; n], vec![false; n]);
        for &(i, angle, wi) in flat {
            w[i] = wi;
            a[i] = angle;
        }
        Some((w, a))
    }

    /// Whether the metric is the plain Euclidean norm on every coordinate.
    pub fn is_euclidean(&self) -> bool {
        matches!(self.root, Some(Block::Real { norm: Norm::L2, .. }))
    }

    /// Whether the metric can be bounded at all.
    pub fn prunes(&self) -> bool {
        self.root.is_some()
    }

    /// Writes the canonical coordinates of `q` into `out`.
    #[inline]
    pub fn canonical(&self, q: &[f64], out: &mut [f64]) {
        if self.xy_theta {
            out[..3].copy_from_slice(&Self::canonical_xy_theta(q));
            return;
        }
        out.copy_from_slice(q);
        for &a in &self.angles {
            out[a] = wrap_angle(out[a]);
        }
        for &o in &self.quats {
            if out[o + 3] < 0.0 {
                for v in &mut out[o..o + 4] {
                    *v = -*v;
                }
            }
        }
    }

    /// [`Bounder::canonical`] for the (x, y, θ) layout, written out.
    #[inline(always)]
    pub fn canonical_xy_theta(q: &[f64]) -> [f64; 3] {
        let q = &q[..3];
        [q[0], q[1], wrap_angle(q[2])]
    }

    /// A lower bound on the distance from canonical `q` to any point of the box `[lo, hi]`.
    #[inline]
    pub fn lower_bound(&self, q: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
        if let Some(flat) = &self.flat {
            let mut s = 0.0;
            for &(i, angle, w) in flat {
                let (x, l, h) = (q[i], lo[i], hi[i]);
                let g = if !angle {
                    gap(x, l, h)
                } else if x >= l && x <= h {
                    0.0
                } else {
                    canonical_angle_distance(x, l).min(canonical_angle_distance(x, h))
                };
                s += w * g * g;
            }
            // Rounding: the bound must never exceed a true distance computed differently.
            return s.sqrt() * (1.0 - 1e-12);
        }
        match &self.root {
            Some(b) => block_bound(b, q, lo, hi),
            None => 0.0,
        }
    }
}

#[inline(always)]
fn gap(x: f64, lo: f64, hi: f64) -> f64 {
    (lo - x).max(x - hi).max(0.0)
}

fn block_bound(b: &Block, q: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
    match b {
        Block::Real { off, len, norm } => {
            let r = *off..off + len;
            let (q, lo, hi) = (&q[r.clone()], &lo[r.clone()], &hi[r]);
            match norm {
                Norm::L2 => {
                    let mut s = 0.0;
                    for ((x, l), h) in q.iter().zip(lo).zip(hi) {
                        let g = gap(*x, *l, *h);
                        s += g * g;
                    }
                    s.sqrt()
                }
                Norm::L1 => (0..q.len()).map(|k| gap(q[k], lo[k], hi[k])).sum(),
                Norm::LInf => (0..q.len()).fold(0.0, |m, k| f64::max(m, gap(q[k], lo[k], hi[k]))),
                Norm::Lp(p) => {
                    (0..q.len()).map(|k| gap(q[k], lo[k], hi[k]).powf(*p)).sum::<f64>().powf(1.0 / p)
                }
            }
        }
        Block::Angle { off } => {
            let (x, l, h) = (q[*off], lo[*off], hi[*off]);
            if x >= l && x <= h {
                0.0
            } else {
                angle_distance(x, l).min(angle_distance(x, h))
            }
        }
        Block::Quat { off } => {
            let (mut dp, mut dm) = (0.0, 0.0);
            for k in *off..off + 4 {
                let gp = gap(q[k], lo[k], hi[k]);
                let gm = gap(-q[k], lo[k], hi[k]);
                dp += gp * gp;
                dm += gm * gm;
            }
            let c = dp.min(dm).sqrt();
            (4.0 * (c / 2.0).min(1.0).asin() - 4e-6).max(0.0)
        }
        Block::Product { parts, p } => {
            let vals = parts.iter().map(|(b, w)| (*w, block_bound(b, q, lo, hi)));
            if *p == 2.0 {
                vals.map(|(w, v)| w * v * v).sum::<f64>().sqrt()
            } else if *p == 1.0 {
                vals.map(|(w, v)| w * v).sum()
            } else if p.is_infinite() {
                vals.fold(0.0, |m, (w, v)| f64::max(m, w * v))
            } else {
                vals.map(|(w, v)| w * v.powf(*p)).sum::<f64>().powf(1.0 / p)
            }
        }
    }
}
