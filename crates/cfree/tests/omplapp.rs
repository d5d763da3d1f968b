//! OMPL.app problems (`.cfg`) and COLLADA meshes, on files written here (OMPL.app's own may
//! not be copied into the repo): node transforms, `<library_nodes>`, unit and up axis,
//! several geometries a file, polygons triangulated, OMPL.app's robot centre and bounds, a
//! 2D and a 3D problem planned end to end, and every malformed input an error naming the
//! key or the file. Cost: well under a second of planning in all.

#[path = "support/collada.rs"]
mod collada;

use cfree::io::dae;
use cfree::plan::{PlanOptions, PlannerKind};
use cfree::scene::{Placement, Scene};
use cfree::space::AnySpace;
use collada::*;

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() < 1e-9)
}

fn bbox(v: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in v {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    }
    (lo, hi)
}

fn area(c: &dae::Collada) -> f64 {
    c.triangles
        .iter()
        .map(|t| {
            let [a, b, d] = t.map(|k| c.vertices[k as usize]);
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let v = [d[0] - a[0], d[1] - a[1], d[2] - a[2]];
            let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
            0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
        })
        .sum()
}

#[test]
fn collada_boxes_in_every_primitive_kind_read_the_same() {
    for prim in ["triangles", "polylist", "polygons"] {
        let doc = document(
            1.0,
            "Y_UP",
            &box_geometry("b", [-1.0, -2.0, -3.0], [1.0, 2.0, 3.0], prim),
            &node("", "b"),
            "",
        );
        let c = dae::read(&doc, "box.dae").unwrap();
        assert_eq!(c.triangles.len(), 12, "{prim}");
        assert_eq!(bbox(&c.vertices), ([-1.0, -2.0, -3.0], [1.0, 2.0, 3.0]), "{prim}");
        assert!((area(&c) - 2.0 * (4.0 * 6.0 + 2.0 * 6.0 + 2.0 * 4.0)).abs() < 1e-9, "{prim}");
        assert!(close(c.center, [0.0; 3]) && c.lower == [-1.0, -2.0, -3.0] && c.upper == [1.0, 2.0, 3.0]);
    }
}

#[test]
fn node_transforms_compose_parent_first_and_in_document_order() {
    // A unit cube at the origin, placed by translate, then rotate 90° about z, then scale 2
    // (applied to the geometry in reverse order: scale first), inside a parent translated by
    // (0, 0, 100).
    let g = box_geometry("c", [0.0, 0.0, 0.0], [1.0, 1.0, 1.0], "triangles");
    let child = "<node><translate>10 0 0</translate><rotate>0 0 1 90</rotate><scale>2 2 2</scale>\
                 <instance_geometry url=\"#c\"/></node>";
    let nodes = format!("<node><translate>0 0 100</translate>{child}</node>");
    let c = dae::read(&document(1.0, "Y_UP", &g, &nodes, ""), "t.dae").unwrap();
    let (lo, hi) = bbox(&c.vertices);
    // Scaled: [0,2]³; turned about z: x ∈ [−2, 0], y ∈ [0, 2]; moved by (10, 0, 100).
    assert!(close(lo, [8.0, 0.0, 100.0]) && close(hi, [10.0, 2.0, 102.0]), "{lo:?} {hi:?}");
    // The same as one <matrix> (row-major).
    let m =
        "<node><matrix>0 -2 0 10  2 0 0 0  0 0 2 100  0 0 0 1</matrix><instance_geometry url=\"#c\"/></node>";
    let d = dae::read(&document(1.0, "Y_UP", &g, m, ""), "m.dae").unwrap();
    assert_eq!(c.triangles, d.triangles);
    for (p, q) in c.vertices.iter().zip(&d.vertices) {
        assert!(close(*p, *q), "{p:?} {q:?}");
    }
}

#[test]
fn instanced_twice_placed_twice_never_instanced_left_out_library_nodes_followed() {
    let geoms = box_geometry("a", [0.0; 3], [1.0; 3], "polylist")
        + &box_geometry("unused", [50.0; 3], [51.0; 3], "triangles");
    let lib = "<node id=\"shared\"><instance_geometry url=\"#a\"/></node>";
    let nodes = "<node><translate>5 0 0</translate><instance_node url=\"#shared\"/></node>\
                 <node><translate>-5 0 0</translate><instance_geometry url=\"#a\"/></node>";
    let c = dae::read(&document(1.0, "Y_UP", &geoms, nodes, lib), "i.dae").unwrap();
    assert_eq!(c.triangles.len(), 24);
    assert_eq!(bbox(&c.vertices), ([-5.0, 0.0, 0.0], [6.0, 1.0, 1.0]));
    assert!(close(c.center, [0.5, 0.5, 0.5]), "{:?}", c.center);
}

