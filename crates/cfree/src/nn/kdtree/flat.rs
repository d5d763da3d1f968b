//! A flat weighted-L2 metric (SE(2), R^n × SO(2)^k, …): ρ² = Σ w_k g_k² over coordinates,
//! g_k a real gap or a circular one, so box bounds and leaf filters need no square root and
//! no remainder (leaves of such a tree hold canonical coordinates). The box bound here is
//! O(d), branch-free; [`super::avx2`] has the same bound for three coordinates in lanes.

use super::super::bound::canonical_angle_distance;

/// A weighted-L2 product of L2 reals and angles.
#[derive(Debug, Clone)]
pub(super) struct Flat {
    pub w: Vec<f64>,
    pub angle: Vec<bool>,
    /// `w` on real axes, 0 on angles: the weight of a split plane's gap (an angle's plane
    /// bounds nothing, the circle goes round it).
    pub plane_w: Vec<f64>,
}

/// Angle-axis mask for [`Flat`]'s compile-time specialisations: bit k set when coordinate k
/// is an angle; `DYNAMIC` reads `Flat::angle` at run time instead.
pub(super) const DYNAMIC: u64 = u64::MAX;
/// SE(2): x, y real, θ an angle.
pub(super) const SE2_MASK: u64 = 0b100;

impl Flat {
    pub fn new(w: Vec<f64>, angle: Vec<bool>) -> Self {
        let plane_w = w.iter().zip(&angle).map(|(&w, &a)| if a { 0.0 } else { w }).collect();
        Flat { w, angle, plane_w }
    }

    /// Whether coordinate `k` is an angle (known at compile time unless `A` is `DYNAMIC`).
    #[inline(always)]
    pub fn is_angle<const A: u64>(&self, k: usize) -> bool {
        if A == DYNAMIC {
            self.angle[k]
        } else {
            A >> k & 1 == 1
        }
    }

    /// A lower bound on ρ² from canonical `c` to the box `[lo, hi]`, rounded down. `D` is
    /// the dimension when known at compile time (0: `c.len()`), `A` the angle axes.
    #[inline(always)]
    pub fn bound_sq<const D: usize, const A: u64>(&self, c: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
        let n = if D == 0 { c.len() } else { D };
        let (c, lo, hi, w) = (&c[..n], &lo[..n], &hi[..n], &self.w[..n]);
        let mut s = 0.0;
        for k in 0..n {
            let (x, l, h) = (c[k], lo[k], hi[k]);
            // Selections by masks, not branches: the side of the box is a coin toss to a
            // branch predictor (no NaN here: every point and query is checked on the way in).
            let real = || {
                let g = sel(l - x > x - h, l - x, x - h);
                sel(g > 0.0, g, 0.0)
            };
            let arc = || {
                let (a, b) = (canonical_angle_distance(x, l), canonical_angle_distance(x, h));
                sel(x >= l && x <= h, 0.0, sel(a < b, a, b))
            };
            let g = if A == DYNAMIC {
                sel(self.angle[k], arc(), real())
            } else if self.is_angle::<A>(k) {
                arc()
            } else {
                real()
            };
            s += w[k] * g * g;
        }
        s * (1.0 - 1e-12)
    }
}

/// `if c { a } else { b }` without a branch (a mask on the bits).
#[inline(always)]
fn sel(c: bool, a: f64, b: f64) -> f64 {
    let m = (c as u64).wrapping_neg();
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}
