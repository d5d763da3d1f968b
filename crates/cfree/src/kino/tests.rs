use super::*;
use crate::space::{AnySpace, Metric, RealVector, Space};
use crate::{Error, Result};

/// ẍ = −x: x(t) = cos t, v(t) = −sin t from (1, 0).
#[derive(Debug)]
struct Oscillator {
    space: AnySpace,
    controls: ControlSpace,
}

impl Oscillator {
    fn new() -> Self {
        Oscillator {
            space: AnySpace::Real(RealVector::new(&[-2.0, -2.0], &[2.0, 2.0], 2.0).unwrap()),
            controls: ControlSpace::new(&[0.0], &[0.0]).unwrap(),
        }
    }
}

impl System for Oscillator {
    fn name(&self) -> &'static str {
        "oscillator"
    }
    fn state_space(&self) -> &AnySpace {
        &self.space
    }
    fn control_space(&self) -> &ControlSpace {
        &self.controls
    }
    fn derivative(&self, x: &[f64], _u: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -x[0];
    }
}

fn integrate_error(method: Integrator, h: f64) -> f64 {
    let sys = Oscillator::new();
    let mut x = [1.0, 0.0];
    let mut s = Scratch::default();
    let n = (2.0 / h).round() as usize;
    for _ in 0..n {
        method.step(&sys, &mut x, &[0.0], h, &mut s);
    }
    let t = n as f64 * h;
    ((x[0] - t.cos()).powi(2) + (x[1] + t.sin()).powi(2)).sqrt()
}

#[test]
fn integrators_converge_at_their_order() {
    for method in [Integrator::Euler, Integrator::Midpoint, Integrator::Rk4] {
        let (e1, e2, e3) =
            (integrate_error(method, 0.02), integrate_error(method, 0.01), integrate_error(method, 0.005));
        let (o1, o2) = ((e1 / e2).log2(), (e2 / e3).log2());
        let p = method.order() as f64;
        assert!((o1 - p).abs() < 0.15 && (o2 - p).abs() < 0.15, "{method:?}: observed orders {o1}, {o2}");
        assert!(e3 < e2 && e2 < e1);
    }
    // Higher order, smaller error at the same step.
    let h = 0.01;
    assert!(integrate_error(Integrator::Rk4, h) < 1e-3 * integrate_error(Integrator::Midpoint, h));
    assert!(integrate_error(Integrator::Midpoint, h) < 1e-2 * integrate_error(Integrator::Euler, h));
}

#[test]
fn midpoint_and_rk4_are_exact_on_the_double_integrator() {
    let sys = DoubleIntegrator::new(&[-10.0, -10.0], &[10.0, 10.0], 5.0, 1.0).unwrap();
    for method in [Integrator::Midpoint, Integrator::Rk4] {
        let mut x = [0.5, -0.25, 0.1, 0.2];
        let u = [0.3, -0.7];
        let mut s = Scratch::default();
        for _ in 0..10 {
            method.step(&sys, &mut x, &u, 0.1, &mut s);
        }
        let t = 1.0;
        let exact =
            [0.5 + 0.1 * t + 0.15 * t * t, -0.25 + 0.2 * t - 0.35 * t * t, 0.1 + 0.3 * t, 0.2 - 0.7 * t];
        for i in 0..4 {
            assert!((x[i] - exact[i]).abs() < 1e-12, "{method:?} coordinate {i}: {} vs {}", x[i], exact[i]);
        }
    }
    // Euler is not: its position error is (h/2)·a·t.
    let mut x = [0.0, 0.0, 0.0, 0.0];
    let mut s = Scratch::default();
    for _ in 0..10 {
        Integrator::Euler.step(&sys, &mut x, &[1.0, 0.0], 0.1, &mut s);
    }
    assert!((x[0] - (0.5 - 0.05)).abs() < 1e-12, "{}", x[0]);
}

#[test]
fn unicycle_drives_its_circle() {
    // v = 1, ω = 1: a unit circle; after π seconds the robot is at (0, 2) facing −x.
    let sys = Unicycle::new([-5.0, -5.0], [5.0, 5.0], [-1.0, 1.0], 1.0).unwrap();
    let mut sim = OdeSimulator::new(sys, Integrator::Rk4, 0.001, &[0.0, 0.0, 0.0]).unwrap();
    sim.apply(&[1.0, 1.0]).unwrap();
    sim.step(std::f64::consts::PI).unwrap();
    let x = sim.state();
    assert!(x[0].abs() < 1e-9 && (x[1] - 2.0).abs() < 1e-9, "{x:?}");
    assert!((x[2].abs() - std::f64::consts::PI).abs() < 1e-9, "angle wraps to ±π: {}", x[2]);
}

