//! Dubins paths (Dubins 1957): the shortest forward-only path of a car with turning radius ρ
//! between two poses `[x, y, θ]`, made of three segments, each a left turn (L), a right turn
//! (R) or a straight line (S): one of the six words LSL, RSR, LSR, RSL, RLR, LRL.
//!
//! The closed forms are Shkel & Lumelsky's (2001) in the normalised frame: d = |Δp| / ρ,
//! α = θ_a − φ and β = θ_b − φ with φ the heading of Δp; all six words are evaluated and
//! the shortest kept (≈ 40 ns). Tolerances follow OMPL's `DubinsStateSpace` so lengths agree
//! with it to 1e-9 in the near-degenerate cases too: coincident poses give the empty LSL
//! path, an angle within 5e-7 of 2π counts as 0, a word whose discriminant is ≥ −1e-7
//! counts as feasible.
//!
//! Segment lengths are kept in units of ρ (angles, in radians, for turns); `length()` is in
//! the units of the poses. Dubins distance is **not symmetric**: ρ(a, b) ≠ ρ(b, a).

use std::f64::consts::PI;

const TWO_PI: f64 = 2.0 * PI;
const EPS: f64 = 1e-6;
const ZERO: f64 = -1e-7;

/// One segment kind of a car path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Turn {
    /// Turn left (counter-clockwise) on a circle of radius ρ.
    Left,
    /// Straight ahead.
    Straight,
    /// Turn right (clockwise).
    Right,
}

impl Turn {
    /// `L`, `S` or `R`.
    pub fn letter(self) -> char {
        match self {
            Turn::Left => 'L',
            Turn::Straight => 'S',
            Turn::Right => 'R',
        }
    }
}

use Turn::{Left as L, Right as R, Straight as S};

/// The six Dubins words, in the order they are tried.
pub const DUBINS_WORDS: [[Turn; 3]; 6] = [[L, S, L], [R, S, R], [R, S, L], [L, S, R], [R, L, R], [L, R, L]];

/// A Dubins path: its word and segment lengths (in units of the radius).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DubinsPath {
    /// The word, e.g. `[Left, Straight, Left]`.
    pub word: [Turn; 3],
    /// Segment lengths in units of ρ (≥ 0).
    pub segments: [f64; 3],
    /// The turning radius ρ.
    pub radius: f64,
}

fn mod2pi(x: f64) -> f64 {
    if x < 0.0 && x > ZERO {
        return 0.0;
    }
    let xm = x - TWO_PI * (x / TWO_PI).floor();
    if TWO_PI - xm < 0.5 * EPS {
        0.0
    } else {
        xm
    }
}

/// The shortest Dubins path from `a` to `b` (each `[x, y, θ]`) with turning radius `radius`
/// (> 0, checked by the callers that take user input).
pub fn dubins(a: &[f64], b: &[f64], radius: f64) -> DubinsPath {
    let dx = b[0] - a[0];
    let dy = b[1] - a[1];
    let d = (dx * dx + dy * dy).sqrt() / radius;
    let th = if d > 0.0 { dy.atan2(dx) } else { 0.0 };
    let alpha = mod2pi(a[2] - th);
    let beta = mod2pi(b[2] - th);
    let (word, segments) = normalised(d, alpha, beta);
    DubinsPath { word, segments, radius }
}

fn normalised(d: f64, alpha: f64, beta: f64) -> ([Turn; 3], [f64; 3]) {
    if d < EPS && (alpha - beta).abs() < EPS {
        return (DUBINS_WORDS[0], [0.0, d, 0.0]);
    }
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    let cab = ca * cb + sa * sb;
    let mut best = (f64::INFINITY, DUBINS_WORDS[0], [0.0; 3]);
    let mut offer = |i: usize, t: f64, p: f64, q: f64| {
        let l = t + p + q;
        if l < best.0 {
            best = (l, DUBINS_WORDS[i], [t, p, q]);
        }
    };
    // LSL
    let tmp = 2.0 + d * d - 2.0 * (cab - d * (sa - sb));
    if tmp >= ZERO {
        let theta = (cb - ca).atan2(d + sa - sb);
        offer(0, mod2pi(-alpha + theta), tmp.max(0.0).sqrt(), mod2pi(beta - theta));
    }
    // RSR
    let tmp = 2.0 + d * d - 2.0 * (cab - d * (sb - sa));
    if tmp >= ZERO {
        let theta = (ca - cb).atan2(d - sa + sb);
        offer(1, mod2pi(alpha - theta), tmp.max(0.0).sqrt(), mod2pi(-beta + theta));
    }
    // RSL
    let tmp = d * d - 2.0 + 2.0 * (cab - d * (sa + sb));
    if tmp >= ZERO {
        let p = tmp.max(0.0).sqrt();
        let theta = (ca + cb).atan2(d - sa - sb) - 2.0f64.atan2(p);
        offer(2, mod2pi(alpha - theta), p, mod2pi(beta - theta));
    }
    // LSR
    let tmp = -2.0 + d * d + 2.0 * (cab + d * (sa + sb));
    if tmp >= ZERO {
        let p = tmp.max(0.0).sqrt();
        let theta = (-ca - cb).atan2(d + sa + sb) - (-2.0f64).atan2(p);
        offer(3, mod2pi(-alpha + theta), p, mod2pi(-beta + theta));
    }
    // RLR
    let tmp = 0.125 * (6.0 - d * d + 2.0 * (cab + d * (sa - sb)));
    if tmp.abs() < 1.0 {
        let p = TWO_PI - tmp.acos();
        let theta = (ca - cb).atan2(d - sa + sb);
        let t = mod2pi(alpha - theta + 0.5 * p);
        offer(4, t, p, mod2pi(alpha - beta - t + p));
    }
    // LRL
    let tmp = 0.125 * (6.0 - d * d + 2.0 * (cab - d * (sa - sb)));
    if tmp.abs() < 1.0 {
        let p = TWO_PI - tmp.acos();
        let theta = (-ca + cb).atan2(d + sa - sb);
        let t = mod2pi(-alpha + theta + 0.5 * p);
        offer(5, t, p, mod2pi(beta - alpha - t + p));
    }
    (best.1, best.2)
}

