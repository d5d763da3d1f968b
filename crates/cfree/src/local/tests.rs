//! Steering and motion validation: step lengths, endpoints, bisection order, last valid state.

use super::*;
use crate::space::{Metric, RealVector, Se2, Se3, So2};

/// The states a motion check visits (the known start excluded).
fn visited<S: Space>(v: &MotionValidator<S>, a: &[f64], b: &[f64]) -> usize {
    let mut n = 0;
    assert!(v.check(a, b, &mut |_| {
        n += 1;
        true
    }));
    n
}

#[test]
fn each_component_is_checked_at_its_own_resolution_as_in_ompl() {
    // SE(2) on the unit square, resolution 0.01: translation steps of 0.01·√2, turns of
    // 0.01·π, whatever the weights (OMPL's compound rule: the largest count).
    for (wt, wr) in [(1.0, 0.25), (1.0, 1.0), (4.0, 0.01)] {
        let se2 = Se2::with_weights(&[0.0, 0.0], &[1.0, 1.0], wt, wr).unwrap();
        let v = MotionValidator::new(se2, 0.01).unwrap();
        let turn = visited(&v, &[0.5, 0.5, 0.0], &[0.5, 0.5, std::f64::consts::FRAC_PI_2]);
        assert_eq!(turn, 50, "a quarter turn at weights ({wt}, {wr})");
        let across = visited(&v, &[0.0, 0.0, 0.0], &[1.0, 1.0, 0.0]);
        assert_eq!(across, 100, "the diagonal at weights ({wt}, {wr})");
        // Both at once: the larger count.
        let both = visited(&v, &[0.0, 0.0, 0.0], &[0.5, 0.5, 3.0]);
        assert_eq!(both, (3.0 / (0.01 * std::f64::consts::PI)).ceil() as usize);
    }
    let se3 = Se3::new(&[0.0; 3], &[2.0; 3]).unwrap();
    let v = MotionValidator::new(se3, 0.02).unwrap();
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let half_turn_about_z = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    assert_eq!(visited(&v, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], &half_turn_about_z), 50);
    // A quarter turn: 25 segments (26 where the angle's rounding lands just above π/2).
    let quarter = visited(&v, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0], &[0.0, 0.0, 0.0, 0.0, 0.0, h, h]);
    assert!((25..=26).contains(&quarter), "{quarter}");
}

#[test]
fn a_cap_keeps_its_metric_bound_beside_the_component_counts() {
    let se2 = Se2::new(&[0.0, 0.0], &[1.0, 1.0]).unwrap();
    let mut v = MotionValidator::new(se2.clone(), 0.01).unwrap();
    v.cap_step(0.001);
    let (a, b) = ([0.0, 0.0, 0.0], [0.1, 0.0, 0.0]);
    assert_eq!(visited(&v, &a, &b), (se2.distance(&a, &b) / 0.001).ceil() as usize);
    // A cap above fraction · extent changes nothing.
    let mut w = MotionValidator::new(se2, 0.01).unwrap();
    w.cap_step(10.0);
    assert_eq!(visited(&w, &a, &b), 8);
}

#[test]
fn steer_moves_at_most_max_step_along_the_geodesic() {
    let se2 = Se2::new(&[0.0; 2], &[1.0; 2]).unwrap();
    let (a, b) = ([0.1, 0.1, 3.0], [0.9, 0.8, -3.0]);
    let mut out = [0.0; 3];
    steer(&se2, &a, &b, 0.05, &mut out);
    assert!((se2.distance(&a, &out) - 0.05).abs() < 1e-12);
    assert!((se2.distance(&a, &out) + se2.distance(&out, &b) - se2.distance(&a, &b)).abs() < 1e-12);
    steer(&se2, &a, &b, 10.0, &mut out);
    assert_eq!(out, b);
    steer(&So2, &[3.0], &[-3.0], 0.1, &mut out[..1]);
    assert!(out[0] > 3.0 || out[0] < -3.0, "steers across ±π, got {}", out[0]);
}

