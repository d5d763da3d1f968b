//! Every AVX2 piece of the kd-tree (x86-64 only; the portable code is the fallback): the
//! builds of the flat walk, of the Euclidean walk and of the SE(2) sweep compiled for AVX2, and the kernels they
//! inline — a box bound for three coordinates in one register, the scan of a leaf of exactly
//! [`CHUNK`] slots in eight registers, and the sweep's bound of every leaf, four a register.
//! No FMA anywhere, and every sum in the portable code's order, so the answers are the
//! portable build's bit for bit. Which build runs is decided once per tree ([`detected`]).

use super::flat::{Flat, DYNAMIC};
use super::sizes::{threshold_sq, CHUNK, ROUND, SWEEP_MAX, WITHIN_WORDS};
use super::KdTree;
use crate::nn::Collect;
use crate::space::Metric;
use std::arch::x86_64::*;

/// Whether this CPU has AVX2.
pub(super) fn detected() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}

impl<M: Metric> KdTree<M> {
    /// [`Self::search_flat`] compiled for AVX2 (4 lanes in the leaf scan instead of SSE2's 2;
    /// no FMA, so every sum is the same as the SSE2 build's, bit for bit).
    #[target_feature(enable = "avx2")]
    pub(super) fn search_flat_avx2<C: Collect, const D: usize, const A: u64>(
        &self,
        f: &Flat,
        q: &[f64],
        c: &[f64],
        col: &C,
    ) -> u64 {
        self.search_flat::<C, D, A, true>(f, q, c, col)
    }

    /// [`Self::sweep_scan`] compiled for AVX2 (one function for the sweep's two call sites,
    /// the leaf scan inlined into it).
    #[target_feature(enable = "avx2")]
    pub(super) fn sweep_scan_avx2<C: Collect>(
        &self,
        f: &Flat,
        q: &[f64],
        c: &[f64; 3],
        col: &C,
        n: u32,
    ) -> u64 {
        self.sweep_scan(f, q, c, col, n)
    }

    /// [`Self::search_sweep`] compiled for AVX2.
    #[target_feature(enable = "avx2")]
    pub(super) fn search_sweep_avx2<C: Collect>(&self, f: &Flat, q: &[f64], c: &[f64; 3], col: &C) -> u64 {
        // SAFETY: this function is compiled with AVX2, so it runs only where the CPU has it.
        unsafe { self.search_sweep(f, q, c, col) }
    }
}

/// [`Flat::bound_sq`] for three coordinates in AVX2 lanes: the same selections (`max` and
/// `min` are the comparisons `sel` makes), the same products and the same sum, in the same
/// order, so the same bound bit for bit.
///
/// # Safety
///
/// The CPU must have AVX2.
#[target_feature(enable = "avx2")]
#[inline]
pub(super) unsafe fn bound3<const A: u64>(f: &Flat, c: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
    assert!(c.len() >= 3 && lo.len() >= 3 && hi.len() >= 3 && f.w.len() >= 3);
    let three = _mm256_set_epi64x(0, -1, -1, -1);
    // SAFETY: every slice has at least three elements (asserted above) and the mask loads
    // only the first three.
    let load = |p: &[f64]| unsafe { _mm256_maskload_pd(p.as_ptr(), three) };
    let (x, l, h, w) = (load(c), load(lo), load(hi), load(&f.w));
    let zero = _mm256_setzero_pd();
    // Real axes: max(l − x, x − h, 0).
    let real = _mm256_max_pd(_mm256_max_pd(_mm256_sub_pd(l, x), _mm256_sub_pd(x, h)), zero);
    // Angles: 0 inside the arc [l, h], else the shorter way round to its nearer end.
    let abs = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
    let tau = _mm256_set1_pd(std::f64::consts::TAU);
    let circ = |a: __m256d, b: __m256d| {
        let d = _mm256_and_pd(_mm256_sub_pd(a, b), abs);
        _mm256_min_pd(_mm256_sub_pd(tau, d), d)
    };
    let inside = _mm256_and_pd(_mm256_cmp_pd::<_CMP_GE_OQ>(x, l), _mm256_cmp_pd::<_CMP_LE_OQ>(x, h));
    let arc = _mm256_blendv_pd(_mm256_min_pd(circ(x, l), circ(x, h)), zero, inside);
    let angle = if A == DYNAMIC {
        let m = |k: usize| -(f.angle[k] as i64);
        _mm256_castsi256_pd(_mm256_set_epi64x(0, m(2), m(1), m(0)))
    } else {
        let m = |k: usize| -((A >> k & 1) as i64);
        _mm256_castsi256_pd(_mm256_set_epi64x(0, m(2), m(1), m(0)))
    };
    let g = _mm256_blendv_pd(real, arc, angle);
    let v = _mm256_mul_pd(_mm256_mul_pd(w, g), g);
    // ((v0 + v1) + v2), the scalar loop's order.
    let v01 = _mm256_castpd256_pd128(v);
    let s = _mm_add_sd(_mm_add_sd(v01, _mm_unpackhi_pd(v01, v01)), _mm256_extractf128_pd::<1>(v));
    _mm_cvtsd_f64(s) * (1.0 - 1e-12)
}

