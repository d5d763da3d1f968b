//! Certified motion validation by distance-based conservative advancement (Schwarzer, Saha
//! and Latombe, IEEE T-RO 2005): a motion a → b is accepted only when every state on it is
//! proven collision-free, not just the states at a resolution.
//!
//! The argument: at a state q(t) whose clearance (distance from the robot to the nearest
//! obstacle) is d, the robot is free at every q(s) such that no robot point moves farther
//! than d between q(t) and q(s). [`Clearance::motion_bound`] gives an upper bound `rate` on
//! how far any robot point moves per unit of the interpolation parameter along a → b
//! (constant along the motion for the spaces here: see [`rigid_motion_bound`]), so the state
//! with clearance d certifies the parameter interval `[t − d/rate, t + d/rate]`. The
//! validator queries the unknown endpoint first (rejecting the motion when it is not free),
//! then the middles of the uncertified intervals, widest first (the first, the middle of the
//! motion, certifies it whole when it is farther than half the sweep from every obstacle), until every interval is certified (accept), a state
//! has clearance below [`CertifiedValidator::min_clearance`] (reject: in collision, touching
//! or grazing; this also bounds the queries, since every query then certifies an interval of
//! at least `2 · min_clearance / rate`), or [`CertifiedValidator::max_queries`] queries were
//! spent (reject). A query asks for `enough` = the interval's half sweep plus twice the
//! tolerance, so a clearance that covers the interval certifies it whole despite rounding
//! (no sliver of it is left to split further).
//!
//! Floating point: the rate is inflated by a relative 1e-9 and every clearance is lowered by
//! an absolute tolerance ([`CertifiedValidator::tolerance`], default 1e-9 in the scene's
//! units) before it certifies anything. Both cover the rounding of the distance query
//! (relative ~1e-15 of the coordinates), of the interpolated state (a few ulps of the
//! coordinates) and of the bound itself, for scenes whose coordinates are below ~1e5; a
//! state is accepted only with a clearance strictly above the tolerance, so rounding can
//! only make the validator reject more, never accept a collision.
//!
//! Cost: one clearance query for a motion far from obstacles; near an obstacle at distance δ
//! about (sweep near it) / δ queries. A distance query costs more than an intersection test,
//! which is why [`Clearance::clearance`] takes `enough`: a world can stop once it knows the
//! clearance is at least that (every obstacle whose bounding box is that far away is skipped).

use crate::space::{quaternion_angle, wrap_angle, AnySpace, Metric, Space};
use std::cell::Cell;
use std::collections::VecDeque;

/// What the certified validator asks of the world.
pub trait Clearance {
    /// A lower bound on the clearance of the robot at `q` (≤ 0 in collision). It may stop
    /// early: any value ≥ `enough` is as good as the exact clearance, so the answer must be
    /// ≤ the true clearance and ≥ min(true clearance, `enough`) (up to rounding below).
    fn clearance(&mut self, q: &[f64], enough: f64) -> f64;

    /// An upper bound on how far any point of the robot moves per unit of the interpolation
    /// parameter along a → b (the whole motion sweeps at most this far); +∞ or NaN when no
    /// bound is known (the motion is then rejected).
    fn motion_bound(&self, a: &[f64], b: &[f64]) -> f64;
}

/// The bound of [`Clearance::motion_bound`] for a rigid robot whose points lie within
/// `radius` of its reference point, moving along the geodesics of `space`:
///
/// - R^n (a translating robot): |Δx| (interpolation is linear whatever the norm);
/// - SE(2): |Δp| + r·|Δθ| (position and angle are interpolated linearly);
/// - SE(3): |Δp| + r·angle(q_a, q_b) (slerp turns at a constant rate about one axis);
/// - Dubins / Reeds–Shepp: L·(1 + r/ρ) for a path of length L and turning radius ρ (the
///   reference point moves L, the heading turns at most L/ρ).
///
/// `None` for spaces without a rigid placement (SO(2), SO(3) and compounds alone).
pub fn rigid_motion_bound(space: &AnySpace, radius: f64, a: &[f64], b: &[f64]) -> Option<f64> {
    let norm = |k: usize| (0..k).map(|i| (b[i] - a[i]) * (b[i] - a[i])).sum::<f64>().sqrt();
    Some(match space {
        AnySpace::Real(_) => norm(a.len()),
        AnySpace::Se2(_) => norm(2) + radius * wrap_angle(b[2] - a[2]).abs(),
        AnySpace::Se3(_) => norm(3) + radius * quaternion_angle(&a[3..7], &b[3..7]),
        AnySpace::Dubins(s) => s.distance(a, b) * (1.0 + radius / s.radius()),
        AnySpace::ReedsShepp(s) => s.distance(a, b) * (1.0 + radius / s.radius()),
        _ => return None,
    })
}

