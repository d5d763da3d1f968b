//! Local planning by straight lines (geodesics of the space) and motion validation.
//!
//! - [`steer`]: from `from` towards `towards`, at most `max_step` along the geodesic.
//! - [`MotionValidator`]: checks the states along a motion a → b at a resolution given as a
//!   fraction of the space's extent (OMPL's `longest_valid_segment_fraction`, default 1%):
//!   the endpoint b first, then interior states in bisection order (largest gaps first), and
//!   stops at the first invalid one; `last_valid` walks from a instead and reports the last
//!   valid state and its fraction, which RRT-Connect's extend needs. The start `a` is taken as
//!   valid (it is a tree node); [`MotionValidator::check_known`] names which endpoints are
//!   known valid ([`Known`]: the start, the end — a tree grown towards the goal — or both, an
//!   edge between milestones), and those are never passed to the checker. Cost:
//!   ⌈ρ(a, b) / resolution⌉ validity checks at most.
//!
//! - [`CertifiedValidator`]: accepts a motion only when every state on it is proven free,
//!   from clearance queries ([`Clearance`]) and a bound on how far the robot's points move
//!   ([`rigid_motion_bound`]): conservative advancement (see `certified.rs`).
//!
//! - [`dubins()`] / [`reeds_shepp()`]: shortest car paths, and [`DubinsSpace`] /
//!   [`ReedsSheppSpace`], the spaces whose geodesics they are, so any planner uses them as
//!   its local planner. They live in `space::car` (a car space is a space); they are
//!   re-exported here, where a car's local planner is looked for.

mod arm;
mod certified;
pub use certified::{rigid_motion_bound, CertifiedValidator, Clearance, FnClearance};

pub use crate::space::car::{dubins, reeds_shepp};
pub use crate::space::car::{DubinsSpace, ReedsSheppSpace};
pub use dubins::{dubins, DubinsPath, Turn, DUBINS_WORDS};
pub use reeds_shepp::{reeds_shepp, ReedsSheppPath};

use crate::space::Space;
use std::cell::Cell;

/// Writes into `out` the state at most `max_step` from `from` along the geodesic to
/// `towards` (`towards` itself when it is closer).
pub fn steer<S: Space + ?Sized>(space: &S, from: &[f64], towards: &[f64], max_step: f64, out: &mut [f64]) {
    let d = space.distance(from, towards);
    if d <= max_step || d == 0.0 {
        // Element by element: `copy_from_slice` of a few coordinates was a `memcpy` call.
        for (o, &t) in out.iter_mut().zip(towards) {
            *o = t;
        }
    } else {
        space.interpolate(from, towards, max_step / d, out);
    }
}

/// The interior indices 1..n of a motion cut into n segments, in bisection order: the
/// middle first, then the middles of the halves, widest intervals first (a FIFO of halves).
/// The FIFO never holds more than n/2 + 1 halves, so motions of up to `2 · (RING − 1)`
/// segments (every motion at ordinary resolutions) keep it in a ring on the stack: a motion
/// check allocates nothing (the heap queue it replaced was 5% of an RRT-Connect).
struct BisectionOrder<'r> {
    /// The caller's ring, left uninitialised (filling it cost as much as the heap queue did;
    /// owned, it was copied on every return, ~90 instructions a motion); entries
    /// `head .. head + len` (mod RING) are written before they are read.
    ring: &'r mut Ring,
    head: usize,
    len: usize,
    /// Motions longer than the ring holds.
    queue: Option<std::collections::VecDeque<(usize, usize)>>,
}

const RING: usize = 64;

/// The storage of a [`BisectionOrder`], declared uninitialised by its caller:
/// `let mut ring = EMPTY_RING;`.
type Ring = [std::mem::MaybeUninit<(u32, u32)>; RING];
const EMPTY_RING: Ring = [const { std::mem::MaybeUninit::uninit() }; RING];

impl<'r> BisectionOrder<'r> {
    #[inline(always)]
    fn new(n: usize, ring: &'r mut Ring) -> Self {
        let mut o = BisectionOrder { ring, head: 0, len: 0, queue: None };
        if n > 2 * (RING - 1) {
            o.queue = Some(std::collections::VecDeque::new());
        }
        if n > 1 {
            o.push(1, n - 1);
        }
        o
    }

