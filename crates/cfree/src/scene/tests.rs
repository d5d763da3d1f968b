//! Scene files: the shipped narrow passage equals the built-in one, 2D shapes behave as
//! planar ones, and every malformed input names the file, the field and the problem.

use super::*;
use crate::collide::Shape;
use crate::kino::{AnySystem, Integrator};
use crate::sample::{AnyEngine, Engine};

const NARROW: &str = include_str!("../../../../scenes/narrow_passage.toml");

/// The lecture's narrow passage written out: unit square workspace, a square robot of side
/// 0.1, walls around the square, a wall x ∈ [0.45, 0.55] but for a gap of width 0.11 centred
/// at y = 0.8; boxes of height 1 on the z = 0 plane. Returns the 3D world and robot and their
/// planar sections.
struct Lecture {
    world: World,
    robot: Robot,
    planar: (planar::World, planar::Robot),
}

impl Lecture {
    fn new() -> Self {
        let wall = |lo: [f64; 2], hi: [f64; 2]| {
            let c = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, 0.0];
            let h = [(hi[0] - lo[0]) / 2.0, (hi[1] - lo[1]) / 2.0, 0.5];
            (Shape::cuboid(h).unwrap(), Pose::from_translation(c))
        };
        let world = World::new(vec![
            wall([0.45, 0.0], [0.55, 0.745]),
            wall([0.45, 0.855], [0.55, 1.0]),
            wall([-1.0, -1.0], [0.0, 2.0]),
            wall([1.0, -1.0], [2.0, 2.0]),
            wall([-1.0, -1.0], [2.0, 0.0]),
            wall([-1.0, 1.0], [2.0, 2.0]),
        ])
        .unwrap();
        let robot = Robot { parts: vec![(Shape::cuboid([0.05, 0.05, 0.05]).unwrap(), Pose::IDENTITY)] };
        let sections = |v: Vec<(&Shape, &Pose)>| -> Vec<(planar::Shape, planar::Pose)> {
            v.into_iter().map(|(s, p)| planar::section(s, p).unwrap()).collect()
        };
        let planar_world = planar::World::new(sections(world.obstacles().collect())).unwrap();
        let planar_robot =
            planar::Robot { parts: sections(robot.parts.iter().map(|(s, p)| (s, p)).collect()) };
        Lecture { world, robot, planar: (planar_world, planar_robot) }
    }

    fn is_valid(&self, q: &[f64]) -> bool {
        let (w, r) = &self.planar;
        planar::Pose::from_se2(q).is_ok_and(|p| w.is_free_finite(r, &p))
    }

    fn is_valid_3d(&self, q: &[f64]) -> bool {
        Pose::from_se2(q).and_then(|p| self.world.is_free(&self.robot, &p)).unwrap_or(false)
    }
}

#[test]
fn shipped_narrow_passage_is_the_lecture_scene() {
    let file = Scene::parse(NARROW, "narrow_passage.toml", "x").unwrap();
    let built = Lecture::new();
    assert_eq!((file.start.clone(), file.goal.clone()), (vec![0.1, 0.5, 0.0], vec![0.9, 0.5, 0.0]));
    assert_eq!(file.name, "narrow_passage");
    let unit_square = crate::space::Se2::new(&[0.0, 0.0], &[1.0, 1.0]).unwrap();
    assert!(matches!(&file.space, AnySpace::Se2(s) if *s == unit_square), "{:?}", file.space);
    // Its checker is the planar one.
    assert!(file.planar.is_some() && file.placement == Placement::Planar && file.kino.is_none());
    let mut rng = AnyEngine::new("pcg64", 1).unwrap();
    let mut disagree = 0;
    let mut free = 0;
    for _ in 0..20_000 {
        let q = [rng.next_unit() * 1.2 - 0.1, rng.next_unit() * 1.2 - 0.1, rng.next_unit() * 7.0 - 3.5];
        let (a, b) = (file.is_valid(&q), built.is_valid(&q));
        disagree += (a != b) as usize;
        free += a as usize;
    }
    assert_eq!(disagree, 0);
    assert!(free > 5_000 && free < 19_000, "{free}");
}

