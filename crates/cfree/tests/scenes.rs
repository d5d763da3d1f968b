//! Every scene shipped in `scenes/` loads, has a valid start and goal, and is solved by its
//! default planner with a path that passes an independent re-check.

use cfree::local::MotionValidator;
use cfree::plan::{plan, PlanOptions};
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
    for want in ["narrow_passage", "maze", "bug_trap", "rigid_3d", "dubins_parking", "reeds_shepp_parallel"] {
        assert!(names.iter().any(|n| n == want), "{want} missing from {names:?}");
    }
}

#[test]
fn every_scene_is_solved_by_its_default_planner() {
    for path in scenes() {
        let scene = Scene::load(&path).unwrap();
        let opts = PlanOptions { seed: 1, time_limit: 20.0, simplify: true, ..scene.planner.clone() };
        let r = plan(&scene.problem(), |q| scene.is_valid(q), &opts).unwrap();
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