#[test]
fn kinematic_car_turns_at_its_radius() {
    let (l, phi) = (0.5_f64, 0.4_f64);
    let sys = KinematicCar::new([-5.0, -5.0], [5.0, 5.0], [0.0, 1.0], 0.5, l).unwrap();
    let radius = l / phi.tan();
    let mut sim = OdeSimulator::new(sys, Integrator::Rk4, 0.001, &[0.0, 0.0, 0.0]).unwrap();
    sim.apply(&[1.0, phi]).unwrap();
    sim.step(std::f64::consts::PI * radius).unwrap(); // half a circle
    let x = sim.state();
    assert!(x[0].abs() < 1e-8 && (x[1] - 2.0 * radius).abs() < 1e-8, "{x:?}");
}

#[test]
fn controls_are_sampled_inside_their_box_and_checked() {
    let c = ControlSpace::new(&[-1.0, 0.0], &[1.0, 3.0]).unwrap();
    let mut rng = crate::sample::AnyEngine::new("mt19937", 5).unwrap();
    let mut u = [0.0; 2];
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for _ in 0..10_000 {
        c.sample(&mut rng, &mut u);
        c.check(&u).unwrap();
        for i in 0..2 {
            lo[i] = lo[i].min(u[i]);
            hi[i] = hi[i].max(u[i]);
        }
    }
    assert!(lo[0] < -0.99 && hi[0] > 0.99 && lo[1] < 0.01 && hi[1] > 2.99, "{lo:?} {hi:?}");
    let e = c.check(&[0.0, 3.5]).unwrap_err().to_string();
    assert!(e.contains("control[1]") && e.contains("3.5"), "{e}");
    assert!(c.check(&[f64::NAN, 1.0]).is_err());
    assert!(c.check(&[0.0]).is_err());
    assert!(ControlSpace::new(&[1.0], &[0.0]).is_err());
    assert!(ControlSpace::new(&[f64::NAN], &[0.0]).is_err());
    assert!(ControlSpace::new(&[], &[]).is_err());
    // A sequence draws controls too.
    let mut halton = crate::sample::Halton::new(2).unwrap();
    c.sample(&mut halton, &mut u);
    c.sample(&mut halton, &mut u);
    assert_eq!(u, [0.0, 1.0]); // Halton's second point (1/2, 1/3)
}

#[test]
fn bad_simulator_input_is_an_error() {
    let sys = Unicycle::new([-5.0, -5.0], [5.0, 5.0], [-1.0, 1.0], 1.0).unwrap();
    let mut sim = OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.01, &[0.0, 0.0, 0.0]).unwrap();
    assert!(sim.apply(&[2.0, 0.0]).unwrap_err().to_string().contains("control[0]"));
    for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(sim.step(dt).is_err(), "dt = {dt}");
    }
    assert!(sim.restore(&vec![0.0; 2]).is_err());
    assert!(sim.restore(&vec![f64::NAN, 0.0, 0.0]).is_err());
    for h in [0.0, -0.1, f64::NAN] {
        assert!(OdeSimulator::new(sys.clone(), Integrator::Rk4, h, &[0.0, 0.0, 0.0]).is_err());
    }
    assert!(OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.1, &[0.0, f64::NAN, 0.0]).is_err());
    assert!(Integrator::from_name("leapfrog").unwrap_err().to_string().contains("rk4"));
    assert!(Unicycle::new([0.0, 0.0], [1.0, 1.0], [0.0, 1.0], -1.0).is_err());
    assert!(KinematicCar::new([0.0, 0.0], [1.0, 1.0], [0.0, 1.0], 2.0, 1.0).is_err());
    assert!(DoubleIntegrator::new(&[0.0], &[1.0], 1.0, 1.0).is_err());
    assert!(Pendulum::new(1.0, 1.0, -0.1, 5.0, 1.0).is_err());
}

/// ẋ = x²: blows up at t = 1 / x0.
#[derive(Debug)]
struct BlowUp {
    space: AnySpace,
    controls: ControlSpace,
}

impl System for BlowUp {
    fn name(&self) -> &'static str {
        "blowup"
    }
    fn state_space(&self) -> &AnySpace {
        &self.space
    }
    fn control_space(&self) -> &ControlSpace {
        &self.controls
    }
    fn derivative(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        dx[0] = u[0] * x[0] * x[0] * x[0] * x[0];
    }
}