#[test]
fn unit_and_up_axis_apply_at_the_root_as_assimp_does() {
    let g = box_geometry("p", [100.0, 200.0, 300.0], [101.0, 201.0, 301.0], "triangles");
    let read = |up: &str| dae::read(&document(0.01, up, &g, &node("", "p"), ""), "u.dae").unwrap();
    // Z_UP: (x, y, z) → (x, z, −y); X_UP: (−y, x, z); all times 0.01.
    let (lo, hi) = bbox(&read("Z_UP").vertices);
    assert!(close(lo, [1.0, 3.0, -2.01]) && close(hi, [1.01, 3.01, -2.0]), "{lo:?} {hi:?}");
    let (lo, hi) = bbox(&read("X_UP").vertices);
    assert!(close(lo, [-2.01, 1.0, 3.0]) && close(hi, [-2.0, 1.01, 3.01]), "{lo:?} {hi:?}");
    let (lo, _) = bbox(&read("Y_UP").vertices);
    assert!(close(lo, [1.0, 2.0, 3.0]));
    // The helper that writes boxes as a centimetre Z_UP file undoes it.
    let c = dae::read(&boxes_z_up_cm(&[([1.0, 2.0, 3.0], [4.0, 5.0, 6.0]), ([0.0; 3], [1.0; 3])]), "b.dae")
        .unwrap();
    assert_eq!(c.triangles.len(), 24);
    let (lo, hi) = bbox(&c.vertices);
    assert!(close(lo, [0.0; 3]) && close(hi, [4.0, 5.0, 6.0]), "{lo:?} {hi:?}");
}

#[test]
fn concave_polygons_are_ear_clipped_not_fanned() {
    // An L-shaped hexagon (area 3) starting at its reflex corner: a fan from there would
    // cover area outside it.
    let v = [
        [1.0, 1.0, 0.0],
        [2.0, 1.0, 0.0],
        [2.0, 2.0, 0.0],
        [0.0, 2.0, 0.0],
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
    ];
    let faces = vec![vec![1, 2, 3, 4, 5, 0]];
    for prim in ["polylist", "polygons"] {
        let c =
            dae::read(&document(1.0, "Y_UP", &geometry("l", &v, &faces, prim), &node("", "l"), ""), "l.dae")
                .unwrap();
        assert_eq!(c.triangles.len(), 4, "{prim}");
        assert!((area(&c) - 3.0).abs() < 1e-9, "{prim}: area {}", area(&c));
    }
}

#[test]
fn the_centre_is_the_mean_of_assimps_joined_vertices_lines_included() {
    // Two triangles sharing an edge with shared normals: Assimp joins the shared corners
    // (4 vertices); a line far away adds its 2 vertices.
    let doc = "<?xml version=\"1.0\"?><COLLADA><library_geometries><geometry id=\"g\"><mesh>\
        <source id=\"p\"><float_array id=\"pa\" count=\"18\">0 0 0  1 0 0  0 1 0  1 1 0  10 0 0  10 6 0</float_array>\
        <technique_common><accessor source=\"#pa\" count=\"6\" stride=\"3\"/></technique_common></source>\
        <source id=\"n\"><float_array id=\"na\" count=\"3\">0 0 1</float_array>\
        <technique_common><accessor source=\"#na\" count=\"1\" stride=\"3\"/></technique_common></source>\
        <vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\
        <triangles count=\"2\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>\
        <input semantic=\"NORMAL\" source=\"#n\" offset=\"1\"/><p>0 0 1 0 2 0  1 0 3 0 2 0</p></triangles>\
        <lines count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>4 5</p></lines>\
        </mesh></geometry></library_geometries><library_visual_scenes><visual_scene id=\"s\">\
        <node><instance_geometry url=\"#g\"/></node></visual_scene></library_visual_scenes>\
        <scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>";
    let c = dae::read(doc, "j.dae").unwrap();
    assert_eq!(c.triangles.len(), 2);
    // (0+1+0+1+10+10)/6, (0+0+1+1+0+6)/6.
    assert!(close(c.center, [22.0 / 6.0, 8.0 / 6.0, 0.0]), "{:?}", c.center);
    assert_eq!((c.lower, c.upper), ([0.0; 3], [10.0, 6.0, 0.0]));
    // Without normals Assimp makes face normals: the two triangles' normals are equal (both
    // +z), so the shared corners still join.
    let no_normals = doc
        .replace("<input semantic=\"NORMAL\" source=\"#n\" offset=\"1\"/>", "")
        .replace("<p>0 0 1 0 2 0  1 0 3 0 2 0</p>", "<p>0 1 2 1 3 2</p>");
    let d = dae::read(&no_normals, "k.dae").unwrap();
    assert!(close(d.center, c.center), "{:?}", d.center);
}

