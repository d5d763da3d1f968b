//! Random engines: the C library's `rand()` and better, all seedable and reproducible.
//!
//! | name | engine | period | output | unit float |
//! |---|---|---|---|---|
//! | `lcg` | [`Lcg`]: x ← (1103515245 x + 12345) mod 2^31, glibc's `TYPE_0` `rand()` (the ANSI C example constants) | 2^31 | 31 bits | x / 2^31, as `rand() / (RAND_MAX + 1.0)` |
//! | `minstd` | [`MinStd`]: Park–Miller x ← 16807 x mod (2^31 − 1) (C++ `minstd_rand0`; 48271 for `minstd_rand`) | 2^31 − 2 | 31 bits | (x − 1) / (2^31 − 2) |
//! | `mt19937` | [`Mt19937`], bit-identical to C++ `std::mt19937` | 2^19937 − 1 | 32 bits | 53-bit `genrand_res53` |
//! | `pcg64` | [`Pcg64`] = PCG XSL RR 128/64 (`rand_pcg::Pcg64`) | 2^128 | 64 bits | top 53 bits / 2^53 |
//! | `xoshiro256pp` | [`Xoshiro256pp`] (`rand_xoshiro`) | 2^256 − 1 | 64 bits | top 53 bits / 2^53 |
//!
//! The two 31-bit engines keep their own unit-float map so that sampling with them behaves
//! as C code that calls `rand()` does — coarse and correlated — which is the point of the
//! lecture's experiment "does the RNG change planner performance?". Their `next_u32` takes
//! the high 16 bits of two successive outputs (the low bits of a power-of-two LCG are the
//! weakest); `next_u64` joins two `next_u32`. Every engine costs a few ns per number.

use crate::Result;
use rand_core::{RngCore, SeedableRng};

/// A seedable random engine with its own map to a uniform float in [0, 1).
pub trait Engine: RngCore {
    /// A uniform number in [0, 1).
    #[inline]
    fn next_unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// `out.len()` uniform numbers in [0, 1), in order: the same as as many `next_unit`s
    /// ([`AnyEngine`] picks its engine once for them all).
    #[inline]
    fn fill_units(&mut self, out: &mut [f64]) {
        for o in out {
            *o = self.next_unit();
        }
    }
}

named_choice! {
    /// Which engine: the typed choice behind a name (parsed with `FromStr`, error `rng`).
    pub enum EngineKind("rng") {
        /// [`Lcg`]
        Lcg = "lcg",
        /// [`MinStd`]
        MinStd = "minstd",
        /// [`Mt19937`]
        Mt19937 = "mt19937",
        /// [`Pcg64`]
        Pcg64 = "pcg64",
        /// [`Xoshiro256pp`]
        Xoshiro256pp = "xoshiro256pp",
    }
}

/// The names accepted by [`AnyEngine::new`] (those of [`EngineKind`]).
pub const ENGINE_NAMES: [&str; 5] = EngineKind::NAMES;

/// `RngCore` for a 31-bit engine with `next_raw`: `next_u32` joins the high 16 bits of two
/// outputs (the low bits of a power-of-two LCG are the weakest), `next_u64` two `next_u32`s.
macro_rules! rng_core_31_bit {
    ($E:ty) => {
        impl RngCore for $E {
            #[inline]
            fn next_u32(&mut self) -> u32 {
                let hi = self.next_raw() >> 15;
                let lo = self.next_raw() >> 15;
                (hi << 16) | lo
            }
            #[inline]
            fn next_u64(&mut self) -> u64 {
                ((self.next_u32() as u64) << 32) | self.next_u32() as u64
            }
            fn fill_bytes(&mut self, dst: &mut [u8]) {
                rand_core::impls::fill_bytes_via_next(self, dst)
            }
        }
    };
}

/// The classic C `rand()`: x ← (1103515245 x + 12345) mod 2^31, output x (31 bits).
///
/// This is glibc's `TYPE_0` generator (`srandom` with an 8-byte state) and the generator of
/// the C standard's example `rand()`. Seed 0 is replaced by 1, as glibc does.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Lcg {
    state: u32,
}

impl Lcg {
    /// `RAND_MAX + 1` of this generator.
    pub const MODULUS: u32 = 1 << 31;

