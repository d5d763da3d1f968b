//! The planners added for issue #28 (KPIECE1, BiTRRT, LBKPIECE1) on the shipped geometric scenes: each
//! solves the narrow passage, the maze and the bug trap within a time box, under the scene's
//! validation (certified) and under OMPL's discrete one; every returned motion passes a fine
//! independent re-check; the same seed gives the same path; OMPL's spellings parse. Each
//! plan is bounded by a time limit of seconds (a solve takes milliseconds).

use cfree::local::{Known, MotionValidator};
use cfree::plan::{PlanOptions, PlannerKind, Validation};
use cfree::scene::Scene;

const NEW: [PlannerKind; 3] = [PlannerKind::Kpiece, PlannerKind::BiTrrt, PlannerKind::LbKpiece];

fn scene(name: &str) -> Scene {
    Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/").to_string() + name + ".toml").unwrap()
}

#[test]
fn new_planners_solve_the_shipped_scenes_with_valid_paths() {
    for name in ["narrow_passage", "maze", "bug_trap"] {
        let s = scene(name);
        let fine = MotionValidator::new(s.space.clone(), 1e-4).unwrap();
        for planner in NEW {
            for validation in [Validation::Certified, Validation::Discrete] {
                let mut solved = 0;
                for seed in 0..3 {
                    let o = PlanOptions {
                        planner,
                        seed,
                        validation,
                        time_limit: 10.0,
                        max_iterations: 2_000_000,
                        simplify: seed == 1,
                        ..s.planner.clone()
                    };
                    let r = s.plan(&o).unwrap();
                    assert_eq!(r.validation, validation);
                    if !r.solved {
                        continue;
                    }
                    solved += 1;
                    let states = r.states();
                    assert_eq!(states[0], &s.start[..], "{name} {planner}");
                    assert!(s.problem().in_goal(states[states.len() - 1]), "{name} {planner}");
                    for q in &states {
                        assert!(s.is_valid(q), "{name} {planner} seed {seed}: state {q:?} collides");
                    }
                    if validation == Validation::Certified {
                        for w in states.windows(2) {
                            assert!(
                                fine.check_known(w[0], w[1], Known::Both, &mut |q: &[f64]| s.is_valid(q)),
                                "{name} {planner} seed {seed}: {:?} → {:?} fails the fine re-check",
                                w[0],
                                w[1]
                            );
                        }
                    }
                }
                assert_eq!(solved, 3, "{name}: {planner} ({validation}) solved {solved} of 3 seeds");
            }
        }
    }
}

#[test]
fn new_planners_give_the_same_path_for_the_same_seed() {
    let s = scene("maze");
    for planner in NEW {
        let o = PlanOptions { planner, seed: 11, time_limit: 10.0, ..s.planner.clone() };
        let run = |o: &PlanOptions| {
            let mut r = s.plan(o).unwrap();
            r.time = 0.0;
            for b in &mut r.best_costs {
                b.0 = 0.0;
            }
            r
        };
        let a = run(&o);
        assert!(a.solved, "{planner}");
        assert_eq!(a, run(&o), "{planner}");
        let b = run(&PlanOptions { seed: 12, ..o.clone() });
        assert!(a.path != b.path, "{planner}: seed 12 gave seed 11's path");
        // The planner data is a tree: one parent per vertex but the roots.
        let n = a.data.vertices.len() / a.dim;
        let roots = if planner == PlannerKind::Kpiece { 1 } else { 2 };
        assert_eq!(a.data.edges.len() + roots, n, "{planner}");
    }
}

#[test]
fn ompl_spellings_parse() {
    for (name, kind) in [
        ("KPIECE1", PlannerKind::Kpiece),
        ("kpiece", PlannerKind::Kpiece),
        ("geometric_KPIECE1", PlannerKind::Kpiece),
        ("BiTRRT", PlannerKind::BiTrrt),
        ("bi-trrt", PlannerKind::BiTrrt),
        ("LBKPIECE1", PlannerKind::LbKpiece),
        ("lbkpiece", PlannerKind::LbKpiece),
    ] {
        assert_eq!(name.parse::<PlannerKind>().unwrap(), kind, "{name}");
    }
}

#[test]
fn bidirectional_planners_take_a_goal_bias() {
    let s = scene("narrow_passage");
    for planner in [PlannerKind::BiTrrt, PlannerKind::LbKpiece] {
        for bias in [0.0, 0.3] {
            let o = PlanOptions {
                planner,
                goal_bias: Some(bias),
                time_limit: 10.0,
                max_iterations: 2_000_000,
                ..s.planner.clone()
            };
            let r = s.plan(&o).unwrap();
            assert!(r.solved, "{planner} with goal bias {bias}");
        }
    }
}