#[test]
fn bad_collada_files_are_errors_naming_the_file_never_panics() {
    let good = document(1.0, "Y_UP", &box_geometry("b", [0.0; 3], [1.0; 3], "triangles"), &node("", "b"), "");
    let cases: Vec<(String, &str)> = vec![
        ("not xml <".into(), "not XML"),
        ("<?xml version=\"1.0\"?><mesh/>".into(), "not a COLLADA"),
        (good.replace("<p>0 2 3", "<p>0 2 99"), "past the"),
        (good.replace("<p>0 2 3", "<p>0 2 x"), "not an index"),
        (
            good.replace(
                "<float_array id=\"b-a\" count=\"24\">0",
                "<float_array id=\"b-a\" count=\"24\">nan",
            ),
            "not finite",
        ),
        (good.replace("url=\"#b\"", "url=\"#nothing\""), "names no element"),
        (
            good.replace("<instance_geometry", "<lookat>0 0 0 1 1 1 0 1 0</lookat><instance_geometry"),
            "not supported",
        ),
        (good.replace("Y_UP", "W_UP"), "up_axis"),
        (good.replace("meter=\"1\"", "meter=\"-2\""), "meter"),
        (good.replace("<instance_geometry url=\"#b\"/>", ""), "places no triangles"),
        (good.replace("<p>0 2 3 ", "<p>0 2 "), "not whole"),
    ];
    for (text, want) in cases {
        let e = dae::read(&text, "bad.dae").expect_err(want).to_string();
        assert!(e.contains("bad.dae") && e.contains(want), "want '{want}': {e}");
    }
    // A node that instances itself: an error at the nesting limit, not a hang.
    let cyc = document(
        1.0,
        "Y_UP",
        &box_geometry("b", [0.0; 3], [1.0; 3], "triangles"),
        "<node><instance_node url=\"#loop\"/></node>",
        "<node id=\"loop\"><instance_geometry url=\"#b\"/><instance_node url=\"#loop\"/></node>",
    );
    let e = dae::read(&cyc, "cyc.dae").unwrap_err().to_string();
    assert!(e.contains("deeper than"), "{e}");
    // Nodes that each place the next twice, 40 deep and no geometry: 2^40 placements are cut
    // off at the node limit, not walked.
    let lib: String = (0..40)
        .map(|i| {
            format!(
                "<node id=\"n{i}\"><instance_node url=\"#n{}\"/><instance_node url=\"#n{}\"/></node>",
                i + 1,
                i + 1
            )
        })
        .collect::<String>()
        + "<node id=\"n40\"/>";
    let wide = document(
        1.0,
        "Y_UP",
        &box_geometry("b", [0.0; 3], [1.0; 3], "triangles"),
        "<node><instance_node url=\"#n0\"/></node>",
        &lib,
    );
    let e = dae::read(&wide, "wide.dae").unwrap_err().to_string();
    assert!(e.contains("more than"), "{e}");
}

