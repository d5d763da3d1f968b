//! Reeds–Shepp paths (Reeds & Shepp 1990): the shortest path of a car with turning radius ρ
//! that may drive forwards and backwards, between two poses `[x, y, θ]`. A path has at most
//! five segments (L, R, S) with at most two cusps; the 48 forms come from the families CSC,
//! CCC, CCCC, CCSC and CCSCC and their time-flip, reflection and backwards variants.
//!
//! The formulas are the paper's 8.1–8.11 (with its two known typos corrected), in the frame
//! of the start pose scaled by 1/ρ, in the form OMPL's `ReedsSheppStateSpace` uses, so that
//! lengths agree with it to 1e-9 (tested). Each family is evaluated for the four symmetric
//! variants and the shortest feasible form kept (≈ 0.3 µs a pair).
//!
//! A segment length is signed: negative means driving backwards. Reeds–Shepp distance is a
//! metric (symmetric, triangle inequality), unlike Dubins.

use super::dubins::{sample_path, walk, Turn};
use std::f64::consts::PI;

const TWO_PI: f64 = 2.0 * PI;
const HALF_PI: f64 = 0.5 * PI;
const ZERO: f64 = 10.0 * f64::EPSILON;

use Turn::{Left as L, Right as R, Straight as S};

/// The 18 segment sequences of the Reeds–Shepp families (`None` pads to five segments);
/// signs of the lengths give the 48 forms with cusps.
const TYPES: [[Option<Turn>; 5]; 18] = [
    [Some(L), Some(R), Some(L), None, None],
    [Some(R), Some(L), Some(R), None, None],
    [Some(L), Some(R), Some(L), Some(R), None],
    [Some(R), Some(L), Some(R), Some(L), None],
    [Some(L), Some(R), Some(S), Some(L), None],
    [Some(R), Some(L), Some(S), Some(R), None],
    [Some(L), Some(S), Some(R), Some(L), None],
    [Some(R), Some(S), Some(L), Some(R), None],
    [Some(L), Some(R), Some(S), Some(R), None],
    [Some(R), Some(L), Some(S), Some(L), None],
    [Some(R), Some(S), Some(R), Some(L), None],
    [Some(L), Some(S), Some(L), Some(R), None],
    [Some(L), Some(S), Some(R), None, None],
    [Some(R), Some(S), Some(L), None, None],
    [Some(L), Some(S), Some(L), None, None],
    [Some(R), Some(S), Some(R), None, None],
    [Some(L), Some(R), Some(S), Some(L), Some(R)],
    [Some(R), Some(L), Some(S), Some(R), Some(L)],
];

/// A Reeds–Shepp path: up to five segments with signed lengths in units of ρ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReedsSheppPath {
    /// Segment kinds; `None` ends the path early.
    pub word: [Option<Turn>; 5],
    /// Signed segment lengths in units of ρ (negative = backwards).
    pub segments: [f64; 5],
    /// The turning radius ρ.
    pub radius: f64,
}

/// Centred remainder: x mod 2π in [−π, π].
fn mod2pi(x: f64) -> f64 {
    let v = x % TWO_PI;
    if v < -PI {
        v + TWO_PI
    } else if v > PI {
        v - TWO_PI
    } else {
        v
    }
}

fn polar(x: f64, y: f64) -> (f64, f64) {
    ((x * x + y * y).sqrt(), y.atan2(x))
}

fn tau_omega(u: f64, v: f64, xi: f64, eta: f64, phi: f64) -> (f64, f64) {
    let delta = mod2pi(u - v);
    let a = u.sin() - delta.sin();
    let b = u.cos() - delta.cos() - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (delta.cos() - v.cos() - u.cos()) + 3.0;
    let tau = if t2 < 0.0 { mod2pi(t1 + PI) } else { mod2pi(t1) };
    (tau, mod2pi(tau - u + v - phi))
}