/// [`super::leaf_scan::scan_leaf`] for a leaf whose room is exactly [`CHUNK`] slots (every
/// leaf of a flat tree with the default leaf size), in AVX2: the chunk's ρ² stay in eight
/// registers of four lanes, their minimum is a tree of `min`s, and its position and the
/// candidates are bit masks over the lanes (slots past the leaf's points are set to +∞ and
/// masked off), so the scan has one data-dependent branch unless a point is offered. The
/// same sums (no FMA, the coordinates added in order), the same offers in the same order as
/// the portable scan.
///
/// # Safety
///
/// The CPU must have AVX2.
#[target_feature(enable = "avx2")]
#[inline]
#[allow(clippy::too_many_arguments)]
pub(super) unsafe fn scan_full_leaf<const D: usize, const A: u64, C: Collect, F: Fn(u32, f64)>(
    f: &Flat,
    c: &[f64],
    block: &[f64],
    ids: &[u32],
    col: &C,
    round: f64,
    offer: F,
) {
    const Q: usize = CHUNK / 4;
    let n = if D == 0 { c.len() } else { D };
    assert!(block.len() >= n * CHUNK && ids.len() <= CHUNK);
    if ids.is_empty() {
        return;
    }
    let mut acc = [_mm256_setzero_pd(); Q];
    let abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
    let tau = _mm256_set1_pd(std::f64::consts::TAU);
    for k in 0..n {
        let (ck, w) = (_mm256_set1_pd(c[k]), _mm256_set1_pd(f.w[k]));
        let angle = f.is_angle::<A>(k);
        // SAFETY: `k < n` and `block` holds `n` columns of `CHUNK` (asserted above).
        let col_k = unsafe { block.as_ptr().add(k * CHUNK) };
        for (j, a) in acc.iter_mut().enumerate() {
            // SAFETY: `4 j + 3 < CHUNK`, inside column `k`.
            let mut g = _mm256_sub_pd(unsafe { _mm256_loadu_pd(col_k.add(4 * j)) }, ck);
            if angle {
                // |g|, then the shorter way round: `if h < g { h } else { g }` is min(h, g).
                g = _mm256_and_pd(g, abs_mask);
                g = _mm256_min_pd(_mm256_sub_pd(tau, g), g);
            }
            let v = _mm256_mul_pd(_mm256_mul_pd(w, g), g);
            *a = if k == 0 { v } else { _mm256_add_pd(*a, v) };
        }
    }
    let m = ids.len();
    let live: u64 = (1u64 << m) - 1;
    let mf = _mm256_set1_pd(m as f64);
    let inf = _mm256_set1_pd(f64::INFINITY);
    let mut lo4 = inf;
    for (j, a) in acc.iter_mut().enumerate() {
        let b = 4.0 * j as f64;
        let slot = _mm256_set_pd(b + 3.0, b + 2.0, b + 1.0, b);
        *a = _mm256_blendv_pd(inf, *a, _mm256_cmp_pd::<_CMP_LT_OQ>(slot, mf));
        lo4 = _mm256_min_pd(*a, lo4);
    }
    let lo2 = _mm_min_pd(_mm256_castpd256_pd128(lo4), _mm256_extractf128_pd::<1>(lo4));
    let lo = _mm_cvtsd_f64(_mm_min_sd(_mm_unpackhi_pd(lo2, lo2), lo2));
    let mut t2 = threshold_sq(col);
    if lo * round > t2 {
        return;
    }
    let mut skip = 0u64;
    if C::NEAREST {
        let l = _mm256_set1_pd(lo);
        let mut eq = 0u64;
        for (j, a) in acc.iter().enumerate() {
            eq |= (_mm256_movemask_pd(_mm256_cmp_pd::<_CMP_EQ_OQ>(*a, l)) as u64) << (4 * j);
        }
        let at = (eq & live).trailing_zeros() as usize;
        offer(ids[at], lo);
        t2 = threshold_sq(col);
        skip = 1u64 << at;
    }
    let (r, t) = (_mm256_set1_pd(round), _mm256_set1_pd(t2));
    let mut cand = 0u64;
    for (j, a) in acc.iter().enumerate() {
        let pass = _mm256_cmp_pd::<_CMP_LE_OQ>(_mm256_mul_pd(*a, r), t);
        cand |= (_mm256_movemask_pd(pass) as u64) << (4 * j);
    }
    cand &= live & !skip;
    if cand == 0 {
        return;
    }
    let mut out = [0.0f64; CHUNK];
    for (j, a) in acc.iter().enumerate() {
        // SAFETY: `4 j + 3 < CHUNK`, inside `out`.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr().add(4 * j), *a) };
    }
    while cand != 0 {
        let i = cand.trailing_zeros() as usize;
        cand &= cand - 1;
        // The threshold may have fallen since the mask was taken.
        if out[i] * round <= t2 {
            offer(ids[i], out[i]);
            t2 = threshold_sq(col);
        }
    }
}

