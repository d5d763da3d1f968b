//! The vector operations of the sphere tests, explicit per instruction set: [`Baseline`]
//! (plain loops over [`LANES`] numbers, any target) and [`Avx2`] (`std::arch` intrinsics,
//! one instruction each, chosen at run time). Every operation is one IEEE-754 f32
//! operation per lane with the same rounding in both (add, sub, mul, sqrt are correctly
//! rounded; `max0` is `x > 0 ? x : 0`, which is what `vmaxps x, 0` computes, NaN included;
//! `abs` clears the sign bit), so the two builds compute the same bits and the same masks.
//! Hits stay vector compare masks until [`Isa::bits`] turns them into a [`Mask`] once per
//! decision (one `vmovmskps`). Cost: none beyond the instructions themselves.

use super::{Mask, F, LANES};

/// Lane-wise f32 arithmetic and compare masks.
pub(super) trait Isa {
    /// [`LANES`] numbers.
    type V: Copy;
    /// [`LANES`] booleans.
    type M: Copy;
    fn load(a: &F) -> Self::V;
    fn store(v: Self::V, out: &mut F);
    fn splat(x: f32) -> Self::V;
    fn add(a: Self::V, b: Self::V) -> Self::V;
    fn sub(a: Self::V, b: Self::V) -> Self::V;
    fn mul(a: Self::V, b: Self::V) -> Self::V;
    fn sqrt(a: Self::V) -> Self::V;
    fn abs(a: Self::V) -> Self::V;
    /// `a > 0 ? a : 0` per lane.
    fn max0(a: Self::V) -> Self::V;
    /// `a ≤ b` per lane (false when either is NaN).
    fn le(a: Self::V, b: Self::V) -> Self::M;
    fn or(a: Self::M, b: Self::M) -> Self::M;
    fn none() -> Self::M;
    /// Bit i set where lane i is true.
    fn bits(m: Self::M) -> Mask;
}

/// Any target: loops the compiler may vectorise.
pub(super) struct Baseline;

impl Isa for Baseline {
    type V = F;
    type M = [bool; LANES];
    #[inline(always)]
    fn load(a: &F) -> F {
        *a
    }
    #[inline(always)]
    fn store(v: F, out: &mut F) {
        *out = v;
    }
    #[inline(always)]
    fn splat(x: f32) -> F {
        [x; LANES]
    }
    #[inline(always)]
    fn add(a: F, b: F) -> F {
        std::array::from_fn(|l| a[l] + b[l])
    }
    #[inline(always)]
    fn sub(a: F, b: F) -> F {
        std::array::from_fn(|l| a[l] - b[l])
    }
    #[inline(always)]
    fn mul(a: F, b: F) -> F {
        std::array::from_fn(|l| a[l] * b[l])
    }
    #[inline(always)]
    fn sqrt(a: F) -> F {
        std::array::from_fn(|l| a[l].sqrt())
    }
    #[inline(always)]
    fn abs(a: F) -> F {
        std::array::from_fn(|l| a[l].abs())
    }
    #[inline(always)]
    fn max0(a: F) -> F {
        std::array::from_fn(|l| if a[l] > 0.0 { a[l] } else { 0.0 })
    }
    #[inline(always)]
    fn le(a: F, b: F) -> [bool; LANES] {
        std::array::from_fn(|l| a[l] <= b[l])
    }
    #[inline(always)]
    fn or(a: [bool; LANES], b: [bool; LANES]) -> [bool; LANES] {
        std::array::from_fn(|l| a[l] | b[l])
    }
    #[inline(always)]
    fn none() -> [bool; LANES] {
        [false; LANES]
    }
    #[inline(always)]
    fn bits(m: [bool; LANES]) -> Mask {
        let mut b = 0;
        for (i, &x) in m.iter().enumerate() {
            b |= (x as Mask) << i;
        }
        b
    }
}

/// x86-64 with AVX2: one 256-bit register per [`LANES`] numbers. Only code compiled with
/// `#[target_feature(enable = "avx2")]` and run where `is_x86_feature_detected!("avx2")`
/// holds may use it (the intrinsics are inlined into that code).
#[cfg(target_arch = "x86_64")]
pub(super) struct Avx2;

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{Avx2, Isa, Mask, F, LANES};
    use std::arch::x86_64::*;

    const _: () = assert!(LANES == 8);

    // SAFETY (every block below): the intrinsics need AVX (AVX2 ⊇ AVX), which `Avx2`'s
    // contract guarantees; loads and stores touch exactly the 32 bytes of an `F`.
    impl Isa for Avx2 {
        type V = __m256;
        type M = __m256;
        #[inline(always)]
        fn load(a: &F) -> __m256 {
            unsafe { _mm256_loadu_ps(a.as_ptr()) }
        }
        #[inline(always)]
        fn store(v: __m256, out: &mut F) {
            unsafe { _mm256_storeu_ps(out.as_mut_ptr(), v) }
        }
        #[inline(always)]
        fn splat(x: f32) -> __m256 {
            unsafe { _mm256_set1_ps(x) }
        }
        #[inline(always)]
        fn add(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_add_ps(a, b) }
        }
        #[inline(always)]
        fn sub(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_sub_ps(a, b) }
        }
        #[inline(always)]
        fn mul(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_mul_ps(a, b) }
        }
        #[inline(always)]
        fn sqrt(a: __m256) -> __m256 {
            unsafe { _mm256_sqrt_ps(a) }
        }
        #[inline(always)]
        fn abs(a: __m256) -> __m256 {
            unsafe { _mm256_andnot_ps(_mm256_set1_ps(-0.0), a) }
        }
        #[inline(always)]
        fn max0(a: __m256) -> __m256 {
            // vmaxps: the first operand where it is greater, else the second.
            unsafe { _mm256_max_ps(a, _mm256_setzero_ps()) }
        }
        #[inline(always)]
        fn le(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_cmp_ps::<_CMP_LE_OQ>(a, b) }
        }
        #[inline(always)]
        fn or(a: __m256, b: __m256) -> __m256 {
            unsafe { _mm256_or_ps(a, b) }
        }
        #[inline(always)]
        fn none() -> __m256 {
            unsafe { _mm256_setzero_ps() }
        }
        #[inline(always)]
        fn bits(m: __m256) -> Mask {
            unsafe { _mm256_movemask_ps(m) as Mask }
        }
    }
}