#[test]
fn a_diverging_system_never_puts_nan_in_the_tree() {
    let sys = BlowUp {
        space: AnySpace::Real(RealVector::new(&[-1e6], &[1e6], 2.0).unwrap()),
        controls: ControlSpace::new(&[0.0], &[1e-3]).unwrap(),
    };
    let mut sim = OdeSimulator::new(sys, Integrator::Euler, 0.05, &[10.0]).unwrap();
    // A direct step diverges with an error naming the state.
    sim.apply(&[1e-3]).unwrap();
    let e = sim.step(100.0).unwrap_err().to_string();
    assert!(e.contains("diverged"), "{e}");
    sim.restore(&vec![10.0]).unwrap();
    let space = sim.system().state_space().clone();
    let problem =
        KinoProblem { space, start: vec![10.0], goal: vec![1e5], goal_tolerance: 1.0, goal_coords: vec![] };
    let opts = KinoOptions { max_iterations: 300, ..Default::default() };
    let r = plan(&problem, &mut sim, |_| true, &opts).unwrap();
    assert!(!r.solved);
    assert!(r.tree.states.iter().all(|v| v.is_finite()), "a non-finite state entered the tree");
    assert!(r.tree.trajectories.iter().flatten().all(|v| v.is_finite()));
    assert!(r.vertices > 1, "small controls still give valid edges");
}

/// The stop hook ends a kinodynamic plan at its poll.
#[test]
fn a_stop_hook_ends_kinodynamic_planning() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let (sys, free) = car_world();
    let problem = car_problem(&sys);
    for planner in ["rrt", "est"] {
        let polls = std::sync::Arc::new(AtomicUsize::new(0));
        let p = polls.clone();
        let stop = crate::plan::StopHook::new(move || p.fetch_add(1, Ordering::Relaxed) + 1 >= 2);
        let mut sim = OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.02, &problem.start).unwrap();
        let opts = KinoOptions {
            planner: planner.parse().unwrap(),
            max_iterations: usize::MAX,
            time_limit: 1e6,
            stop: Some(stop),
            ..Default::default()
        };
        let r = plan(&problem, &mut sim, free.clone(), &opts).unwrap();
        assert_eq!(polls.load(Ordering::Relaxed), 2, "{planner}");
        assert!(r.iterations == crate::plan::STOP_POLL_ITERATIONS || r.solved, "{planner}: {}", r.iterations);
    }
}

fn car_world() -> (KinematicCar, impl Fn(&[f64]) -> bool + Clone) {
    let sys = KinematicCar::new([0.0, 0.0], [10.0, 10.0], [0.0, 1.0], 0.6, 0.5).unwrap();
    // A wall at x ∈ [4, 6] with a gap at y ∈ [6, 8].
    let free = |x: &[f64]| !(x[0] > 4.0 && x[0] < 6.0 && !(x[1] > 6.0 && x[1] < 8.0));
    (sys, free)
}

fn car_problem(sys: &KinematicCar) -> KinoProblem<AnySpace> {
    KinoProblem {
        space: sys.state_space().clone(),
        start: vec![1.0, 1.0, 0.0],
        goal: vec![9.0, 2.0, 0.0],
        goal_tolerance: 0.5,
        goal_coords: vec![],
    }
}

#[test]
fn control_rrt_and_est_solve_the_car_through_a_gap_and_the_solution_replays() {
    let (sys, free) = car_world();
    let problem = car_problem(&sys);
    for planner in ["rrt", "est"] {
        let mut sim = OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.02, &problem.start).unwrap();
        let opts = KinoOptions {
            planner: planner.parse().unwrap(),
            seed: 3,
            max_iterations: 50_000,
            ..Default::default()
        };
        let r = plan(&problem, &mut sim, free.clone(), &opts).unwrap();
        assert!(r.solved, "{planner}: goal distance {}", r.goal_distance);
        assert!(problem.space.distance(r.states.last().unwrap(), &problem.goal) <= 0.5);
        assert_eq!(r.states.len(), r.edges.len() + 1);
        assert!(r.trajectory.iter().all(|x| free(x) && problem.space.satisfies_bounds(x)));
        assert!(r.trajectory.iter().any(|x| x[0] > 4.0 && x[0] < 6.0), "{planner}: through the gap");
        for e in &r.edges {
            sys.control_space().check(&e.control).unwrap();
            assert!((1..=10).contains(&e.steps) && e.tail == 0.0);
        }
        let replayed = replay(&mut sim, &r.start_saved, &r.edges, opts.step).unwrap();
        assert_eq!(replayed, r.states[1..], "{planner}: replay is bit-identical");
        assert!((r.duration - r.edges.iter().map(|e| e.steps as f64 * 0.1).sum::<f64>()).abs() < 1e-9);
        // Same seed, same answer.
        let mut sim2 = OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.02, &problem.start).unwrap();
        let r2 = plan(&problem, &mut sim2, free.clone(), &opts).unwrap();
        assert_eq!(r2.states, r.states);
        assert_eq!(r2.edges, r.edges);
    }
}

