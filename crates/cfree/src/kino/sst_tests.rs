//! Tests of SST ([`super::sst`]): it solves the benchmark car scene, its trajectory
//! re-propagates from the start into the goal through valid states only, its best cost never
//! increases and more iterations never make it worse, same seed gives the same answer, the
//! time limit and the cost threshold stop it, and the options it cannot honour are refused
//! by name. Each plan is bounded by iterations (a few tenths of a second in release).

use super::*;
use crate::space::{AnySpace, Metric, Space};

/// A state validity test.
type Valid = fn(&[f64]) -> bool;

/// The scene of `bench/kino/ompl_kino_car.cpp`: two walls, the goal position (9, 9) ± 0.5.
fn bench_car() -> (KinematicCar, KinoProblem<AnySpace>, Valid) {
    let sys = KinematicCar::new([0.0, 0.0], [10.0, 10.0], [0.0, 1.0], 0.6, 0.5).unwrap();
    fn free(x: &[f64]) -> bool {
        !((x[0] > 3.0 && x[0] < 3.5 && x[1] < 6.0) || (x[0] > 6.5 && x[0] < 7.0 && x[1] > 4.0))
    }
    let problem = KinoProblem::new(sys.state_space().clone(), &[1.0, 1.0, 0.0], &[9.0, 9.0, 0.0], 0.5)
        .with_goal_coords(&[0, 1]);
    (sys, problem, free)
}

fn sst(seed: u64, iterations: usize) -> KinoOptions {
    KinoOptions {
        planner: KinoPlannerKind::Sst,
        seed,
        max_iterations: iterations,
        time_limit: 1e6,
        controls: 1,
        ..Default::default()
    }
}

fn run(opts: &KinoOptions) -> KinoResult<Vec<f64>> {
    let (sys, problem, free) = bench_car();
    let mut sim = OdeSimulator::new(sys, Integrator::Rk4, 0.02, &problem.start).unwrap();
    plan(&problem, &mut sim, free, opts).unwrap()
}

/// Re-propagates `r`'s controls from the start, checking every step; returns the end state.
fn repropagate(r: &KinoResult<Vec<f64>>, step: f64) -> Vec<f64> {
    let (sys, problem, free) = bench_car();
    let mut sim = OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.02, &problem.start).unwrap();
    let mut x = problem.start.clone();
    for (i, e) in r.edges.iter().enumerate() {
        sys.control_space().check(&e.control).unwrap();
        assert_eq!(e.tail, 0.0, "SST keeps whole steps");
        sim.apply(&e.control).unwrap();
        for _ in 0..e.steps {
            sim.step(step).unwrap();
            sim.read_state(&mut x);
            assert!(free(&x) && problem.space.satisfies_bounds(&x), "edge {i}: invalid state {x:?}");
        }
        assert_eq!(x, r.states[i + 1], "edge {i} re-propagates bit for bit");
    }
    x
}

#[test]
fn sst_solves_the_car_scene_and_its_trajectory_repropagates_into_the_goal() {
    let (_, problem, free) = bench_car();
    let opts = sst(1, 20_000);
    let r = run(&opts);
    assert!(r.solved, "goal distance {}", r.goal_distance);
    assert_eq!(r.planner, "sst");
    assert_eq!(r.states.len(), r.edges.len() + 1);
    assert_eq!(r.states[0], problem.start);
    let end = repropagate(&r, opts.step);
    assert!(problem.goal_distance(&end) <= problem.goal_tolerance, "ends in the goal: {end:?}");
    assert!(r.trajectory.iter().all(|x| free(x) && problem.space.satisfies_bounds(x)));
    // The cost is the duration (the default objective), and it is the last best cost.
    assert!((r.cost - r.duration).abs() < 1e-9, "{} vs {}", r.cost, r.duration);
    assert_eq!(r.best_costs.last().unwrap().2, r.cost);
    assert!(!r.threshold_met);
    // The tree is a tree: parents come first, the root is 0.
    assert_eq!(r.tree.parents[0], usize::MAX);
    assert!(r.tree.parents.iter().enumerate().skip(1).all(|(i, &p)| p < i));
    assert_eq!(r.tree.len(), r.vertices);
    // SST prunes: fewer survivors than nodes an RRT would keep for as many propagations.
    assert!(r.vertices < r.iterations, "{} vertices after {} iterations", r.vertices, r.iterations);
}