fn err(text: &str) -> String {
    Scene::parse(text, "bad.toml", "bad").unwrap_err().to_string()
}

const OK: &str = r#"
[space]
type = "rn"
lower = [0.0, 0.0]
upper = [1.0, 1.0]
[[obstacles]]
shape = "circle"
radius = 0.1
position = [0.5, 0.5]
[query]
start = [0.1, 0.1]
goal = [0.9, 0.9]
"#;

#[test]
fn a_point_robot_in_the_plane() {
    let s = Scene::parse(OK, "ok.toml", "ok").unwrap();
    assert_eq!(s.name, "ok");
    assert!(s.is_valid(&[0.1, 0.1]) && !s.is_valid(&[0.55, 0.5]) && s.is_valid(&[0.61, 0.5]));
    assert!(!s.is_valid(&[f64::NAN, 0.5]) && !s.is_valid(&[0.5]));
    assert_eq!(s.placement, Placement::Point(2));
    let fp = s.world.footprints();
    assert_eq!(fp.len(), 1);
    assert!(fp[0].iter().all(|p| ((p[0] - 0.5).hypot(p[1] - 0.5) - 0.1).abs() < 1e-12));
}

#[test]
fn polygons_are_prisms_in_the_plane() {
    let text = OK.replace(
        "shape = \"circle\"\nradius = 0.1\nposition = [0.5, 0.5]",
        "shape = \"polygon\"\nvertices = [[0.4, 0.4], [0.6, 0.4], [0.5, 0.6]]",
    );
    let s = Scene::parse(&text, "tri.toml", "tri").unwrap();
    // Inside the triangle (centroid), outside beside its slanted edge, and just below its base.
    assert!(!s.is_valid(&[0.5, 0.466]) && s.is_valid(&[0.43, 0.55]) && s.is_valid(&[0.5, 0.39]));
    assert_eq!(s.world.footprints()[0].len(), 3);
}

#[test]
fn errors_name_the_file_the_field_and_the_problem() {
    let cases: Vec<(String, &[&str])> = vec![
        (OK.replace("type = \"rn\"", "type = \"torus\""), &["bad.toml", "space.type", "torus"]),
        (OK.replace("radius = 0.1", "radius = -0.1"), &["bad.toml", "obstacles[0].radius"]),
        (OK.replace("radius = 0.1", "radiuss = 0.1"), &["bad.toml", "radiuss"]),
        (OK.replace("shape = \"circle\"", "shape = \"torus\""), &["obstacles[0].shape", "torus"]),
        (OK.replace("shape = \"circle\"", "shape = \"mesh\""), &["obstacles[0].file", "a mesh needs a file"]),
        (OK.replace("start = [0.1, 0.1]", "start = [0.5, 0.5]"), &["query.start", "collision"]),
        (OK.replace("goal = [0.9, 0.9]", "goal = [0.9, 1.9]"), &["query.goal", "bounds"]),
        (OK.replace("goal = [0.9, 0.9]", "goal = [0.9]"), &["query.goal", "length"]),
        (OK.replace("goal = [0.9, 0.9]", "goal = [0.9, nan]"), &["query.goal", "NaN"]),
        (OK.replace("upper = [1.0, 1.0]", "upper = [1.0, -1.0]"), &["bad.toml", "space"]),
        (OK.replace("[query]", "[querry]"), &["bad.toml", "querry"]),
        (
            OK.replace("position = [0.5, 0.5]", "position = [0.5, 0.5, 0.1, 0.2]"),
            &["obstacles[0].position", "3 values"],
        ),
        (
            OK.replace("lower = [0.0, 0.0]", "lower = [0.0, 0.0]\nradius = 2.0"),
            &["space.radius", "car spaces"],
        ),
        (OK.replace("type = \"rn\"", "type = \"dubins\""), &["space.radius", "turning radius"]),
        (OK.replace("type = \"rn\"", "type = \"se2\""), &["robot", "at least one"]),
        (OK.replace("start = [0.1, 0.1]", "start = \"here\""), &["bad.toml", "start"]),
        (format!("{OK}\n[planner]\nname = 3\n"), &["bad.toml", "name"]),
        ("not toml at all [".to_string(), &["bad.toml", "TOML"]),
        (
            OK.replace("shape = \"circle\"\nradius = 0.1", "shape = \"polygon\""),
            &["obstacles[0].vertices", "needs vertices"],
        ),
        (
            OK.replace(
                "shape = \"circle\"\nradius = 0.1",
                "shape = \"polygon\"\nvertices = [[0.4, 0.4], [0.6]]",
            ),
            &["obstacles[0].vertices[1]", "2 finite"],
        ),
        (
            OK.replace(
                "shape = \"circle\"\nradius = 0.1",
                "shape = \"polygon\"\nvertices = [[0.4, 0.4], [0.6, 0.4]]",
            ),
            &["obstacles[0].vertices", "at least 3"],
        ),
    ];
    for (text, needles) in cases {
        let e = err(&text);
        for n in needles {
            assert!(e.contains(n), "'{n}' not in: {e}");
        }
    }
    let e = Scene::load("no/such/scene.toml").unwrap_err().to_string();
    assert!(e.contains("no/such/scene.toml"), "{e}");
}