/// How many tree edges reach their recorded child when replayed from the parent's state.
fn replaying_edges<Sim: Simulator>(
    sim: &mut Sim,
    tree: &KinoTree,
    saved_root: &Sim::Saved,
    dt: f64,
) -> (usize, usize) {
    let mut good = 0;
    let n = tree.len();
    for i in 1..n {
        // The parent's state along the tree, from the root by replay.
        let mut chain = vec![i];
        while tree.parents[*chain.last().unwrap()] != 0 {
            chain.push(tree.parents[*chain.last().unwrap()]);
        }
        chain.reverse();
        let edges: Vec<Edge> = chain.iter().map(|&j| tree.edges[j].clone().unwrap()).collect();
        let got = replay(sim, saved_root, &edges, dt).unwrap();
        let want = tree.state(i);
        if got.last().unwrap().iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-9) {
            good += 1;
        }
    }
    (good, n - 1)
}

#[test]
fn restarts_make_edges_replay_and_no_restarts_do_not() {
    let sys = Unicycle::new([0.0, 0.0], [10.0, 10.0], [-1.0, 1.0], 1.0).unwrap();
    let free = |_: &[f64]| true;
    let problem = KinoProblem {
        space: sys.state_space().clone(),
        start: vec![5.0, 5.0, 0.0],
        goal: vec![9.0, 9.0, 0.0],
        goal_tolerance: 0.01,
        goal_coords: vec![],
    };
    let mut with = (0, 0);
    let mut without = (0, 0);
    for (restore, out) in [(true, &mut with), (false, &mut without)] {
        let mut sim = OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.02, &problem.start).unwrap();
        let opts =
            KinoOptions { restore, max_iterations: 200, controls: 1, max_steps: 3, ..Default::default() };
        let r = plan(&problem, &mut sim, free, &opts).unwrap();
        *out = replaying_edges(&mut sim, &r.tree, &r.start_saved, opts.step);
    }
    assert!(with.1 > 50 && with.0 == with.1, "with restarts every edge replays: {with:?}");
    eprintln!("edges that replay: with restarts {with:?}, without {without:?}");
    assert!(without.1 > 50, "{without:?}");
    assert!(
        (without.0 as f64) < 0.2 * without.1 as f64,
        "without restarts most edges do not replay: {without:?}"
    );
}

#[test]
fn contact_time_is_located_by_bisection() {
    // Unicycle at v = 1 towards a wall at x = 1.2345: contact at t = 1.2345 − 0.
    let sys = Unicycle::new([-5.0, -5.0], [5.0, 5.0], [-1.0, 1.0], 1.0).unwrap();
    let mut sim = OdeSimulator::new(sys, Integrator::Rk4, 0.01, &[0.0, 0.0, 0.0]).unwrap();
    let start = sim.save();
    let mut free = |x: &[f64]| x[0] < 1.2345;
    for eps in [1e-2, 1e-4, 1e-8] {
        let opts = PropagateOptions { dt: 0.1, contact_tolerance: Some(eps), record: true, deadline: None };
        let p = propagate(&mut sim, Some(&start), &[1.0, 0.0], 20, &opts, &mut free).unwrap();
        let tc = p.contact.unwrap();
        assert!(tc >= 1.2345 - 1e-12 && tc <= 1.2345 + eps, "eps {eps}: t_c = {tc}");
        let t_end = p.edge.duration(0.1);
        assert!(t_end < 1.2345 && t_end > 1.2345 - eps - 1e-12, "eps {eps}: ends at {t_end}");
        assert_eq!(p.edge.steps, 12);
        assert!(free(&p.end) && (p.end[0] - t_end).abs() < 1e-9);
        assert_eq!(p.trajectory.len(), 13 * 3, "12 whole steps and the tail");
        // The cut edge replays to the same end.
        let got = replay(&mut sim, &start, std::slice::from_ref(&p.edge), 0.1).unwrap();
        assert_eq!(got[0], p.end);
    }
    // Without a tolerance: whole steps only.
    let opts = PropagateOptions { dt: 0.1, contact_tolerance: None, record: false, deadline: None };
    let p = propagate(&mut sim, Some(&start), &[1.0, 0.0], 20, &opts, &mut free).unwrap();
    assert_eq!((p.edge.steps, p.edge.tail), (12, 0.0));
    assert!((p.contact.unwrap() - 1.3).abs() < 1e-12);
    assert!((p.end[0] - 1.2).abs() < 1e-9);
    // Fully valid: every step kept.
    let p = propagate(&mut sim, Some(&start), &[1.0, 0.0], 5, &opts, &mut free).unwrap();
    assert_eq!((p.edge.steps, p.contact), (5, None));
}

