//! Halton and Hammersley point sets: radical inverses in the first primes.
//!
//! The radical inverse of i in base b mirrors the base-b digits of i about the point:
//! i = Σ d_k b^k ↦ φ_b(i) = Σ d_k b^{−k−1}. It is computed with integers (digits reversed
//! into a numerator over b^K) and one final division, so unscrambled values are the
//! correctly rounded rationals of the published tables (φ_2: 0, 1/2, 1/4, 3/4, 1/8, …;
//! φ_3: 0, 1/3, 2/3, 1/9, 4/9, …). Cost O(log_b i) per coordinate.
//!
//! - [`Halton`]: point i = (φ_2(i), φ_3(i), φ_5(i), …), one prime base per dimension,
//!   from a start index (default 0, which is the origin, as SciPy's unscrambled Halton).
//!   Optional scrambling applies a random permutation of {0, …, b−1} to each digit position
//!   of each dimension (Matoušek's random digit permutation), drawn from a seeded `pcg64`,
//!   over enough digits to fill a double; it breaks the linear correlation between the
//!   bases above ~ 17 that makes plain Halton streaky in high dimensions.
//! - [`Hammersley`]: n points known in advance, point i = (i/n, φ_2(i), φ_3(i), …). After n
//!   points it starts over. Its randomisation (`scrambled(seed)`) applies the same random
//!   digit permutations to the radical-inverse coordinates and a Cranley–Patterson rotation
//!   to the first: i/n ↦ (i/n + u) mod 1 with u uniform in [0, 1) from the seed. The first
//!   coordinate still puts one point in each interval [k/n, (k+1)/n), and an anchored box of
//!   the rotated set is at most two boxes of the original (the interval wraps), so the star
//!   discrepancy grows by a constant factor at most (≤ 4) and keeps its order
//!   O((log n)^{d−1} / n). Cost: that of scrambled Halton plus one addition.
//!
//! Randomised quasi-Monte Carlo: every seed gives another sequence of the same structure
//! (each scrambled Halton coordinate is still one point per interval of width b^−k over any
//! b^k consecutive points from a multiple of b^k), so runs over several seeds measure a
//! spread instead of repeating one run. Scrambled points cost O(digits of a double) per
//! coordinate: 53 digits in base 2, 23 in base 5, … (plain ones O(log_b i)).

use super::primes::first_primes;
use super::sampler::PointSource;
use super::Engine;
use crate::{Error, Result};
use rand_core::SeedableRng;

/// Highest dimension [`Halton`] and [`Hammersley`] accept (bases up to the 1000th prime).
pub const MAX_HALTON_DIM: usize = 1000;

/// The radical inverse φ_b(i) of `i` in base `b` ≥ 2.
#[inline]
pub fn radical_inverse(b: u64, i: u64) -> f64 {
    if b == 2 {
        // Bit reversal; exact for i < 2^53 (the reversed bits fit a double's mantissa).
        return i.reverse_bits() as f64 * (1.0 / 18_446_744_073_709_551_616.0);
    }
    let (mut rev, mut den, mut j) = (0u64, 1u64, i);
    while j > 0 {
        if den > u64::MAX / b {
            return radical_inverse_wide(b, i);
        }
        rev = rev * b + j % b;
        den *= b;
        j /= b;
    }
    rev as f64 / den as f64
}

/// [`radical_inverse`] in 128-bit arithmetic, for indices whose digits overflow 64 bits.
#[cold]
fn radical_inverse_wide(b: u64, mut i: u64) -> f64 {
    let b128 = b as u128;
    let mut rev: u128 = 0;
    let mut den: u128 = 1;
    while i > 0 {
        rev = rev * b128 + (i % b) as u128;
        den *= b128;
        i /= b;
    }
    rev as f64 / den as f64
}

/// Number of base-b digits that resolve a double's 53 bits.
fn digits_for(b: u64) -> usize {
    (53.0 / (b as f64).log2()).ceil() as usize
}

/// Per-dimension, per-digit permutations for scrambled Halton.
#[derive(Debug, Clone)]
struct DigitPermutations {
    /// `perms[dim][digit * b + d]`.
    perms: Vec<Vec<u16>>,
}

impl DigitPermutations {
    fn new(bases: &[u64], seed: u64) -> Self {
        Self::from_rng(bases, &mut super::Pcg64::seed_from_u64(seed))
    }

    fn from_rng(bases: &[u64], rng: &mut super::Pcg64) -> Self {
        let perms = bases
            .iter()
            .map(|&b| {
                let b = b as usize;
                let mut table = Vec::with_capacity(b * digits_for(b as u64));
                for _ in 0..digits_for(b as u64) {
                    let mut p: Vec<u16> = (0..b as u16).collect();
                    for k in (1..b).rev() {
                        let j = (rng.next_unit() * (k + 1) as f64) as usize;
                        p.swap(k, j.min(k));
                    }
                    table.extend_from_slice(&p);
                }
                table
            })
            .collect();
        DigitPermutations { perms }
    }