/// Moves `q = [x, y, θ]` (unit radius frame) along one segment of signed length `v`
/// (negative = backwards, used by Reeds–Shepp).
#[inline]
pub(crate) fn advance(q: &mut [f64; 3], turn: Turn, v: f64) {
    let phi = q[2];
    match turn {
        Turn::Left => {
            q[0] += (phi + v).sin() - phi.sin();
            q[1] += -(phi + v).cos() + phi.cos();
            q[2] = phi + v;
        }
        Turn::Right => {
            q[0] += -(phi - v).sin() + phi.sin();
            q[1] += (phi - v).cos() - phi.cos();
            q[2] = phi - v;
        }
        Turn::Straight => {
            q[0] += v * phi.cos();
            q[1] += v * phi.sin();
        }
    }
}

impl DubinsPath {
    /// Total length, in the units of the poses.
    pub fn length(&self) -> f64 {
        (self.segments[0] + self.segments[1] + self.segments[2]) * self.radius
    }

    /// The word as text, e.g. `"LSL"`.
    pub fn word_str(&self) -> String {
        self.word.iter().map(|t| t.letter()).collect()
    }

    /// Segment lengths in the units of the poses (turn lengths are arc lengths).
    pub fn segment_lengths(&self) -> [f64; 3] {
        self.segments.map(|s| s * self.radius)
    }

    /// The pose a fraction `t` ∈ [0, 1] of the way along the path that starts at `from`;
    /// θ is wrapped to [−π, π).
    pub fn state_at(&self, from: &[f64], t: f64, out: &mut [f64]) {
        walk(from, self.radius, self.word.iter().copied().zip(self.segments), t, out);
    }

    /// Poses along the path from `from`, at most `step` apart (both ends included).
    pub fn sample(&self, from: &[f64], step: f64) -> Vec<[f64; 3]> {
        sample_path(self.length(), step, |t, out| self.state_at(from, t, out))
    }
}

/// The pose a fraction `t` (by length) along segments of signed lengths (units of the
/// radius; negative = backwards) from `from`, θ wrapped to [−π, π). Shared by Dubins and
/// Reeds–Shepp paths.
pub(crate) fn walk(
    from: &[f64],
    radius: f64,
    segments: impl Iterator<Item = (Turn, f64)> + Clone,
    t: f64,
    out: &mut [f64],
) {
    let total: f64 = segments.clone().map(|(_, l)| l.abs()).sum();
    let mut seg = t.clamp(0.0, 1.0) * total;
    let mut q = [0.0, 0.0, from[2]];
    for (turn, len) in segments {
        if seg <= 0.0 {
            break;
        }
        let v = if len < 0.0 {
            let v = (-seg).max(len);
            seg += v;
            v
        } else {
            let v = seg.min(len);
            seg -= v;
            v
        };
        advance(&mut q, turn, v);
    }
    out[0] = q[0] * radius + from[0];
    out[1] = q[1] * radius + from[1];
    out[2] = crate::space::wrap_angle(q[2]);
}

/// Evenly spaced states along a path of length `len`, at most `step` apart, ends included.
pub(crate) fn sample_path(len: f64, step: f64, at: impl Fn(f64, &mut [f64])) -> Vec<[f64; 3]> {
    let n = if step > 0.0 && len > 0.0 { ((len / step).ceil() as usize).max(1) } else { 1 };
    (0..=n)
        .map(|i| {
            let mut q = [0.0; 3];
            at(i as f64 / n as f64, &mut q);
            q
        })
        .collect()
}