const CAR: &str = include_str!("../../../../scenes/car_slalom.toml");
const PUSH: &str = include_str!("../../../../scenes/push_box.toml");

#[test]
fn kinodynamic_scenes_load_with_their_system_and_goal_region() {
    let s = Scene::parse(CAR, "car_slalom.toml", "x").unwrap();
    let k = s.kino.as_ref().unwrap();
    assert!(
        matches!(&k.model, KinoModel::Ode { system: AnySystem::Car(_), integrator: Integrator::Rk4, h } if *h == 0.02)
    );
    assert_eq!((k.options.controls, k.options.max_steps, k.goal_coords.clone()), (4, 10, vec![0, 1]));
    // The car's footprint collides with the walls, not only its centre.
    assert!(s.is_valid(&[2.7, 2.0, 0.0]) && !s.is_valid(&[2.8, 2.0, 0.0]));
    let p = s.kino_problem().unwrap();
    assert!((p.goal_distance(&[9.0, 9.3, 2.0]) - 0.3).abs() < 1e-12);
    let s = Scene::parse(PUSH, "push_box.toml", "x").unwrap();
    assert_eq!(s.start, vec![2.0, 5.0, 0.0, 4.0, 5.0, 0.0], "the Rapier world's state at the placements");
    #[cfg(feature = "physics")]
    assert!(s.rapier().unwrap().is_ok());
}

#[test]
fn kinodynamic_scene_errors_name_the_field() {
    let cases: [(&str, &str, &str); 10] = [
        ("type = \"car\"", "type = \"boat\"", "system.type"),
        ("speed = [0.0, 1.0]\n", "", "system.speed"),
        ("max_steer = 0.6", "max_steer = 2.0", "max steer"),
        ("integrator = \"rk4\"", "integrator = \"leapfrog\"", "system.integrator"),
        ("h = 0.02", "h = -0.02", "system.h"),
        ("goal_coords = [0, 1]", "goal_coords = [0, 7]", "query.goal_coords"),
        ("goal_tolerance = 0.5", "goal_tolerance = 0.0", "query.goal_tolerance"),
        ("name = \"rrt\"", "name = \"prm\"", "planner.name"),
        ("type = \"se2\"", "type = \"se3\"", "space"),
        ("start = [1.0, 1.0, 0.0]", "start = [3.2, 1.0, 0.0]", "collision"),
    ];
    for (from, to, needle) in cases {
        assert!(CAR.contains(from), "{from}");
        let e = err(&CAR.replacen(from, to, 1));
        assert!(e.contains("bad.toml") && e.contains(needle), "{from} → {to}: {e}");
    }
    let e = err(&PUSH.replace("start = [2.0, 5.0, 4.0, 5.0]", "start = [2.0, 5.0, 0.0]"));
    assert!(e.contains("query.start") && e.contains("robot x"), "{e}");
    let e = err(&format!("{PUSH}\n[[obstacles]]\nshape = \"circle\"\nradius = 0.1\nposition = [1.0, 1.0]\n"));
    assert!(e.contains("obstacles") && e.contains("own world"), "{e}");
    let e = err(
        &PUSH.replace("type = \"rapier_push_box\"", "type = \"rapier_push_box\"\nintegrator = \"euler\"")
    );
    assert!(e.contains("system.integrator"), "{e}");
}