    /// Seeded as `srand(seed)`; seeds are taken mod 2^31.
    pub fn new(seed: u64) -> Self {
        let s = (seed % Self::MODULUS as u64) as u32;
        Lcg { state: if s == 0 { 1 } else { s } }
    }

    /// The next raw output in [0, 2^31), exactly as `rand()` returns it.
    #[inline]
    pub fn next_raw(&mut self) -> u32 {
        self.state = self.state.wrapping_mul(1_103_515_245).wrapping_add(12_345) & 0x7fff_ffff;
        self.state
    }
}

rng_core_31_bit!(Lcg);

impl Engine for Lcg {
    #[inline]
    fn next_unit(&mut self) -> f64 {
        self.next_raw() as f64 / Self::MODULUS as f64
    }
}

/// Park and Miller's "minimal standard" generator x ← a x mod (2^31 − 1).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MinStd {
    state: u32,
    a: u64,
}

impl MinStd {
    /// The modulus 2^31 − 1.
    pub const MODULUS: u32 = 0x7fff_ffff;

    /// Park–Miller with a = 16807 (C++ `minstd_rand0`); seeds are taken mod 2^31 − 1, 0 → 1.
    pub fn new(seed: u64) -> Self {
        Self::with_multiplier(seed, 16807)
    }

    /// The revised multiplier a = 48271 (C++ `minstd_rand`).
    pub fn new_48271(seed: u64) -> Self {
        Self::with_multiplier(seed, 48271)
    }

    fn with_multiplier(seed: u64, a: u64) -> Self {
        let s = (seed % Self::MODULUS as u64) as u32;
        MinStd { state: if s == 0 { 1 } else { s }, a }
    }

    /// The next raw output in [1, 2^31 − 2].
    #[inline]
    pub fn next_raw(&mut self) -> u32 {
        self.state = ((self.state as u64 * self.a) % Self::MODULUS as u64) as u32;
        self.state
    }
}

rng_core_31_bit!(MinStd);

impl Engine for MinStd {
    #[inline]
    fn next_unit(&mut self) -> f64 {
        (self.next_raw() - 1) as f64 / (Self::MODULUS - 1) as f64
    }
}

/// The Mersenne Twister MT19937 (Matsumoto & Nishimura 1998), bit-identical to C++
/// `std::mt19937`: `Mt19937::new(5489)` is the default-constructed engine, and its 10000th
/// output is 4123659995.
#[derive(Clone)]
pub struct Mt19937 {
    mt: Box<[u32; 624]>,
    index: usize,
}

impl std::fmt::Debug for Mt19937 {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Mt19937 {{ index: {} }}", self.index)
    }
}

impl Mt19937 {
    /// The C++ default seed.
    pub const DEFAULT_SEED: u32 = 5489;

    /// Seeded with `init_genrand(seed)`; a seed above 2^32 − 1 is folded to 32 bits by XOR
    /// of its halves.
    pub fn new(seed: u64) -> Self {
        let s = if seed <= u32::MAX as u64 { seed as u32 } else { (seed ^ (seed >> 32)) as u32 };
        let mut mt = Box::new([0u32; 624]);
        mt[0] = s;
        for i in 1..624 {
            mt[i] = 1_812_433_253u32.wrapping_mul(mt[i - 1] ^ (mt[i - 1] >> 30)).wrapping_add(i as u32);
        }
        Mt19937 { mt, index: 624 }
    }

    fn twist(&mut self) {
        const UPPER: u32 = 0x8000_0000;
        const LOWER: u32 = 0x7fff_ffff;
        for i in 0..624 {
            let y = (self.mt[i] & UPPER) | (self.mt[(i + 1) % 624] & LOWER);
            let mut v = self.mt[(i + 397) % 624] ^ (y >> 1);
            if y & 1 != 0 {
                v ^= 0x9908_b0df;
            }
            self.mt[i] = v;
        }
        self.index = 0;
    }
}

impl RngCore for Mt19937 {
    #[inline]
    fn next_u32(&mut self) -> u32 {
        if self.index >= 624 {
            self.twist();
        }
        let mut y = self.mt[self.index];
        self.index += 1;
        y ^= y >> 11;
        y ^= (y << 7) & 0x9d2c_5680;
        y ^= (y << 15) & 0xefc6_0000;
        y ^ (y >> 18)
    }
    #[inline]
    fn next_u64(&mut self) -> u64 {
        ((self.next_u32() as u64) << 32) | self.next_u32() as u64
    }
    fn fill_bytes(&mut self, dst: &mut [u8]) {
        rand_core::impls::fill_bytes_via_next(self, dst)
    }
}

