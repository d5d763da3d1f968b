//! Every scene shipped in `scenes/` loads, has a valid start and goal, and is solved by its
//! default planner with a path that passes an independent re-check.

use cfree::kino::{self, KinoOptions, OdeSimulator};
use cfree::local::MotionValidator;
use cfree::plan::PlanOptions;
use cfree::scene::Scene;

fn scenes() -> Vec<std::path::PathBuf> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn the_issue_s_scenes_are_shipped() {
    let names: Vec<String> =
        scenes().iter().map(|p| p.file_stem().unwrap().to_string_lossy().into_owned()).collect();
    for want in [
        "narrow_passage",
        "maze",
        "bug_trap",
        "rigid_3d",
        "dubins_parking",
        "reeds_shepp_parallel",
        "car_slalom",
        "push_box",
        "hill",
        "push_box_3d",
        "mesh_ring",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} missing from {names:?}");
    }
}

#[test]
fn every_scene_is_solved_by_its_default_planner() {
    for path in scenes() {
        let scene = Scene::load(&path).unwrap();
        if scene.kino.is_some() {
            solve_kinodynamic(&scene);
            continue;
        }
        let opts = PlanOptions { seed: 1, time_limit: 20.0, simplify: true, ..scene.planner.clone() };
        let r = scene.plan(&opts).unwrap();
        assert_eq!(r.validation, opts.validation);
        assert!(r.solved, "{}: not solved by {}", scene.name, opts.planner);
        let v = MotionValidator::new(scene.space.clone(), opts.resolution).unwrap();
        let mut ok = |q: &[f64]| scene.is_valid(q);
        let states = r.states();
        assert_eq!(states[0], scene.start.as_slice());
        for w in states.windows(2) {
            assert!(v.check(w[0], w[1], &mut ok), "{}: segment collides", scene.name);
        }
    }
}

/// A kinodynamic scene: solved, every recorded state valid, the solution replays exactly.
fn solve_kinodynamic(scene: &Scene) {
    let k = scene.kino.as_ref().unwrap();
    let problem = scene.kino_problem().unwrap();
    let opts = KinoOptions { time_limit: 60.0, ..k.options.clone() };
    let check = |states: &[Vec<f64>], trajectory: &[Vec<f64>]| {
        assert_eq!(states[0], scene.start, "{}", scene.name);
        assert!(trajectory.iter().all(|x| scene.is_valid(x)), "{}: a state collides", scene.name);
        assert!(problem.goal_distance(states.last().unwrap()) <= scene.goal_tolerance, "{}", scene.name);
    };
    match &k.model {
        cfree::scene::KinoModel::Ode { system, integrator, h } => {
            let mut sim = OdeSimulator::new(system.clone(), *integrator, *h, &scene.start).unwrap();
            let r = kino::plan(&problem, &mut sim, |x| scene.is_valid(x), &opts).unwrap();
            assert!(r.solved, "{}: not solved", scene.name);
            check(&r.states, &r.trajectory);
            assert_eq!(kino::replay(&mut sim, &r.start_saved, &r.edges, opts.step).unwrap(), r.states[1..]);
        }
        cfree::scene::KinoModel::Rapier3PushBox => {
            let mut sim = scene.rapier3d().unwrap().unwrap();
            let r = kino::plan(&problem, &mut sim, |x| scene.is_valid(x), &opts).unwrap();
            assert!(r.solved, "{}: not solved", scene.name);
            check(&r.states, &r.trajectory);
            assert_eq!(kino::replay(&mut sim, &r.start_saved, &r.edges, opts.step).unwrap(), r.states[1..]);
        }
        _ => {
            let mut sim = scene.rapier().unwrap().unwrap();
            let r = kino::plan(&problem, &mut sim, |x| scene.is_valid(x), &opts).unwrap();
            assert!(r.solved, "{}: not solved", scene.name);
            check(&r.states, &r.trajectory);
            assert_eq!(kino::replay(&mut sim, &r.start_saved, &r.edges, opts.step).unwrap(), r.states[1..]);
        }
    }
}

/// RRT-Connect with a quasi-random sequence: each tree draws from its own stream. Dealt out
/// alternately, the base-2 first coordinate of Halton and Sobol sent every sample of one tree
/// to one half of the maze: for 3 of seeds 0–3 with Halton neither tree ever grew (2 vertices
/// after 200,000 iterations), found by the RNG study (bench/studies/).
#[test]
fn rrt_connect_with_a_sequence_grows_both_trees() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/maze.toml");
    let scene = Scene::load(path).unwrap();
    for sampler in ["halton", "sobol"] {
        for deterministic in [false, true] {
            for seed in 0..6 {
                let opts = PlanOptions {
                    seed,
                    sampler: sampler.parse().unwrap(),
                    deterministic,
                    validation: "discrete".parse().unwrap(),
                    max_iterations: 100_000,
                    time_limit: 30.0,
                    ..scene.planner.clone()
                };
                let r = scene.plan(&opts).unwrap();
                assert!(r.solved, "{sampler} (plain: {deterministic}), seed {seed}: not solved in {} iterations, {} vertices", r.iterations, r.vertices);
                if deterministic {
                    break; // the plain sequence does not depend on the seed
                }
            }
        }
    }
}
