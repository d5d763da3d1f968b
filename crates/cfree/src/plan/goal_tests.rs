//! Goals and samplers of one's own, each against its built-in equivalent: a list of one goal
//! state is the plain goal (same path), a predicate ball with a sampler of its centre is
//! `goal_tolerance` (same path for the unidirectional planners, in the region for all),
//! several goal states with one unreachable and one in collision reach the third, a user
//! sampler that replays the built-in engine gives the built-in path, the valid-state
//! samplers concentrate near obstacles, and bad goals are named. Every planning run is
//! bounded by iterations (seconds in all).

use super::super::*;
use super::{GoalPredicate, GoalRegion};
use crate::sample::{AnyEngine, AnySource, EngineKind, SpaceSampler, ValidSampler, ValidSamplerKind};
use crate::space::{Metric, RealVector, Space};
use std::sync::{Arc, Mutex};

fn narrow_passage() -> crate::scene::Scene {
    crate::scene::Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/narrow_passage.toml"))
        .unwrap()
}

fn opts(planner: &str, seed: u64) -> PlanOptions {
    let mut o = PlanOptions { planner: planner.parse().unwrap(), seed, ..Default::default() };
    if planner.ends_with("star") || o.planner.optimizes() {
        o.max_iterations = 2000;
    }
    if planner == "lbkpiece" || planner == "est" {
        // Many cheap iterations: the narrow passage takes LBKPIECE1 (lazy) ~10⁶ and EST
        // ~4·10⁵ (its near states within OMPL's share of the range, SE(2)'s angle a third).
        o.max_iterations = 2_000_000;
    }
    o
}

fn without_time(mut r: PlanResult) -> PlanResult {
    r.time = 0.0;
    for b in &mut r.best_costs {
        b.0 = 0.0;
    }
    r
}

#[test]
fn a_list_of_one_goal_state_is_the_plain_goal() {
    let scene = narrow_passage();
    let plain = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
    let listed =
        Problem::with_goal_states(scene.space.clone(), &scene.start, std::slice::from_ref(&scene.goal));
    assert!(matches!(listed.goal_region, GoalRegion::States(_)) && listed.goal == plain.goal);
    for planner in PLANNER_NAMES {
        let o = PlanOptions { simplify: true, ..opts(planner, 5) };
        let a = plan(&plain, |q| scene.is_valid(q), &o).unwrap();
        let b = plan(&listed, |q| scene.is_valid(q), &o).unwrap();
        assert!(a.solved || o.planner.optimizes(), "{planner}");
        assert_eq!((a.solved, &a.path, a.iterations), (b.solved, &b.path, b.iterations), "{planner}");
    }
}

/// The ball of radius t around the goal as a predicate, sampled at its centre.
fn ball(space: &RealVector, goal: &[f64], t: f64, sampler: bool) -> GoalPredicate {
    let (s, g) = (space.clone(), goal.to_vec());
    let region = GoalPredicate::new(move |q| s.distance(q, &g) <= t);
    let (s, g) = (space.clone(), goal.to_vec());
    let region = region.with_distance(move |q| s.distance(q, &g));
    if !sampler {
        return region;
    }
    let g = goal.to_vec();
    region.with_sampler(move |out| {
        out.copy_from_slice(&g);
        true
    })
}

#[test]
fn a_predicate_ball_behaves_as_goal_tolerance() {
    let space = RealVector::unit_cube(2).unwrap();
    // The goal behind a closed wall; the region of radius 0.25 reaches the start side.
    let wall = |q: &[f64]| !(0.7..=0.72).contains(&q[0]);
    let (start, goal, t) = ([0.1, 0.5], [0.9, 0.5], 0.25);
    let mut tol = Problem::new(space.clone(), &start, &goal);
    tol.goal_tolerance = t;
    for planner in PLANNER_NAMES {
        let kind: PlannerKind = planner.parse().unwrap();
        if !kind.takes_goal_regions() {
            // Refused by name (see bad_goals_are_named).
            let region = Problem::with_goal_predicate(space.clone(), &start, ball(&space, &goal, t, true));
            assert!(plan(&region, wall, &opts(planner, 0)).is_err(), "{planner}");
            continue;
        }
        for sampler in [true, false] {
            if (planner == "rrtconnect" || planner == "aorrtc") && !sampler {
                continue; // refused: see bad_goals_are_named
            }
            let region = Problem::with_goal_predicate(space.clone(), &start, ball(&space, &goal, t, sampler));
            for seed in 0..2 {
                let o = PlanOptions { max_iterations: 20_000, simplify: seed == 1, ..opts(planner, seed) };
                let r = plan(&region, wall, &o).unwrap();
                assert!(r.solved, "{planner} sampler {sampler} seed {seed}");
                let end = &r.path[r.path.len() - 2..];
                assert!(space.distance(end, &goal) <= t + 1e-12, "{planner}: ends at {end:?}");
                assert!(end[0] < 0.7, "{planner}: crossed the wall to {end:?}");
                // A sampler of the centre is the goal bias of the ball: the same search.
                if sampler && ["rrt", "est", "rrtstar"].contains(&planner) {
                    let b = plan(&tol, wall, &o).unwrap();
                    assert_eq!(without_time(r), without_time(b), "{planner} seed {seed}");
                }
            }
        }
    }
}

