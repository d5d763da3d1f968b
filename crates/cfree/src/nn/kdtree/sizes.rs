//! The sizes and the threshold rule that the portable searches and their AVX2 builds
//! (`avx2.rs`) share: kept below both, so that neither imports the other for a constant.
//! Costs nothing at run time (constants and an inlined function).

use super::super::{slack, Collect};

/// Points of a leaf at a time: ρ² of up to this many are computed in one pass.
pub(super) const CHUNK: usize = 32;

/// A flat leaf scan's rounding allowance: ρ² · ROUND ≤ threshold² lets a point through.
pub(super) const ROUND: f64 = 1.0 - 1e-12;

/// The collector's threshold with its slack, squared: what a leaf's ρ² are compared with.
#[inline(always)]
pub(super) fn threshold_sq<C: Collect>(col: &C) -> f64 {
    let t = slack(col.threshold());
    t * t
}

/// Leaves of a tree the sweep takes at most (≈ 3,500 points at the default leaf size): past
/// that, bounding every leaf costs more than the walk's mispredictions.
pub(super) const SWEEP_MAX: usize = 128;

/// Words of the mask of leaves within the threshold (the columns hold up to
/// `SWEEP_MAX + 3` slots).
pub(super) const WITHIN_WORDS: usize = SWEEP_MAX.div_ceil(64) + 1;
