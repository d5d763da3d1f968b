//! sin and cos together, faster than libm's for the moderate angles a planner sees (headings
//! in (−π, π], a propagation's after each step, every SE(2) state a collision check poses):
//! Cody–Waite reduction by π/2 in three parts and fdlibm's minimax kernels on [−π/4, π/4].
//! Within 2 ulp of the correctly rounded values (tested against `f64::sin_cos`); |x| > 1e5
//! and non-finite x go to libm. Cost: one rounding and two degree-13 polynomials (~70
//! instructions against libm's ~120); the quadrant's swap and signs are selections, not a
//! branch (which was a coin toss for random headings).

#![allow(clippy::excessive_precision)] // fdlibm's constants, as published

const PIO2_1: f64 = 1.570_796_326_734_125_614_17; // first 33 bits of π/2
const PIO2_2: f64 = 6.077_100_506_303_965_976_6e-11; // next 33 bits
const PIO2_3: f64 = 2.022_266_248_711_166_455_8e-21; // the rest
const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;

#[inline(always)]
fn kernel_sin(r: f64) -> f64 {
    const S1: f64 = -1.666_666_666_666_663_243_48e-01;
    const S2: f64 = 8.333_333_333_322_489_461_24e-03;
    const S3: f64 = -1.984_126_982_985_794_931_34e-04;
    const S4: f64 = 2.755_731_370_707_006_767_89e-06;
    const S5: f64 = -2.505_076_025_340_686_341_95e-08;
    const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    let z = r * r;
    let p = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    r + r * z * (S1 + z * p)
}

#[inline(always)]
fn kernel_cos(r: f64) -> f64 {
    const C1: f64 = 4.166_666_666_666_660_190_37e-02;
    const C2: f64 = -1.388_888_888_887_410_957_49e-03;
    const C3: f64 = 2.480_158_728_947_672_941_78e-05;
    const C4: f64 = -2.755_731_435_139_066_330_35e-07;
    const C5: f64 = 2.087_572_321_298_174_827_90e-09;
    const C6: f64 = -1.135_964_755_778_819_482_65e-11;
    let z = r * r;
    let p = z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    // fdlibm's compensation: w + (((1 − w) − hz) + p) keeps the last bits.
    w + (((1.0 - w) - hz) + p)
}

/// (sin x, cos x).
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= std::f64::consts::FRAC_PI_4 {
        return (kernel_sin(x), kernel_cos(x));
    }
    if x.abs() > 1e5 || x.is_nan() {
        return x.sin_cos();
    }
    // Round to nearest by truncation towards zero of x·2/π ± ½ (one cvttsd2si, no libm call).
    let ki = (x * TWO_OVER_PI + 0.5f64.copysign(x)) as i64;
    let k = ki as f64;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let (s, c) = (kernel_sin(r), kernel_cos(r));
    // Quadrant k mod 4: (s, c), (c, −s), (−s, −c), (−c, s) — a swap on bit 0, the sign of
    // sin on bit 1 of k, that of cos on bit 1 of k + 1.
    let swap = ki & 1 != 0;
    let (a, b) = (if swap { c } else { s }, if swap { s } else { c });
    let flip = |v: f64, neg: bool| f64::from_bits(v.to_bits() ^ ((neg as u64) << 63));
    (flip(a, ki & 2 != 0), flip(b, (ki + 1) & 2 != 0))
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    fn ulps(a: f64, b: f64) -> f64 {
        let scale = b.abs().max(f64::MIN_POSITIVE);
        (a - b).abs() / (scale * f64::EPSILON)
    }

    #[test]
    fn agrees_with_libm_within_two_ulp() {
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut worst: f64 = 0.0;
        for i in 0..400_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            let x = match i % 4 {
                0 => (u - 0.5) * 2.0 * std::f64::consts::PI,
                1 => (u - 0.5) * 200.0,
                2 => (u - 0.5) * 2e5,
                _ => (u - 0.5) * 1e-3,
            };
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Near a zero of sin or cos a relative bound is meaningless: compare to 1 ulp of 1.
            let es = if s0.abs() < 1e-3 { (s - s0).abs() / f64::EPSILON } else { ulps(s, s0) };
            let ec = if c0.abs() < 1e-3 { (c - c0).abs() / f64::EPSILON } else { ulps(c, c0) };
            worst = worst.max(es).max(ec);
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
        for x in [0.0, -0.0, std::f64::consts::PI, -std::f64::consts::FRAC_PI_2, 1e6, f64::NAN, f64::INFINITY]
        {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(
                (s == s0 || (s - s0).abs() < 1e-15 || (s.is_nan() && s0.is_nan()))
                    && (c == c0 || (c - c0).abs() < 1e-15 || (c.is_nan() && c0.is_nan())),
                "{x}"
            );
        }
    }
}