#[test]
fn several_goal_states_reach_the_reachable_one() {
    let space = RealVector::unit_cube(2).unwrap();
    // A closed box around (0.8, 0.8): its goal state is valid but unreachable; (0.5, 0.5)
    // is inside an obstacle; (0.2, 0.8) is the one to reach.
    let valid = |q: &[f64]| {
        let ring = (0.65..=0.95).contains(&q[0])
            && (0.65..=0.95).contains(&q[1])
            && !((0.7..=0.9).contains(&q[0]) && (0.7..=0.9).contains(&q[1]));
        let block = (0.45..=0.55).contains(&q[0]) && (0.45..=0.55).contains(&q[1]);
        !ring && !block
    };
    let goals = vec![vec![0.8, 0.8], vec![0.5, 0.5], vec![0.2, 0.8]];
    let problem = Problem::with_goal_states(space.clone(), &[0.2, 0.2], &goals);
    assert_eq!(problem.goal_distance(&[0.2, 0.7]).map(|d| (d * 1e9).round()), Some(1e8));
    assert!(problem.in_goal(&[0.8, 0.8]) && !problem.in_goal(&[0.8, 0.7]));
    for planner in PLANNER_NAMES {
        for seed in 0..2 {
            let base = opts(planner, seed);
            // Optimising planners run to their iteration limit: opts() keeps theirs small.
            let max_iterations = if base.planner.optimizes() { base.max_iterations } else { 20_000 };
            let o = PlanOptions { max_iterations, simplify: true, ..base };
            let r = plan(&problem, valid, &o).unwrap();
            assert!(r.solved, "{planner} seed {seed}");
            assert_eq!(&r.path[r.path.len() - 2..], &[0.2, 0.8], "{planner} seed {seed}");
        }
    }
    // With a tolerance, each goal state is a ball.
    let mut tol = problem.clone();
    tol.goal_tolerance = 0.05;
    for planner in PLANNER_NAMES {
        let base = opts(planner, 3);
        let max_iterations = if base.planner.optimizes() { base.max_iterations } else { 20_000 };
        let o = PlanOptions { max_iterations, ..base };
        let r = plan(&tol, valid, &o).unwrap();
        let end = &r.path[r.path.len() - 2..];
        assert!(r.solved && space.distance(end, &[0.2, 0.8]) <= 0.05 + 1e-12, "{planner}: {end:?}");
    }
}

#[test]
fn a_user_sampler_replaying_the_engine_gives_the_built_in_path() {
    let scene = narrow_passage();
    let problem = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
    for planner in ["rrt", "rrtconnect", "prm", "rrtstar"] {
        let o = opts(planner, 11);
        let a = plan(&problem, |q| scene.is_valid(q), &o).unwrap();
        // The planner's own stream for query 0: the engine seeded with the seed.
        let replay = Mutex::new(
            SpaceSampler::new(
                scene.space.clone(),
                AnySource::Random(AnyEngine::from_kind(EngineKind::Pcg64, 11)),
            )
            .unwrap(),
        );
        let user = PlanOptions {
            state_sampler: Some(StateSampler::new(move |out| replay.lock().unwrap().sample(out))),
            ..o.clone()
        };
        let b = plan(&problem, |q| scene.is_valid(q), &user).unwrap();
        assert!(a.solved || planner == "rrtstar", "{planner}");
        assert_eq!(without_time(a), without_time(b), "{planner}");
    }
}