#[test]
fn planners_reach_goals_for_every_shipped_system() {
    let opts = KinoOptions { seed: 7, max_iterations: 60_000, ..Default::default() };
    let free = |_: &[f64]| true;
    // Unicycle.
    let sys = Unicycle::new([0.0, 0.0], [10.0, 10.0], [-1.0, 1.0], 1.0).unwrap();
    run_system(sys, &[1.0, 1.0, 0.0], &[8.0, 8.0, 1.5], 0.5, &opts, free);
    // Second-order car: from rest to a pose at any speed within the tolerance.
    let sys = SecondOrderCar::new([0.0, 0.0], [10.0, 10.0], [-1.0, 2.0], 0.6, 0.5, 1.0, 1.0).unwrap();
    run_system(sys, &[1.0, 1.0, 0.0, 0.0, 0.0], &[8.0, 6.0, 1.0, 0.0, 0.0], 0.8, &opts, free);
    // Double integrators.
    let sys = DoubleIntegrator::new(&[0.0, 0.0], &[10.0, 10.0], 2.0, 1.0).unwrap();
    run_system(sys, &[1.0, 1.0, 0.0, 0.0], &[8.0, 8.0, 0.0, 0.0], 0.5, &opts, free);
    let sys = DoubleIntegrator::new(&[0.0, 0.0, 0.0], &[5.0, 5.0, 5.0], 2.0, 1.0).unwrap();
    run_system(sys, &[1.0, 1.0, 1.0, 0.0, 0.0, 0.0], &[4.0, 4.0, 4.0, 0.0, 0.0, 0.0], 0.6, &opts, free);
    // Pendulum swing-up with too little torque to lift it directly.
    let sys = Pendulum::new(1.0, 1.0, 0.1, 8.0, 3.0).unwrap();
    run_system(sys, &[0.0, 0.0], &[std::f64::consts::PI, 0.0], 0.3, &opts, free);
}

fn run_system<S: System + Clone>(
    sys: S,
    start: &[f64],
    goal: &[f64],
    tol: f64,
    opts: &KinoOptions,
    free: impl Fn(&[f64]) -> bool + Copy,
) {
    let problem = KinoProblem::new(sys.state_space().clone(), start, goal, tol);
    let mut sim = OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.02, start).unwrap();
    let r = plan(&problem, &mut sim, free, opts).unwrap();
    assert!(r.solved, "{}: goal distance {} after {} iterations", sys.name(), r.goal_distance, r.iterations);
    let replayed = replay(&mut sim, &r.start_saved, &r.edges, opts.step).unwrap();
    assert_eq!(replayed, r.states[1..], "{}", sys.name());
    assert!(r.trajectory.iter().all(|x| problem.space.satisfies_bounds(x)), "{}", sys.name());
}

/// A simulator that refuses to restore after a number of restores.
struct Flaky {
    inner: OdeSimulator<Unicycle>,
    restores_left: usize,
}

impl Simulator for Flaky {
    type Saved = Vec<f64>;
    fn state_dim(&self) -> usize {
        3
    }
    fn control_space(&self) -> &ControlSpace {
        self.inner.control_space()
    }
    fn save(&self) -> Vec<f64> {
        self.inner.save()
    }
    fn restore(&mut self, s: &Vec<f64>) -> Result<()> {
        if self.restores_left == 0 {
            return Err(Error::invalid("saved state", "…", "this simulator lost it"));
        }
        self.restores_left -= 1;
        self.inner.restore(s)
    }
    fn apply(&mut self, u: &[f64]) -> Result<()> {
        self.inner.apply(u)
    }
    fn step(&mut self, dt: f64) -> Result<()> {
        self.inner.step(dt)
    }
    fn read_state(&self, out: &mut [f64]) {
        self.inner.read_state(out)
    }
}