#[test]
fn sst_best_cost_never_increases_and_more_iterations_are_no_worse() {
    for seed in [2, 3] {
        let short = run(&sst(seed, 6_000));
        let long = run(&sst(seed, 24_000));
        assert!(long.solved, "seed {seed}");
        for r in [&short, &long] {
            for w in r.best_costs.windows(2) {
                assert!(w[1].2 < w[0].2 && w[1].1 > w[0].1 && w[1].0 >= w[0].0, "seed {seed}: {w:?}");
            }
        }
        // The longer run repeats the shorter one's iterations, then goes on.
        let prefix = |r: &KinoResult<Vec<f64>>| r.best_costs.iter().map(|c| (c.1, c.2)).collect::<Vec<_>>();
        assert_eq!(prefix(&short)[..], prefix(&long)[..short.best_costs.len()], "seed {seed}");
        assert!(long.cost <= short.cost, "seed {seed}: {} > {}", long.cost, short.cost);
    }
}

#[test]
fn sst_same_seed_same_answer() {
    let a = run(&sst(5, 8_000));
    let b = run(&sst(5, 8_000));
    assert_eq!(a.states, b.states);
    assert_eq!(a.edges, b.edges);
    assert_eq!(a.tree.states, b.tree.states);
    let costs = |r: &KinoResult<Vec<f64>>| r.best_costs.iter().map(|c| (c.1, c.2)).collect::<Vec<_>>();
    assert_eq!(costs(&a), costs(&b));
    let c = run(&sst(6, 8_000));
    assert_ne!(a.tree.states, c.tree.states, "another seed, another tree");
}

#[test]
fn sst_stops_at_its_time_limit_and_its_cost_threshold() {
    let opts = KinoOptions { time_limit: 0.25, max_iterations: usize::MAX, ..sst(1, 0) };
    let r = run(&opts);
    // A margin no loaded machine breaks: the limit is polled every 16 iterations.
    assert!(r.time < 0.25 + 2.0, "{} s", r.time);
    assert!(r.iterations > 0);
    // Any solution meets a huge threshold: it stops at the first one.
    let r = run(&KinoOptions { cost_threshold: Some(1e9), ..sst(1, 50_000) });
    assert!(r.solved && r.threshold_met);
    assert_eq!(r.best_costs.len(), 1);
    assert!(r.iterations < 50_000);
    // None meets a negative one: it runs to the iteration limit.
    let r = run(&KinoOptions { cost_threshold: Some(-1.0), ..sst(1, 5_000) });
    assert!(!r.threshold_met);
    assert_eq!(r.iterations, 5_000);
}

#[test]
fn sst_minimises_the_length_objective_as_ompl_defines_it() {
    let (_, problem, _) = bench_car();
    let opts = KinoOptions { objective: KinoObjective::Length, ..sst(1, 20_000) };
    let r = run(&opts);
    assert!(r.solved);
    let length: f64 = r.states.windows(2).map(|w| problem.space.distance(&w[0], &w[1])).sum();
    assert!((r.cost - length).abs() < 1e-9 * length.max(1.0), "{} vs {length}", r.cost);
    // RRT reports its first trajectory's cost under the objective too.
    let r = run(&KinoOptions { planner: KinoPlannerKind::Rrt, ..opts });
    assert!(r.solved && r.best_costs.len() == 1);
    let length: f64 = r.states.windows(2).map(|w| problem.space.distance(&w[0], &w[1])).sum();
    assert!((r.cost - length).abs() < 1e-9 * length.max(1.0));
    assert_eq!("pathlength".parse::<KinoObjective>().unwrap(), KinoObjective::Length);
    assert!("clearance".parse::<KinoObjective>().is_err());
}

