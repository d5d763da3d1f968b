//! The command line as a user meets it: outputs, files, and one-line errors with exit 2.

use std::process::Command;

fn cfree(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cfree")).args(args).output().expect("run cfree");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn sample_writes_csv_svg_png_and_reports() {
    let dir = std::env::temp_dir().join(format!("cfree-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, svg, png) = (dir.join("p.csv"), dir.join("p.svg"), dir.join("p.png"));
    let (code, out, err) = cfree(&[
        "sample",
        "--sampler",
        "halton",
        "--n",
        "64",
        "--csv",
        csv.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--voronoi",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("dispersion (l2, exact)") && out.contains("L2-star discrepancy"), "{out}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 65);
    assert_eq!(rows[0], "x0,x1");
    assert_eq!(rows[2], "0.5,0.3333333333333333");
    let svg_text = std::fs::read_to_string(&svg).unwrap();
    assert!(svg_text.starts_with("<svg") && svg_text.matches("<circle").count() >= 65);
    let png_bytes = std::fs::read(&png).unwrap();
    assert_eq!(&png_bytes[1..4], b"PNG");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn csv_to_stdout_moves_the_report_to_stderr() {
    let (code, out, err) = cfree(&["sample", "--sampler", "sobol", "--n", "4", "--dim", "3", "--csv", "-"]);
    assert_eq!(code, 0);
    assert_eq!(out, "x0,x1,x2\n0,0,0\n0.5,0.5,0.5\n0.75,0.25,0.25\n0.25,0.75,0.75\n");
    assert!(err.contains("dispersion"));
}

#[test]
fn same_seed_same_points() {
    let a = cfree(&["sample", "--rng", "mt19937", "--seed", "9", "--n", "10", "--csv", "-"]);
    let b = cfree(&["sample", "--rng", "mt19937", "--seed", "9", "--n", "10", "--csv", "-"]);
    let c = cfree(&["sample", "--rng", "mt19937", "--seed", "10", "--n", "10", "--csv", "-"]);
    assert_eq!(a.1, b.1);
    assert_ne!(a.1, c.1);
}

#[test]
fn bad_input_is_one_line_naming_the_flag_with_exit_2() {
    let cases: &[(&[&str], &str)] = &[
        (&["sample", "--n", "0"], "--n"),
        (&["sample", "--n", "abc"], "--n"),
        (&["sample", "--n", "-3"], "--n"),
        (&["sample", "--n", "-1", "--dim", "2"], "'-1' for '--n"),
        (&["sample", "--sampler", "halton", "--start", "18446744073709551615"], "--start"),
        (&["sample", "--sampler", "halton", "--start", "4294967295", "--n", "2"], "2^32"),
        (&["sample", "--png", "/nonexistent/dir/x.png"], "--png"),
        (&["sample", "--dim", "0"], "--dim"),
        (&["sample", "--sampler", "sobol", "--dim", "41"], "--dim"),
        (&["sample", "--sampler", "halton", "--dim", "1001"], "--dim"),
        (&["sample", "--sampler", "latin"], "--sampler"),
        (&["sample", "--rng", "rand48"], "--rng"),
        (&["sample", "--lower", "nan"], "--lower"),
        (&["sample", "--upper", "1,2,3"], "--upper"),
        (&["sample", "--lower", "1", "--upper", "0"], "--lower/--upper"),
        (&["sample", "--metric", "l0.5"], "--metric"),
        (&["sample", "--metric", "banana"], "--metric"),
        (&["sample", "--seed", "nan"], "--seed"),
        (&["sample", "--csv", "/nonexistent/dir/x.csv"], "/nonexistent/dir/x.csv"),
    ];
    for (args, needle) in cases {
        let (code, _, err) = cfree(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: not one line: {err}");
        assert!(err.contains(needle), "{args:?}: '{err}' does not name {needle}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

fn scene(name: &str) -> String {
    format!("{}/../../scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn plan_prints_a_summary_and_writes_json_svg_png() {
    let dir = std::env::temp_dir().join(format!("cfree-plan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (json, svg, png) = (dir.join("r.json"), dir.join("r.svg"), dir.join("r.png"));
    for planner in
        ["rrt", "rrtconnect", "est", "prm", "lazyprm", "rrtstar", "prmstar", "kpiece", "bitrrt", "lbkpiece"]
    {
        let (code, out, err) = cfree(&[
            "plan",
            &scene("maze"),
            "--planner",
            planner,
            "--time-limit",
            "10",
            // Enough for every planner to solve the maze with this seed (an unsolved plan
            // exits 1); RRT* grows its tree slowly there.
            "--max-iterations",
            match planner {
                "rrtstar" => "30000",
                "prmstar" => "3000",
                // Lazy: cheap iterations, many of them.
                "lbkpiece" => "2000000",
                _ => "200000",
            },
            "--seed",
            "2",
            "--json",
            json.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
            "--png",
            png.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{planner}: {err}");
        assert_eq!(out.lines().count(), 1, "{out}");
        assert!(out.starts_with("maze: ") && out.contains(planner), "{out}");
        let text = std::fs::read_to_string(&json).unwrap();
        for key in [
            "\"solved\"",
            "\"time_s\"",
            "\"iterations\"",
            "\"vertices\"",
            "\"checks\"",
            "\"nn_queries\"",
            "\"length\"",
            "\"raw_length\"",
            "\"path\"",
            "\"planner_data\"",
        ] {
            assert!(text.contains(key), "{planner}: {key} missing");
        }
        assert_eq!(text.contains("\"solved\": true"), !out.contains("NOT solved"), "{out}");
        assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
        assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
    }
    // Same seed, same JSON path.
    let run = || {
        cfree(&["plan", &scene("narrow_passage"), "--seed", "4", "--json", json.to_str().unwrap()]);
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        (v["path"].clone(), v["planner_data"].clone())
    };
    let (a, b) = (run(), run());
    assert!(a == b && a.0.as_array().unwrap().len() >= 2, "same seed, different path");
}

#[test]
fn every_shipped_scene_plans_from_the_command_line() {
    for s in [
        "narrow_passage",
        "maze",
        "bug_trap",
        "rigid_3d",
        "dubins_parking",
        "reeds_shepp_parallel",
        "car_slalom",
    ] {
        let (code, out, err) = cfree(&["plan", &scene(s), "--seed", "1"]);
        assert_eq!(code, 0, "{s}: {err}");
        assert!(out.contains("solved in") && !out.contains("NOT"), "{s}: {out}");
    }
}

#[test]
fn kinodynamic_scenes_plan_write_json_and_draw_trajectories() {
    let dir = std::env::temp_dir().join(format!("cfree-kino-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (s, planner) in [("car_slalom", "rrt"), ("car_slalom", "est"), ("push_box", "rrt")] {
        let json = dir.join(format!("{s}-{planner}.json"));
        let svg = dir.join(format!("{s}-{planner}.svg"));
        let (code, out, err) = cfree(&[
            "plan",
            &scene(s),
            "--planner",
            planner,
            "--json",
            json.to_str().unwrap(),
            "--svg",
            svg.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{s}: {err}");
        assert!(
            out.contains(&format!("control {planner}")) && out.contains("solved in") && !out.contains("NOT"),
            "{out}"
        );
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let states = v["states"].as_array().unwrap();
        let controls = v["controls"].as_array().unwrap();
        assert_eq!(states.len(), controls.len() + 1);
        assert_eq!(v["durations_s"].as_array().unwrap().len(), controls.len());
        assert!(v["trajectory"].as_array().unwrap().len() > states.len());
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.matches("<line").count() > 100, "{s}: the tree's trajectories are drawn");
    }
    // Same seed, same plan.
    let a = cfree(&["plan", &scene("car_slalom"), "--seed", "5"]).1;
    let b = cfree(&["plan", &scene("car_slalom"), "--seed", "5"]).1;
    let strip = |s: &str| s.split(" in ").next().unwrap().to_string() + s.split('—').nth(1).unwrap_or("");
    assert_eq!(strip(&a), strip(&b));
    // Geometric-only flags are refused with one line.
    let (code, _, err) = cfree(&["plan", &scene("car_slalom"), "--resolution", "0.01"]);
    assert!(code == 2 && err.contains("--resolution"), "{err}");
    let (code, _, err) = cfree(&["plan", &scene("car_slalom"), "--planner", "prm"]);
    assert!(code == 2 && err.contains("prm"), "{err}");
}

#[test]
fn kinodynamic_sst_plans_from_flags_and_scene_files_and_refuses_bad_radii() {
    let dir = std::env::temp_dir().join(format!("cfree-sst-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("sst.json");
    let (code, out, err) = cfree(&[
        "plan",
        &scene("car_slalom"),
        "--planner",
        "sst",
        "--time-limit",
        "60",
        "--max-iterations",
        "6000",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("control sst") && out.contains("improvements") && !out.contains("NOT"), "{out}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let costs = v["best_costs"].as_array().unwrap();
    assert!(!costs.is_empty());
    assert_eq!(v["objective"], "duration");
    assert_eq!(costs.last().unwrap()["cost"], v["cost"]);
    // A scene file names sst, its radii, an objective and a threshold any path meets.
    let text = std::fs::read_to_string(scene("car_slalom")).unwrap().replace("name = \"rrt\"", "name = \"sst\"\nobjective = \"length\"\ncost_threshold = 1e9\npruning_radius = 0.2\nselection_radius = 0.4");
    let file = dir.join("sst.toml");
    std::fs::write(&file, text).unwrap();
    let (code, out, err) = cfree(&["plan", file.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("control sst") && out.contains("length cost") && out.contains("threshold met"),
        "{out}"
    );
    // Bad radii name the flag's field and value; geometric scenes refuse SST's radii.
    let (code, _, err) =
        cfree(&["plan", &scene("car_slalom"), "--planner", "sst", "--selection-radius", "-1"]);
    assert!(code == 2 && err.contains("selection radius") && err.contains("-1"), "{err}");
    let (code, _, err) = cfree(&["plan", &scene("car_slalom"), "--pruning-radius", "0.2"]);
    assert!(code == 2 && err.contains("pruning radius"), "{err}");
    let (code, _, err) = cfree(&["plan", &scene("maze"), "--selection-radius", "0.2"]);
    assert!(code == 2 && err.contains("--selection-radius"), "{err}");
}

#[test]
fn plan_and_demo_errors_are_one_line_with_exit_2() {
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["plan".into(), "no/such.toml".into()], "no/such.toml"),
        (vec!["plan".into(), scene("maze"), "--planner".into(), "rrg".into()], "rrg"),
        (vec!["plan".into(), scene("maze"), "--nn".into(), "octree".into()], "octree"),
        (vec!["plan".into(), scene("maze"), "--time-limit".into(), "-1".into()], "time limit"),
        (vec!["plan".into(), scene("maze"), "--seed".into(), "x".into()], "--seed"),
        (vec!["plan".into(), scene("maze"), "--resolution".into(), "NaN".into()], "resolution"),
        (vec!["demo".into(), "--runs".into(), "0".into()], "--runs"),
    ];
    for (args, needle) in cases {
        let a: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        let (code, _, err) = cfree(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{a:?}: {err}");
    }
    let bad = std::env::temp_dir().join(format!("cfree-bad-{}.toml", std::process::id()));
    std::fs::write(&bad, "[space]\ntype = \"se2\"\nlower = [0, 0]\nupper = [1, 1]\n[query]\nstart = [0.1, 0.1, 0]\ngoal = [0.9, 0.9, 0]\n").unwrap();
    let (code, _, err) = cfree(&["plan", bad.to_str().unwrap()]);
    assert!(code == 2 && err.contains(bad.to_str().unwrap()) && err.contains("robot"), "{err}");
}

#[test]
fn demo_counts_distinct_runs_and_scrambles_quasi_random_rows() {
    let png = std::env::temp_dir().join(format!("cfree-demo10-{}.png", std::process::id()));
    let (code, out, err) = cfree(&["demo", "--runs", "10", "--png", png.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("distinct") && out.contains("IQR ms"), "{out}");
    let distinct = |label: &str| -> String {
        let line = out.lines().find(|l| l.starts_with(label)).unwrap_or_else(|| panic!("{label}: {out}"));
        line[label.len()..].split_whitespace().nth(1).unwrap().to_string()
    };
    for label in ["halton / pcg64", "sobol / pcg64", "random / pcg64"] {
        let n: usize = distinct(label).parse().unwrap();
        assert!(n > 1, "{label}: {n} distinct runs of 10\n{out}");
    }
    for label in ["halton plain / pcg64", "sobol plain / pcg64"] {
        assert_eq!(distinct(label), "1", "{label}\n{out}");
        assert!(out.lines().any(|l| l.starts_with(label) && l.contains("1 (plain)")), "{out}");
    }
    assert!(out.contains("plain row is one run timed 10 times"), "{out}");
}

#[test]
fn plan_scrambles_sobol_per_seed_unless_deterministic() {
    let iterations = |args: &[&str]| -> String {
        let np = scene("narrow_passage");
        let mut a = vec!["plan", np.as_str(), "--sampler", "sobol"];
        a.extend_from_slice(args);
        let (code, out, err) = cfree(&a);
        assert_eq!(code, 0, "{err}");
        out.split(" iterations").next().unwrap().rsplit(' ').next().unwrap().to_string()
    };
    let seeded: Vec<String> = (0..4).map(|s| iterations(&["--seed", &s.to_string()])).collect();
    assert!(seeded.iter().any(|n| *n != seeded[0]), "{seeded:?}");
    assert_eq!(iterations(&["--seed", "2"]), seeded[2]);
    let plain: Vec<String> =
        (0..3).map(|s| iterations(&["--seed", &s.to_string(), "--deterministic"])).collect();
    assert!(plain.iter().all(|n| *n == plain[0]), "{plain:?}");
}

#[test]
fn demo_prints_the_table_and_draws() {
    let png = std::env::temp_dir().join(format!("cfree-demo-{}.png", std::process::id()));
    let (code, out, err) = cfree(&["demo", "--runs", "2", "--png", png.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for row in ["random / lcg", "random / mt19937", "random / pcg64", "halton / pcg64", "sobol / pcg64"] {
        assert!(out.contains(row), "{out}");
    }
    assert!(out.contains("2/2"), "{out}");
    assert_eq!(&std::fs::read(&png).unwrap()[1..4], b"PNG");
}

#[test]
fn unsolved_plans_exit_1_and_bad_files_are_named_at_once() {
    // 0 solved, 1 not solved, 2 bad input (README).
    let (code, out, err) = cfree(&[
        "plan",
        &scene("narrow_passage"),
        "--planner",
        "rrt",
        "--max-iterations",
        "1",
        "--seed",
        "1",
    ]);
    assert_eq!(code, 1, "{out} {err}");
    assert!(out.contains("NOT"), "{out}");
    // The output file is checked before the 140 runs, not after them.
    let t0 = std::time::Instant::now();
    let (code, _, err) = cfree(&["demo", "--png", "/nonexistent/dir/demo.png"]);
    assert!(code == 2 && err.contains("--png") && err.contains("/nonexistent/dir/demo.png"), "{err}");
    assert!(t0.elapsed().as_secs() < 60, "the bad --png is refused before the runs");
    let (code, _, err) = cfree(&["plan", &scene("maze"), "--json", "/nonexistent/dir/m.json"]);
    assert!(code == 2 && err.contains("--json"), "{err}");
    // A file without end is refused once it passes the size limit.
    if std::path::Path::new("/dev/zero").exists() {
        let (code, _, err) = cfree(&["plan", "/dev/zero"]);
        assert!(code == 2 && err.contains("/dev/zero") && err.contains("limit"), "{err}");
    }
    // An invalid coordinate names the file and the field.
    let bad = std::env::temp_dir().join(format!("cfree-nan-{}.toml", std::process::id()));
    let text = std::fs::read_to_string(scene("narrow_passage")).unwrap();
    let start = text.lines().find(|l| l.trim_start().starts_with("start")).expect("a start line").to_string();
    std::fs::write(&bad, text.replace(&start, "start = [nan, 0.5, 0.0]")).unwrap();
    let (code, _, err) = cfree(&["plan", bad.to_str().unwrap()]);
    assert!(code == 2 && err.contains(bad.to_str().unwrap()) && err.contains("query.start"), "{err}");
    // Long numbers print in exponent form.
    let (code, _, err) = cfree(&["plan", &scene("maze"), "--resolution", "1e308"]);
    if code == 2 {
        assert!(!err.contains("00000000000000000000"), "{err}");
    }
}

/// Standard base64 (with padding) to bytes.
fn unbase64(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let mut out = vec![];
    for chunk in s.as_bytes().chunks(4) {
        let pad = chunk.iter().filter(|&&c| c == b'=').count();
        let n = chunk.iter().fold(0u32, |n, &c| (n << 6) | if c == b'=' { 0 } else { val(c) as u32 });
        out.extend(&n.to_be_bytes()[1..4 - pad]);
    }
    out
}

fn f32s(v: &serde_json::Value) -> Vec<f32> {
    unbase64(v.as_str().expect("a base64 string"))
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect()
}

fn u32s(v: &serde_json::Value) -> Vec<u32> {
    unbase64(v.as_str().expect("a base64 string"))
        .chunks_exact(4)
        .map(|b| u32::from_le_bytes(b.try_into().unwrap()))
        .collect()
}

/// The data a viewer page embeds.
fn page_data(html: &str) -> serde_json::Value {
    let open = "<script type=\"application/json\" id=\"cfree-data\">";
    let at = html.find(open).expect("the page embeds its data") + open.len();
    let end = at + html[at..].find("</script>").expect("the data's script closes");
    serde_json::from_str(&html[at..end]).expect("the embedded data is JSON")
}

#[test]
fn html_viewer_is_written_for_every_shipped_scene_with_its_data() {
    let dir = std::env::temp_dir().join(format!("cfree-html-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scenes = format!("{}/../../scenes", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = std::fs::read_dir(&scenes)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "toml").then(|| p.file_stem().unwrap().to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    assert!(names.len() >= 11, "{names:?}");
    for name in &names {
        let (html, json) = (dir.join(format!("{name}.html")), dir.join(format!("{name}.json")));
        let (code, out, err) = cfree(&[
            "plan",
            &scene(name),
            "--seed",
            "1",
            "--html",
            html.to_str().unwrap(),
            "--json",
            json.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{name}: {err}");
        assert!(!out.contains("NOT solved"), "{name}: {out}");
        let page = std::fs::read_to_string(&html).unwrap();
        let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        // Self-contained: three.js and the viewer inlined, nothing loaded from elsewhere.
        assert!(
            page.starts_with("<!DOCTYPE html>")
                && page.contains("CFREE_THREE")
                && page.contains("OrbitControls")
        );
        assert!(
            !page.contains("<script src") && !page.contains("<link") && !page.contains("import "),
            "{name}"
        );
        assert!(page.len() < 3 << 20, "{name}: {} bytes", page.len());
        let v = page_data(&page);
        assert_eq!((v["format"].as_str(), v["version"].as_u64()), (Some("cfree-view"), Some(1)), "{name}");
        assert_eq!(v["name"], *name);
        assert_eq!(v["solved"], true, "{name}");
        // Obstacles: the file's, or a Rapier scene's fixed colliders.
        let text = std::fs::read_to_string(scene(name)).unwrap();
        let listed = text.lines().filter(|l| l.trim() == "[[obstacles]]").count();
        let expected = match name.as_str() {
            "push_box" => 4,
            "push_box_3d" => 5,
            "hill" => 100,
            _ => listed,
        };
        assert_eq!(v["obstacles"].as_array().unwrap().len(), expected, "{name}");
        // Frames: every body has a pose per frame; the reference point's trace and the times
        // too; the path's states (or the kinodynamic solution's) are counted.
        let frames = v["frames"].as_u64().unwrap() as usize;
        let kino = r.get("states").is_some();
        let waypoints = if kino { &r["states"] } else { &r["path"] }.as_array().unwrap().len();
        assert_eq!(v["waypoints"].as_u64().unwrap() as usize, waypoints, "{name}");
        assert!(frames >= waypoints && frames > 2, "{name}: {frames} frames");
        let times = f32s(&v["times"]);
        assert_eq!(times.len(), frames);
        assert!(times.windows(2).all(|w| w[0] <= w[1]) && times[frames - 1] > 0.0, "{name}");
        let bodies = v["bodies"].as_array().unwrap();
        let arm = name == "panda_shelf";
        // An arm: a body per link with spheres (the Panda's 11), tip first.
        let want_bodies = if name.starts_with("push_box") {
            2
        } else if arm {
            11
        } else {
            1
        };
        assert_eq!(bodies.len(), want_bodies, "{name}");
        for b in bodies {
            assert_eq!(f32s(&b["poses"]).len(), 7 * frames, "{name}");
            assert!(!b["parts"].as_array().unwrap().is_empty(), "{name}");
        }
        let path = f32s(&v["path"]);
        assert_eq!(path.len(), 3 * frames);
        // The trace ends where the plan ends (x, y of the last state).
        let last = if kino {
            r["trajectory"].as_array().unwrap().last()
        } else {
            r["path"].as_array().unwrap().last()
        };
        let last: Vec<f64> = last.unwrap().as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        if arm {
            // The trace is the tip link's origin, within the Panda's reach of its base.
            assert!(path.chunks(3).all(|p| p.iter().map(|x| x * x).sum::<f32>().sqrt() < 1.3), "{name}");
        } else if !kino || frames == r["trajectory"].as_array().unwrap().len() {
            let (x, y) = (path[3 * frames - 3] as f64, path[3 * frames - 2] as f64);
            assert!(
                (x - last[0]).abs() < 1e-4 && (y - last[1]).abs() < 1e-4,
                "{name}: ({x}, {y}) vs {last:?}"
            );
        }
        // The tree: as many vertices and edges as the plan's, segments indexing its points.
        let tree = &v["tree"];
        let (tv, te) = (tree["vertices"].as_u64().unwrap(), tree["edges"].as_u64().unwrap());
        if kino {
            assert_eq!(tv, r["vertices"].as_u64().unwrap(), "{name}");
            assert_eq!(te, tv - 1, "{name}");
        } else {
            assert_eq!(tv, r["vertices"].as_u64().unwrap(), "{name}");
            assert_eq!(te, r["edges"].as_u64().unwrap(), "{name}");
        }
        assert_eq!(tree["drawn_edges"], tree["edges"], "{name}: every edge drawn");
        let points = f32s(&tree["points"]);
        let segments = u32s(&tree["segments"]);
        assert!(segments.len() >= 2 * te as usize && segments.len().is_multiple_of(2), "{name}");
        assert!(segments.iter().all(|&i| (i as usize) < points.len() / 3), "{name}");
        // The mesh scene's meshes: the ring's 1536 triangles among them.
        for m in v["meshes"].as_array().unwrap() {
            let (nv, nt) =
                (m["vertices"].as_u64().unwrap() as usize, m["triangles"].as_u64().unwrap() as usize);
            assert_eq!(f32s(&m["positions"]).len(), 3 * nv);
            let idx = u32s(&m["indices"]);
            assert_eq!(idx.len(), 3 * nt);
            assert!(idx.iter().all(|&i| (i as usize) < nv));
        }
        if name == "mesh_ring" {
            let tris: Vec<u64> =
                v["meshes"].as_array().unwrap().iter().map(|m| m["triangles"].as_u64().unwrap()).collect();
            assert!(tris.contains(&1536), "{tris:?}");
        }
        assert_eq!(
            v["planar"],
            !matches!(name.as_str(), "mesh_ring" | "rigid_3d" | "push_box_3d" | "panda_shelf"),
            "{name}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_bad_html_path_is_named_before_planning() {
    let (code, out, err) = cfree(&[
        "plan",
        &scene("maze"),
        "--planner",
        "rrtstar",
        "--time-limit",
        "30",
        "--html",
        "/nonexistent/dir/plan.html",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "nothing planned (the summary line comes after the plan): {out}");
    assert!(err.contains("--html") && err.contains("/nonexistent/dir/plan.html"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    // The same for a kinodynamic scene.
    let (code, _, err) = cfree(&["plan", &scene("car_slalom"), "--html", "/nonexistent/dir/plan.html"]);
    assert!(code == 2 && err.contains("--html"), "{err}");
}

#[test]
fn an_unsolved_plan_still_writes_its_page() {
    let dir = std::env::temp_dir().join(format!("cfree-html-unsolved-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let html = dir.join("p.html");
    let (code, out, _) = cfree(&[
        "plan",
        &scene("narrow_passage"),
        "--planner",
        "rrt",
        "--max-iterations",
        "5",
        "--html",
        html.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{out}");
    let v = page_data(&std::fs::read_to_string(&html).unwrap());
    assert_eq!(v["solved"], false);
    assert_eq!(v["frames"], 1, "the robot at the start");
    assert_eq!(f32s(&v["bodies"][0]["poses"]).len(), 7);
    std::fs::remove_dir_all(&dir).ok();
}

#[path = "../../cfree/tests/support/collada.rs"]
mod collada;

#[test]
fn plan_takes_an_omplapp_cfg_and_names_a_bad_key_in_one_line() {
    let d = collada::temp_dir("cli");
    for (cfg, space) in [(collada::write_problem_3d(&d), "SE(3)"), (collada::write_problem_2d(&d), "SE(2)")] {
        let json = d.join("plan.json");
        let (code, out, err) =
            cfree(&["plan", cfg.to_str().unwrap(), "--seed", "2", "--json", json.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("solved in") && !out.contains("NOT"), "{out}");
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        assert_eq!((v["solved"].as_bool(), v["space"].as_str()), (Some(true), Some(space)));
        assert!(v["path"].as_array().is_some_and(|p| p.len() >= 2));
    }
    let bad = std::fs::read_to_string(d.join("problem2d.cfg"))
        .unwrap()
        .replace("[problem]\n", "[problem]\ncontrol = kinematic_car\n");
    std::fs::write(d.join("car.cfg"), bad).unwrap();
    let (code, _, err) = cfree(&["plan", d.join("car.cfg").to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("car.cfg") && err.contains("problem.control") && err.lines().count() == 1, "{err}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn plan_takes_an_objective_and_a_cost_threshold() {
    // RRT* on the maze with a threshold any path meets: it stops at its first solution,
    // long before the iteration limit, and the JSON reports the cost and its history.
    let dir = std::env::temp_dir().join(format!("cfree-cli-obj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("r.json");
    let (code, out, err) = cfree(&[
        "plan",
        &scene("maze"),
        "--planner",
        "RRTstar",
        "--objective",
        "clearance",
        "--cost-threshold",
        "1e12",
        "--max-iterations",
        "200000",
        "--time-limit",
        "60",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("clearance cost") && out.contains("threshold met"), "{out}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["objective"], "clearance");
    assert_eq!(v["threshold_met"], true);
    assert!(v["iterations"].as_u64().unwrap() < 200_000);
    assert_eq!(v["best_costs"].as_array().unwrap().len(), 1);
    assert!(v["cost"].as_f64().unwrap() > 0.0);
    let (code, _, err) = cfree(&["plan", &scene("maze"), "--objective", "speed"]);
    assert_eq!(code, 2);
    assert!(err.contains("objective") && err.contains("speed"), "{err}");
}

#[test]
fn plan_takes_goal_states_a_valid_sampler_and_samples() {
    let dir = std::env::temp_dir().join(format!("cfree-cli-goals-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let maze = std::fs::read_to_string(scene("maze")).unwrap();
    assert!(maze.contains("goal = [0.9, 0.9, 0.0]"));
    let two = dir.join("two.toml");
    std::fs::write(
        &two,
        maze.replace("goal = [0.9, 0.9, 0.0]", "goals = [[0.9, 0.9, 0.0], [0.3, 0.9, 0.0]]"),
    )
    .unwrap();
    let json = dir.join("r.json");
    let read =
        || -> serde_json::Value { serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap() };
    let (code, _, err) =
        cfree(&["plan", two.to_str().unwrap(), "--seed", "1", "--json", json.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let v = read();
    assert_eq!(v["goals"].as_array().unwrap().len(), 2);
    let end = v["path"].as_array().unwrap().last().unwrap().clone();
    assert!(v["goals"].as_array().unwrap().contains(&end), "{end}");
    let (code, _, err) = cfree(&[
        "plan",
        two.to_str().unwrap(),
        "--planner",
        "prm",
        "--valid-sampler",
        "gaussian",
        "--seed",
        "2",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(read()["valid_sampler"], "gaussian");
    let (code, _, err) = cfree(&[
        "plan",
        &scene("narrow_passage"),
        "--planner",
        "fmt",
        "--samples",
        "400",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(code == 0 || code == 1, "{err}");
    assert_eq!(read()["samples"], 400);
    let cases: &[(&[&str], &[&str])] = &[
        (&["--valid-sampler", "magic"], &["valid sampler", "magic"]),
        (&["--planner", "est", "--valid-sampler", "gaussian"], &["valid sampler", "est"]),
        (&["--samples", "5"], &["samples", "rrtconnect"]),
    ];
    for (flags, needles) in cases {
        let mut args = vec!["plan", two.to_str().unwrap()];
        args.extend_from_slice(flags);
        let (code, _, err) = cfree(&args);
        assert_eq!(code, 2, "{flags:?}: {err}");
        assert!(
            err.trim_end().lines().count() == 1 && needles.iter().all(|n| err.contains(n)),
            "{flags:?}: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `../shared/data/robots` beside the repository or a folder above it; `None`, saying so.
fn robot_data() -> Option<std::path::PathBuf> {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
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

#[test]
fn plan_takes_the_shipped_arm_scene_and_rechecks_its_path() {
    let dir = std::env::temp_dir().join(format!("cfree-arm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("shelf.json");
    let (code, out, err) =
        cfree(&["plan", &scene("panda_shelf"), "--seed", "2", "--json", json.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("panda_shelf: rrtconnect") && out.contains("solved in"), "{out}");
    assert!(out.contains("re-checked every 1/1024 rad: 0 of"), "{out}");
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let path = r["path"].as_array().unwrap();
    assert!(r["solved"] == true && path.len() >= 2 && path.iter().all(|q| q.as_array().unwrap().len() == 7));
    assert_eq!(r["validation"], "certified", "arm scenes certify by default");
    // The start and goal are the file's.
    let first: Vec<f64> = path[0].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert_eq!(first, [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
    // Arm scenes draw in the 3D viewer, not from above; discrete validation is taken.
    let (code, _, err) =
        cfree(&["plan", &scene("panda_shelf"), "--png", dir.join("a.png").to_str().unwrap()]);
    assert!(code == 2 && err.contains("--html"), "{err}");
    let (code, out, err) =
        cfree(&["plan", &scene("panda_shelf"), "--validation", "discrete", "--json", json.to_str().unwrap()]);
    assert!(code == 0 && out.contains("solved in"), "{err}");
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(r["validation"], "discrete");
    // A scene file and a MotionBenchMaker pair at once: refused by name.
    let (code, _, err) =
        cfree(&["plan", &scene("panda_shelf"), "--mbm-scene", "s.yaml", "--mbm-request", "r.yaml"]);
    assert!(code == 2 && err.contains("mbm-scene"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plan_and_bench_take_motionbenchmaker_problems_where_the_data_is() {
    let Some(data) = robot_data() else { return };
    let dir = std::env::temp_dir().join(format!("cfree-mbm-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let d = data.to_str().unwrap();
    let ok = Command::new("tar")
        .arg("xjf")
        .arg(data.join("panda/problems.tar.bz2"))
        .arg("-C")
        .arg(&dir)
        .arg("problems/table_pick_panda/scene0001.yaml")
        .arg("problems/table_pick_panda/request0001.yaml")
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "tar unpacks the Panda problems");
    let p = dir.join("problems/table_pick_panda");
    let (s, r) = (p.join("scene0001.yaml"), p.join("request0001.yaml"));
    let (code, out, err) = cfree(&[
        "plan",
        "--mbm-scene",
        s.to_str().unwrap(),
        "--mbm-request",
        r.to_str().unwrap(),
        "--robot",
        "panda",
        "--data",
        d,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("scene0001: rrtconnect") && out.contains("re-checked every 1/1024 rad: 0 of"),
        "{out}"
    );
    // A robot folder without the model: one line naming the file.
    let (code, _, err) = cfree(&[
        "plan",
        "--mbm-scene",
        s.to_str().unwrap(),
        "--mbm-request",
        r.to_str().unwrap(),
        "--robot",
        "panda",
        "--data",
        dir.to_str().unwrap(),
    ]);
    assert!(code == 2 && err.contains("panda.urdf") && err.lines().count() == 1, "{err}");
    // The benchmark: two problems of one set, what VAMP's evaluation prints.
    let (code, out, err) =
        cfree(&["bench", "mbm", "--robot", "panda", "--set", "table_pick", "--limit", "2", "--data", d]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("valid 2 / solved 2 / total 2"), "{out}");
    assert!(out.contains("planning time: median") && out.contains("simplification time: median"), "{out}");
    assert!(out.contains("raw 0 of 2"), "{out}");
    let (code, _, err) = cfree(&["bench", "mbm", "--robot", "kuka", "--data", d]);
    assert!(code == 2 && err.contains("--robot") && err.contains("panda, ur5, fetch"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