#[test]
fn a_simulator_that_fails_to_restore_rejects_edges_without_a_panic() {
    let sys = Unicycle::new([0.0, 0.0], [10.0, 10.0], [-1.0, 1.0], 1.0).unwrap();
    let mut sim = Flaky {
        inner: OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.02, &[1.0, 1.0, 0.0]).unwrap(),
        restores_left: 40,
    };
    let problem = KinoProblem {
        space: sys.state_space().clone(),
        start: vec![1.0, 1.0, 0.0],
        goal: vec![9.0, 9.0, 0.0],
        goal_tolerance: 0.1,
        goal_coords: vec![],
    };
    let opts = KinoOptions { max_iterations: 200, ..Default::default() };
    let r = plan(&problem, &mut sim, |_| true, &opts).unwrap();
    assert!(!r.solved);
    assert!(r.vertices <= 41, "only edges with a successful restore enter: {}", r.vertices);
    assert!(r.propagations >= 200);
}

#[test]
fn bad_planner_options_and_problems_are_errors() {
    let (sys, free) = car_world();
    let problem = car_problem(&sys);
    let mut sim = OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.02, &problem.start).unwrap();
    let bad = [
        KinoOptions { step: 0.0, ..Default::default() },
        KinoOptions { step: f64::NAN, ..Default::default() },
        KinoOptions { min_steps: 0, ..Default::default() },
        KinoOptions { min_steps: 5, max_steps: 2, ..Default::default() },
        KinoOptions { controls: 0, ..Default::default() },
        KinoOptions { time_limit: -1.0, ..Default::default() },
        KinoOptions { goal_bias: Some(1.5), ..Default::default() },
        KinoOptions { contact_tolerance: Some(0.0), ..Default::default() },
        KinoOptions { contact_tolerance: Some(-1.0), ..Default::default() },
        KinoOptions { contact_tolerance: Some(f64::NAN), ..Default::default() },
        // Below the float spacing of the step: bisection could never reach it (issue #22).
        KinoOptions { contact_tolerance: Some(1e-18), ..Default::default() },
    ];
    // Unknown names are refused where they are parsed.
    assert!("kpiece".parse::<crate::kino::KinoPlannerKind>().is_err());
    assert!("octree".parse::<crate::nn::NnKind>().is_err());
    for o in &bad {
        let r = plan(&problem, &mut sim, free.clone(), o);
        match r {
            Err(e) => assert!(!e.to_string().is_empty()),
            Ok(r) => assert!(r.vertices == 1, "{o:?} should fail"), // contact tolerance fails per propagation
        }
    }
    let mut p = problem.clone();
    p.goal_tolerance = 0.0;
    assert!(plan(&p, &mut sim, free.clone(), &KinoOptions::default()).is_err());
    let mut p = problem.clone();
    p.start = vec![5.0, 1.0, 0.0]; // inside the wall, and not the simulator's state
    assert!(plan(&p, &mut sim, free.clone(), &KinoOptions::default()).is_err());
    let mut p = problem.clone();
    p.goal = vec![f64::NAN, 1.0, 0.0];
    assert!(plan(&p, &mut sim, free.clone(), &KinoOptions::default())
        .unwrap_err()
        .to_string()
        .contains("goal"));
}

// ---- Rapier ----

/// The Rapier simulators (the `physics` feature).
#[cfg(feature = "physics")]
mod rapier {
    use super::*;

    fn run_for(sim: &mut RapierSim, u: &[f64], steps: usize) -> Vec<Vec<f64>> {
        sim.apply(u).unwrap();
        (0..steps)
            .map(|_| {
                sim.step(1.0 / 60.0).unwrap();
                let mut x = vec![0.0; sim.state_dim()];
                sim.read_state(&mut x);
                x
            })
            .collect()
    }

    #[test]
    fn rapier_restore_replays_bit_for_bit() {
        let mut sim = RapierSim::push_box([2.0, 5.0], [4.0, 5.0]).unwrap();
        run_for(&mut sim, &[1.5, 0.1], 30); // into contact with the box
        let saved = sim.save();
        let first = run_for(&mut sim, &[1.0, -0.5], 120);
        assert!(first.last().unwrap()[3] > 4.2, "the box was pushed: {:?}", first.last());
        run_for(&mut sim, &[-1.0, 1.0], 50); // wander off
        sim.restore(&saved).unwrap();
        let again = run_for(&mut sim, &[1.0, -0.5], 120);
        assert_eq!(first, again, "replay after restore is bit-identical");
        // A restore from another simulator's state is refused.
        let other = RapierSim::hill(5.0).unwrap();
        assert!(sim.restore(&other.save()).is_err());
        assert!(sim.apply(&[2.0, 0.0]).is_err());
        assert!(sim.step(0.0).is_err());
    }

