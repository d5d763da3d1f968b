//! OMPL's `sampleUniformNear`: a state drawn near a given one, within the planner's range —
//! the box sampler over real vectors, angles and their products ([`NearBox`]), and for other
//! spaces a direction from the sampler and a distance uniform in volume ([`sample_near`]).
//! KPIECE1, LBKPIECE1 and EST (geometric and kinodynamic) draw their expansions with it.
//! Cost: one uniform number per coordinate (the box), or one sample and one interpolation.

use super::ctx::Ctx;
use crate::space::{Space, Topology};

/// OMPL's `sampleUniformNear(c, range)` box over a space of real vectors, angles and their
/// products: coordinate i is drawn uniformly from [c_i − h_i, c_i + h_i] ∩ its bounds, with
/// h_i = range · share_i. OMPL's compound sampler gives part i the distance
/// `range · w_i / Σ w_j` (its metric weights); cfree's product (Σ c_i ρ_i^p)^{1/p} weighs part
/// i's distance by c_i^{1/p} (1 for p = ∞: the max ignores weights), so part i's share is
/// c_i^{1/p} / Σ_j c_j^{1/p}, nested products multiplying their shares. Default SE(2)
/// (c = 1, 0.25, p = 2) and OMPL's SE(2) (1 and 0.5, p = 1) both give 2/3 to the position and
/// 1/3 to the angle; a lone real vector or angle gets 1. A part of weight 0 keeps its parent's
/// share. Real coordinates are drawn inside their bounds, as OMPL's `RealVectorStateSampler`
/// does — never drawn past a bound and clamped onto it, which put a third of the samples of a
/// state near a wall exactly on the bound, an invalid state the lazy LBKPIECE1 then grew its
/// tree from — and angles wrap. Cost: one uniform number per coordinate.
#[derive(Debug, Clone)]
pub(crate) struct NearBox {
    pub(super) share: Vec<f64>,
    pub(super) lo: Vec<f64>,
    pub(super) hi: Vec<f64>,
}

impl NearBox {
    /// The box of `space`, `None` when its topology has a part without one (a quaternion, an
    /// opaque metric).
    pub fn new<S: Space>(space: &S) -> Option<Self> {
        fn walk(t: &Topology, share: f64, out: &mut Vec<(f64, bool)>) -> bool {
            match t {
                Topology::Real { len, .. } => {
                    out.extend(std::iter::repeat_n((share, false), *len));
                    true
                }
                Topology::Angle => {
                    out.push((share, true));
                    true
                }
                Topology::Product { parts, p } => {
                    let lin = |c: f64| if p.is_finite() { c.max(0.0).powf(1.0 / p) } else { 1.0 };
                    let sum: f64 = parts.iter().map(|(_, c)| lin(*c)).sum();
                    parts.iter().all(|(part, c)| {
                        let l = lin(*c);
                        let s = if l > 0.0 && sum.is_finite() { share * l / sum } else { share };
                        walk(part, s, out)
                    })
                }
                _ => false,
            }
        }
        let mut coords = vec![];
        if !walk(&space.topology(), 1.0, &mut coords) || coords.len() != space.dim() {
            return None;
        }
        let (mut a, mut b) = (vec![0.0; space.dim()], vec![0.0; space.dim()]);
        space.map_unit(&vec![0.0; space.unit_dim()], &mut a);
        space.map_unit(&vec![1.0; space.unit_dim()], &mut b);
        let mut near = NearBox { share: vec![], lo: vec![], hi: vec![] };
        for (i, &(share, angle)) in coords.iter().enumerate() {
            near.share.push(share);
            let (l, h) = (a[i].min(b[i]), a[i].max(b[i]));
            let bounded = !angle && l <= h;
            near.lo.push(if bounded { l } else { f64::NEG_INFINITY });
            near.hi.push(if bounded { h } else { f64::INFINITY });
        }
        Some(near)
    }

    /// A state near `c` into `out`, `unit` giving uniform numbers in [0, 1) (one a
    /// coordinate); the caller enforces the space's bounds (angles wrap).
    pub fn sample(&self, range: f64, mut unit: impl FnMut() -> f64, c: &[f64], out: &mut [f64]) {
        for (i, (o, &x)) in out.iter_mut().zip(c).enumerate() {
            let h = range * self.share[i];
            let (a, b) = ((x - h).max(self.lo[i]), (x + h).min(self.hi[i]));
            // A centre outside its bounds (not a state of the space) gives an empty interval:
            // the bound nearest it.
            *o = if a <= b { a + (b - a) * unit() } else { x.clamp(self.lo[i], self.hi[i]) };
        }
    }
}

/// OMPL's `sampleUniformNear(c, range)` into `out`: the [`NearBox`] where the space has one,
/// then bounds enforced; else (quaternions, opaque metrics) a direction from the sampler and a
/// distance up to `range`, uniform in volume (as EST).
pub(crate) fn sample_near<S, V>(ctx: &mut Ctx<'_, S, V>, near: Option<&NearBox>, c: &[f64], out: &mut [f64])
where
    S: Space + Clone,
    V: FnMut(&[f64]) -> bool,
{
    if let Some(near) = near {
        let range = ctx.range;
        near.sample(range, || ctx.unit(), c, out);
        ctx.space.enforce_bounds(out);
        return;
    }
    let mut dir = vec![0.0; c.len()];
    ctx.sample(&mut dir);
    let dist = ctx.space.distance(c, &dir);
    let want = ctx.range * ctx.unit().powf(1.0 / c.len() as f64);
    if dist > want && dist > 0.0 {
        ctx.space.interpolate(c, &dir, want / dist, out);
    } else {
        out.copy_from_slice(&dir);
    }
}
