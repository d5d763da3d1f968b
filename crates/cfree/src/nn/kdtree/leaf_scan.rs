//! The flat leaf scan: ρ² of a leaf's points from a canonical query, computed a coordinate at
//! a time over the leaf's column block (O(d · room) a leaf, vectorised), then the metric's
//! own distance only for the points within the threshold. This is the portable build; a leaf
//! of exactly [`CHUNK`] slots in the AVX2 build of a search is scanned by
//! [`super::avx2`]'s kernel instead, with the same sums and the same offers.

use super::super::Collect;
use super::flat::Flat;
pub(super) use super::sizes::{threshold_sq, CHUNK, ROUND};

/// Scans a leaf's column block (stride `cap`) from canonical `c`: computes ρ² (Σ w_k g_k²,
/// summed over k in order, so for weights of 1 it is the Euclidean square bit for bit) for
/// a chunk of points a coordinate at a time, then offers every point whose ρ²·`round` is
/// within the current threshold squared; `offer(id, ρ²)` decides with the metric's own
/// distance. Written against branch mispredictions, which cost more here than instructions:
/// a leaf that fits one chunk is computed over all `cap` slots (the same trip count for
/// every leaf of a tree, so the loop exits are predicted; slots past the leaf's points hold
/// finite stale values and are never offered), a chunk whose minimum fails the threshold is
/// skipped on one branch, and a nearest-point search ([`Collect::NEAREST`]) offers the
/// chunk's minimum first, so the threshold drops before the other points are compared and
/// their comparisons almost all go the same way. `AVX`: called from an AVX2 build of a
/// search, which scans a leaf of exactly [`CHUNK`] slots with the AVX2 kernel.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn scan_leaf<const D: usize, const A: u64, const AVX: bool, C: Collect, F: Fn(u32, f64)>(
    f: &Flat,
    c: &[f64],
    block: &[f64],
    cap: usize,
    ids: &[u32],
    col: &C,
    round: f64,
    offer: F,
) {
    #[cfg(target_arch = "x86_64")]
    if AVX && cap == CHUNK {
        // SAFETY: `AVX` is set only by the AVX2 builds of the searches (`super::avx2`), which
        // run only where the CPU has AVX2.
        return unsafe { super::avx2::scan_full_leaf::<D, A, C, F>(f, c, block, ids, col, round, offer) };
    }
    let n = if D == 0 { c.len() } else { D };
    let mut buf = [0.0f64; CHUNK];
    let mut base = 0;
    while base < ids.len() {
        let m = (ids.len() - base).min(CHUNK);
        let width = if base == 0 && cap <= CHUNK { cap } else { m };
        let out = &mut buf[..width];
        for k in 0..n {
            let col_k = &block[k * cap + base..k * cap + base + width];
            let (ck, w) = (c[k], f.w[k]);
            // The first coordinate stores, the others add (0 + x = x: the same sums).
            match (f.is_angle::<A>(k), k == 0) {
                (true, first) => {
                    for (o, &x) in out.iter_mut().zip(col_k) {
                        let g = (x - ck).abs();
                        let h = std::f64::consts::TAU - g;
                        let g = if h < g { h } else { g };
                        *o = if first { w * g * g } else { *o + w * g * g };
                    }
                }
                (false, true) => {
                    for (o, &x) in out.iter_mut().zip(col_k) {
                        let g = x - ck;
                        *o = w * g * g;
                    }
                }
                (false, false) => {
                    for (o, &x) in out.iter_mut().zip(col_k) {
                        let g = x - ck;
                        *o += w * g * g;
                    }
                }
            }
        }
        let (ids, out) = (&ids[base..base + m], &buf[..m]);
        base += m;
        // The minimum and where it is, without a branch per point.
        let (mut lo, mut at) = (out[0], 0);
        for (i, &x) in out.iter().enumerate().skip(1) {
            let less = x < lo;
            lo = if less { x } else { lo };
            at = if less { i } else { at };
        }
        // The threshold changes only when a point is offered.
        let mut t2 = threshold_sq(col);
        if lo * round > t2 {
            continue;
        }
        if C::NEAREST {
            offer(ids[at], lo);
            t2 = threshold_sq(col);
        }
        for i in 0..m {
            if out[i] * round <= t2 && !(C::NEAREST && i == at) {
                offer(ids[i], out[i]);
                t2 = threshold_sq(col);
            }
        }
    }
}