    #[test]
    fn rapier_contacts_are_classified_by_relative_normal_velocity() {
        let mut sim = RapierSim::hill(5.0).unwrap();
        // Lift the wheel and let it fall onto the valley floor.
        let body = sim.world().bodies.iter().find(|(_, b)| b.is_dynamic()).map(|(h, _)| h).unwrap();
        let rb = &mut sim.world_mut().bodies[body];
        let t = rb.translation();
        rb.set_translation(rapier2d_f64::prelude::Vector::new(t.x, t.y + 1.0), true);
        sim.apply(&[0.0]).unwrap();
        let mut kinds = vec![];
        for _ in 0..300 {
            sim.step(1.0 / 60.0).unwrap();
            kinds.extend(sim.contacts(0.05).iter().map(|c| c.kind));
            if kinds.contains(&ContactKind::Colliding) {
                break;
            }
        }
        assert!(kinds.contains(&ContactKind::Colliding), "the falling wheel hits the ground: {kinds:?}");
        for _ in 0..300 {
            sim.step(1.0 / 60.0).unwrap();
        }
        let resting = sim.contacts(0.05);
        assert!(!resting.is_empty() && resting.iter().all(|c| c.kind == ContactKind::Resting), "{resting:?}");
        assert!(resting.iter().all(|c| c.depth >= 0.0
            && c.depth < 0.05
            && (c.normal[0].hypot(c.normal[1]) - 1.0).abs() < 1e-9));
        // The query leaves the simulation as it was.
        let saved = sim.save();
        let a = run_for(&mut sim, &[0.2], 30);
        sim.restore(&saved).unwrap();
        sim.contacts(0.05);
        let b = run_for(&mut sim, &[0.2], 30);
        assert_eq!(a, b);
        assert_eq!(ContactKind::classify(0.2, 0.05), ContactKind::Separating);
        assert_eq!(ContactKind::classify(-0.2, 0.05), ContactKind::Colliding);
    }

    #[test]
    fn rapier_rrt_pushes_the_box_into_the_goal_region_and_replays() {
        let mut sim = RapierSim::push_box([2.0, 5.0], [4.0, 5.0]).unwrap();
        let space = sim.space().clone();
        let start = {
            let mut x = vec![0.0; 6];
            sim.read_state(&mut x);
            x
        };
        let mut goal = start.clone();
        goal[3] = 7.0;
        goal[4] = 7.0;
        let problem = KinoProblem::new(space, &start, &goal, 0.5).with_goal_coords(&[3, 4]);
        let opts = KinoOptions {
            seed: 2,
            step: 0.25,
            max_steps: 4,
            goal_bias: Some(0.2),
            max_iterations: 3000,
            ..Default::default()
        };
        let r = plan(&problem, &mut sim, |_| true, &opts).unwrap();
        assert!(r.solved, "box ends {:?} after {} iterations", r.states.last(), r.iterations);
        let end = r.states.last().unwrap();
        assert!((end[3] - 7.0).hypot(end[4] - 7.0) <= 0.5);
        let replayed = replay(&mut sim, &r.start_saved, &r.edges, opts.step).unwrap();
        assert_eq!(replayed, r.states[1..], "the solution replays in Rapier bit for bit");
        // Without restarts the edges do not replay.
        let mut sim = RapierSim::push_box([2.0, 5.0], [4.0, 5.0]).unwrap();
        let o = KinoOptions { restore: false, max_iterations: 60, ..opts.clone() };
        let r = plan(&problem, &mut sim, |_| true, &o).unwrap();
        let (good, all) = replaying_edges(&mut sim, &r.tree, &r.start_saved, o.step);
        eprintln!("rapier, no restarts: {good} of {all} edges replay");
        assert!(all > 30 && (good as f64) < 0.2 * all as f64, "{good} of {all}");
    }