#[test]
fn dae_meshes_load_in_toml_scenes_too() {
    let d = temp_dir("toml");
    std::fs::write(d.join("b.dae"), boxes_z_up_cm(&[([0.4, 0.4, -0.5], [0.6, 0.6, 0.5])])).unwrap();
    let m = cfree::collide::load_mesh(d.join("b.dae")).unwrap();
    assert_eq!(m.triangles().len(), 12);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_3d_cfg_plans_end_to_end_with_the_robot_centred_as_omplapp_does() {
    let d = temp_dir("3d");
    let scene = Scene::load(write_problem_3d(&d)).unwrap();
    assert_eq!(scene.name, "window3d");
    assert_eq!(scene.placement, Placement::Spatial);
    let info = scene.omplapp.as_ref().unwrap();
    assert!(close(info.robot_center, [20.0; 3]), "{:?}", info.robot_center);
    assert_eq!(info.planners, ["rrtconnect", "kpiece"]);
    assert_eq!((info.time_limit, info.mem_limit, info.run_count), (Some(10.0), Some(1000.0), Some(3)));
    assert_eq!(scene.planner.time_limit, 10.0);
    assert_eq!(scene.planner.planner, PlannerKind::RrtConnect);
    let AnySpace::Se3(se3) = &scene.space else { panic!("{:?}", scene.space) };
    // The defaults: the metric in the robot's size, certified validation (proven-free paths).
    let r = scene.robot_radius();
    assert!((r - 0.75f64.sqrt()).abs() < 1e-9, "the cube's half diagonal: {r}");
    assert_eq!(se3.weights(), (1.0, cfree::scene::ROTATION_WEIGHT_SCALE * r * r));
    assert_eq!(scene.planner.validation, cfree::plan::Validation::Certified);
    // The goal: a quarter turn about z, OMPL's axis–angle.
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!(
        scene.goal[3..].iter().zip([0.0, 0.0, h, h]).all(|(a, b)| (a - b).abs() < 1e-7),
        "{:?}",
        scene.goal
    );
    // The centred cube (half side 0.5) fits the window (y, z ∈ [4, 6]) but not the wall.
    assert!(scene.is_valid(&[4.5, 5.0, 5.0, 0.0, 0.0, 0.0, 1.0]));
    assert!(!scene.is_valid(&[4.5, 3.0, 5.0, 0.0, 0.0, 0.0, 1.0]));
    assert!(!scene.is_valid(&[4.5, 5.0, 6.2, 0.0, 0.0, 0.0, 1.0]));
    let r = scene.plan(&PlanOptions { seed: 1, time_limit: 20.0, ..scene.planner.clone() }).unwrap();
    assert!(r.solved);
    let states: Vec<&[f64]> = r.path.chunks(r.dim).collect();
    assert_eq!(states[0], &scene.start[..]);
    assert!(states.iter().all(|q| scene.is_valid(q)));
    assert!(
        states.iter().any(|q| (4.0..5.0).contains(&q[0]))
            || states.windows(2).any(|w| w[0][0] < 4.0 && w[1][0] > 5.0)
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_2d_cfg_plans_end_to_end_in_se2() {
    let d = temp_dir("2d");
    let scene = Scene::load(write_problem_2d(&d)).unwrap();
    assert_eq!(scene.placement, Placement::Planar);
    assert!(matches!(scene.space, AnySpace::Se2(_)));
    // 2D: the centre's z is kept (the robot's prism stays at z ∈ [0, 1]).
    assert!(close(scene.omplapp.as_ref().unwrap().robot_center, [30.0, 30.0, 0.0]));
    assert!(scene.is_valid(&[4.5, 5.0, 0.0]));
    assert!(
        !scene.is_valid(&[4.5, 5.0, std::f64::consts::FRAC_PI_2]),
        "the bar across the gap hits the wall"
    );
    assert!(!scene.is_valid(&[4.5, 3.0, 0.0]));
    let r = scene.plan(&PlanOptions { seed: 3, time_limit: 20.0, ..scene.planner.clone() }).unwrap();
    assert!(r.solved);
    assert!(r.path.chunks(3).all(|q| scene.is_valid(q)));
    assert_eq!(r.path[r.path.len() - 3..], scene.goal[..]);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bounds_are_the_environments_box_grown_to_the_start_and_goal_when_no_volume_is_given() {
    let d = temp_dir("bounds");
    let cfg = std::fs::read_to_string(write_problem_3d(&d)).unwrap();
    let no_volume: String =
        cfg.lines().filter(|l| !l.starts_with("volume.")).map(|l| format!("{l}\n")).collect();
    // The goal outside the wall's box [4, 5] × [0, 10]²: the bounds grow to hold it.
    let moved = no_volume.replace("goal.x = 8.0", "goal.x = 12.0");
    std::fs::write(d.join("nv.cfg"), moved).unwrap();
    let s = Scene::load(d.join("nv.cfg")).unwrap();
    let AnySpace::Se3(se3) = &s.space else { panic!() };
    let (lo, hi) = se3.bounds();
    assert!(close(lo, [2.0, 0.0, 0.0]) && close(hi, [12.0, 10.0, 10.0]), "{lo:?} {hi:?}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn ini_comments_whitespace_and_empty_values_read_as_boost_reads_them() {
    let d = temp_dir("ini");
    let cfg = std::fs::read_to_string(write_problem_2d(&d)).unwrap();
    let messy = cfg
        .replace("[problem]\n", "; a comment line\n  [ problem ]   # trailing comment\n\n")
        .replace("start.x = 2", "   start.x=2   # two")
        .replace("rrtconnect =", "RRTConnect=\nrrtconnect.range = 1.5\nsomeone_elses_planner=\nprm=\nprm=");
    std::fs::write(d.join("messy.cfg"), messy).unwrap();
    let s = Scene::load(d.join("messy.cfg")).unwrap();
    assert_eq!(s.start, [2.0, 5.0, 0.0]);
    let info = s.omplapp.as_ref().unwrap();
    assert_eq!(info.planners, ["rrtconnect", "prm", "prm"]);
    assert_eq!(s.planner.range, 1.5);
    assert_eq!(info.unused, [("planner.someone_elses_planner".to_string(), String::new())]);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn unsupported_keys_control_problems_and_missing_meshes_are_errors_naming_them() {
    let d = temp_dir("errors");
    let good = std::fs::read_to_string(write_problem_3d(&d)).unwrap();
    let cases: Vec<(String, &[&str])> = vec![
        (
            good.replace("[problem]\n", "[problem]\ncontrol = quadrotor\n"),
            &["problem.control", "quadrotor", "not supported"],
        ),
        (
            good.replace("[problem]\n", "[problem]\nsolution_length = 3\n"),
            &["problem.solution_length", "not supported"],
        ),
        (good.replace("[benchmark]\n", "[benchmark]\nwarp = 9\n"), &["benchmark.warp", "not supported"]),
        (
            good.replace("[problem]\n", "[problem]\nobjective = smoothness\n"),
            &["problem.objective", "length"],
        ),
        (
            good.replace("[problem]\n", "[problem]\nsampler = telepathic\n"),
            &["problem.sampler", "telepathic"],
        ),
        (
            good.replace("rrtconnect=\n", "rrtconnect=\nrrtconnect.intermediate_states = 1\n"),
            &["planner.rrtconnect.intermediate_states"],
        ),
        (
            good.replace("robot = cube_robot.dae", "robot = nowhere/robot.dae"),
            &["problem.robot", "tried", "nowhere/robot.dae"],
        ),
        (good.replace("world = wall_env.dae\n", ""), &["problem.world", "required"]),
        (good.replace("goal.axis.z = 1\n", ""), &["problem.goal.axis.z", "missing"]),
        (good.replace("volume.max.z = 10\n", ""), &["problem.volume.max.z", "every volume bound"]),
        (good.replace("start.x = 2.0", "start.x = two"), &["problem.start.x", "two", "number"]),
        (good.replace("start.y = 5.0\n", "start.y = 5.0\nstart.y = 6.0\n"), &["problem.start.y", "twice"]),
        (
            good.replace("start.x = 2.0", "start.x = 4.5").replace("start.y = 5.0", "start.y = 2.0"),
            &["problem.start", "in collision"],
        ),
        (good.replace("run_count=3", "run_count=3.5"), &["benchmark.run_count", "whole"]),
        (good.replace("[problem]\n", "[problem]\nstatespace = dubins\n"), &["problem.statespace", "SE(3)"]),
        (good.replace("start.x = 2.0", "[problem\nstart.x = 2.0"), &["section header"]),
        (good.replace("start.x = 2.0", "start.x 2.0"), &["key = value"]),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let p = d.join(format!("bad{i}.cfg"));
        std::fs::write(&p, text).unwrap();
        let e = Scene::load(&p).expect_err(want[0]).to_string();
        assert!(e.contains(&format!("bad{i}.cfg")), "{e}");
        for w in *want {
            assert!(e.contains(w), "want '{w}': {e}");
        }
    }
    // A bad mesh names the mesh file and the key.
    std::fs::write(d.join("wall_env.dae"), "<COLLADA><broken").unwrap();
    let e = Scene::load(d.join("problem3d.cfg")).unwrap_err().to_string();
    assert!(e.contains("problem.world") && e.contains("wall_env.dae") && e.contains("not XML"), "{e}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn a_2d_cfg_with_a_car_space_takes_its_turning_radius() {
    let d = temp_dir("car");
    let cfg = std::fs::read_to_string(write_problem_2d(&d)).unwrap();
    std::fs::write(
        d.join("car.cfg"),
        cfg.replace("[problem]\n", "[problem]\nstatespace = reedsshepp\nturningradius = 0.5\n"),
    )
    .unwrap();
    let s = Scene::load(d.join("car.cfg")).unwrap();
    let AnySpace::ReedsShepp(c) = &s.space else { panic!("{:?}", s.space) };
    assert_eq!(c.radius(), 0.5);
    std::fs::remove_dir_all(&d).ok();
}
