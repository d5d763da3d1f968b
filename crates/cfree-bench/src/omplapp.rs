//! An OMPL.app problem file (`.cfg`) as a whole benchmark, as OMPL.app's `ompl_benchmark
//! problem.cfg` runs it: `cfree bench problem.cfg --db out.db` (and Python's
//! `cfree.bench.run("problem.cfg")`).
//!
//! - The one problem is the `.cfg`'s scene ([`cfree::scene::Scene::load`]); the benchmark's
//!   name is `problem.name` (else the file's stem), as OMPL.app names its experiment.
//! - `[benchmark] run_count` runs per planner, seeds 0, 1, …; `time_limit` seconds and
//!   `mem_limit` MB per run; `simplify`. Where a key is absent, OMPL's own
//!   `Benchmark::Request` default is used (100 runs, 5 s, 4096 MB) and a note says so
//!   (OMPL.app itself stops with "Unable to parse benchmark parameters").
//! - `[planner]`: one planner config per instance ([`cfree::scene::OmplApp::planner_instances`]),
//!   in the order listed; a second instance of a planner is named `<Name> 2`, and `name = …`
//!   names an instance as OMPL's `setName` does. Parameters OMPL and cfree share are taken:
//!   `range`, `goal_bias`, `max_nearest_neighbors` (PRM's k); any other is an error naming
//!   the key. Planners OMPL has and cfree lacks (`sbl`, `stride`, …) are skipped with a
//!   note; a `.cfg` that lists none cfree has is an error.
//!
//! Cost: the scene's loading; the rest is a few strings per planner.

use crate::{bad, ompl_name, BenchError, Config, PlannerConfig, Problem, ProblemKind};
use cfree::plan::PlannerKind;
use cfree::scene::Scene;
use std::path::Path;

/// OMPL's `Benchmark::Request` defaults: runs, seconds, MB.
const OMPL_DEFAULTS: (usize, f64, f64) = (100, 5.0, 4096.0);

/// Loads `file` (a `.cfg`) as a benchmark; `notes` receives what was defaulted or skipped.
pub(crate) fn load_cfg(file: &str) -> Result<Config, BenchError> {
    let path = Path::new(file);
    let scene = Scene::load(path).map_err(|e| BenchError(e.to_string()))?;
    let Some(app) = scene.omplapp.clone() else {
        return Err(BenchError(format!("{file}: not an OMPL.app problem (.cfg)")));
    };
    let mut notes = vec![];
    let (runs, time_limit, memory_limit) = (
        app.run_count.unwrap_or(OMPL_DEFAULTS.0),
        app.time_limit.unwrap_or(OMPL_DEFAULTS.1),
        app.mem_limit.unwrap_or(OMPL_DEFAULTS.2),
    );
    for (key, given, default) in [
        ("run_count", app.run_count.is_some(), format!("{}", OMPL_DEFAULTS.0)),
        ("time_limit", app.time_limit.is_some(), format!("{} s", OMPL_DEFAULTS.1)),
        ("mem_limit", app.mem_limit.is_some(), format!("{} MB", OMPL_DEFAULTS.2)),
    ] {
        if !given {
            notes.push(format!("{file}: benchmark.{key} not given: OMPL's default, {default}"));
        }
    }
    if runs == 0 {
        return Err(bad(
            file,
            "benchmark.run_count",
            0,
            "must be ≥ 1 (OMPL's 0, as many runs as fit in the time limit, is not supported)",
        ));
    }
    if !(memory_limit.is_finite() && memory_limit >= 0.0) {
        return Err(bad(file, "benchmark.mem_limit", memory_limit, "must be finite and ≥ 0 MB"));
    }
    let mut planners: Vec<PlannerConfig> = vec![];
    let mut skipped = vec![];
    for inst in &app.planner_instances {
        let Ok(kind) = inst.planner.parse::<PlannerKind>() else {
            if !skipped.contains(&inst.planner) {
                skipped.push(inst.planner.clone());
            }
            continue;
        };
        let mut cfg = PlannerConfig {
            name: ompl_name(kind),
            planner: kind,
            sampler: None,
            rng: None,
            nn: None,
            validation: None,
            range: None,
            resolution: None,
            goal_bias: None,
            k: None,
            radius: None,
            max_iterations: None,
            deterministic: None,
            simplify: scene.planner.simplify,
        };
        let mut named = false;
        for (param, v) in &inst.params {
            let key = format!("planner.{}.{param}", inst.planner);
            let num = || v.trim().parse::<f64>().ok().filter(|x| x.is_finite() && *x >= 0.0);
            match param.as_str() {
                "name" if !v.trim().is_empty() => {
                    cfg.name = v.trim().to_string();
                    named = true;
                }
                "range" => cfg.range = Some(num().ok_or_else(|| bad(file, &key, v, "must be a number ≥ 0"))?),
                "goal_bias" => {
                    cfg.goal_bias = Some(
                        num()
                            .filter(|x| *x <= 1.0)
                            .ok_or_else(|| bad(file, &key, v, "must be a probability in [0, 1]"))?,
                    )
                }
                "max_nearest_neighbors" => {
                    cfg.k = Some(
                        v.trim()
                            .parse::<usize>()
                            .ok()
                            .filter(|k| *k > 0)
                            .ok_or_else(|| bad(file, &key, v, "must be a whole number ≥ 1"))?,
                    )
                }
                _ => {
                    return Err(bad(
                        file,
                        &key,
                        v,
                        "is not a parameter cfree takes from a .cfg (name, range, goal_bias, max_nearest_neighbors)",
                    ))
                }
            }
        }
        if !named {
            let base = cfg.name.clone();
            let mut n = 1;
            while planners.iter().any(|p| p.name == cfg.name) {
                n += 1;
                cfg.name = format!("{base} {n}");
            }
        } else if planners.iter().any(|p| p.name == cfg.name) {
            return Err(bad(
                file,
                &format!("planner.{}.name", inst.planner),
                &cfg.name,
                "two planner instances have this name (Planner Arena would merge them)",
            ));
        }
        planners.push(cfg);
    }
    if !skipped.is_empty() {
        notes.push(format!(
            "{file}: skipped planners cfree does not have: {} (OMPL.app lists them)",
            skipped.join(", ")
        ));
    }
    if planners.is_empty() {
        return Err(BenchError(format!(
            "{file}: [planner] lists no planner cfree has{} (cfree's: {})",
            if skipped.is_empty() { String::new() } else { format!(" (only {})", skipped.join(", ")) },
            cfree::plan::PLANNER_NAMES.join(", ")
        )));
    }
    let name = scene.name.clone();
    Ok(Config {
        file: file.to_string(),
        name: name.clone(),
        description: format!("OMPL.app benchmark {file}"),
        seeds: (0..runs as u64).collect(),
        time_limit,
        memory_limit,
        max_vertices: 0,
        problems: vec![Problem { name, kind: ProblemKind::Scene, path: path.to_path_buf(), scene }],
        planners,
        notes,
    })
}