#[test]
fn check_visits_the_endpoint_first_then_bisection_order() {
    let r = RealVector::new(&[0.0], &[1.0], 2.0).unwrap();
    let v = MotionValidator::new(r, 0.125).unwrap();
    let mut seen = vec![];
    assert!(v.check(&[0.0], &[1.0], &mut |q: &[f64]| {
        seen.push(q[0]);
        true
    }));
    assert_eq!(seen, vec![1.0, 0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875]);
    // Stops at the first invalid state.
    let mut calls = 0;
    assert!(!v.check(&[0.0], &[1.0], &mut |q: &[f64]| {
        calls += 1;
        q[0] < 0.4
    }));
    assert_eq!(calls, 1, "the endpoint 1.0 is invalid and is checked first");
    let mut calls = 0;
    assert!(!v.check(&[0.0], &[0.9], &mut |q: &[f64]| {
        calls += 1;
        !(0.3..0.35).contains(&q[0])
    }));
    assert!(calls <= 8);
    assert!(v.checks() > 0);
}

#[test]
fn known_endpoints_are_never_asked_about_and_the_other_is_asked_first() {
    let r = RealVector::new(&[0.0], &[1.0], 2.0).unwrap();
    let v = MotionValidator::new(r, 0.125).unwrap();
    let interior = [0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875];
    for (known, first) in [(Known::Start, Some(1.0)), (Known::End, Some(0.0)), (Known::Both, None)] {
        let mut seen = vec![];
        assert!(v.check_known(&[0.0], &[1.0], known, &mut |q: &[f64]| {
            seen.push(q[0]);
            true
        }));
        let want: Vec<f64> = first.into_iter().chain(interior).collect();
        assert_eq!(seen, want, "{known:?}");
        // The same states, in the same order, through the batch checker; the same verdicts
        // on every invalid set.
        let mut rows = vec![];
        assert!(v.check_batch_known(&[0.0], &[1.0], known, &mut |s: &[f64], out: &mut [bool]| {
            rows.extend_from_slice(s);
            out.fill(true);
        }));
        assert_eq!(rows, want, "{known:?} batch");
        for bad in 0..=8 {
            let x = bad as f64 / 8.0;
            let ok = |q: &[f64]| q[0] != x;
            let expect = want.iter().all(|&y| y != x);
            assert_eq!(v.check_known(&[0.0], &[1.0], known, &mut |q: &[f64]| ok(q)), expect, "{known:?} {x}");
            let mut batch = |s: &[f64], out: &mut [bool]| {
                for (o, q) in out.iter_mut().zip(s.chunks(1)) {
                    *o = ok(q);
                }
            };
            assert_eq!(v.check_batch_known(&[0.0], &[1.0], known, &mut batch), expect, "{known:?} {x} batch");
        }
    }
    // A one-segment motion between known states asks nothing.
    let mut calls = 0;
    assert!(v.check_known(&[0.0], &[0.1], Known::Both, &mut |_: &[f64]| {
        calls += 1;
        false
    }));
    assert_eq!(calls, 0);
}