/// Relative inflation of the motion bound (rounding of the bound and of interpolation).
const RATE_INFLATION: f64 = 1.0 + 1e-9;

/// Certifies motions by conservative advancement (see the module doc).
#[derive(Debug)]
pub struct CertifiedValidator<S> {
    space: S,
    /// Absolute amount taken off every clearance before it certifies anything.
    pub tolerance: f64,
    /// A state on the motion closer than this to an obstacle (scene units, after the
    /// tolerance) rejects the motion.
    pub min_clearance: f64,
    /// Clearance queries allowed per motion before it is rejected.
    pub max_queries: u64,
    queries: Cell<u64>,
}

impl<S: Space> CertifiedValidator<S> {
    /// A validator with tolerance 1e-9, minimum clearance 1e-7 and 100 000 queries a motion.
    pub fn new(space: S) -> Self {
        CertifiedValidator {
            space,
            tolerance: 1e-9,
            min_clearance: 1e-7,
            max_queries: 100_000,
            queries: Cell::new(0),
        }
    }

    /// The space.
    pub fn space(&self) -> &S {
        &self.space
    }

    /// Clearance queries made so far.
    pub fn queries(&self) -> u64 {
        self.queries.get()
    }

    fn query(&self, c: &mut (impl Clearance + ?Sized), q: &[f64], enough: f64) -> f64 {
        self.queries.set(self.queries.get() + 1);
        let d = c.clearance(q, enough + 2.0 * self.tolerance);
        if d.is_nan() {
            -1.0
        } else {
            d - self.tolerance
        }
    }

    /// Whether every state on a → b is proven free; the endpoints `known` names are taken as
    /// valid (never queried); the answer for a motion between free states does not depend on
    /// `known`.
    pub fn check_known(
        &self,
        a: &[f64],
        b: &[f64],
        known: super::Known,
        c: &mut (impl Clearance + ?Sized),
    ) -> bool {
        let rate = c.motion_bound(a, b) * RATE_INFLATION;
        if !(rate >= 0.0 && rate.is_finite()) {
            return false;
        }
        let mut q = vec![0.0; a.len()];
        // The unknown endpoint first, as a rejection test only (it rejects most failing
        // motions at once): what is certified below depends on (a, b) alone, not on which
        // endpoints are known, so a motion accepted during planning is accepted again by the
        // final re-check of the path.
        let unknown = match known {
            super::Known::Start => Some(b),
            super::Known::End => Some(a),
            super::Known::Both => None,
        };
        if let Some(e) = unknown {
            if self.query(c, e, 0.0) <= 0.0 {
                return false;
            }
        }
        if rate == 0.0 {
            return true;
        }
        let mut queue = VecDeque::from([(0.0f64, 1.0f64)]);
        let mut spent = 0u64;
        while let Some((lo, hi)) = queue.pop_front() {
            let half = 0.5 * (hi - lo);
            if spent >= self.max_queries {
                return false;
            }
            let mid = lo + half;
            self.space.interpolate(a, b, mid, &mut q);
            spent += 1;
            let sweep = half * rate;
            let d = self.query(c, &q, sweep);
            if d.is_nan() || d < self.min_clearance {
                return false;
            }
            if d >= sweep {
                continue;
            }
            let r = d / rate;
            queue.push_back((lo, mid - r));
            queue.push_back((mid + r, hi));
        }
        true
    }

    /// [`CertifiedValidator::check_known`] with a known valid: the motion from a tree node.
    pub fn check(&self, a: &[f64], b: &[f64], c: &mut (impl Clearance + ?Sized)) -> bool {
        self.check_known(a, b, super::Known::Start, c)
    }
}

/// A [`Clearance`] from two closures: `clearance(q, enough)` and `bound(a, b)`.
pub struct FnClearance<C, B> {
    /// The clearance query.
    pub clearance: C,
    /// The motion bound.
    pub bound: B,
}

impl<C: FnMut(&[f64], f64) -> f64, B: Fn(&[f64], &[f64]) -> f64> Clearance for FnClearance<C, B> {
    fn clearance(&mut self, q: &[f64], enough: f64) -> f64 {
        (self.clearance)(q, enough)
    }

    fn motion_bound(&self, a: &[f64], b: &[f64]) -> f64 {
        (self.bound)(a, b)
    }
}