    #[inline]
    fn push(&mut self, lo: usize, hi: usize) {
        match &mut self.queue {
            Some(q) => q.push_back((lo, hi)),
            None => {
                debug_assert!(self.len < RING);
                self.ring[(self.head + self.len) % RING].write((lo as u32, hi as u32));
                self.len += 1;
            }
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<(usize, usize)> {
        match &mut self.queue {
            Some(q) => q.pop_front(),
            None if self.len == 0 => None,
            None => {
                // SAFETY: `head` is below `head + len`, written by `push`; the pair is Copy.
                let (lo, hi) = unsafe { self.ring[self.head].assume_init() };
                self.head = (self.head + 1) % RING;
                self.len -= 1;
                Some((lo as usize, hi as usize))
            }
        }
    }
}

impl Iterator for BisectionOrder<'_> {
    type Item = usize;

    #[inline(always)]
    fn next(&mut self) -> Option<usize> {
        let (lo, hi) = self.pop()?;
        let mid = (lo + hi) / 2;
        if lo < mid {
            self.push(lo, mid - 1);
        }
        if mid < hi {
            self.push(mid + 1, hi);
        }
        Some(mid)
    }
}

/// Which endpoints of a motion a → b are known to be valid (tree nodes, milestones), so the
/// validator does not ask about them again.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Known {
    /// a is valid; b is checked first (a tree grown forwards: a is the node, b the new state).
    Start,
    /// b is valid; a is checked first (a tree grown backwards, towards its root at the goal:
    /// the new state a travels to the node b).
    End,
    /// Both are valid (an edge between milestones, a shortcut between path states): only the
    /// interior is checked.
    Both,
}

impl Known {
    fn first<'a>(self, a: &'a [f64], b: &'a [f64]) -> Option<&'a [f64]> {
        match self {
            Known::Start => Some(b),
            Known::End => Some(a),
            Known::Both => None,
        }
    }
}

/// The most states one motion across the whole space may need: a finer resolution is
/// rejected by [`MotionValidator::new`] (1e7 checks are seconds, and the bisection queue of
/// such a motion is ~80 MB).
pub const MAX_MOTION_STATES: f64 = 1e7;

/// Checks motions state by state at a fixed resolution, OMPL's way: a motion a → b gets
/// ⌈[`Space::extent_fraction`]`(a, b)` / fraction⌉ segments (each component of a compound
/// space at its own resolution, the largest count), and at least ⌈distance / cap⌉ when a cap
/// is set ([`MotionValidator::cap_step`]).
#[derive(Debug)]
pub struct MotionValidator<S> {
    space: S,
    /// 1 / the resolution fraction.
    per_fraction: f64,
    /// The largest gap between checked states in the metric (fraction · extent, or the cap).
    step: f64,
    /// Whether a cap below fraction · extent is set (then ⌈distance / step⌉ also bounds the
    /// count from below).
    capped: bool,
    /// Rows per batch call ([`MotionValidator::set_batch_chunk`]); 0: 1, 1, 2, 4, ….
    chunk: usize,
    checks: Cell<u64>,
}

impl<S: Space> MotionValidator<S> {
    /// Validates at `fraction` of the space's extent, in [1 / [`MAX_MOTION_STATES`], 1];
    /// OMPL's default is 0.01. A smaller fraction is an error naming `resolution`: the
    /// longest motion (the extent) would need more than [`MAX_MOTION_STATES`] checks.
    pub fn new(space: S, fraction: f64) -> crate::Result<Self> {
        if !(fraction > 0.0 && fraction <= 1.0) {
            return Err(crate::Error::invalid("resolution", fraction, "must be a fraction in (0, 1]"));
        }
        if fraction * MAX_MOTION_STATES < 1.0 {
            return Err(crate::Error::invalid(
                "resolution",
                fraction,
                format!("is too fine: a motion across the space would need more than {MAX_MOTION_STATES:e} checks"),
            ));
        }
        let step = fraction * space.max_extent();
        Ok(MotionValidator {
            space,
            per_fraction: 1.0 / fraction,
            step,
            capped: false,
            chunk: 0,
            checks: Cell::new(0),
        })
    }