impl Engine for Mt19937 {
    /// `genrand_res53` of the reference implementation: 53 bits from two outputs.
    #[inline]
    fn next_unit(&mut self) -> f64 {
        let a = (self.next_u32() >> 5) as f64;
        let b = (self.next_u32() >> 6) as f64;
        (a * 67_108_864.0 + b) * (1.0 / 9_007_199_254_740_992.0)
    }
}

/// PCG XSL RR 128/64 (O'Neill 2014), from `rand_pcg`.
pub type Pcg64 = rand_pcg::Pcg64;
/// xoshiro256++ (Blackman & Vigna 2019), from `rand_xoshiro`.
pub type Xoshiro256pp = rand_xoshiro::Xoshiro256PlusPlus;

impl Engine for Pcg64 {}
impl Engine for Xoshiro256pp {}

/// Any of cfree's engines, chosen by name at run time.
#[derive(Debug, Clone)]
pub enum AnyEngine {
    /// `lcg`
    Lcg(Lcg),
    /// `minstd`
    MinStd(MinStd),
    /// `mt19937`
    Mt19937(Mt19937),
    /// `pcg64`
    Pcg64(Pcg64),
    /// `xoshiro256pp`
    Xoshiro256pp(Xoshiro256pp),
}

impl AnyEngine {
    /// The engine called `name` (one of [`ENGINE_NAMES`]) seeded with `seed`: the edges'
    /// form of [`AnyEngine::from_kind`].
    pub fn new(name: &str, seed: u64) -> Result<Self> {
        Ok(Self::from_kind(name.parse()?, seed))
    }

    /// The engine `kind` seeded with `seed`.
    ///
    /// `pcg64` and `xoshiro256pp` expand the seed with `SeedableRng::seed_from_u64`.
    pub fn from_kind(kind: EngineKind, seed: u64) -> Self {
        match kind {
            EngineKind::Lcg => AnyEngine::Lcg(Lcg::new(seed)),
            EngineKind::MinStd => AnyEngine::MinStd(MinStd::new(seed)),
            EngineKind::Mt19937 => AnyEngine::Mt19937(Mt19937::new(seed)),
            EngineKind::Pcg64 => AnyEngine::Pcg64(Pcg64::seed_from_u64(seed)),
            EngineKind::Xoshiro256pp => AnyEngine::Xoshiro256pp(Xoshiro256pp::seed_from_u64(seed)),
        }
    }

    /// Which engine this is.
    pub fn kind(&self) -> EngineKind {
        match self {
            AnyEngine::Lcg(_) => EngineKind::Lcg,
            AnyEngine::MinStd(_) => EngineKind::MinStd,
            AnyEngine::Mt19937(_) => EngineKind::Mt19937,
            AnyEngine::Pcg64(_) => EngineKind::Pcg64,
            AnyEngine::Xoshiro256pp(_) => EngineKind::Xoshiro256pp,
        }
    }

    /// The engine's name.
    pub fn name(&self) -> &'static str {
        self.kind().name()
    }
}

macro_rules! dispatch {
    ($self:ident, $e:ident => $body:expr) => {
        match $self {
            AnyEngine::Lcg($e) => $body,
            AnyEngine::MinStd($e) => $body,
            AnyEngine::Mt19937($e) => $body,
            AnyEngine::Pcg64($e) => $body,
            AnyEngine::Xoshiro256pp($e) => $body,
        }
    };
}

impl RngCore for AnyEngine {
    #[inline]
    fn next_u32(&mut self) -> u32 {
        dispatch!(self, e => e.next_u32())
    }
    #[inline]
    fn next_u64(&mut self) -> u64 {
        dispatch!(self, e => e.next_u64())
    }
    fn fill_bytes(&mut self, dst: &mut [u8]) {
        dispatch!(self, e => e.fill_bytes(dst))
    }
}

impl Engine for AnyEngine {
    #[inline]
    fn next_unit(&mut self) -> f64 {
        dispatch!(self, e => e.next_unit())
    }

    #[inline]
    fn fill_units(&mut self, out: &mut [f64]) {
        dispatch!(self, e => e.fill_units(out))
    }
}
