//! Random and quasi-random sampling, and how well a point set covers its space.
//!
//! Two kinds of source, one interface ([`PointSource`]: fill the next point of [0, 1)^k):
//!
//! - **Random engines** ([`engine`]): `lcg` (the C `rand()`), `minstd` (Park–Miller),
//!   `mt19937`, `pcg64`, `xoshiro256pp`. All implement [`rand_core::RngCore`] and cfree's
//!   [`Engine`], which adds the engine's own map to a unit float. Every engine is a
//!   [`PointSource`] of any dimension (independent draws per coordinate).
//! - **Quasi-random sequences**: [`Halton`] (first d primes as bases, optional random digit
//!   permutations), [`Hammersley`] (n fixed in advance, first coordinate i/n; optional digit
//!   permutations + a Cranley–Patterson rotation of i/n), [`Sobol`] (Joe–Kuo direction
//!   numbers, optional linear matrix scramble + digital shift). Scrambled by a seed they are
//!   randomised quasi-Monte Carlo: another low-discrepancy sequence per seed, which is what
//!   the planners use unless asked for the plain sequence.
//!
//! [`SpaceSampler`] maps any source into any [`crate::space::Space`] through
//! [`crate::space::Space::map_unit`]; [`AnySource`] picks source and engine by kind ([`SamplerKind`], [`EngineKind`], parsed
//! from their names at the edges).
//! [`quality`] measures the result: dispersion (largest empty ball) and L2-star discrepancy.

pub mod engine;
mod halton;
mod primes;
pub mod quality;
mod sampler;
mod sobol;
mod uniform;

pub use engine::{AnyEngine, Engine, EngineKind, Lcg, MinStd, Mt19937, Pcg64, Xoshiro256pp, ENGINE_NAMES};
pub use halton::{radical_inverse, Halton, Hammersley, MAX_HALTON_DIM};
pub use primes::first_primes;
pub use quality::{discrepancy_l2_star, dispersion, voronoi_edges_2d, Dispersion};
pub use sampler::{AnySource, PointSource, SamplerKind, SourceOptions, SpaceSampler, SAMPLER_NAMES};
pub use sobol::{Sobol, MAX_SOBOL_DIM};
pub use uniform::sample_uniform;

#[cfg(test)]
mod tests;