#[test]
fn sst_refuses_options_it_cannot_honour_by_name() {
    let (sys, problem, free) = bench_car();
    let mut sim = OdeSimulator::new(sys, Integrator::Rk4, 0.02, &problem.start).unwrap();
    let cases: Vec<(KinoOptions, &str, &str)> = vec![
        (KinoOptions { selection_radius: Some(0.0), ..sst(1, 10) }, "selection radius", "0"),
        (KinoOptions { selection_radius: Some(f64::NAN), ..sst(1, 10) }, "selection radius", "NaN"),
        (KinoOptions { pruning_radius: Some(-0.5), ..sst(1, 10) }, "pruning radius", "-0.5"),
        (KinoOptions { pruning_radius: Some(f64::INFINITY), ..sst(1, 10) }, "pruning radius", "inf"),
        (KinoOptions { contact_tolerance: Some(1e-3), ..sst(1, 10) }, "contact tolerance", "0.001"),
        (KinoOptions { restore: false, ..sst(1, 10) }, "restore", "false"),
        (KinoOptions { range: 1.0, ..sst(1, 10) }, "range", "1"),
        (KinoOptions { projection: vec![0, 1], ..sst(1, 10) }, "projection", "[0, 1]"),
        (KinoOptions { cost_threshold: Some(f64::NAN), ..sst(1, 10) }, "cost threshold", "NaN"),
        (
            KinoOptions { planner: KinoPlannerKind::Rrt, selection_radius: Some(0.3), ..sst(1, 10) },
            "selection radius",
            "0.3",
        ),
        (
            KinoOptions { planner: KinoPlannerKind::Est, pruning_radius: Some(0.3), ..sst(1, 10) },
            "pruning radius",
            "0.3",
        ),
    ];
    for (o, field, value) in cases {
        let e = plan(&problem, &mut sim, free, &o)
            .err()
            .unwrap_or_else(|| panic!("{field} accepted"))
            .to_string();
        assert!(e.contains(field) && e.contains(value), "{field}: {e}");
    }
    // Radii of one's own are honoured: a larger pruning radius keeps fewer nodes.
    let fine = run(&sst(1, 6_000));
    let coarse =
        run(&KinoOptions { pruning_radius: Some(0.5), selection_radius: Some(1.0), ..sst(1, 6_000) });
    assert!(coarse.vertices < fine.vertices, "{} vs {}", coarse.vertices, fine.vertices);
}

#[test]
fn sst_plans_with_several_controls_towards_an_unreachable_goal() {
    // k = 4 controls towards the sample, and a goal in a wall: approximate, never solved.
    let (sys, mut problem, free) = bench_car();
    problem.goal = vec![3.2, 1.0, 0.0];
    problem.goal_tolerance = 0.1;
    let mut sim = OdeSimulator::new(sys, Integrator::Rk4, 0.02, &problem.start).unwrap();
    let r = plan(&problem, &mut sim, free, &KinoOptions { controls: 4, ..sst(1, 3_000) }).unwrap();
    assert!(!r.solved && r.cost.is_infinite() && r.best_costs.is_empty());
    assert!(r.goal_distance > 0.1 && r.goal_distance < 0.5, "approaches the wall: {}", r.goal_distance);
    assert_eq!(r.states.len(), r.edges.len() + 1);
    assert!((problem.goal_distance(r.states.last().unwrap()) - r.goal_distance).abs() < 1e-12);
}

/// An ODE simulator that claims its saves are dear: propagation re-simulates blocked edges.
struct Dear(OdeSimulator<KinematicCar>);

impl Simulator for Dear {
    type Saved = Vec<f64>;
    fn state_dim(&self) -> usize {
        self.0.state_dim()
    }
    fn control_space(&self) -> &ControlSpace {
        self.0.control_space()
    }
    fn save(&self) -> Vec<f64> {
        self.0.save()
    }
    fn restore(&mut self, saved: &Vec<f64>) -> crate::Result<()> {
        self.0.restore(saved)
    }
    fn apply(&mut self, u: &[f64]) -> crate::Result<()> {
        self.0.apply(u)
    }
    fn step(&mut self, dt: f64) -> crate::Result<()> {
        self.0.step(dt)
    }
    fn read_state(&self, out: &mut [f64]) {
        self.0.read_state(out)
    }
}

#[test]
fn restoring_the_last_valid_step_gives_the_states_re_simulation_gives() {
    let (sys, problem, free) = bench_car();
    for planner in [KinoPlannerKind::Rrt, KinoPlannerKind::Est, KinoPlannerKind::Sst] {
        let opts = KinoOptions { planner, ..sst(4, 3_000) };
        let mut cheap = OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.02, &problem.start).unwrap();
        let mut dear = Dear(OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.02, &problem.start).unwrap());
        let a = plan(&problem, &mut cheap, free, &opts).unwrap();
        let b = plan(&problem, &mut dear, free, &opts).unwrap();
        assert_eq!(a.tree.states, b.tree.states, "{planner}");
        assert_eq!(a.states, b.states, "{planner}");
        assert_eq!(a.propagations, b.propagations, "{planner}");
        assert!(a.sim_steps < b.sim_steps, "{planner}: {} vs {} steps", a.sim_steps, b.sim_steps);
    }
}