#[test]
fn fixed_batch_chunks_give_the_same_states_and_verdicts() {
    // A motion of 40 segments: b then 39 interior states, in calls of at most `chunk` rows.
    let r = RealVector::new(&[0.0], &[1.0], 2.0).unwrap();
    let mut v = MotionValidator::new(r, 1.0 / 40.0).unwrap();
    let mut want = vec![];
    assert!(v.check_known(&[0.0], &[1.0], Known::Start, &mut |q: &[f64]| {
        want.push(q[0]);
        true
    }));
    for chunk in [1, 3, 8, 64] {
        v.set_batch_chunk(chunk);
        let (mut rows, mut sizes) = (vec![], vec![]);
        assert!(v.check_batch_known(&[0.0], &[1.0], Known::Start, &mut |s: &[f64], out: &mut [bool]| {
            rows.extend_from_slice(s);
            sizes.push(s.len());
            out.fill(true);
        }));
        assert_eq!(rows, want, "chunk {chunk}");
        assert!(sizes.iter().all(|&n| n <= chunk) && sizes.iter().rev().skip(1).all(|&n| n == chunk));
        for bad in [1.0, want[5], want[30]] {
            let mut calls = 0;
            let ok = v.check_batch_known(&[0.0], &[1.0], Known::Start, &mut |s: &[f64], out: &mut [bool]| {
                calls += 1;
                for (o, q) in out.iter_mut().zip(s) {
                    *o = *q != bad;
                }
            });
            assert!(!ok, "chunk {chunk}, {bad}");
            let at = want.iter().position(|&x| x == bad).unwrap();
            assert_eq!(calls, at / chunk + 1, "chunk {chunk}: stops after the chunk with the collision");
        }
    }
    v.set_batch_chunk(0);
    let mut sizes = vec![];
    v.check_batch_known(&[0.0], &[1.0], Known::Start, &mut |s: &[f64], out: &mut [bool]| {
        sizes.push(s.len());
        out.fill(true);
    });
    assert_eq!(sizes[..4], [1, 1, 2, 4], "0: the doubling chunks again");
}

#[test]
fn last_valid_reports_the_state_before_the_first_collision() {
    let r = RealVector::new(&[0.0, 0.0], &[1.0, 1.0], 2.0).unwrap();
    let v = MotionValidator::new(r, 0.01).unwrap();
    let mut last = [0.0; 2];
    let (ok, t) = v.last_valid(&[0.0, 0.0], &[1.0, 1.0], &mut |q: &[f64]| q[0] < 0.5, &mut last);
    assert!(!ok && t > 0.45 && t < 0.5, "t = {t}");
    assert!(last[0] < 0.5 && last[0] > 0.45);
    let (ok, t) = v.last_valid(&[0.0, 0.0], &[0.2, 0.0], &mut |_| true, &mut last);
    assert!(ok && t == 1.0 && last == [0.2, 0.0]);
    assert!(MotionValidator::new(RealVector::unit_cube(1).unwrap(), 0.0).is_err());
    assert!(MotionValidator::new(RealVector::unit_cube(1).unwrap(), f64::NAN).is_err());
}

#[test]
fn bisection_order_in_the_ring_equals_the_queue() {
    // The order as first written, with a heap FIFO.
    fn reference(n: usize) -> Vec<usize> {
        let mut q = std::collections::VecDeque::new();
        if n > 1 {
            q.push_back((1usize, n - 1));
        }
        let mut out = vec![];
        while let Some((lo, hi)) = q.pop_front() {
            let mid = (lo + hi) / 2;
            out.push(mid);
            if lo < mid {
                q.push_back((lo, mid - 1));
            }
            if mid < hi {
                q.push_back((mid + 1, hi));
            }
        }
        out
    }
    // Both sides of the ring's limit (2 · 63 segments), and the heap queue past it.
    for n in (0..=300).chain([1000, 4097]) {
        let mut ring = EMPTY_RING;
        let got: Vec<usize> = BisectionOrder::new(n, &mut ring).collect();
        assert_eq!(got, reference(n), "n = {n}");
        let mut sorted = got.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (1..n.max(1)).collect::<Vec<_>>(), "every interior index once, n = {n}");
    }
}

/// A point robot in the plane and one disc obstacle of radius 0.2 at (0.5, 0.5): the exact
/// clearance of a state, and of a whole segment (the oracle: the segment's distance to the
/// centre, minus the radius).
mod certified {
    use super::super::{CertifiedValidator, FnClearance, Known};
    use crate::sample::{Engine, Mt19937};
    use crate::space::RealVector;

    const C: [f64; 2] = [0.5, 0.5];
    const R: f64 = 0.2;