    /// Caps the gap between checked states at `max` (metric units; ignored unless > 0):
    /// a scene bounds it by its robot's and obstacles' sizes, so that a distorted extent
    /// (huge bounds, a huge turning radius) cannot make the resolution coarser than them.
    pub fn cap_step(&mut self, max: f64) {
        if max > 0.0 && max < self.step {
            self.step = max;
            self.capped = true;
        }
    }

    /// Batch calls of a fixed `rows` rows (the states in the same order, b first, generated
    /// chunk by chunk): for a checker with that many SIMD lanes, whose cost per call does not
    /// depend on how many of them are filled. 0 restores the doubling chunks of
    /// [`MotionValidator::check_batch`].
    pub fn set_batch_chunk(&mut self, rows: usize) {
        self.chunk = rows;
    }

    /// The space.
    pub fn space(&self) -> &S {
        &self.space
    }

    /// The largest gap between checked states in the metric's units (a compound space's
    /// component may be checked more finely: see the type's doc).
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Validity checks made so far.
    pub fn checks(&self) -> u64 {
        self.checks.get()
    }

    fn segments(&self, a: &[f64], b: &[f64]) -> usize {
        // ⌈x⌉ by a truncation and a comparison: x86-64's baseline has no rounding instruction,
        // and `f64::ceil` was a call (NaN gives 0, +∞ saturates; at least one segment).
        let mut x = self.space.extent_fraction(a, b) * self.per_fraction;
        if self.capped {
            x = x.max(self.space.distance(a, b) / self.step);
        }
        let n = x as usize;
        n.saturating_add(((n as f64) < x) as usize).max(1)
    }

    /// Whether every state along a → b is valid: b first, then bisection order (a is known
    /// valid: `check_known(a, b, Known::Start, ..)`).
    pub fn check(&self, a: &[f64], b: &[f64], is_valid: &mut impl FnMut(&[f64]) -> bool) -> bool {
        self.check_known(a, b, Known::Start, is_valid)
    }

    /// Whether every state along a → b is valid, given that the endpoints `known` names are:
    /// the other endpoint first (if any), then the interior in bisection order. A known
    /// endpoint is never passed to `is_valid`.
    pub fn check_known(
        &self,
        a: &[f64],
        b: &[f64],
        known: Known,
        is_valid: &mut impl FnMut(&[f64]) -> bool,
    ) -> bool {
        if let Some(end) = known.first(a, b) {
            self.checks.set(self.checks.get() + 1);
            if !is_valid(end) {
                return false;
            }
        }
        let n = self.segments(a, b);
        if n == 1 {
            return true;
        }
        // The interior state on the machine stack for the usual dimensions.
        let (mut small, mut heap) = ([0.0f64; 16], Vec::new());
        let q: &mut [f64] = if a.len() <= 16 {
            &mut small[..a.len()]
        } else {
            heap.resize(a.len(), 0.0);
            &mut heap
        };
        let mut ring = EMPTY_RING;
        for mid in BisectionOrder::new(n, &mut ring) {
            self.space.interpolate(a, b, mid as f64 / n as f64, q);
            self.checks.set(self.checks.get() + 1);
            if !is_valid(q) {
                return false;
            }
        }
        true
    }

    /// The same answer as [`MotionValidator::check`] from a few calls of a batch checker:
    /// the states (b, then the interior in bisection order) go in chunks of 1, 1, 2, 4, 8, …
    /// rows, written row after row into a flat buffer; `batch(states, out)` fills one bool
    /// per row, and the walk stops after the first chunk with an invalid state. A motion of
    /// n states costs at most ⌈log2 n⌉ + 1 calls (one or two when it fails early, as most
    /// do); the states of a failing chunk after the invalid one count as checked too.
    pub fn check_batch(&self, a: &[f64], b: &[f64], batch: &mut dyn FnMut(&[f64], &mut [bool])) -> bool {
        self.check_batch_known(a, b, Known::Start, batch)
    }

