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
    for planner in ["rrt", "rrtconnect", "est", "prm", "lazyprm", "rrtstar", "prmstar"] {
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