/// Two walls with a gap x ∈ (0.45, 0.55) between them, in the unit square.
fn walls() -> [[f64; 4]; 2] {
    [[0.2, 0.2, 0.45, 0.8], [0.55, 0.2, 0.8, 0.8]]
}

fn clearance(q: &[f64]) -> f64 {
    walls()
        .iter()
        .map(|b| {
            let dx = (b[0] - q[0]).max(q[0] - b[2]).max(0.0);
            let dy = (b[1] - q[1]).max(q[1] - b[3]).max(0.0);
            (dx * dx + dy * dy).sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn valid_state_samplers_concentrate_near_obstacles() {
    let space = RealVector::unit_cube(2).unwrap();
    let valid = |q: &[f64]| clearance(q) > 0.0;
    let mean = |kind: ValidSamplerKind| {
        let vs = ValidSampler::new(kind, &space);
        assert!((vs.std_dev - 0.1 * 2f64.sqrt()).abs() < 1e-12 && vs.attempts == 100);
        let mut uni = SpaceSampler::new(space.clone(), AnyEngine::from_kind(EngineKind::Pcg64, 1)).unwrap();
        let mut rng = AnyEngine::from_kind(EngineKind::Pcg64, 2);
        let (mut sum, mut n, mut checks) = (0.0, 0, 0u64);
        let mut q = [0.0; 2];
        let mut draws = vec![];
        for _ in 0..2000 {
            let mut check = |q: &[f64]| {
                checks += 1;
                valid(q)
            };
            if vs.sample(&space, &mut |o: &mut [f64]| uni.sample(o), &mut rng, &mut check, &mut q) {
                assert!(valid(&q) && space.satisfies_bounds(&q), "{kind}: {q:?}");
                sum += clearance(&q);
                n += 1;
                draws.push(q);
            }
        }
        assert!(n >= 1500, "{kind}: {n} of 2000 samples");
        (sum / n as f64, draws, checks)
    };
    let (uniform, _, _) = mean(ValidSamplerKind::Uniform);
    for kind in [ValidSamplerKind::ObstacleBased, ValidSamplerKind::Gaussian, ValidSamplerKind::BridgeTest] {
        let (m, draws, _) = mean(kind);
        assert!(m < 0.8 * uniform, "{kind}: mean clearance {m} vs uniform's {uniform}");
        assert_eq!(draws, mean(kind).1, "{kind}: same seeds, same states");
    }
    // The bridge test finds the gap between the walls: its states lie there or at corners.
    let (_, bridge, _) = mean(ValidSamplerKind::BridgeTest);
    let in_gap =
        bridge.iter().filter(|q| (0.45..=0.55).contains(&q[0]) && (0.2..=0.8).contains(&q[1])).count();
    assert!(in_gap * 2 > bridge.len(), "{in_gap} of {} bridge states in the gap", bridge.len());
}

#[test]
fn prm_with_the_bridge_test_solves_the_narrow_passage() {
    let scene = narrow_passage();
    let problem = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
    for kind in ValidSamplerKind::ALL {
        for planner in ["prm", "rrt", "rrtconnect"] {
            let o = PlanOptions {
                valid_sampler: Some(kind),
                max_iterations: 20_000,
                time_limit: 20.0,
                ..opts(planner, 2)
            };
            let r = plan(&problem, |q| scene.is_valid(q), &o).unwrap();
            assert!(r.solved, "{planner} with {kind}");
            let again = plan(&problem, |q| scene.is_valid(q), &o).unwrap();
            assert_eq!(r.path, again.path, "{planner} with {kind}: same seed, same path");
        }
    }
}

#[test]
fn valid_sampler_names_parse_as_ompl_spells_them() {
    for (name, kind) in [
        ("uniform", ValidSamplerKind::Uniform),
        ("obstacle", ValidSamplerKind::ObstacleBased),
        ("ObstacleBasedValidStateSampler", ValidSamplerKind::ObstacleBased),
        ("gaussian", ValidSamplerKind::Gaussian),
        ("bridge", ValidSamplerKind::BridgeTest),
        ("bridge_test", ValidSamplerKind::BridgeTest),
    ] {
        assert_eq!(name.parse::<ValidSamplerKind>().unwrap(), kind, "{name}");
    }
    let e = "maximal".parse::<ValidSamplerKind>().unwrap_err().to_string();
    assert!(e.contains("valid sampler") && e.contains("bridge"), "{e}");
}

#[test]
fn bad_goals_are_named() {
    let space = RealVector::unit_cube(2).unwrap();
    let free = |_: &[f64]| true;
    let o = opts("rrt", 0);
    let err = |p: &Problem<RealVector>, o: &PlanOptions| plan(p, free, o).unwrap_err().to_string();
    let empty = Problem::with_goal_states(space.clone(), &[0.1, 0.1], &[]);
    assert!(err(&empty, &o).contains("goal"), "{}", err(&empty, &o));
    let nan = Problem::with_goal_states(space.clone(), &[0.1, 0.1], &[vec![0.5, 0.5], vec![f64::NAN, 0.5]]);
    assert!(err(&nan, &o).contains("goal") && err(&nan, &o).contains("NaN"), "{}", err(&nan, &o));
    let short = Problem::with_goal_states(space.clone(), &[0.1, 0.1], &[vec![0.5]]);
    assert!(err(&short, &o).contains("goal"), "{}", err(&short, &o));
    let outside = Problem::with_goal_states(space.clone(), &[0.1, 0.1], &[vec![1.5, 0.5]]);
    assert!(err(&outside, &o).contains("outside the bounds"), "{}", err(&outside, &o));
    let blocked = Problem::with_goal_states(space.clone(), &[0.1, 0.1], &[vec![0.5, 0.5], vec![0.6, 0.6]]);
    let e = plan(&blocked, |q: &[f64]| q[0] < 0.4, &o).unwrap_err().to_string();
    assert!(e.contains("every goal state is in collision"), "{e}");
    let mut tol =
        Problem::with_goal_predicate(space.clone(), &[0.1, 0.1], GoalPredicate::new(|q| q[0] > 0.9));
    tol.goal_tolerance = 0.1;
    assert!(err(&tol, &o).contains("goal tolerance"), "{}", err(&tol, &o));
    // Bidirectional planners need goal states: a region without a sampler is refused.
    let region = Problem::with_goal_predicate(space.clone(), &[0.1, 0.1], GoalPredicate::new(|q| q[0] > 0.9));
    let e = err(&region, &opts("rrtconnect", 0));
    assert!(e.contains("goal") && e.contains("sampler"), "{e}");
    // A sampler that never gives a goal state is named.
    let never = GoalPredicate::new(|q| q[0] > 0.9).with_sampler(|out| {
        out.copy_from_slice(&[0.5, 0.5]);
        true
    });
    let e = err(&Problem::with_goal_predicate(space.clone(), &[0.1, 0.1], never), &opts("rrtconnect", 0));
    assert!(e.contains("goal sampler") && e.contains("100 tries"), "{e}");
    // EST draws its own states: a valid-state sampler or a user sampler is refused by name.
    let plain = Problem::new(space.clone(), &[0.1, 0.1], &[0.9, 0.9]);
    let vs = PlanOptions { valid_sampler: Some(ValidSamplerKind::BridgeTest), ..opts("est", 0) };
    assert!(err(&plain, &vs).contains("valid sampler"), "{}", err(&plain, &vs));
    let us = PlanOptions { state_sampler: Some(StateSampler::new(|out| out.fill(0.5))), ..opts("est", 0) };
    assert!(err(&plain, &us).contains("sampler"), "{}", err(&plain, &us));
    // Without a sampler RRT still solves it, goal bias off.
    let r = plan(&region, free, &o).unwrap();
    assert!(r.solved && r.path[r.path.len() - 2] > 0.9);
    let shared: Arc<Mutex<usize>> = Arc::default();
    let counter = shared.clone();
    let counted = GoalPredicate::new(|q| q[0] > 0.9).with_sampler(move |out| {
        *counter.lock().unwrap() += 1;
        out.copy_from_slice(&[0.95, 0.5]);
        true
    });
    let prm = plan(&Problem::with_goal_predicate(space.clone(), &[0.1, 0.1], counted), free, &opts("prm", 0))
        .unwrap();
    assert!(prm.solved && *shared.lock().unwrap() >= 1);
}