/// The sweep's bounds ([`super::sweep`]): sets bit `i` of `within` when the box of leaf `i`
/// — lower x, y, θ then upper in `cols`, padded to a multiple of 4 with empty boxes — lies
/// within `t2` of canonical `c` (squared, with the flat search's slack; the bound of
/// [`bound3`], four leaves a register).
///
/// # Safety
///
/// The CPU must have AVX2.
#[target_feature(enable = "avx2")]
#[inline]
pub(super) unsafe fn sweep_within(
    f: &Flat,
    cols: &[Vec<f64>; 6],
    c: &[f64; 3],
    t2: f64,
    within: &mut [u64; WITHIN_WORDS],
) {
    let t2 = _mm256_set1_pd(t2);
    let (x, y, th) = (_mm256_set1_pd(c[0]), _mm256_set1_pd(c[1]), _mm256_set1_pd(c[2]));
    let (w0, w1, w2) = (_mm256_set1_pd(f.w[0]), _mm256_set1_pd(f.w[1]), _mm256_set1_pd(f.w[2]));
    let zero = _mm256_setzero_pd();
    let abs = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
    let tau = _mm256_set1_pd(std::f64::consts::TAU);
    let slack_lanes = _mm256_set1_pd(ROUND);
    let real = |x: __m256d, l: __m256d, h: __m256d| {
        _mm256_max_pd(_mm256_max_pd(_mm256_sub_pd(l, x), _mm256_sub_pd(x, h)), zero)
    };
    let circ = |a: __m256d, b: __m256d| {
        let d = _mm256_and_pd(_mm256_sub_pd(a, b), abs);
        _mm256_min_pd(_mm256_sub_pd(tau, d), d)
    };
    let padded = cols[0].len();
    assert!(cols.iter().all(|col| col.len() == padded) && padded <= SWEEP_MAX + 3);
    // SAFETY: `g` is a multiple of 4 below `padded`, itself a multiple of 4 (the columns are
    // padded so), and every column has `padded` values: lanes `g .. g + 4` are inside.
    let ld = |k: usize, g: usize| unsafe { _mm256_loadu_pd(cols[k].as_ptr().add(g)) };
    let mut g = 0;
    while g < padded {
        let gx = real(x, ld(0, g), ld(3, g));
        let gy = real(y, ld(1, g), ld(4, g));
        let (l, h) = (ld(2, g), ld(5, g));
        let inside = _mm256_and_pd(_mm256_cmp_pd::<_CMP_GE_OQ>(th, l), _mm256_cmp_pd::<_CMP_LE_OQ>(th, h));
        let gt = _mm256_blendv_pd(_mm256_min_pd(circ(th, l), circ(th, h)), zero, inside);
        let v = |w: __m256d, g: __m256d| _mm256_mul_pd(_mm256_mul_pd(w, g), g);
        let b = _mm256_mul_pd(_mm256_add_pd(_mm256_add_pd(v(w0, gx), v(w1, gy)), v(w2, gt)), slack_lanes);
        let m = _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LE_OQ>(b, t2)) as u64;
        within[g / 64] |= m << (g % 64);
        g += 4;
    }
}
