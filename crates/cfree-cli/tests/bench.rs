//! `cfree bench` as a user meets it: the database it writes (Planner Arena's schema, one row
//! per run), determinism per seed, resuming, failed runs recorded, bad configs refused.

use rusqlite::types::Value;
use rusqlite::Connection;
use std::path::{Path, PathBuf};
use std::process::Command;

fn cfree(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_cfree")).args(args).output().expect("run cfree");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// A fresh folder for one test.
fn dir(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cfree-bench-{test}-{}", std::process::id()));
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn scene(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes").join(name).display().to_string()
}

/// The tiny benchmark: 2 scenes × 2 planner configs × 3 seeds.
fn tiny(d: &Path) -> String {
    let text = format!(
        r#"
name = "tiny"
runs = 3
seed = 5
time_limit = 5.0
memory_limit = 2048

[[problems]]
path = "{}"

[[problems]]
kind = "scene"
path = "{}"
name = "bugtrap"

[[planners]]
name = "RRTConnect_fast"
planner = "rrtconnect"
range = 0.2

[[planners]]
planner = "rrt"
sampler = "halton"
rng = "xoshiro256pp"
goal_bias = 0.1
max_iterations = 20000
simplify = false
"#,
        scene("narrow_passage.toml"),
        scene("bug_trap.toml")
    );
    let p = d.join("tiny.toml");
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn bench(config: &str, db: &Path) -> String {
    let (code, out, err) = cfree(&["bench", config, "--db", db.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    out
}

fn count(c: &Connection, sql: &str) -> i64 {
    c.query_row(sql, [], |r| r.get(0)).unwrap()
}

fn columns(c: &Connection, table: &str) -> Vec<String> {
    let mut st = c.prepare(&format!("PRAGMA table_info({table})")).unwrap();
    let v = st.query_map([], |r| r.get::<_, String>(1)).unwrap();
    v.map(Result::unwrap).collect()
}

/// Every run's row without its id and the columns that depend on timing (time, memory),
/// ordered by (experiment, planner, seed).
fn rows_but_timings(c: &Connection) -> Vec<Vec<Value>> {
    let keep: Vec<String> =
        columns(c, "runs").into_iter().filter(|n| !["id", "time", "memory"].contains(&n.as_str())).collect();
    let sql = format!("SELECT {} FROM runs ORDER BY experimentid, plannerid, seed", keep.join(", "));
    let mut st = c.prepare(&sql).unwrap();
    let n = keep.len();
    let rows = st.query_map([], |r| (0..n).map(|i| r.get::<_, Value>(i)).collect()).unwrap();
    rows.map(Result::unwrap).collect()
}

#[test]
fn bench_writes_planner_arena_tables_with_one_row_per_run() {
    let d = dir("schema");
    let db = d.join("out.db");
    let out = bench(&tiny(&d), &db);
    assert!(out.contains("tiny: 12 runs") && out.contains("0 already recorded"), "{out}");
    let c = Connection::open(&db).unwrap();
    let exp = columns(&c, "experiments");
    let head = [
        "id",
        "name",
        "totaltime",
        "timelimit",
        "memorylimit",
        "runcount",
        "version",
        "hostname",
        "cpuinfo",
        "date",
        "seed",
        "setup",
    ];
    assert_eq!(exp[..12], head, "OMPL's experiment columns, in order");
    assert_eq!(exp[12..], ["benchmark"]);
    assert_eq!(columns(&c, "plannerConfigs"), ["id", "name", "settings"]);
    assert_eq!(columns(&c, "enums"), ["name", "value", "description"]);
    assert_eq!(columns(&c, "progress"), ["runid", "time", "best_cost"]);
    let runs = columns(&c, "runs");
    assert_eq!(runs[..3], ["id", "experimentid", "plannerid"]);
    for col in [
        "time",
        "memory",
        "status",
        "solved",
        "approximate_solution",
        "solution_length",
        "solution_clearance",
        "solution_segments",
        "simplified_solution_length",
        "graph_states",
        "graph_motions",
        "iterations",
        "collision_checks",
        "nn_queries",
        "seed",
        "sampler",
        "engine",
        "validation",
    ] {
        assert!(runs.iter().any(|r| r == col), "runs has no column {col}: {runs:?}");
    }
    assert_eq!(count(&c, "SELECT COUNT(*) FROM experiments"), 2);
    assert_eq!(count(&c, "SELECT COUNT(*) FROM experiments WHERE runcount = 3 AND timelimit = 5.0 AND memorylimit = 2048 AND benchmark = 'tiny' AND version LIKE 'cfree %'"), 2);
    let names: Vec<String> = {
        let mut st = c.prepare("SELECT name FROM experiments ORDER BY id").unwrap();
        let v = st.query_map([], |r| r.get(0)).unwrap();
        v.map(Result::unwrap).collect()
    };
    assert_eq!(names, ["narrow_passage", "bugtrap"]);
    let planners: Vec<(String, String)> = {
        let mut st = c.prepare("SELECT name, settings FROM plannerConfigs ORDER BY id").unwrap();
        let v = st.query_map([], |r| Ok((r.get(0)?, r.get(1)?))).unwrap();
        v.map(Result::unwrap).collect()
    };
    assert_eq!(planners[0].0, "geometric_RRTConnect_fast");
    assert_eq!(planners[1].0, "geometric_RRT");
    assert!(planners[1].1.contains("planner=rrt; sampler=halton; rng=xoshiro256pp"), "{:?}", planners[1]);
    assert_eq!(count(&c, "SELECT COUNT(*) FROM runs"), 12);
    assert_eq!(count(&c, "SELECT COUNT(DISTINCT seed) FROM runs"), 3);
    assert_eq!(count(&c, "SELECT MIN(seed) FROM runs"), 5);
    assert_eq!(count(&c, "SELECT COUNT(*) FROM enums WHERE name = 'status'"), 10);
    let exact: String = c
        .query_row("SELECT description FROM enums WHERE name = 'status' AND value = 6", [], |r| r.get(0))
        .unwrap();
    assert_eq!(exact, "Exact solution");
    // Every status agrees with `solved`: a solution, or no path within the 20000 iterations.
    let agree = "SELECT COUNT(*) FROM runs WHERE (solved = 1 AND status = 6) OR (solved = 0 AND status = 4 AND plannerid = 2 AND iterations = 20000)";
    assert_eq!(count(&c, agree), 12);
    assert_eq!(count(&c, "SELECT COUNT(*) FROM runs WHERE time > 0 AND graph_states > 0 AND collision_checks > 0 AND nn_queries > 0"), 12);
    assert_eq!(count(&c, "SELECT COUNT(*) FROM runs WHERE (solved = 1) != (solution_length > 0)"), 0);
    // RRT-Connect solves both scenes and simplifies: its raw path's segments are unknown,
    // the simplified path's are not.
    let rrtc = "SELECT COUNT(*) FROM runs WHERE plannerid = 1 AND solved = 1 AND sampler = 'random' \
                AND simplified_solution_length <= solution_length + 1e-9 AND simplified_solution_segments >= 1 \
                AND simplified_solution_clearance > 0 AND solution_segments IS NULL";
    assert_eq!(count(&c, rrtc), 6);
    // RRT does not simplify: the path as found is described, nothing after simplification.
    let rrt = "SELECT COUNT(*) FROM runs WHERE plannerid = 2 AND solution_segments >= 1 AND solution_clearance > 0 \
               AND simplified_solution_length IS NULL AND sampler = 'halton' AND engine = 'xoshiro256pp'";
    assert_eq!(count(&c, rrt), count(&c, "SELECT COUNT(*) FROM runs WHERE plannerid = 2 AND solved = 1"));
    assert!(count(&c, "SELECT COUNT(*) FROM runs WHERE plannerid = 2 AND solved = 1") >= 3);
    let total: f64 = c.query_row("SELECT SUM(totaltime) FROM experiments", [], |r| r.get(0)).unwrap();
    let times: f64 = c.query_row("SELECT SUM(time) FROM runs", [], |r| r.get(0)).unwrap();
    assert!(total >= times * 0.99 && total > 0.0, "total {total}, runs {times}");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bench_same_seeds_give_the_same_rows_but_timings() {
    let d = dir("determinism");
    let config = tiny(&d);
    let (a, b) = (d.join("a.db"), d.join("b.db"));
    bench(&config, &a);
    bench(&config, &b);
    let (ra, rb) =
        (rows_but_timings(&Connection::open(&a).unwrap()), rows_but_timings(&Connection::open(&b).unwrap()));
    assert_eq!(ra.len(), 12);
    assert_eq!(ra, rb);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bench_resumes_skipping_recorded_runs_and_refills_lost_ones() {
    let d = dir("resume");
    let config = tiny(&d);
    let db = d.join("out.db");
    bench(&config, &db);
    let before = rows_but_timings(&Connection::open(&db).unwrap());
    let out = bench(&config, &db);
    assert!(out.contains("tiny: 0 runs") && out.contains("12 already recorded"), "{out}");
    let c = Connection::open(&db).unwrap();
    assert_eq!(count(&c, "SELECT COUNT(*) FROM runs"), 12);
    assert_eq!(count(&c, "SELECT COUNT(*) FROM experiments"), 2);
    assert_eq!(count(&c, "SELECT COUNT(*) FROM plannerConfigs"), 2);
    // A benchmark killed after 7 runs: the last 5 are missing; the rerun does just those.
    c.execute("DELETE FROM runs WHERE id > 7", []).unwrap();
    drop(c);
    let out = bench(&config, &db);
    assert!(out.contains("tiny: 5 runs") && out.contains("7 already recorded"), "{out}");
    assert_eq!(rows_but_timings(&Connection::open(&db).unwrap()), before);
    // Another seed list adds only the new seeds' runs.
    let more =
        std::fs::read_to_string(&config).unwrap().replace("runs = 3\nseed = 5", "seeds = [5, 6, 7, 8]");
    std::fs::write(&config, more).unwrap();
    let out = bench(&config, &db);
    assert!(out.contains("tiny: 4 runs") && out.contains("12 already recorded"), "{out}");
    // Other limits under the same benchmark name would not compare: refused.
    let other = std::fs::read_to_string(&config).unwrap().replace("time_limit = 5.0", "time_limit = 2.0");
    std::fs::write(&config, other).unwrap();
    let (code, out, err) = cfree(&["bench", &config, "--db", db.to_str().unwrap()]);
    assert_eq!(code, 2, "{out}");
    assert!(
        err.contains("time_limit 5") && err.contains("says 2") && err.contains("rename the benchmark"),
        "{err}"
    );
    assert_eq!(count(&Connection::open(&db).unwrap(), "SELECT COUNT(*) FROM runs"), 16);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bench_records_a_failing_run_with_its_status_and_goes_on() {
    let d = dir("failing");
    // A range below the least step the planner accepts on this scene's extent: planning
    // returns an error, for every seed.
    let config = format!(
        "name = \"failing\"\nseeds = [1, 2]\ntime_limit = 5.0\n[[problems]]\npath = \"{}\"\n\
         [[planners]]\nname = \"no_step\"\nplanner = \"rrtconnect\"\nrange = 1e-12\n\
         [[planners]]\nplanner = \"rrtconnect\"\n",
        scene("narrow_passage.toml")
    );
    std::fs::write(d.join("failing.toml"), config).unwrap();
    let db = d.join("out.db");
    let (code, out, err) =
        cfree(&["bench", d.join("failing.toml").to_str().unwrap(), "--db", db.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("2 errors"), "{out}");
    assert!(err.contains("2 runs failed") && err.contains("range"), "{err}");
    let c = Connection::open(&db).unwrap();
    assert_eq!(count(&c, "SELECT COUNT(*) FROM runs"), 4);
    let crash = "SELECT COUNT(*) FROM runs JOIN plannerConfigs p ON p.id = plannerid \
                 WHERE p.name = 'geometric_no_step' AND status = 7 AND solved = 0 AND time >= 0 AND graph_states IS NULL";
    assert_eq!(count(&c, crash), 2);
    let fine = "SELECT COUNT(*) FROM runs JOIN plannerConfigs p ON p.id = plannerid \
                WHERE p.name = 'geometric_RRTConnect' AND status = 6 AND solved = 1";
    assert_eq!(count(&c, fine), 2);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bench_bad_config_is_one_line_naming_the_key_with_exit_2() {
    let d = dir("bad");
    let good = std::fs::read_to_string(tiny(&d)).unwrap();
    let cases: &[(&str, &str, &[&str])] = &[
        ("range = 0.2", "rangee = 0.2", &["rangee"]),
        ("sampler = \"halton\"", "sampler = \"latin\"", &["planners[1].sampler", "latin", "halton"]),
        ("rng = \"xoshiro256pp\"", "rng = 3", &["rng = 3"]),
        ("planner = \"rrt\"", "planner = \"rrtx\"", &["planners[1].planner", "rrtx"]),
        ("time_limit = 5.0", "time_limit = -1.0", &["time_limit", "-1"]),
        ("runs = 3", "runs = 0", &["runs", "0"]),
        ("goal_bias = 0.1", "goal_bias = 1.5", &["planners[1].goal_bias", "1.5"]),
        ("kind = \"scene\"", "kind = \"arm\"", &["arm"]),
        ("name = \"bugtrap\"", "name = \"narrow_passage\"", &["problems[1].name", "narrow_passage"]),
        (
            "planner = \"rrt\"",
            "planner = \"rrtconnect\"\nname = \"RRTConnect_fast\"",
            &["planners[1].name", "RRTConnect_fast"],
        ),
        ("memory_limit = 2048", "memory_limit = -5", &["memory_limit", "-5"]),
        ("seed = 5", "seed = 5\nseeds = [1]", &["seeds"]),
    ];
    for (from, to, want) in cases {
        assert!(good.contains(from), "{from}");
        let p = d.join("bad.toml");
        std::fs::write(&p, good.replacen(from, to, 1)).unwrap();
        let (code, out, err) =
            cfree(&["bench", p.to_str().unwrap(), "--db", d.join("bad.db").to_str().unwrap()]);
        assert_eq!(code, 2, "{to}: {err}");
        assert!(out.is_empty(), "{to}: {out}");
        assert_eq!(err.lines().count(), 1, "{to}: {err}");
        assert!(err.contains("bad.toml"), "{to}: {err}");
        for w in *want {
            assert!(err.contains(w), "{to}: wanted '{w}' in {err}");
        }
    }
    let missing = good.replace(&scene("bug_trap.toml"), "no/such/scene.toml");
    std::fs::write(d.join("missing.toml"), missing).unwrap();
    let (code, _, err) = cfree(&[
        "bench",
        d.join("missing.toml").to_str().unwrap(),
        "--db",
        d.join("bad.db").to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("problems[1].path") && err.contains("no/such/scene.toml"), "{err}");
    assert!(!d.join("bad.db").exists(), "a bad config writes no database");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bench_memory_limit_stops_a_growing_roadmap() {
    // PRM* grows its roadmap until the time limit; 2 MB of growth stops it long before 3 s.
    let d = dir("memory");
    let config = format!(
        "name = \"memory\"\nseeds = [1, 2]\ntime_limit = 3.0\nmemory_limit = 2\n[[problems]]\npath = \"{}\"\n\
         [[planners]]\nplanner = \"prmstar\"\n",
        scene("narrow_passage.toml")
    );
    std::fs::write(d.join("memory.toml"), config).unwrap();
    let db = d.join("out.db");
    let (code, _, err) =
        cfree(&["bench", d.join("memory.toml").to_str().unwrap(), "--db", db.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let c = Connection::open(&db).unwrap();
    assert_eq!(count(&c, "SELECT COUNT(*) FROM runs"), 2);
    assert_eq!(
        count(&c, "SELECT COUNT(*) FROM runs WHERE time < 1.5 AND status != 4"),
        2,
        "stopped early, not timed out"
    );
    assert_eq!(count(&c, "SELECT COUNT(*) FROM experiments WHERE memorylimit = 2"), 1);
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bench_killed_midway_keeps_finished_runs_and_resumes_to_the_same_rows() {
    let d = dir("killed");
    let config = format!(
        "name = \"killed\"\nruns = 150\ntime_limit = 5.0\n[[problems]]\npath = \"{}\"\n[[planners]]\nplanner = \"rrtconnect\"\nrange = 0.2\n",
        scene("bug_trap.toml")
    );
    let file = d.join("killed.toml");
    std::fs::write(&file, config).unwrap();
    let db = d.join("out.db");
    let mut child = Command::new(env!("CARGO_BIN_EXE_cfree"))
        .args(["bench", file.to_str().unwrap(), "--db", db.to_str().unwrap()])
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Kill it (SIGKILL: no clean-up) once a few runs are in.
    let t0 = std::time::Instant::now();
    loop {
        std::thread::sleep(std::time::Duration::from_millis(2));
        assert!(child.try_wait().unwrap().is_none(), "finished before it could be killed");
        let n = Connection::open(&db)
            .and_then(|c| {
                c.busy_timeout(std::time::Duration::from_secs(5))?;
                c.query_row("SELECT COUNT(*) FROM runs", [], |r| r.get::<_, i64>(0))
            })
            .unwrap_or(0);
        if n >= 3 || t0.elapsed().as_secs() > 20 {
            child.kill().unwrap();
            child.wait().unwrap();
            break;
        }
    }
    let c = Connection::open(&db).unwrap();
    let ok: String = c.query_row("PRAGMA integrity_check", [], |r| r.get(0)).unwrap();
    assert_eq!(ok, "ok");
    let kept = count(&c, "SELECT COUNT(*) FROM runs");
    assert!((3..150).contains(&kept), "{kept}");
    let total: f64 = c.query_row("SELECT totaltime FROM experiments", [], |r| r.get(0)).unwrap();
    let times: f64 = c.query_row("SELECT SUM(time) FROM runs", [], |r| r.get(0)).unwrap();
    assert!(total >= times * 0.99, "every recorded run's time is in the total: {total} < {times}");
    drop(c);
    let out = bench(file.to_str().unwrap(), &db);
    assert!(
        out.contains(&format!("killed: {} runs", 150 - kept))
            && out.contains(&format!("{kept} already recorded")),
        "{out}"
    );
    let fresh = d.join("fresh.db");
    bench(file.to_str().unwrap(), &fresh);
    assert_eq!(
        rows_but_timings(&Connection::open(&db).unwrap()),
        rows_but_timings(&Connection::open(&fresh).unwrap())
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bench_vertex_limit_aborts_runs_and_is_part_of_the_settings() {
    let d = dir("vertices");
    let config = format!(
        "name = \"vertices\"\nseeds = [1, 2, 3]\ntime_limit = 5.0\nmax_vertices = 20\n[[problems]]\npath = \"{}\"\n\
         [[planners]]\nplanner = \"rrtconnect\"\nrange = 0.05\n",
        scene("narrow_passage.toml")
    );
    std::fs::write(d.join("vertices.toml"), config).unwrap();
    let db = d.join("out.db");
    bench(d.join("vertices.toml").to_str().unwrap(), &db);
    let c = Connection::open(&db).unwrap();
    let settings: String = c.query_row("SELECT settings FROM plannerConfigs", [], |r| r.get(0)).unwrap();
    assert_eq!(settings, "planner=rrtconnect; range=0.05; simplify=true; max_vertices=20");
    // Twenty vertices of steps 0.05 cannot cross the unit square: every run stops at the limit.
    assert_eq!(
        count(&c, "SELECT COUNT(*) FROM runs WHERE status = 8 AND solved = 0 AND graph_states <= 21"),
        3
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bench_log_writes_one_ompl_log_per_problem() {
    let d = dir("log");
    let config = tiny(&d);
    let logs = d.join("logs");
    let (code, _, err) = cfree(&[
        "bench",
        &config,
        "--db",
        d.join("out.db").to_str().unwrap(),
        "--log",
        logs.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    for problem in ["narrow_passage", "bugtrap"] {
        let text = std::fs::read_to_string(logs.join(format!("tiny.{problem}.log"))).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert!(lines[0].starts_with("cfree version "), "{}", lines[0]);
        assert_eq!(lines[1], format!("Experiment {problem}"));
        assert!(lines.contains(&"5 seconds per run") && lines.contains(&"2048 MB per run"), "{text}");
        assert!(lines.contains(&"3 runs per planner") && lines.contains(&"2 planners"), "{text}");
        assert!(lines.contains(&"geometric_RRTConnect_fast") && lines.contains(&"geometric_RRT"), "{text}");
        assert_eq!(lines.iter().filter(|l| **l == "3 runs").count(), 2, "{text}");
        assert_eq!(lines.iter().filter(|l| **l == ".").count(), 2, "{text}");
        // One line per run: the 20 properties, each followed by "; ".
        let runs: Vec<&&str> = lines.iter().filter(|l| l.ends_with("; ")).collect();
        assert_eq!(runs.len(), 6);
        assert!(runs.iter().all(|l| l.matches("; ").count() == 20), "{runs:?}");
    }
    std::fs::remove_dir_all(&d).ok();
}

#[path = "../../cfree/tests/support/collada.rs"]
mod collada;

#[test]
fn bench_runs_omplapp_cfg_problems() {
    let d = dir("cfg");
    let (p2, p3) = (collada::write_problem_2d(&d), collada::write_problem_3d(&d));
    let config = format!(
        "name = \"omplapp\"\nseeds = [1, 2]\ntime_limit = 10.0\n[[problems]]\npath = \"{}\"\n\
         [[problems]]\npath = \"{}\"\n[[planners]]\nplanner = \"rrtconnect\"\n",
        p2.display(),
        p3.display()
    );
    std::fs::write(d.join("omplapp.toml"), config).unwrap();
    let db = d.join("out.db");
    bench(d.join("omplapp.toml").to_str().unwrap(), &db);
    let c = Connection::open(&db).unwrap();
    assert_eq!(count(&c, "SELECT COUNT(*) FROM runs"), 4);
    assert_eq!(count(&c, "SELECT COUNT(*) FROM runs WHERE solved = 1"), 4);
    assert_eq!(count(&c, "SELECT COUNT(*) FROM experiments"), 2);
    std::fs::remove_dir_all(&d).ok();
}

/// A `.cfg` given to `cfree bench` directly is a whole benchmark, as `ompl_benchmark` runs
/// it: `run_count` seeds, its limits, one planner config per `[planner]` instance (a second
/// instance numbered, `name` and shared parameters taken, planners cfree lacks skipped with
/// a note), and an unknown parameter is one line naming its key.
#[test]
fn bench_runs_a_cfg_as_ompl_benchmark_does() {
    let d = dir("cfgbench");
    let p2 = collada::write_problem_2d(&d);
    let text = std::fs::read_to_string(&p2).unwrap();
    let head = &text[..text.find("[benchmark]").unwrap()];
    let cfg = format!(
        "{head}[benchmark]\ntime_limit = 10\nrun_count = 2\n[planner]\nrrtconnect =\nsbl =\nrrtconnect =\n\
         rrt.range = 3\nrrt.name = rrt_far\n"
    );
    let file = d.join("gap.cfg");
    std::fs::write(&file, &cfg).unwrap();
    let db = d.join("out.db");
    let (code, out, err) = cfree(&["bench", file.to_str().unwrap(), "--db", db.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("skipped planners cfree does not have: sbl"), "{err}");
    assert!(err.contains("benchmark.mem_limit not given") && !err.contains("run_count not given"), "{err}");
    assert!(out.contains("gap2d: 6 runs"), "{out}");
    let c = Connection::open(&db).unwrap();
    let names: Vec<(String, String)> = {
        let mut st = c.prepare("SELECT name, settings FROM plannerConfigs ORDER BY id").unwrap();
        let v = st.query_map([], |r| Ok((r.get(0)?, r.get(1)?))).unwrap();
        v.map(Result::unwrap).collect()
    };
    let just: Vec<&str> = names.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(just, ["geometric_RRTConnect", "geometric_RRTConnect 2", "geometric_rrt_far"]);
    assert!(names[2].1.contains("planner=rrt;") && names[2].1.contains("range=3"), "{names:?}");
    let (tl, ml, rc): (f64, f64, i64) = c
        .query_row("SELECT timelimit, memorylimit, runcount FROM experiments", [], |r| {
            Ok((r.get(0)?, r.get(1)?, r.get(2)?))
        })
        .unwrap();
    assert_eq!((tl, ml, rc), (10.0, 4096.0, 2));
    assert_eq!(count(&c, "SELECT COUNT(*) FROM runs WHERE solved = 1"), 6);
    assert_eq!(count(&c, "SELECT COUNT(DISTINCT seed) FROM runs"), 2);
    // A parameter cfree does not take, and a file whose planners cfree lacks.
    for (to, want) in [
        ("rrt.range = 3\nrrt.rewire_factor = 2\n", "planner.rrt.rewire_factor"),
        ("rrt.range = x\n", "planner.rrt.range"),
    ] {
        std::fs::write(&file, cfg.replace("rrt.range = 3\n", to)).unwrap();
        let (code, _, err) =
            cfree(&["bench", file.to_str().unwrap(), "--db", d.join("bad.db").to_str().unwrap()]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(want) && err.contains("gap.cfg") && err.trim().lines().count() == 1, "{err}");
    }
    let only_sbl = cfg[..cfg.find("[planner]").unwrap()].to_string() + "[planner]\nsbl =\nstride =\n";
    std::fs::write(&file, only_sbl).unwrap();
    let (code, _, err) =
        cfree(&["bench", file.to_str().unwrap(), "--db", d.join("bad.db").to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("lists no planner cfree has") && err.contains("sbl, stride"), "{err}");
    std::fs::remove_dir_all(&d).ok();
}
