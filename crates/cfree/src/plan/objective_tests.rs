//! The objectives through the planners: a cost threshold stops RRT*, Informed RRT* and
//! PRM* early (counted in iterations, never time), the clearance objectives give paths with
//! more clearance than path length on a disc obstacle, results report the path's cost under
//! the objective and the best cost over time, same seed → same path, and objective options
//! that cannot be honoured are refused by name. Each plan is bounded by iterations (a few
//! thousand on R²: milliseconds).

use super::*;
use crate::space::{Metric, RealVector};

fn square() -> RealVector {
    RealVector::new(&[0.0, 0.0], &[1.0, 1.0], 2.0).unwrap()
}

/// A disc obstacle of radius 0.2 at the centre of the unit square.
fn disc_clearance(q: &[f64]) -> f64 {
    ((q[0] - 0.5).powi(2) + (q[1] - 0.5).powi(2)).sqrt() - 0.2
}

fn disc_free(q: &[f64]) -> bool {
    disc_clearance(q) > 0.0
}

struct Disc;

impl crate::local::Clearance for Disc {
    fn clearance(&mut self, q: &[f64], _enough: f64) -> f64 {
        disc_clearance(q)
    }

    fn motion_bound(&self, a: &[f64], b: &[f64]) -> f64 {
        ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
    }
}

fn opts(planner: &str, objective: Objective, iterations: usize) -> PlanOptions {
    PlanOptions {
        planner: planner.parse().unwrap(),
        objective,
        max_iterations: iterations,
        seed: 5,
        ..Default::default()
    }
}

fn min_clearance(r: &PlanResult) -> f64 {
    let s = square();
    let mut worst = f64::INFINITY;
    let mut q = [0.0; 2];
    for w in r.states().windows(2) {
        for j in 0..=100 {
            s.interpolate(w[0], w[1], j as f64 / 100.0, &mut q);
            worst = worst.min(disc_clearance(&q));
        }
    }
    worst
}

#[test]
fn a_length_threshold_stops_the_optimising_planners_early() {
    // Free space: the straight line is 0.8·√2 ≈ 1.131; a threshold of 1.25 is met long
    // before the iteration limit.
    let p = Problem::new(square(), &[0.1, 0.1], &[0.9, 0.9]);
    for planner in ["rrtstar", "informedrrtstar", "prmstar"] {
        let o = PlanOptions { cost_threshold: Some(1.25), ..opts(planner, Objective::PathLength, 50_000) };
        let r = plan(&p, |_| true, &o).unwrap();
        assert!(r.solved && r.threshold_met, "{planner}");
        assert!(r.iterations < 50_000, "{planner}: {} iterations", r.iterations);
        let last = r.best_costs.last().unwrap();
        assert!(last.2 <= 1.25 && last.1 <= r.iterations, "{planner}: {last:?}");
        assert!(r.raw_cost <= 1.25 && r.cost <= r.raw_cost + 1e-12, "{planner}");
        // Best costs only improve, in time and iterations order.
        for w in r.best_costs.windows(2) {
            assert!(w[1].2 < w[0].2 && w[1].1 >= w[0].1 && w[1].0 >= w[0].0, "{planner}: {w:?}");
        }
        // Without a threshold the same planner runs to the limit.
        let o = opts(planner, Objective::PathLength, 3_000);
        let r = plan(&p, |_| true, &o).unwrap();
        assert_eq!(r.iterations, 3_000, "{planner}");
        assert!(!r.threshold_met);
    }
}