#[test]
fn mesh_shapes_load_from_files_relative_to_the_scene() {
    let s = Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/mesh_ring.toml")).unwrap();
    assert!(
        matches!(&s.world.obstacles().next().unwrap().0, Shape::Mesh(m) if m.len() == 1536 && m.is_solid())
    );
    assert!(matches!(&s.robot.parts[0].0, Shape::Mesh(m) if m.len() == 20));
    let h = std::f64::consts::FRAC_1_SQRT_2;
    // Through the hole lying along x (a quarter turn about y): free; upright: too long.
    assert!(s.is_valid(&[0.0, 0.0, 0.0, 0.0, h, 0.0, h]));
    assert!(!s.is_valid(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]));
    // Inside the ring's solid tube, clear of its surface: a collision only because it is solid.
    assert!(!s.is_valid(&[0.0, 0.0, 0.5, 0.0, h, 0.0, h]));
    let text = include_str!("../../../../scenes/mesh_ring.toml");
    let origin = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/mesh_ring.toml");
    let err_at = |t: String| Scene::parse(&t, origin, "x").unwrap_err().to_string();
    let e = err_at(text.replace("meshes/ring.obj", "meshes/none.obj"));
    assert!(e.contains("mesh_ring.toml") && e.contains("obstacles[0].file") && e.contains("none.obj"), "{e}");
    let e = err_at(text.replace("scale = 0.15", "scale = -1.0"));
    assert!(e.contains("robot[0].scale"), "{e}");
}

#[test]
fn planar_sections_answer_as_the_3d_shapes_do() {
    // Every shipped scene that moves in the plane with symmetric shapes gets the planar
    // kernels; on random configurations they agree with the 3D world exactly.
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes");
    let mut planar_scenes = vec![];
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let s = Scene::load(path.to_str().unwrap()).unwrap();
        let Some((w, r)) = &s.planar else { continue };
        planar_scenes.push(s.name.clone());
        let mut rng = AnyEngine::new("pcg64", 3).unwrap();
        let (lo, hi) = s.extent;
        let (mut free, mut n) = (0, 0);
        for _ in 0..20_000 {
            let mut q = vec![0.0; s.space.dim()];
            crate::sample::sample_uniform(&s.space, &mut rng, &mut q);
            // Also outside the bounds a little, where the walls are.
            q[0] = lo[0] + (hi[0] - lo[0]) * (rng.next_unit() * 1.2 - 0.1);
            q[1] = lo[1] + (hi[1] - lo[1]) * (rng.next_unit() * 1.2 - 0.1);
            let three = s.pose(&q).and_then(|p| s.world.is_free(&s.robot, &p)).unwrap();
            let two = w.is_free(r, &s.planar_pose(&q).unwrap()).unwrap();
            assert_eq!(two, three, "{}: {q:?}", s.name);
            free += usize::from(two);
            n += 1;
        }
        assert!(free > n / 20 && free < n, "{}: {free} of {n} free", s.name);
    }
    planar_scenes.sort();
    for name in ["bug_trap", "maze", "narrow_passage"] {
        assert!(planar_scenes.iter().any(|s| s == name), "{name} is not planar: {planar_scenes:?}");
    }
    let built = Lecture::new();
    let mut rng = AnyEngine::new("pcg64", 4).unwrap();
    for _ in 0..20_000 {
        let q = [rng.next_unit() * 1.2 - 0.1, rng.next_unit() * 1.2 - 0.1, rng.next_unit() * 7.0 - 3.5];
        assert_eq!(built.is_valid(&q), built.is_valid_3d(&q), "{q:?}");
    }
}

