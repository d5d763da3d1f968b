//! RRT-Connect's optional mechanisms ([`super::RrtConnectOptions`]): each alone and all
//! together keep every returned motion valid and the same seed's answer; the straight
//! motion first returns a free straight line without a search; the dynamic domain, the
//! balance and the equal connect steps follow their rules.

use super::*;
use crate::local::MotionValidator;
use crate::plan::{plan, PlanOptions, PlannerKind};
use crate::space::{Metric, RealVector};

/// The unit square with a wall at x ∈ [0.45, 0.55] open only for y ∈ [0.7, 0.8].
fn wall(q: &[f64]) -> bool {
    !(0.45..=0.55).contains(&q[0]) || (0.7..=0.8).contains(&q[1])
}

fn opts(rrtc: RrtConnectOptions, seed: u64) -> PlanOptions {
    PlanOptions { planner: PlannerKind::RrtConnect, seed, range: 0.05, rrtc, ..Default::default() }
}

/// One mechanism on, the others off.
fn only(k: usize) -> RrtConnectOptions {
    let mut o = RrtConnectOptions::PLAIN;
    match k {
        0 => o.straight_first = Some(true),
        1 => o.dynamic_domain = Some(true),
        2 => o.balance = Some(true),
        _ => o.equal_steps = Some(true),
    }
    o
}

#[test]
fn every_mechanism_keeps_paths_valid_and_seeded() {
    let space = RealVector::unit_cube(2).unwrap();
    let problem = Problem::new(space.clone(), &[0.1, 0.2], &[0.9, 0.2]);
    // An independent re-check at the planner's resolution (discrete validation's contract).
    let fine = MotionValidator::new(space.clone(), PlanOptions::default().resolution).unwrap();
    let configs = [RrtConnectOptions::PLAIN, only(0), only(1), only(2), only(3), RrtConnectOptions::ALL];
    for (c, rrtc) in configs.into_iter().enumerate() {
        for seed in 0..3 {
            let r = plan(&problem, wall, &opts(rrtc, seed)).unwrap();
            assert!(r.solved, "config {c} seed {seed}");
            let path = r.states();
            assert_eq!(path[0], &[0.1, 0.2]);
            assert_eq!(*path.last().unwrap(), &[0.9, 0.2]);
            for w in path.windows(2) {
                assert!(fine.check(w[0], w[1], &mut wall), "config {c} seed {seed}: {:?} → {:?}", w[0], w[1]);
            }
            let again = plan(&problem, wall, &opts(rrtc, seed)).unwrap();
            assert_eq!(r.path, again.path, "config {c} seed {seed}: same seed, same path");
            assert_eq!(r.iterations, again.iterations);
        }
    }
}

#[test]
fn straight_first_returns_a_free_straight_motion_before_any_iteration() {
    let space = RealVector::unit_cube(2).unwrap();
    let free = Problem::new(space.clone(), &[0.1, 0.2], &[0.9, 0.3]);
    let r = plan(&free, |_: &[f64]| true, &opts(only(0), 0)).unwrap();
    assert!(r.solved);
    assert_eq!(r.iterations, 0);
    assert_eq!(r.path, vec![0.1, 0.2, 0.9, 0.3]);
    let plain = plan(&free, |_: &[f64]| true, &opts(RrtConnectOptions::PLAIN, 0)).unwrap();
    assert!(plain.iterations >= 1);
    // Blocked: the search runs, and its path passes the gap.
    let blocked = Problem::new(space, &[0.1, 0.2], &[0.9, 0.2]);
    let r = plan(&blocked, wall, &opts(only(0), 0)).unwrap();
    assert!(r.solved && r.iterations >= 1 && r.path.len() > 4);
}

#[test]
fn dynamic_domains_follow_the_rule() {
    let range = 0.5;
    let mut d = Domains(vec![]);
    assert_eq!(*d.get(3, 5), f64::INFINITY, "no domain until a failure");
    d.record(3, 5, true, range);
    assert_eq!(*d.get(3, 5), f64::INFINITY, "a success leaves an unbounded domain");
    d.record(3, 5, false, range);
    assert_eq!(*d.get(3, 5), DOMAIN_RADIUS * range);
    d.record(3, 5, false, range);
    assert_eq!(*d.get(3, 5), DOMAIN_RADIUS * range * (1.0 - DOMAIN_ALPHA));
    d.record(3, 5, true, range);
    assert_eq!(*d.get(3, 5), DOMAIN_RADIUS * range * (1.0 - DOMAIN_ALPHA) * (1.0 + DOMAIN_ALPHA));
    for _ in 0..100_000 {
        d.record(3, 5, false, range);
    }
    assert_eq!(*d.get(3, 5), DOMAIN_MIN_RADIUS * range, "shrinks to the least radius, no further");
    assert_eq!(*d.get(6, 7), f64::INFINITY, "grows with the tree");
}

#[test]
fn balance_lets_the_smaller_tree_go_on_while_the_other_is_twice_its_size() {
    // Without balance: strict alternation.
    let mut it = 0;
    for k in 0..6 {
        let (a, next) = turn(it, [1, 100], false);
        assert_eq!(a, k % 2);
        it = next;
    }
    // With balance: tree 0 extended last (it = 1 names tree 1) and tree 1 has ≥ 2× its
    // nodes: tree 0 goes on, and the next turn is tree 1's again.
    assert_eq!(turn(1, [5, 10], true), (0, 3));
    assert_eq!(turn(3, [5, 9], true), (1, 4));
    assert_eq!(turn(0, [10, 5], true), (1, 2));
    assert_eq!(turn(0, [9, 5], true), (0, 1));
    // Equal trees alternate.
    assert_eq!(turn(0, [1, 1], true), (0, 1));
    assert_eq!(turn(1, [2, 1], true), (1, 2));
}

#[test]
fn equal_steps_cover_the_distance_in_the_fewest_equal_steps() {
    let space = RealVector::new(&[-10.0; 3], &[10.0; 3], 2.0).unwrap();
    let mut x = 0x2545_F491_4F6C_DD1Du64;
    let mut unit = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..500 {
        let a: Vec<f64> = (0..3).map(|_| unit() * 16.0 - 8.0).collect();
        let b: Vec<f64> = (0..3).map(|_| unit() * 16.0 - 8.0).collect();
        let range = 0.05 + unit() * 3.0;
        let d = space.distance(&a, &b);
        let step = connect_step(true, d, range);
        assert!(step <= range * (1.0 + 1e-9) && step > 0.0);
        let n = (d / range).ceil().max(1.0) as usize;
        let (mut q, mut out) = (a.clone(), vec![0.0; 3]);
        let mut steps = 0;
        while q != b {
            steer(&space, &q, &b, step, &mut out);
            q.copy_from_slice(&out);
            steps += 1;
            assert!(steps <= n, "{steps} steps of {step} for {d} (range {range})");
        }
        assert_eq!(steps, n);
        assert_eq!(connect_step(false, d, range), range);
    }
}