#[test]
fn clearance_objectives_keep_away_from_the_obstacle() {
    // Start and goal either side of the disc: the shortest path grazes it.
    let p = Problem::new(square(), &[0.1, 0.5], &[0.9, 0.5]);
    let mut length = None;
    for (planner, iters) in [("rrtstar", 3_000), ("prmstar", 1_500)] {
        let o = opts(planner, Objective::PathLength, iters);
        let l = plan_with_clearance(&p, disc_free, Disc, &o).unwrap();
        for obj in [Objective::Clearance, Objective::MaxMinClearance] {
            let o = opts(planner, obj.clone(), iters);
            let c = plan_with_clearance(&p, disc_free, Disc, &o).unwrap();
            assert!(c.solved && l.solved);
            assert!(
                min_clearance(&c) > min_clearance(&l) + 0.02,
                "{planner} {}: {} vs length's {}",
                obj.name(),
                min_clearance(&c),
                min_clearance(&l)
            );
            // The reported cost is the path's under the objective.
            let mut f = disc_clearance;
            let states: Vec<Vec<f64>> = c.states().iter().map(|s| s.to_vec()).collect();
            let cost = path_cost(&obj, &square(), 0.01, Some(&mut f), &states);
            assert!((cost - c.cost).abs() <= 1e-9 * (1.0 + cost.abs()), "{} vs {}", cost, c.cost);
        }
        length = Some(l);
    }
    assert!(length.unwrap().cost > 0.0);
}

#[test]
fn weighted_and_state_cost_objectives_plan_and_report() {
    let p = Problem::new(square(), &[0.1, 0.5], &[0.9, 0.5]);
    // A cost that is high in the lower half: the path should stay in the upper half.
    let high_below = Objective::StateCost(StateCost::new(|q| if q[1] < 0.5 { 10.0 } else { 1.0 }));
    let w = Objective::Weighted(vec![(Objective::PathLength, 1.0), (high_below, 1.0)]);
    for planner in ["rrtstar", "informedrrtstar"] {
        let r = plan_with_clearance(&p, disc_free, Disc, &opts(planner, w.clone(), 2_000)).unwrap();
        assert!(r.solved, "{planner}");
        let below = r.states().iter().filter(|s| s[1] < 0.45).count();
        assert_eq!(below, 0, "{planner}: {:?}", r.states());
        let states: Vec<Vec<f64>> = r.states().iter().map(|s| s.to_vec()).collect();
        let cost = path_cost(&w, &square(), 0.01, None, &states);
        assert!((cost - r.cost).abs() <= 1e-9 * (1.0 + cost), "{cost} vs {}", r.cost);
    }
}

#[test]
fn same_seed_same_path_under_every_objective() {
    let p = Problem::new(square(), &[0.1, 0.5], &[0.9, 0.5]);
    let work = Objective::MechanicalWork { potential: Some(StateCost::new(|q| q[1])), length_weight: 0.1 };
    for obj in [Objective::Clearance, Objective::MaxMinClearance, work] {
        for planner in ["rrtstar", "prmstar", "informedrrtstar"] {
            let o = opts(planner, obj.clone(), 800);
            let a = plan_with_clearance(&p, disc_free, Disc, &o).unwrap();
            let b = plan_with_clearance(&p, disc_free, Disc, &o).unwrap();
            assert_eq!(a.path, b.path, "{planner} {}", obj.name());
            assert_eq!(a.cost, b.cost);
            let costs = |r: &PlanResult| r.best_costs.iter().map(|c| (c.1, c.2)).collect::<Vec<_>>();
            assert_eq!(costs(&a), costs(&b));
        }
    }
}

#[test]
fn first_solution_planners_report_their_cost_and_the_threshold() {
    // OMPL's non-optimising planners ignore the objective: the first path comes back, with
    // its cost under the objective and whether it meets the threshold.
    let p = Problem::new(square(), &[0.1, 0.5], &[0.9, 0.5]);
    for planner in ["rrtconnect", "rrt", "est", "prm", "lazyprm"] {
        let o = PlanOptions { cost_threshold: Some(1e9), ..opts(planner, Objective::Clearance, 20_000) };
        let r = plan_with_clearance(&p, disc_free, Disc, &o).unwrap();
        assert!(r.solved && r.threshold_met, "{planner}");
        assert_eq!(r.best_costs.len(), 1, "{planner}");
        let o = PlanOptions { cost_threshold: Some(0.0), ..o };
        let r = plan_with_clearance(&p, disc_free, Disc, &o).unwrap();
        assert!(r.solved && !r.threshold_met && r.cost > 0.0, "{planner}");
    }
}