// Formula 8.1.
fn lp_sp_lp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (u, t) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if t >= -ZERO {
        let v = mod2pi(phi - t);
        if v >= -ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// Formula 8.2.
fn lp_sp_rp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (u1, t1) = polar(x + phi.sin(), y - 1.0 - phi.cos());
    let u1 = u1 * u1;
    if u1 >= 4.0 {
        let u = (u1 - 4.0).sqrt();
        let theta = 2.0f64.atan2(u);
        let t = mod2pi(t1 + theta);
        let v = mod2pi(t - phi);
        if t >= -ZERO && v >= -ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// Formula 8.3 (typo in the paper corrected).
fn lp_rm_l(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (u1, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if u1 <= 4.0 {
        let u = -2.0 * (0.25 * u1).asin();
        let t = mod2pi(theta + 0.5 * u + PI);
        let v = mod2pi(phi - t + u);
        if t >= -ZERO && u <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// Formula 8.7.
fn lp_rup_lum_rm(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let xi = x + phi.sin();
    let eta = y - 1.0 - phi.cos();
    let rho = 0.25 * (2.0 + (xi * xi + eta * eta).sqrt());
    if rho <= 1.0 {
        let u = rho.acos();
        let (t, v) = tau_omega(u, -u, xi, eta, phi);
        if t >= -ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// Formula 8.8.
fn lp_rum_lum_rp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let xi = x + phi.sin();
    let eta = y - 1.0 - phi.cos();
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if (0.0..=1.0).contains(&rho) {
        let u = -rho.acos();
        if u >= -HALF_PI {
            let (t, v) = tau_omega(u, u, xi, eta, phi);
            if t >= -ZERO && v >= -ZERO {
                return Some((t, u, v));
            }
        }
    }
    None
}

// Formula 8.9.
fn lp_rm_sm_lm(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let (rho, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if rho >= 2.0 {
        let r = (rho * rho - 4.0).sqrt();
        let u = 2.0 - r;
        let t = mod2pi(theta + r.atan2(-2.0));
        let v = mod2pi(phi - HALF_PI - t);
        if t >= -ZERO && u <= ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// Formula 8.10.
fn lp_rm_sm_rm(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let xi = x + phi.sin();
    let eta = y - 1.0 - phi.cos();
    let (rho, theta) = polar(-eta, xi);
    if rho >= 2.0 {
        let t = theta;
        let u = 2.0 - rho;
        let v = mod2pi(t + HALF_PI - phi);
        if t >= -ZERO && u <= ZERO && v <= ZERO {
            return Some((t, u, v));
        }
    }
    None
}

// Formula 8.11 (typo in the paper corrected).
fn lp_rm_slm_rp(x: f64, y: f64, phi: f64) -> Option<(f64, f64, f64)> {
    let xi = x + phi.sin();
    let eta = y - 1.0 - phi.cos();
    let (rho, _) = polar(xi, eta);
    if rho >= 2.0 {
        let u = 4.0 - (rho * rho - 4.0).sqrt();
        if u <= ZERO {
            let t = mod2pi(((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta));
            let v = mod2pi(t - phi);
            if t >= -ZERO && v >= -ZERO {
                return Some((t, u, v));
            }
        }
    }
    None
}

type Formula = fn(f64, f64, f64) -> Option<(f64, f64, f64)>;

struct Best {
    len: f64,
    path: ([Option<Turn>; 5], [f64; 5]),
}

impl Best {
    /// Offers a candidate whose comparison length is `l` (the total minus any fixed
    /// quarter-turns, compared as OMPL does).
    fn offer(&mut self, l: f64, offset: f64, ty: usize, seg: [f64; 5]) {
        if self.len - offset > l {
            self.len = l + offset;
            self.path = (TYPES[ty], seg);
        }
    }
}

/// Tries a three-length formula under its four symmetries (as is, time flip, reflection,
/// both): `build(t, u, v)` makes the segment lengths, `ty` / `ty_r` the types before and
/// after reflection, `weight` the comparison length, `offset` the fixed part of the length.
#[allow(clippy::too_many_arguments)]
fn four(
    best: &mut Best,
    f: Formula,
    (x, y, phi): (f64, f64, f64),
    ty: usize,
    ty_r: usize,
    weight: fn(f64, f64, f64) -> f64,
    offset: f64,
    build: fn(f64, f64, f64) -> [f64; 5],
) {
    let variants =
        [(x, y, phi, 1.0, ty), (-x, y, -phi, -1.0, ty), (x, -y, -phi, 1.0, ty_r), (-x, -y, phi, -1.0, ty_r)];
    for (xx, yy, pp, sign, t) in variants {
        if let Some((a, b, c)) = f(xx, yy, pp) {
            best.offer(weight(a, b, c), offset, t, build(a, b, c).map(|s| s * sign));
        }
    }
}

fn sum3(t: f64, u: f64, v: f64) -> f64 {
    t.abs() + u.abs() + v.abs()
}

fn sum_cccc(t: f64, u: f64, v: f64) -> f64 {
    t.abs() + 2.0 * u.abs() + v.abs()
}

/// The shortest Reeds–Shepp path in the normalised frame (start at the origin, heading 0,
/// unit radius) to `(x, y, phi)`.
fn normalised(x: f64, y: f64, phi: f64) -> ([Option<Turn>; 5], [f64; 5]) {
    let mut best = Best { len: f64::INFINITY, path: (TYPES[0], [f64::INFINITY, 0.0, 0.0, 0.0, 0.0]) };
    let p = (x, y, phi);
    let (cp, sp) = (phi.cos(), phi.sin());
    let back = (x * cp + y * sp, x * sp - y * cp, phi);
    // CSC
    four(&mut best, lp_sp_lp, p, 14, 15, sum3, 0.0, |t, u, v| [t, u, v, 0.0, 0.0]);
    four(&mut best, lp_sp_rp, p, 12, 13, sum3, 0.0, |t, u, v| [t, u, v, 0.0, 0.0]);
    // CCC, forwards then backwards
    four(&mut best, lp_rm_l, p, 0, 1, sum3, 0.0, |t, u, v| [t, u, v, 0.0, 0.0]);
    four(&mut best, lp_rm_l, back, 0, 1, sum3, 0.0, |t, u, v| [v, u, t, 0.0, 0.0]);
    // CCCC
    four(&mut best, lp_rup_lum_rm, p, 2, 3, sum_cccc, 0.0, |t, u, v| [t, u, -u, v, 0.0]);
    four(&mut best, lp_rum_lum_rp, p, 2, 3, sum_cccc, 0.0, |t, u, v| [t, u, u, v, 0.0]);
    // CCSC, forwards then backwards (a fixed quarter turn)
    four(&mut best, lp_rm_sm_lm, p, 4, 5, sum3, HALF_PI, |t, u, v| [t, -HALF_PI, u, v, 0.0]);
    four(&mut best, lp_rm_sm_rm, p, 8, 9, sum3, HALF_PI, |t, u, v| [t, -HALF_PI, u, v, 0.0]);
    four(&mut best, lp_rm_sm_lm, back, 6, 7, sum3, HALF_PI, |t, u, v| [v, u, -HALF_PI, t, 0.0]);
    four(&mut best, lp_rm_sm_rm, back, 10, 11, sum3, HALF_PI, |t, u, v| [v, u, -HALF_PI, t, 0.0]);
    // CCSCC (two fixed quarter turns)
    four(&mut best, lp_rm_slm_rp, p, 16, 17, sum3, PI, |t, u, v| [t, -HALF_PI, u, -HALF_PI, v]);
    best.path
}

/// The shortest Reeds–Shepp path from `a` to `b` (each `[x, y, θ]`) with turning radius
/// `radius` (> 0).
pub fn reeds_shepp(a: &[f64], b: &[f64], radius: f64) -> ReedsSheppPath {
    let dx = b[0] - a[0];
    let dy = b[1] - a[1];
    let dth = b[2] - a[2];
    let (s, c) = a[2].sin_cos();
    let x = c * dx + s * dy;
    let y = -s * dx + c * dy;
    let (word, segments) = normalised(x / radius, y / radius, dth);
    ReedsSheppPath { word, segments, radius }
}

impl ReedsSheppPath {
    /// Total length (sum of |segment|), in the units of the poses.
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|s| s.abs()).sum::<f64>() * self.radius
    }

    /// The word with directions, e.g. `"L+R-L+"` (`+` forwards, `-` backwards); segments of
    /// zero length are kept so the family stays visible.
    pub fn word_str(&self) -> String {
        let mut s = String::new();
        for (t, l) in self.word.iter().zip(self.segments) {
            if let Some(t) = t {
                s.push(t.letter());
                s.push(if l < 0.0 { '-' } else { '+' });
            }
        }
        s
    }

    /// Signed segment lengths in the units of the poses, one per segment of the word.
    pub fn segment_lengths(&self) -> Vec<f64> {
        self.word
            .iter()
            .zip(self.segments)
            .filter(|(t, _)| t.is_some())
            .map(|(_, l)| l * self.radius)
            .collect()
    }

    /// The number of cusps (changes of driving direction).
    pub fn cusps(&self) -> usize {
        let signs: Vec<bool> =
            self.segment_lengths().into_iter().filter(|l| *l != 0.0).map(|l| l < 0.0).collect();
        signs.windows(2).filter(|w| w[0] != w[1]).count()
    }

    /// The pose a fraction `t` ∈ [0, 1] of the way (by length) along the path from `from`;
    /// θ is wrapped to [−π, π).
    pub fn state_at(&self, from: &[f64], t: f64, out: &mut [f64]) {
        let segs = self.word.iter().zip(self.segments).map_while(|(t, l)| t.map(|t| (t, l)));
        walk(from, self.radius, segs, t, out);
    }

    /// Poses along the path from `from`, at most `step` apart (both ends included).
    pub fn sample(&self, from: &[f64], step: f64) -> Vec<[f64; 3]> {
        sample_path(self.length(), step, |t, out| self.state_at(from, t, out))
    }
}
