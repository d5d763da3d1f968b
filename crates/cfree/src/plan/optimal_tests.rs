//! The contract the batch and anytime planners (FMT*, BIT*, AORRTC) each meet, run by each
//! planner's own test: the narrow passage solved with certified motions that pass a fine
//! re-check (1e-4 of the extent), the box scene solved near its known optimum, the best cost
//! never rising over `best_costs`, a reachable cost threshold stopping the run early, an
//! unreachable one honoured to the limit, a time limit kept (a margin a loaded machine
//! cannot break) and the same seed giving the same answer. Cost: about a second a planner
//! in release.

use super::*;
use crate::local::{Known, MotionValidator};
use crate::space::{Metric, RealVector};

fn narrow_passage() -> crate::scene::Scene {
    crate::scene::Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/narrow_passage.toml"))
        .unwrap()
}

/// A square obstacle [0.4, 0.6] × [0.3, 0.7] in the unit square.
pub(super) fn square_obstacle(q: &[f64]) -> bool {
    !(0.4..=0.6).contains(&q[0]) || !(0.3..=0.7).contains(&q[1])
}

/// The shortest path from (0.1, 0.5) to (0.9, 0.5) around the square: over two corners.
pub(super) fn box_optimum() -> f64 {
    2.0 * (0.3f64 * 0.3 + 0.2 * 0.2).sqrt() + 0.2
}

fn without_time(mut r: PlanResult) -> PlanResult {
    r.time = 0.0;
    r.best_costs.iter_mut().for_each(|c| c.0 = 0.0);
    r
}

/// Iterations (samples) that solve the box scene well for `planner`.
fn box_iterations(planner: &str) -> usize {
    match planner {
        "fmt" => 3000,
        _ => 4000,
    }
}

pub(super) fn common_contract(planner: &str) {
    let kind: PlannerKind = planner.parse().unwrap();
    let base = PlanOptions { planner: kind, ..Default::default() };

    // The narrow passage, certified, re-checked finely.
    let scene = narrow_passage();
    let fine = MotionValidator::new(scene.space.clone(), 1e-4).unwrap();
    let mut solved = 0;
    for seed in 0..3 {
        let o = PlanOptions {
            seed,
            validation: Validation::Certified,
            time_limit: 10.0,
            max_iterations: 20_000,
            cost_threshold: Some(10.0),
            ..base.clone()
        };
        let r = scene.plan(&o).unwrap();
        if !r.solved {
            continue;
        }
        solved += 1;
        let s = r.states();
        assert_eq!(s[0], scene.start.as_slice(), "{planner}");
        assert!(scene.space.distance(s[s.len() - 1], &scene.goal) <= 1e-12, "{planner}");
        for w in s.windows(2) {
            assert!(
                fine.check_known(w[0], w[1], Known::Both, &mut |q: &[f64]| scene.is_valid(q)),
                "{planner} seed {seed}: {:?} → {:?} fails the fine re-check",
                w[0],
                w[1]
            );
        }
    }
    assert!(solved >= 2, "{planner}: the narrow passage solved {solved}/3");

    // The box: near the optimum, the best cost never rising.
    let space = RealVector::unit_cube(2).unwrap();
    let problem = Problem::new(space.clone(), &[0.1, 0.5], &[0.9, 0.5]);
    let opt = box_optimum();
    let o = PlanOptions { seed: 3, max_iterations: box_iterations(planner), ..base.clone() };
    let r = plan(&problem, square_obstacle, &o).unwrap();
    assert!(r.solved, "{planner}: the box");
    // Discrete validation at the default resolution (0.01): re-checked at it, as tests.rs does.
    let v = MotionValidator::new(space.clone(), 0.01).unwrap();
    for w in r.states().windows(2) {
        assert!(v.check(w[0], w[1], &mut |q: &[f64]| square_obstacle(q)), "{planner}: box path collides");
    }
    // Discrete validation may clip the corners by a little (tests.rs allows 0.01 too).
    assert!(r.raw_cost >= opt - 0.01, "{planner}: {} below the optimum {opt}", r.raw_cost);
    assert!(r.raw_cost < 1.15 * opt, "{planner}: {} against the optimum {opt}", r.raw_cost);
    assert!(!r.best_costs.is_empty(), "{planner}");
    for w in r.best_costs.windows(2) {
        assert!(w[1].2 <= w[0].2 && w[1].1 >= w[0].1 && w[1].0 >= w[0].0, "{planner}: {:?}", r.best_costs);
    }
    assert!((r.best_costs.last().unwrap().2 - r.raw_cost).abs() < 1e-9, "{planner}");

    // A reachable threshold stops early; an unreachable one is honoured to the limit.
    let easy = PlanOptions { cost_threshold: Some(1.5 * opt), max_iterations: 100_000, ..o.clone() };
    let r = plan(&problem, square_obstacle, &easy).unwrap();
    assert!(r.solved && r.threshold_met && r.raw_cost <= 1.5 * opt, "{planner}: {}", r.raw_cost);
    assert!(r.iterations < 100_000, "{planner}: {} iterations", r.iterations);
    let hard = PlanOptions { cost_threshold: Some(0.5 * opt), max_iterations: 3000, ..o.clone() };
    let r = plan(&problem, square_obstacle, &hard).unwrap();
    assert!(r.solved && !r.threshold_met && r.iterations == 3000, "{planner}: {}", r.iterations);

    // A time limit on an unsolvable problem (a closed wall).
    let wall = |q: &[f64]| (q[0] - 0.5).abs() > 0.02;
    let t = std::time::Instant::now();
    let timed = PlanOptions { time_limit: 0.2, max_iterations: usize::MAX, ..o.clone() };
    let r = plan(&problem, wall, &timed).unwrap();
    let elapsed = t.elapsed().as_secs_f64();
    assert!(!r.solved && elapsed < 0.2 + 2.0, "{planner}: {elapsed} s for a 0.2 s limit");

    // Same seed, same answer; another seed, another path.
    let a = without_time(plan(&problem, square_obstacle, &o).unwrap());
    let b = without_time(plan(&problem, square_obstacle, &o).unwrap());
    assert_eq!(a, b, "{planner}");
    let c = plan(&problem, square_obstacle, &PlanOptions { seed: 4, ..o.clone() }).unwrap();
    assert!(a.path != c.path, "{planner}: seed 4 gave seed 3's path");

    // The batch option: taken by the batch planners, refused by name by the others.
    let batch = PlanOptions { samples: 200, max_iterations: 1000, ..o.clone() };
    let r = plan(&problem, square_obstacle, &batch);
    if kind.takes_samples() {
        assert!(r.unwrap().iterations <= 1000, "{planner}");
    } else {
        let e = r.unwrap_err().to_string();
        assert!(e.contains("samples") && e.contains(planner), "{e}");
    }
}
