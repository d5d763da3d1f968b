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
        (&["sample", "--n", "-3"], "-3"),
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