    fn state_clearance(q: &[f64]) -> f64 {
        ((q[0] - C[0]).hypot(q[1] - C[1]) - R).max(0.0)
    }

    fn segment_clearance(a: &[f64], b: &[f64]) -> f64 {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l2 = dx * dx + dy * dy;
        let t =
            if l2 == 0.0 { 0.0 } else { (((C[0] - a[0]) * dx + (C[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) };
        (a[0] + t * dx - C[0]).hypot(a[1] + t * dy - C[1]) - R
    }

    #[allow(clippy::type_complexity)] // two closure types, named once here
    fn world() -> FnClearance<impl FnMut(&[f64], f64) -> f64, impl Fn(&[f64], &[f64]) -> f64> {
        FnClearance {
            clearance: |q: &[f64], _enough: f64| state_clearance(q),
            bound: |a: &[f64], b: &[f64]| (b[0] - a[0]).hypot(b[1] - a[1]),
        }
    }

    #[test]
    fn accepts_exactly_the_motions_the_exact_oracle_finds_clear() {
        let v = CertifiedValidator::new(RealVector::new(&[0.0; 2], &[1.0; 2], 2.0).unwrap());
        let mut c = world();
        let mut rng = Mt19937::new(7);
        let (mut accepted, mut rejected, mut clear) = (0, 0, 0);
        for _ in 0..20_000 {
            let mut q = || [rng.next_unit(), rng.next_unit()];
            let (a, b) = (q(), q());
            if state_clearance(&a) <= 0.0 {
                continue;
            }
            let exact = segment_clearance(&a, &b);
            let ok = v.check(&a, &b, &mut c);
            // Never accepts a motion through the disc (or touching it).
            assert!(!ok || exact > 0.0, "accepted {a:?} → {b:?}, exact clearance {exact}");
            // Accepts every motion that stays 1e-6 away.
            assert!(ok || exact < 1e-6, "rejected {a:?} → {b:?}, exact clearance {exact}");
            if ok {
                accepted += 1;
            } else {
                rejected += 1;
            }
            clear += (exact > 0.0) as usize;
        }
        assert!(accepted > 1000 && rejected > 1000, "{accepted} accepted, {rejected} rejected");
        assert!(clear >= accepted);
    }

    #[test]
    fn one_query_certifies_a_motion_far_from_obstacles_and_grazing_is_rejected() {
        let v = CertifiedValidator::new(RealVector::new(&[0.0; 2], &[1.0; 2], 2.0).unwrap());
        let mut c = world();
        assert!(v.check(&[0.0, 0.0], &[0.1, 0.0], &mut c));
        assert_eq!(v.queries(), 2, "the endpoint, then the middle's clearance covers the whole motion");
        // Tangent to the disc: touches it at (0.5, 0.3) only.
        let y = C[1] - R;
        assert!(!v.check(&[0.1, y], &[0.9, y], &mut c));
        assert!(!v.check_known(&[0.1, y], &[0.9, y], Known::Both, &mut c));
        // 1e-3 away: accepted, with the endpoints known or not.
        let y = C[1] - R - 1e-3;
        for known in [Known::Start, Known::End, Known::Both] {
            assert!(v.check_known(&[0.1, y], &[0.9, y], known, &mut c), "{known:?}");
        }
        // Through the centre: rejected; an endpoint inside: rejected.
        assert!(!v.check_known(&[0.1, 0.5], &[0.9, 0.5], Known::Both, &mut c));
        assert!(!v.check(&[0.1, 0.1], &[0.5, 0.5], &mut c));
        // No bound: rejected, never accepted.
        let mut unbounded =
            FnClearance { clearance: |_: &[f64], _: f64| 1.0, bound: |_: &[f64], _: &[f64]| f64::NAN };
        assert!(!v.check(&[0.0, 0.0], &[0.1, 0.0], &mut unbounded));
    }
}