    #[test]
    fn rapier_hill_needs_a_swing_and_rrt_finds_it() {
        // Full torque towards the rim does not get the wheel out of the valley…
        let mut sim = RapierSim::hill(5.0).unwrap();
        let straight = run_for(&mut sim, &[-0.25], 600);
        let highest = straight.iter().map(|x| x[0]).fold(f64::MIN, f64::max);
        assert!(highest < 8.5, "full torque alone reaches x = {highest}");
        // …a plan that swings back and forth does.
        let mut sim = RapierSim::hill(5.0).unwrap();
        let mut start = vec![0.0; 6];
        sim.read_state(&mut start);
        let mut goal = start.clone();
        goal[0] = 9.0;
        let problem = KinoProblem::new(sim.space().clone(), &start, &goal, 0.4).with_goal_coords(&[0]);
        let opts = KinoOptions {
            seed: 1,
            step: 0.25,
            max_steps: 8,
            controls: 1,
            goal_bias: Some(0.1),
            max_iterations: 20_000,
            time_limit: 60.0,
            ..Default::default()
        };
        let r = plan(&problem, &mut sim, |_| true, &opts).unwrap();
        eprintln!(
            "hill: {} iterations, {} vertices, {:.2} s, {} sim steps",
            r.iterations, r.vertices, r.time, r.sim_steps
        );
        assert!(r.solved, "best x {:?} after {} iterations", r.states.last().map(|x| x[0]), r.iterations);
        let reversals =
            r.edges.windows(2).filter(|w| w[0].control[0].signum() != w[1].control[0].signum()).count();
        assert!(reversals >= 1, "the solution changes the torque's direction");
        let replayed = replay(&mut sim, &r.start_saved, &r.edges, opts.step).unwrap();
        assert_eq!(replayed, r.states[1..]);
    }

    #[test]
    fn rapier_3d_restores_bit_for_bit_and_rrt_pushes_the_box() {
        let mut sim = Rapier3Sim::push_box([2.0, 5.0], [4.0, 5.0]).unwrap();
        let mut start = vec![0.0; 6];
        sim.read_state(&mut start);
        let saved = sim.save();
        let step = |sim: &mut Rapier3Sim, u: &[f64], n: usize| -> Vec<Vec<f64>> {
            sim.apply(u).unwrap();
            (0..n)
                .map(|_| {
                    sim.step(1.0 / 60.0).unwrap();
                    let mut x = vec![0.0; 6];
                    sim.read_state(&mut x);
                    x
                })
                .collect()
        };
        let a = step(&mut sim, &[1.5, 0.0], 120);
        assert!(a.last().unwrap()[3] > 4.3, "the box moved: {:?}", a.last());
        assert!((a.last().unwrap()[5] - 0.4).abs() < 0.05, "the box stays on the floor");
        sim.restore(&saved).unwrap();
        assert_eq!(step(&mut sim, &[1.5, 0.0], 120), a);
        sim.restore(&saved).unwrap();
        let mut goal = start.clone();
        goal[3] = 5.5;
        goal[4] = 6.0;
        let problem = KinoProblem::new(sim.space().clone(), &start, &goal, 0.5).with_goal_coords(&[3, 4]);
        let opts = KinoOptions {
            seed: 2,
            step: 0.25,
            max_steps: 4,
            goal_bias: Some(0.2),
            max_iterations: 3000,
            time_limit: 60.0,
            ..Default::default()
        };
        let r = plan(&problem, &mut sim, |_| true, &opts).unwrap();
        assert!(r.solved, "box ends {:?} after {} iterations", r.states.last(), r.iterations);
        assert_eq!(replay(&mut sim, &r.start_saved, &r.edges, opts.step).unwrap(), r.states[1..]);
    }
}

/// The kinodynamic planner honours its time limit inside one long propagation and in the
/// contact bisection (issue #22): huge step counts and the finest contact tolerance allowed,
/// measured around `plan`, end within the limit plus 0.1 s (plus a loaded-machine allowance).
#[test]
fn kinodynamic_planning_returns_within_its_time_limit_under_adversarial_parameters() {
    let (sys, free) = car_world();
    let problem = car_problem(&sys);
    let tolerance = 4.0 * f64::EPSILON * 0.1;
    for limit in [0.01, 0.1] {
        for planner in ["rrt", "est"] {
            let mut sim = OdeSimulator::new(sys.clone(), Integrator::Rk4, 0.02, &problem.start).unwrap();
            let opts = KinoOptions {
                planner: planner.parse().unwrap(),
                time_limit: limit,
                max_iterations: usize::MAX,
                min_steps: 1_000_000_000,
                max_steps: 1_000_000_000,
                contact_tolerance: Some(tolerance),
                ..Default::default()
            };
            let t = std::time::Instant::now();
            let r = plan(&problem, &mut sim, free.clone(), &opts);
            let elapsed = t.elapsed().as_secs_f64();
            assert!(r.is_ok(), "{planner}: {:?}", r.err());
            assert!(elapsed <= limit + 0.1 + 0.4, "{planner}: {elapsed} s for a {limit} s limit");
        }
    }
}