#[test]
fn several_goal_states_and_the_sampler_settings_load_and_plan() {
    use crate::sample::ValidSamplerKind;
    let two = OK.replace("goal = [0.9, 0.9]", "goals = [[0.9, 0.9], [0.1, 0.9]]");
    let s = Scene::parse(&two, "two.toml", "two").unwrap();
    assert_eq!((s.goal.clone(), s.goal_states.len()), (vec![0.9, 0.9], 2));
    // The same list under `goal`, integers as numbers.
    let listed = OK.replace("goal = [0.9, 0.9]", "goal = [[0.9, 0.9], [0.1, 0.9]]");
    assert_eq!(Scene::parse(&listed, "l.toml", "l").unwrap().goal_states, s.goal_states);
    let one = Scene::parse(&OK.replace("goal = [0.9, 0.9]", "goal = [1, 1]"), "i.toml", "i").unwrap();
    assert_eq!((one.goal.clone(), one.goal_states.len()), (vec![1.0, 1.0], 0));
    let o = PlanOptions { seed: 1, ..s.planner.clone() };
    let r = s.plan(&o).unwrap();
    let end = r.states().last().unwrap().to_vec();
    assert!(r.solved && s.goal_states.contains(&end), "{end:?}");
    // Valid-state samplers and batch sizes from [planner].
    let vs = format!("{two}\n[planner]\nname = \"prm\"\nvalid_sampler = \"bridge\"\n");
    let s = Scene::parse(&vs, "vs.toml", "vs").unwrap();
    assert_eq!(s.planner.valid_sampler, Some(ValidSamplerKind::BridgeTest));
    assert!(s.plan(&PlanOptions { seed: 2, ..s.planner.clone() }).unwrap().solved);
    let fmt = format!("{OK}\n[planner]\nname = \"fmt\"\nsamples = 300\n");
    let s = Scene::parse(&fmt, "fmt.toml", "fmt").unwrap();
    assert_eq!(s.planner.samples, 300);
    assert!(s.plan(&s.planner).unwrap().solved);
    let cases: Vec<(String, &[&str])> = vec![
        (two.replace("[query]", "[query]\ngoal = [0.9, 0.9]"), &["query.goals", "not both"]),
        (OK.replace("goal = [0.9, 0.9]", ""), &["query.goal", "missing"]),
        (
            OK.replace("goal = [0.9, 0.9]", "goals = [[0.9, 0.9], [0.5, 0.5]]"),
            &["query.goals[1]", "collision"],
        ),
        (OK.replace("goal = [0.9, 0.9]", "goals = [[0.9, 0.9], [0.9]]"), &["query.goals[1]", "length"]),
        (OK.replace("goal = [0.9, 0.9]", "goals = [[0.9, 0.9], [0.9, 3.0]]"), &["query.goals[1]", "bounds"]),
        (OK.replace("goal = [0.9, 0.9]", "goals = []"), &["query.goals", "at least one"]),
        (OK.replace("goal = [0.9, 0.9]", "goal = [[0.9, 0.9], \"x\"]"), &["query.goal[1]", "\"x\""]),
        (OK.replace("goal = [0.9, 0.9]", "goal = \"far\""), &["query.goal", "far"]),
        (format!("{OK}\n[planner]\nvalid_sampler = \"magic\"\n"), &["planner.valid_sampler", "magic"]),
        (
            format!("{OK}\n[planner]\nname = \"est\"\nvalid_sampler = \"gaussian\"\n"),
            &["planner.valid_sampler", "est"],
        ),
        (format!("{OK}\n[planner]\nsamples = 10\n"), &["planner.samples", "rrtconnect"]),
        (
            CAR.replacen("name = \"rrt\"", "name = \"rrt\"\nvalid_sampler = \"bridge\"", 1),
            &["planner.valid_sampler", "controls"],
        ),
        (
            CAR.replacen("goal = [9.0, 9.0, 0.0]", "goals = [[9.0, 9.0, 0.0], [9.0, 8.0, 0.0]]", 1),
            &["query.goals", "one goal"],
        ),
    ];
    for (text, needles) in cases {
        let e = err(&text);
        for n in needles {
            assert!(e.contains(n), "'{n}' not in: {e}");
        }
    }
}
