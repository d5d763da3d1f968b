//! Arm scenes: the shipped Panda scene loads and plans to a path that passes a fine re-check;
//! every bad input is an error naming the file, the field and the value; MotionBenchMaker
//! pairs load when the shared data is there, and certified plans on one problem per robot pass
//! a re-check every 1/1024 rad, simplified or not.

use super::*;
use crate::plan::Validation;
use std::path::PathBuf;

/// `../shared/data/robots` beside the repository or a folder above it (as `robot/tests.rs`
/// finds it); `None`, saying so, where it is absent.
fn data() -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let found = root
        .ancestors()
        .skip(1)
        .map(|a| a.join("shared/data/robots"))
        .find(|d| d.join("panda/panda.urdf").exists());
    if found.is_none() {
        println!("skipped: no shared/data/robots beside {} or a folder above it", root.display());
    }
    found
}

fn scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

/// A scene beside the shipped ones (so that `robots/panda/...` resolves), from its text.
fn parse(text: &str) -> Result<Scene> {
    let origin = scenes_dir().join("test_arm.toml");
    Scene::parse(text, &origin.display().to_string(), "test_arm")
}

const ROBOT: &str = r#"
[robot]
urdf = "robots/panda/panda_spherized.urdf"
srdf = "robots/panda/panda.srdf"
group = "panda_arm"
"#;
const READY: &str = "[0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]";
const OTHER: &str = "[0.5, -0.3, 0.2, -2.0, 0.1, 1.8, 0.5]";

fn with(robot: &str, extra: &str, query: &str) -> String {
    format!("{robot}\n{extra}\n[query]\n{query}\n")
}

