//! The Sobol sequence with Joe and Kuo's direction numbers (`new-joe-kuo-6.21201`).
//!
//! Dimension 1 is van der Corput in base 2; dimension j ≥ 2 uses the primitive polynomial of
//! degree s with coefficients a and initial numbers m_1 … m_s from Joe & Kuo's table, and
//! v_k = v_{k−s} ⊕ (v_{k−s} ≫ s) ⊕ ⨁_{i=1}^{s−1} a_i v_{k−i} (32-bit direction numbers).
//! Points come in Gray-code order (Antonov–Saleev): x_{i+1} = x_i ⊕ v_c with c the index of
//! the lowest zero bit of i, one XOR per coordinate per point; point 0 is the origin, as in
//! SciPy's unscrambled `Sobol`. A start index is reached directly through the Gray code.
//!
//! Scrambling (`scrambled(seed)`) applies, as SciPy does, a random lower-triangular binary
//! matrix to each dimension's direction numbers (Matoušek's linear matrix scramble) and a
//! random digital shift; the result stays a (t, s)-sequence in base 2 (every block of 2^m
//! points from a multiple of 2^m a (t, m, s)-net), another one per seed — randomised
//! quasi-Monte Carlo, as the planners use it. Cost: O(32² · dim) once per scramble, none
//! per point.
//!
//! Limits: [`MAX_SOBOL_DIM`] dimensions and 2^32 points (32-bit direction numbers).

use super::sampler::PointSource;
use crate::{Error, Result};
use rand_core::{RngCore, SeedableRng};

/// Joe & Kuo's rows for dimensions 2 … 40, each `s a m_1 … m_s`.
const JOE_KUO: &str = "1 0 1|2 1 1 3|3 1 1 3 1|3 2 1 1 1|4 1 1 1 3 3|4 4 1 3 5 13|5 2 1 1 5 5 17|\
5 4 1 1 5 5 5|5 7 1 1 7 11 19|5 11 1 1 5 1 1|5 13 1 1 1 3 11|5 14 1 3 5 5 31|6 1 1 3 3 9 7 49|\
6 13 1 1 1 15 21 21|6 16 1 3 1 13 27 49|6 19 1 1 1 15 7 5|6 22 1 3 1 15 13 25|6 25 1 1 5 5 19 61|\
7 1 1 3 7 11 23 15 103|7 4 1 3 7 13 13 15 69|7 7 1 1 3 13 7 35 63|7 8 1 3 5 9 1 25 53|\
7 14 1 3 1 13 9 35 107|7 19 1 3 1 5 27 61 31|7 21 1 1 5 11 19 41 61|7 28 1 3 5 3 3 13 69|\
7 31 1 1 7 13 1 19 1|7 32 1 3 7 5 13 19 59|7 37 1 1 3 9 25 29 41|7 41 1 3 5 13 23 1 55|\
7 42 1 3 7 3 13 59 17|7 50 1 3 1 3 5 53 69|7 55 1 1 5 5 23 33 13|7 56 1 1 7 7 1 61 123|\
7 59 1 1 7 9 13 61 49|7 62 1 3 3 5 3 55 33|8 14 1 3 1 15 31 13 49 245|8 21 1 3 5 15 31 59 63 97|\
8 22 1 3 1 11 11 11 77 249";

/// Highest dimension [`Sobol`] supports.
pub const MAX_SOBOL_DIM: usize = 40;

const BITS: usize = 32;

/// Direction numbers v_1 … v_32 for every dimension up to `dim`.
fn direction_numbers(dim: usize) -> Vec<[u32; BITS]> {
    let mut out = Vec::with_capacity(dim);
    let mut first = [0u32; BITS];
    for (k, v) in first.iter_mut().enumerate() {
        *v = 1u32 << (31 - k);
    }
    out.push(first);
    for row in JOE_KUO.split('|').take(dim.saturating_sub(1)) {
        let nums: Vec<u32> = row.split_whitespace().map(|t| t.parse().expect("table is valid")).collect();
        let (s, a) = (nums[0] as usize, nums[1]);
        let m = &nums[2..];
        let mut v = [0u32; BITS];
        for k in 0..s.min(BITS) {
            v[k] = m[k] << (31 - k);
        }
        for k in s..BITS {
            let mut x = v[k - s] ^ (v[k - s] >> s);
            for i in 1..s {
                if (a >> (s - 1 - i)) & 1 == 1 {
                    x ^= v[k - i];
                }
            }
            v[k] = x;
        }
        out.push(v);
    }
    out
}

/// The Sobol sequence in [0, 1)^dim.
#[derive(Debug, Clone)]
pub struct Sobol {
    v: Vec<[u32; BITS]>,
    shift: Vec<u32>,
    x: Vec<u32>,
    index: u64,
}

impl Sobol {
    /// Unscrambled Sobol points in `dim` dimensions (1 ≤ dim ≤ [`MAX_SOBOL_DIM`]).
    pub fn new(dim: usize) -> Result<Self> {
        if dim == 0 || dim > MAX_SOBOL_DIM {
            return Err(Error::invalid(
                "dim",
                dim,
                format!("Sobol supports 1 to {MAX_SOBOL_DIM} dimensions"),
            ));
        }
        Ok(Sobol { v: direction_numbers(dim), shift: vec![0; dim], x: vec![0; dim], index: 0 })
    }

    /// Linear matrix scramble and digital shift drawn from `seed`; restarts at index 0.
    pub fn scrambled(mut self, seed: u64) -> Self {
        let mut rng = super::Pcg64::seed_from_u64(seed);
        for (v, shift) in self.v.iter_mut().zip(self.shift.iter_mut()) {
            // Lower-triangular L with unit diagonal; row r acts on digit r (bit 31 − r).
            let mut rows = [0u32; BITS];
            for (r, row) in rows.iter_mut().enumerate() {
                let below: u32 = if r == 0 { 0 } else { rng.next_u32() & (u32::MAX << (BITS - r)) };
                *row = below | (1u32 << (31 - r));
            }
            for col in v.iter_mut() {
                let mut y = 0u32;
                for (r, row) in rows.iter().enumerate() {
                    if (row & *col).count_ones() & 1 == 1 {
                        y |= 1u32 << (31 - r);
                    }
                }
                *col = y;
            }
            *shift = rng.next_u32();
        }
        self.with_start(0)
    }

    /// Starts at index `start` (< 2^32).
    pub fn with_start(mut self, start: u64) -> Self {
        let g = start ^ (start >> 1);
        for (x, v) in self.x.iter_mut().zip(&self.v) {
            *x = (0..BITS).filter(|&k| (g >> k) & 1 == 1).fold(0, |acc, k| acc ^ v[k]);
        }
        self.index = start;
        self
    }
}

impl PointSource for Sobol {
    fn dim(&self) -> Option<usize> {
        Some(self.v.len())
    }

    fn next_point(&mut self, out: &mut [f64]) {
        const SCALE: f64 = 1.0 / 4_294_967_296.0;
        for ((o, &x), &s) in out.iter_mut().zip(&self.x).zip(&self.shift) {
            *o = (x ^ s) as f64 * SCALE;
        }
        let c = (self.index.trailing_ones() as usize).min(BITS - 1);
        for (x, v) in self.x.iter_mut().zip(&self.v) {
            *x ^= v[c];
        }
        self.index = self.index.wrapping_add(1);
    }
}