    fn scrambled(&self, dim: usize, b: u64, mut i: u64) -> f64 {
        let table = &self.perms[dim];
        let bu = b as usize;
        let inv = 1.0 / b as f64;
        let mut f = inv;
        let mut v = 0.0;
        for k in 0..digits_for(b) {
            let d = (i % b) as usize;
            i /= b;
            v += table[k * bu + d] as f64 * f;
            f *= inv;
        }
        v.min(1.0 - f64::EPSILON / 2.0)
    }
}

fn check_dim(what: &str, dim: usize) -> Result<()> {
    if dim == 0 || dim > MAX_HALTON_DIM {
        return Err(Error::invalid("dim", dim, format!("{what} supports 1 to {MAX_HALTON_DIM} dimensions")));
    }
    Ok(())
}

/// The Halton sequence in [0, 1)^dim.
#[derive(Debug, Clone)]
pub struct Halton {
    bases: Vec<u64>,
    index: u64,
    scramble: Option<DigitPermutations>,
}

impl Halton {
    /// Unscrambled Halton in `dim` dimensions, starting at index 0.
    pub fn new(dim: usize) -> Result<Self> {
        check_dim("Halton", dim)?;
        Ok(Halton { bases: first_primes(dim), index: 0, scramble: None })
    }

    /// Starts at index `start` (the next point is point `start`).
    pub fn with_start(mut self, start: u64) -> Self {
        self.index = start;
        self
    }

    /// Scrambles with random digit permutations drawn from `seed`.
    pub fn scrambled(mut self, seed: u64) -> Self {
        self.scramble = Some(DigitPermutations::new(&self.bases, seed));
        self
    }

    /// The bases, one prime per dimension.
    pub fn bases(&self) -> &[u64] {
        &self.bases
    }

    /// Point `i` of the sequence, written to `out`, without moving the cursor.
    pub fn point(&self, i: u64, out: &mut [f64]) {
        match &self.scramble {
            None => {
                for (o, &b) in out.iter_mut().zip(&self.bases) {
                    *o = radical_inverse(b, i);
                }
            }
            Some(s) => {
                for (k, (o, &b)) in out.iter_mut().zip(&self.bases).enumerate() {
                    *o = s.scrambled(k, b, i);
                }
            }
        }
    }
}

impl PointSource for Halton {
    fn dim(&self) -> Option<usize> {
        Some(self.bases.len())
    }

    fn next_point(&mut self, out: &mut [f64]) {
        self.point(self.index, out);
        self.index = self.index.wrapping_add(1);
    }
}

/// The Hammersley point set of `n` points in [0, 1)^dim.
#[derive(Debug, Clone)]
pub struct Hammersley {
    n: u64,
    bases: Vec<u64>,
    index: u64,
    /// Cranley–Patterson shift of the first coordinate (0 unscrambled).
    shift: f64,
    scramble: Option<DigitPermutations>,
}

impl Hammersley {
    /// `n` ≥ 1 points in `dim` ≥ 1 dimensions.
    pub fn new(n: u64, dim: usize) -> Result<Self> {
        if n == 0 {
            return Err(Error::invalid("n", n, "Hammersley needs at least one point"));
        }
        check_dim("Hammersley", dim)?;
        Ok(Hammersley { n, bases: first_primes(dim - 1), index: 0, shift: 0.0, scramble: None })
    }

    /// Randomised from `seed`: random digit permutations of the radical-inverse coordinates
    /// (as [`Halton::scrambled`]) and a Cranley–Patterson rotation of the first coordinate,
    /// i/n ↦ (i/n + u) mod 1.
    pub fn scrambled(mut self, seed: u64) -> Self {
        let mut rng = super::Pcg64::seed_from_u64(seed);
        self.scramble = Some(DigitPermutations::from_rng(&self.bases, &mut rng));
        self.shift = rng.next_unit();
        self
    }

    /// The number of points in the set.
    pub fn len(&self) -> u64 {
        self.n
    }

    /// Whether the set is empty (never: n ≥ 1).
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Point `i` (< n) of the set.
    pub fn point(&self, i: u64, out: &mut [f64]) {
        let x = i as f64 / self.n as f64 + self.shift;
        out[0] = if x >= 1.0 { x - 1.0 } else { x };
        match &self.scramble {
            None => {
                for (o, &b) in out[1..].iter_mut().zip(&self.bases) {
                    *o = radical_inverse(b, i);
                }
            }
            Some(s) => {
                for (k, (o, &b)) in out[1..].iter_mut().zip(&self.bases).enumerate() {
                    *o = s.scrambled(k, b, i);
                }
            }
        }
    }
}

impl PointSource for Hammersley {
    fn dim(&self) -> Option<usize> {
        Some(self.bases.len() + 1)
    }

    fn next_point(&mut self, out: &mut [f64]) {
        self.point(self.index, out);
        self.index = (self.index + 1) % self.n;
    }
}