#[test]
fn objective_options_that_cannot_be_honoured_are_refused_by_name() {
    let p = Problem::new(square(), &[0.1, 0.5], &[0.9, 0.5]);
    for obj in [Objective::Clearance, Objective::MaxMinClearance] {
        let e = plan(&p, disc_free, &opts("rrtstar", obj, 100)).unwrap_err().to_string();
        assert!(e.contains("objective") && e.contains("clearance query"), "{e}");
    }
    let bad = Objective::Weighted(vec![(Objective::PathLength, 1.0), (Objective::MaxMinClearance, 1.0)]);
    let e = plan_with_clearance(&p, disc_free, Disc, &opts("rrtstar", bad, 100)).unwrap_err().to_string();
    assert!(e.contains("maxminclearance"), "{e}");
    let nan = PlanOptions { cost_threshold: Some(f64::NAN), ..opts("rrtstar", Objective::PathLength, 100) };
    assert!(plan(&p, disc_free, &nan).unwrap_err().to_string().contains("cost threshold"));
    // A roadmap refuses the same way.
    let o = opts("prmstar", Objective::Clearance, 100);
    let mut rm = Roadmap::new(square(), &o).unwrap();
    assert!(rm.solve(&p, disc_free, &o).unwrap_err().to_string().contains("objective"));
}

#[test]
fn informed_rrt_star_samples_inside_the_spheroid_and_converges() {
    // With the same iterations, the informed planner's best cost is at least as good as a
    // loose bound, and every sample drawn after the first solution lies in the spheroid
    // (checked through the tree: nodes added after the first solution are within c_best of
    // start + goal, up to one extension step).
    let p = Problem::new(square(), &[0.1, 0.1], &[0.9, 0.9]);
    let r = plan(&p, disc_free, &opts("informedrrtstar", Objective::PathLength, 4_000)).unwrap();
    assert!(r.solved);
    let straight = 0.8 * 2f64.sqrt();
    assert!(r.cost < 1.35 * straight, "{} vs {}", r.cost, straight);
    let first = r.best_costs[0].2;
    let v = &r.data.vertices;
    let s = square();
    let late: Vec<&[f64]> = v.chunks(2).skip(v.len() / 2 * 3 / 4).collect();
    let range = 0.2 * s.max_extent();
    for q in late {
        let f = s.distance(q, &p.start) + s.distance(q, &p.goal);
        assert!(f <= first + 2.0 * range, "{q:?}: {f} > {first}");
    }
}

#[test]
fn a_scene_file_names_the_objective_and_the_threshold() {
    let dir = std::env::temp_dir().join(format!("cfree-objective-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = r#"
name = "disc"
[space]
type = "rn"
lower = [0.0, 0.0]
upper = [1.0, 1.0]
[[obstacles]]
shape = "circle"
position = [0.5, 0.5]
radius = 0.2
[query]
start = [0.1, 0.5]
goal = [0.9, 0.5]
[planner]
name = "rrtstar"
max_iterations = 20000
"#;
    let path = dir.join("disc.toml");
    std::fs::write(&path, format!("{base}objective = \"MaximizeMinClearance\"\ncost_threshold = 0.05\n"))
        .unwrap();
    let scene = crate::scene::Scene::load(&path).unwrap();
    assert_eq!(scene.planner.objective.name(), "maxminclearance");
    let r = scene.plan(&scene.planner).unwrap();
    assert!(
        r.solved && r.threshold_met && r.cost >= 0.05 && r.iterations < 20_000,
        "{} {}",
        r.cost,
        r.iterations
    );
    std::fs::write(&path, format!("{base}objective = \"speed\"\n")).unwrap();
    let e = crate::scene::Scene::load(&path).unwrap_err().to_string();
    assert!(e.contains("planner.objective") && e.contains("speed"), "{e}");
}

#[test]
fn the_optimising_planners_are_named() {
    let opt: Vec<&str> = PlannerKind::ALL.iter().filter(|p| p.optimizes()).map(|p| p.name()).collect();
    assert_eq!(opt, ["rrtstar", "prmstar", "informedrrtstar", "fmt", "bitstar", "aorrtc"]);
}