fn err(text: &str) -> String {
    match parse(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_shipped_panda_shelf_loads_plans_and_its_path_passes_a_fine_recheck() {
    let s = Scene::load(scenes_dir().join("panda_shelf.toml")).unwrap();
    let arm = s.arm.as_ref().expect("an arm scene");
    assert_eq!((s.space.dim(), s.placement), (7, Placement::Joints(7)));
    assert_eq!(arm.env.obstacles.len(), 7);
    assert!(arm.env.obstacles.iter().any(|o| matches!(o.shape, crate::robot::Shape::Cylinder { .. })));
    assert!(s.is_valid(&s.start) && s.is_valid(&s.goal));
    // Certified by default; discrete (states 1/32 apart) when asked for.
    assert_eq!(s.planner.validation, Validation::Certified);
    assert_eq!(s.planner.max_step, ARM_MAX_STEP);
    for (seed, validation) in
        [(0, Validation::Certified), (1, Validation::Discrete), (2, Validation::Certified)]
    {
        let r = s.plan(&PlanOptions { seed, validation, ..s.planner.clone() }).unwrap();
        assert_eq!(r.validation, validation);
        assert!(r.solved, "seed {seed}");
        let st = r.states();
        assert_eq!((st[0], *st.last().unwrap()), (s.start.as_slice(), s.goal.as_slice()));
        // The straight line from start to goal collides (the shelf is in the way), so the
        // planner had work to do, and its path is free at a re-check 32 times finer.
        assert_eq!(arm.bad_motions(&s.space, &r.path, ARM_MAX_STEP / 32.0), 0, "seed {seed}");
        let r2 = s.plan(&PlanOptions { seed, validation, ..s.planner.clone() }).unwrap();
        assert_eq!(r.path, r2.path, "same seed, same path");
    }
    let direct = [s.start.clone(), s.goal.clone()].concat();
    assert!(arm.bad_motions(&s.space, &direct, ARM_MAX_STEP) > 0, "the direct motion is blocked");
    // A certified plan counts its clearance queries; a discrete one makes none.
    let (r, queries) = arm.plan_counted(&s.problem(), &s.planner).unwrap();
    assert!(r.solved && queries > 0);
    let discrete = PlanOptions { validation: Validation::Discrete, ..s.planner.clone() };
    assert_eq!(arm.plan_counted(&s.problem(), &discrete).unwrap().1, 0);
    // `[planner] validation = "discrete"` asks for discrete checks.
    let text = std::fs::read_to_string(scenes_dir().join("panda_shelf.toml")).unwrap();
    let d = if text.contains("[planner]") {
        text.replace("[planner]", "[planner]\nvalidation = \"discrete\"")
    } else {
        format!("{text}\n[planner]\nvalidation = \"discrete\"\n")
    };
    let origin = scenes_dir().join("panda_shelf.toml").display().to_string();
    assert_eq!(Scene::parse(&d, &origin, "d").unwrap().planner.validation, Validation::Discrete);
}

#[test]
fn groups_as_chains_and_joint_lists_and_obstacle_shapes() {
    let chain = ROBOT.replace("\"panda_arm\"", "\"panda_link0->panda_link8\"");
    let s = parse(&with(&chain, "", &format!("start = {READY}\ngoal = {OTHER}"))).unwrap();
    assert_eq!(s.space.dim(), 7);
    // Two joints planned, the others held at the ready pose.
    let list0 = ROBOT.replace("\"panda_arm\"", "[\"panda_joint1\", \"panda_joint2\"]");
    let list =
        list0.clone() + "held = { panda_joint4 = -2.356, panda_joint6 = 1.571, panda_joint7 = 0.785 }\n";
    let s = parse(&with(&list, "", "start = [0.0, -0.785]\ngoal = [0.5, -0.3]")).unwrap();
    let arm = s.arm.as_ref().unwrap();
    assert_eq!(arm.robot.group.joint_names, ["panda_joint1", "panda_joint2"]);
    let m = &arm.robot.model;
    assert_eq!(
        arm.robot.group.held[m.joints[m.joint_named("panda_joint4").unwrap()].variable.unwrap()],
        -2.356
    );
    // Without the held values the arm folds into itself at joint 4's neutral value.
    let e = err(&with(&list0, "", "start = [0.0, -0.785]\ngoal = [0.5, -0.3]"));
    assert!(e.contains("query.start") && e.contains("in collision"), "{e}");
    let shapes = r#"
[[obstacles]]
shape = "box"
min = [0.6, -0.5, 0.0]
max = [0.8, 0.5, 0.2]
[[obstacles]]
shape = "sphere"
radius = 0.1
position = [-0.6, 0.0, 0.5]
[[obstacles]]
shape = "cylinder"
radius = 0.05
half_height = 0.3
position = [0.0, 0.7, 0.3]
quaternion = [0.0, 0.0, 0.0, 1.0]
"#;
    let s = parse(&with(ROBOT, shapes, &format!("start = {READY}\ngoals = [{OTHER}, {READY}]"))).unwrap();
    assert_eq!(s.arm.as_ref().unwrap().env.obstacles.len(), 3);
    assert_eq!(s.goal_states.len(), 2);
}

#[test]
fn bad_arm_scenes_name_the_file_field_and_value() {
    let q = format!("start = {READY}\ngoal = {OTHER}");
    let cases: Vec<(String, &[&str])> = vec![
        (
            with(&ROBOT.replace("panda_spherized.urdf", "nope.urdf"), "", &q),
            &["test_arm.toml", "robot", "nope.urdf"],
        ),
        (with(&ROBOT.replace("panda_arm", "no_such_group"), "", &q), &["test_arm.toml", "no_such_group"]),
        (
            with(&format!("{ROBOT}held = {{ no_such_joint = 0.1 }}"), "", &q),
            &["robot.held.no_such_joint", "no_such_joint"],
        ),
        (
            with(&format!("{ROBOT}held = {{ panda_joint1 = 0.1 }}"), "", &q),
            &["robot.held.panda_joint1", "planned"],
        ),
        (
            with(&format!("{ROBOT}held = {{ panda_finger_joint1 = 0.04 }}"), "", &q),
            &["robot.held.panda_finger_joint1", "fixed"],
        ),
        (
            with(ROBOT, "", &format!("start = [0.0, nan, 0.0, -2.356, 0.0, 1.571, 0.785]\ngoal = {OTHER}")),
            &["query.start", "NaN"],
        ),
        (with(ROBOT, "", &format!("start = [0.0, 0.0]\ngoal = {OTHER}")), &["query.start", "7 joints"]),
        (
            with(ROBOT, "", &format!("start = {READY}\ngoal = [9.0, -0.3, 0.2, -2.0, 0.1, 1.8, 0.5]")),
            &["query.goal", "panda_joint1", "limits"],
        ),
        (
            with(ROBOT, "[[obstacles]]\nshape = \"sphere\"\nradius = 0.3\nposition = [0.0, 0.0, 0.3]", &q),
            &["query.start", "in collision"],
        ),
        (
            with(ROBOT, "[[obstacles]]\nshape = \"capsule\"\nradius = 0.1\nhalf_height = 0.2", &q),
            &["obstacles[0].shape", "capsule", "box, sphere or cylinder"],
        ),
        (with(ROBOT, "", &format!("{q}\nmbm_request = \"r.yaml\"")), &["query.mbm_request", "not both"]),
        (with(ROBOT, "", &format!("goal = {OTHER}")), &["query.start", "missing"]),
        (with(ROBOT, "[world]\nmbm_scene = \"nope.yaml\"", &q), &["world.mbm_scene", "nope.yaml"]),
        (with(ROBOT, "[planner]\nvalidation = \"sometimes\"", &q), &["planner.validation", "sometimes"]),
        (with(ROBOT, "[space]\ntype = \"rn\"", &q), &["test_arm.toml", "space"]),
    ];
    for (text, want) in &cases {
        let e = err(text);
        for w in *want {
            assert!(e.contains(w), "'{w}' not in: {e}\n{text}");
        }
        assert!(!e.contains('\n'), "one line: {e}");
    }
}

#[test]
fn a_motionbenchmaker_pair_loads_and_plans_where_the_data_is() {
    let Some(data) = data() else { return };
    let dir = std::env::temp_dir().join(format!("cfree-arm-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ok = std::process::Command::new("tar")
        .arg("xjf")
        .arg(data.join("panda/problems.tar.bz2"))
        .arg("-C")
        .arg(&dir)
        .arg("problems/bookshelf_small_panda/scene0001.yaml")
        .arg("problems/bookshelf_small_panda/request0001.yaml")
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        println!("skipped: tar could not unpack the Panda problems");
        return;
    }
    let p = dir.join("problems/bookshelf_small_panda");
    let files = RobotFiles::named("panda", &data);
    let s = Scene::from_mbm(&p.join("scene0001.yaml"), &p.join("request0001.yaml"), &files).unwrap();
    // The shipped scene is this problem written as TOML: the same obstacles, start and goal.
    let shipped = Scene::load(scenes_dir().join("panda_shelf.toml")).unwrap();
    let (a, b) = (s.arm.as_ref().unwrap(), shipped.arm.as_ref().unwrap());
    assert_eq!(a.env.obstacles.len(), b.env.obstacles.len());
    for (x, y) in a.env.obstacles.iter().zip(&b.env.obstacles) {
        assert!(x.pose.iter().zip(&y.pose).all(|(u, v)| (u - v).abs() < 1e-5), "{} vs {}", x.name, y.name);
    }
    assert!(s.goal.iter().zip(&shipped.goal).all(|(u, v)| (u - v).abs() < 1e-5));
    let r = s.plan(&s.planner).unwrap();
    assert!(r.solved);
    assert_eq!(a.bad_motions(&s.space, &r.path, ARM_MAX_STEP / 32.0), 0);
    // A request naming a joint the robot lacks: an error naming the request and the joint.
    let bad = std::fs::read_to_string(p.join("request0001.yaml"))
        .unwrap()
        .replace("joint_name: panda_joint3", "joint_name: elbow_x");
    let rq = dir.join("bad_request.yaml");
    std::fs::write(&rq, bad).unwrap();
    let e = Scene::from_mbm(&p.join("scene0001.yaml"), &rq, &files).unwrap_err().to_string();
    assert!(e.contains("bad_request.yaml") && e.contains("elbow_x"), "{e}");
    // A robot folder without the files: the error names the path and the variable.
    let e = Scene::from_mbm(&p.join("scene0001.yaml"), &rq, &RobotFiles::named("panda", &dir)).unwrap_err();
    assert!(e.to_string().contains("panda.urdf") && e.to_string().contains(ROBOT_DATA_ENV), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn certified_plans_on_one_problem_per_robot_pass_a_fine_recheck() {
    let Some(data) = data() else { return };
    let dir = std::env::temp_dir().join(format!("cfree-arm-certified-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // One problem per robot, from a set where discrete paths were seen to cut corners.
    for (robot, set) in [("panda", "bookshelf_small"), ("ur5", "table_pick"), ("fetch", "table_pick")] {
        let folder = format!("problems/{set}_{robot}");
        let ok = std::process::Command::new("tar")
            .arg("xjf")
            .arg(data.join(robot).join("problems.tar.bz2"))
            .arg("-C")
            .arg(&dir)
            .arg(format!("{folder}/scene0002.yaml"))
            .arg(format!("{folder}/request0002.yaml"))
            .status()
            .is_ok_and(|s| s.success());
        if !ok {
            println!("skipped: tar could not unpack the {robot} problems");
            continue;
        }
        let p = dir.join(&folder);
        let files = RobotFiles::named(robot, &data);
        let s = Scene::from_mbm(&p.join("scene0002.yaml"), &p.join("request0002.yaml"), &files).unwrap();
        assert_eq!(s.planner.validation, Validation::Certified);
        let arm = s.arm.as_ref().unwrap();
        for simplify in [false, true] {
            // Time-boxed: a plan that runs out of time is not solved, and checks nothing.
            let o = PlanOptions { simplify, time_limit: 5.0, ..s.planner.clone() };
            let t = std::time::Instant::now();
            let (r, queries) = arm.plan_counted(&s.problem(), &o).unwrap();
            println!(
                "{robot} {set} 2, simplify {simplify}: solved {} in {:.3} s, {queries} clearance queries",
                r.solved,
                t.elapsed().as_secs_f64()
            );
            assert!(r.solved, "{robot}: solved");
            assert_eq!(r.validation, Validation::Certified);
            assert_eq!(arm.bad_motions(&s.space, &r.path, 1.0 / 1024.0), 0, "{robot}, simplify {simplify}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