    /// [`MotionValidator::check_known`] through a batch checker, chunked as
    /// [`MotionValidator::check_batch`].
    pub fn check_batch_known(
        &self,
        a: &[f64],
        b: &[f64],
        known: Known,
        batch: &mut dyn FnMut(&[f64], &mut [bool]),
    ) -> bool {
        if self.chunk > 0 {
            return self.check_fixed_chunks(a, b, known, batch);
        }
        let n = self.segments(a, b);
        let d = a.len();
        let mut states = Vec::with_capacity(n * d);
        if let Some(end) = known.first(a, b) {
            states.extend_from_slice(end);
        }
        let mut q = vec![0.0; d];
        let mut ring = EMPTY_RING;
        for mid in BisectionOrder::new(n, &mut ring) {
            self.space.interpolate(a, b, mid as f64 / n as f64, &mut q);
            states.extend_from_slice(&q);
        }
        let total = states.len() / d;
        let mut out = vec![false; total];
        let (mut start, mut size) = (0usize, 1usize);
        while start < total {
            let end = (start + size).min(total);
            self.checks.set(self.checks.get() + (end - start) as u64);
            batch(&states[start * d..end * d], &mut out[start..end]);
            if !out[start..end].iter().all(|&v| v) {
                return false;
            }
            if start > 0 {
                size *= 2;
            }
            start = end;
        }
        true
    }

    /// [`MotionValidator::check_batch_known`] in calls of `self.chunk` rows, each chunk's
    /// states interpolated just before its call (a motion failing in its first chunk
    /// interpolates no more); on the machine stack for up to 8 × 16 numbers.
    fn check_fixed_chunks(
        &self,
        a: &[f64],
        b: &[f64],
        known: Known,
        batch: &mut dyn FnMut(&[f64], &mut [bool]),
    ) -> bool {
        let n = self.segments(a, b);
        let (d, k) = (a.len(), self.chunk);
        let (mut small, mut heap) = ([0.0f64; 128], Vec::new());
        let (mut small_out, mut heap_out) = ([false; 8], Vec::new());
        let (states, out): (&mut [f64], &mut [bool]) = if k * d <= 128 && k <= 8 {
            (&mut small[..k * d], &mut small_out[..k])
        } else {
            heap.resize(k * d, 0.0);
            heap_out.resize(k, false);
            (&mut heap, &mut heap_out)
        };
        let mut rows = 0;
        if let Some(end) = known.first(a, b) {
            states[..d].copy_from_slice(end);
            rows = 1;
        }
        let mut ring = EMPTY_RING;
        let mut order = BisectionOrder::new(n, &mut ring);
        loop {
            let mid = order.next();
            // A full chunk (or the last one) goes out before the next state is written.
            if rows == k || (mid.is_none() && rows > 0) {
                self.checks.set(self.checks.get() + rows as u64);
                batch(&states[..rows * d], &mut out[..rows]);
                if !out[..rows].iter().all(|&v| v) {
                    return false;
                }
                rows = 0;
            }
            let Some(mid) = mid else { return true };
            self.space.interpolate(a, b, mid as f64 / n as f64, &mut states[rows * d..(rows + 1) * d]);
            rows += 1;
        }
    }

    /// Walks from a to b; returns `(true, 1.0)` when the whole motion is valid, else
    /// `(false, t)` with `last` set to the last valid state, at fraction t (0 = a itself).
    pub fn last_valid(
        &self,
        a: &[f64],
        b: &[f64],
        is_valid: &mut impl FnMut(&[f64]) -> bool,
        last: &mut [f64],
    ) -> (bool, f64) {
        let n = self.segments(a, b);
        let mut q = vec![0.0; a.len()];
        last.copy_from_slice(a);
        for i in 1..=n {
            let t = i as f64 / n as f64;
            if i == n {
                q.copy_from_slice(b);
            } else {
                self.space.interpolate(a, b, t, &mut q);
            }
            self.checks.set(self.checks.get() + 1);
            if !is_valid(&q) {
                return (false, (i - 1) as f64 / n as f64);
            }
            last.copy_from_slice(&q);
        }
        (true, 1.0)
    }
}

#[cfg(test)]
mod tests;
