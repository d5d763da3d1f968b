//! cfree's benchmark runner, shared by `cfree bench CONFIG.toml --db out.db` and Python's
//! `cfree.bench.run`: a config of every (problem, planner config, seed) ([`load`]), the jobs
//! a database still lacks ([`prepare`]), one measured run ([`run_one`]) and the Planner
//! Arena database they are recorded in ([`db`]; [`db::Db::ompl_log`] also writes OMPL's
//! benchmark log, which `ompl_benchmark_statistics.py` reads into the same rows).
//! The runs of a job list are independent: a driver may run them on this thread (the CLI),
//! in worker processes or on a Ray cluster (Python), and record the rows as they come.
//!
//! # The config (TOML; `bench/configs/example.toml` shows every key)
//!
//! An OMPL.app problem file (`.cfg`) is a config too: its one problem, `[benchmark]
//! run_count` seeds, `time_limit`, `mem_limit`, and one planner config per `[planner]`
//! instance (the `omplapp` module: `src/omplapp.rs`).
//!
//! | key | meaning |
//! |---|---|
//! | `name` | the benchmark's name (required): the experiment property `benchmark`, and with the problem the key under which runs are recorded |
//! | `description` | free text, kept in each experiment's `setup` |
//! | `runs`, `seed` | `runs` seeds from `seed` on (`seed` defaults to 0): seeds `seed`, `seed + 1`, … |
//! | `seeds` | an explicit list of seeds instead of `runs` / `seed` |
//! | `time_limit` | seconds per run (required, > 0) |
//! | `memory_limit` | MB per run (0 or absent: none): a run whose resident memory grows by more stops (checked every 2048 iterations) and is recorded as `Abort` |
//! | `max_vertices` | vertex limit of the tree or roadmap per run (0 or absent: none; [`cfree::plan::PlanOptions::max_vertices`]) |
//! | `[[problems]]` | `kind` (`"scene"`, the default and for now the only kind), `path` (relative to the config file), `name` (default: the scene's) |
//! | `[[planners]]` | a planner config: `name` (default: OMPL's name of the planner, e.g. `RRTConnect`), `planner` (required), and any of `sampler`, `rng`, `nn`, `validation`, `range`, `resolution`, `goal_bias`, `k`, `radius`, `max_iterations`, `deterministic`, `simplify` (default true); what it leaves out comes from each scene's `[planner]` table |
//!
//! Names are parsed where they enter, with the core's `FromStr` ([`PlannerKind`],
//! [`SamplerKind`], [`EngineKind`], [`NnKind`], [`Validation`]); a bad key or value is one
//! line naming the file, the key and the value (exit status 2), before anything runs.
//!
//! # Runs
//!
//! Problems, then planner configs, then seeds ([`prepare`]'s order); `cfree bench` runs them
//! one at a time on its thread (a timing benchmark must not share the CPU with itself), the
//! Python backends on as many workers as asked, recording the worker count in each
//! experiment's `cpuinfo`. A run already in the database for the same
//! benchmark name, problem, planner config (name and settings) and seed is skipped, so an
//! interrupted benchmark resumes where it stopped; each finished run is committed in its own
//! transaction. `max_vertices` is part of each planner config's settings (another value is
//! another config); a `time_limit` or `memory_limit` other than the one a benchmark's
//! problem was recorded under is refused (rename the benchmark or use another database). A run whose planning fails is recorded with its status (`Invalid start`,
//! `Invalid goal`, or `Crash` for any other error or a panic) and the benchmark goes on.
//! Statuses: `Exact solution` (solved), `Timeout` (no path within the limits), `Abort`
//! (stopped by `memory_limit` or `max_vertices` before a path).
//!
//! `approximate_solution` is always 0: cfree's planners return an exact solution or none.
//! Measured per run: the planner's [`cfree::plan::PlanResult`] statistics; `time` is
//! planning plus simplification (cfree does not time them apart, so there is no
//! `simplification_time` column); `memory` is the peak resident-set growth in MB (Linux:
//! `/proc/self/clear_refs` resets the peak before each run; NULL where that is not
//! possible); clearances are the least clearance over the path's states (OMPL's
//! definition). `solution_*` describe the path as the planner found it and `simplified_*` the
//! path after shortcutting; cfree returns one path, so the segments and clearance of the
//! raw path are known only when `simplify = false`.
//!
//! Cost: the runs themselves, plus per run one SQLite transaction and, with `memory_limit`,
//! one read of `/proc/self/status` every 2048 iterations.

pub mod db;
mod omplapp;

use crate::db::{Db, Experiment, RunRow};
use cfree::nn::NnKind;
use cfree::plan::{PlanOptions, PlanResult, PlannerKind, StopHook, Validation};
use cfree::sample::{EngineKind, SamplerKind};
use cfree::scene::Scene;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// A benchmark error: one line naming the file, key or value and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchError(pub String);

impl std::fmt::Display for BenchError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BenchError {}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct FileConfig {
    name: String,
    description: Option<String>,
    runs: Option<u64>,
    seed: Option<u64>,
    seeds: Option<Vec<u64>>,
    time_limit: f64,
    memory_limit: Option<f64>,
    max_vertices: Option<usize>,
    #[serde(default)]
    problems: Vec<FileProblem>,
    #[serde(default)]
    planners: Vec<FilePlanner>,
}

/// What a problem is; a new kind (an arm) is a new variant here and an
/// arm in `load_problem`.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum ProblemKind {
    /// A scene file ([`Scene::load`]: TOML, or an OMPL.app problem `.cfg`, by extension).
    #[default]
    Scene,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct FileProblem {
    #[serde(default)]
    kind: ProblemKind,
    path: String,
    name: Option<String>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct FilePlanner {
    name: Option<String>,
    planner: String,
    sampler: Option<String>,
    rng: Option<String>,
    nn: Option<String>,
    validation: Option<String>,
    range: Option<f64>,
    resolution: Option<f64>,
    goal_bias: Option<f64>,
    k: Option<usize>,
    radius: Option<f64>,
    max_iterations: Option<usize>,
    deterministic: Option<bool>,
    simplify: Option<bool>,
}

impl ProblemKind {
    /// The kind's name in a config.
    pub fn name(self) -> &'static str {
        match self {
            ProblemKind::Scene => "scene",
        }
    }
}

/// A problem of the benchmark, loaded.
pub struct Problem {
    /// Its name: the `experiments.name` Planner Arena shows.
    pub name: String,
    /// What it is.
    pub kind: ProblemKind,
    /// The file, as resolved against the config's folder.
    pub path: PathBuf,
    /// The scene.
    pub scene: Scene,
}

/// A planner config: a planner and the options it overrides, names parsed.
#[derive(Debug, Clone)]
pub struct PlannerConfig {
    /// The config's name (`plannerConfigs.name` is `geometric_` + it).
    pub name: String,
    pub planner: PlannerKind,
    pub sampler: Option<SamplerKind>,
    pub rng: Option<EngineKind>,
    pub nn: Option<NnKind>,
    pub validation: Option<Validation>,
    pub range: Option<f64>,
    pub resolution: Option<f64>,
    pub goal_bias: Option<f64>,
    pub k: Option<usize>,
    pub radius: Option<f64>,
    pub max_iterations: Option<usize>,
    pub deterministic: Option<bool>,
    pub simplify: bool,
}

impl PlannerConfig {
    /// `key=value` for the planner, every option the config sets and the benchmark's
    /// `max_vertices` (when set), `; `-separated, in a fixed order: `plannerConfigs.settings`,
    /// part of the config's identity on resume.
    pub fn settings(&self, max_vertices: usize) -> String {
        let mut s = vec![format!("planner={}", self.planner)];
        macro_rules! push {
            ($($f:ident),*) => { $( if let Some(v) = &self.$f { s.push(format!("{}={}", stringify!($f), v)); } )* };
        }
        push!(
            sampler,
            rng,
            nn,
            validation,
            range,
            resolution,
            goal_bias,
            k,
            radius,
            max_iterations,
            deterministic
        );
        s.push(format!("simplify={}", self.simplify));
        if max_vertices > 0 {
            s.push(format!("max_vertices={max_vertices}"));
        }
        s.join("; ")
    }

    /// The options of one run on `scene`: the scene's defaults, then this config's, then the
    /// benchmark's limits and the seed.
    pub fn options(&self, scene: &Scene, bench: &Config, seed: u64) -> PlanOptions {
        let mut o = scene.planner.clone();
        o.planner = self.planner;
        macro_rules! set {
            ($($f:ident),*) => { $( if let Some(v) = self.$f { o.$f = v; } )* };
        }
        set!(sampler, rng, nn, validation, range, resolution, k, radius, max_iterations, deterministic);
        if self.goal_bias.is_some() {
            o.goal_bias = self.goal_bias;
        }
        o.simplify = self.simplify;
        o.interpolate = false;
        o.seed = seed;
        o.time_limit = bench.time_limit;
        o.max_vertices = bench.max_vertices;
        o
    }
}

/// A benchmark config, checked and loaded.
pub struct Config {
    /// The file it came from.
    pub file: String,
    pub name: String,
    pub description: String,
    pub seeds: Vec<u64>,
    pub time_limit: f64,
    /// MB; 0 = none.
    pub memory_limit: f64,
    /// 0 = none.
    pub max_vertices: usize,
    pub problems: Vec<Problem>,
    pub planners: Vec<PlannerConfig>,
    /// What the loader chose for the user (a `.cfg`'s defaulted keys, skipped planners):
    /// lines a driver shows before it runs.
    pub notes: Vec<String>,
}

/// OMPL's name of a planner (`geometric_` + this is what OMPL's benchmarks write).
fn ompl_name(p: PlannerKind) -> String {
    match p.name() {
        "rrt" => "RRT".into(),
        "rrtconnect" => "RRTConnect".into(),
        "est" => "EST".into(),
        "prm" => "PRM".into(),
        "lazyprm" => "LazyPRM".into(),
        "rrtstar" => "RRTstar".into(),
        "prmstar" => "PRMstar".into(),
        "informedrrtstar" => "InformedRRTstar".into(),
        other => other.into(),
    }
}

/// A TOML error as one line: the file, the line and column, the message and the line's text
/// (which names the key).
fn toml_error(file: &str, text: &str, e: &toml::de::Error) -> BenchError {
    let msg = e.message().trim().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            let src = text.lines().nth(line - 1).unwrap_or("").trim();
            BenchError(format!("{file}:{line}:{col}: {msg} (in `{src}`)"))
        }
        None => BenchError(format!("{file}: {msg}")),
    }
}

fn bad(file: &str, key: &str, value: impl std::fmt::Display, why: &str) -> BenchError {
    BenchError(format!("{file}: {key} = {value}: {why}"))
}

/// Parses one name with the core's `FromStr`, naming the key on error.
fn name<T: std::str::FromStr<Err = cfree::Error>>(
    file: &str,
    key: &str,
    v: &Option<String>,
) -> Result<Option<T>, BenchError> {
    v.as_ref()
        .map(|s| s.parse::<T>().map_err(|e| bad(file, key, format!("\"{s}\""), &e.to_string())))
        .transpose()
}

/// Reads and checks a benchmark config; problems are loaded (paths relative to its folder).
/// A file ending in `.cfg` is an OMPL.app problem run as OMPL.app's `ompl_benchmark` runs it
/// (its `[benchmark]` and `[planner]` sections; the `omplapp` module's docs give the rules).
pub fn load(file: &str) -> Result<Config, BenchError> {
    if Path::new(file).extension().is_some_and(|e| e.eq_ignore_ascii_case("cfg")) {
        return omplapp::load_cfg(file);
    }
    let text =
        std::fs::read_to_string(file).map_err(|e| BenchError(format!("cannot read config '{file}': {e}")))?;
    let fc: FileConfig = toml::from_str(&text).map_err(|e| toml_error(file, &text, &e))?;
    let dir = Path::new(file).parent().unwrap_or(Path::new("."));
    if fc.name.trim().is_empty() {
        return Err(bad(file, "name", "\"\"", "must not be empty"));
    }
    let seeds: Vec<u64> = match (&fc.seeds, fc.runs, fc.seed) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
            return Err(bad(file, "seeds", "[…]", "give either seeds or runs (and seed), not both"))
        }
        (Some(s), None, None) => s.clone(),
        (None, Some(0), _) => return Err(bad(file, "runs", 0, "must be ≥ 1")),
        (None, Some(n), s) => {
            let s = s.unwrap_or(0);
            (0..n)
                .map(|i| s.checked_add(i).ok_or_else(|| bad(file, "seed", s, "seed + runs overflows")))
                .collect::<Result<_, _>>()?
        }
        (None, None, _) => return Err(BenchError(format!("{file}: runs: missing (or give seeds = [..])"))),
    };
    if seeds.is_empty() {
        return Err(bad(file, "seeds", "[]", "must name at least one seed"));
    }
    if let Some(s) = seeds.iter().find(|&&s| s > i64::MAX as u64) {
        return Err(bad(file, "seeds", s, "must be ≤ 2^63 − 1 (the database stores them as INTEGER)"));
    }
    let mut uniq = seeds.clone();
    uniq.sort_unstable();
    uniq.dedup();
    if uniq.len() != seeds.len() {
        return Err(bad(file, "seeds", format!("{seeds:?}"), "must not repeat a seed"));
    }
    if !(fc.time_limit.is_finite() && fc.time_limit > 0.0) {
        return Err(bad(file, "time_limit", fc.time_limit, "must be finite and > 0 seconds"));
    }
    let memory_limit = fc.memory_limit.unwrap_or(0.0);
    if !(memory_limit.is_finite() && memory_limit >= 0.0) {
        return Err(bad(file, "memory_limit", memory_limit, "must be finite and ≥ 0 MB (0 = none)"));
    }
    if fc.problems.is_empty() {
        return Err(BenchError(format!("{file}: problems: missing (add a [[problems]] table)")));
    }
    if fc.planners.is_empty() {
        return Err(BenchError(format!("{file}: planners: missing (add a [[planners]] table)")));
    }
    let mut problems: Vec<Problem> = Vec::new();
    for (i, p) in fc.problems.iter().enumerate() {
        let prob = load_problem(file, i, p, dir)?;
        if problems.iter().any(|q| q.name == prob.name) {
            return Err(bad(
                file,
                &format!("problems[{i}].name"),
                format!("\"{}\"", prob.name),
                "two problems have this name",
            ));
        }
        problems.push(prob);
    }
    let mut planners: Vec<PlannerConfig> = Vec::new();
    for (i, p) in fc.planners.iter().enumerate() {
        let key = |k: &str| format!("planners[{i}].{k}");
        let planner: PlannerKind = p.planner.parse().map_err(|e: cfree::Error| {
            bad(file, &key("planner"), format!("\"{}\"", p.planner), &e.to_string())
        })?;
        let check = |k: &str, v: Option<f64>, ok: fn(f64) -> bool, why: &str| match v {
            Some(x) if !ok(x) => Err(bad(file, &key(k), x, why)),
            _ => Ok(()),
        };
        check(
            "range",
            p.range,
            |x| x.is_finite() && x >= 0.0,
            "must be finite and ≥ 0 (0 = 20% of the extent)",
        )?;
        check(
            "resolution",
            p.resolution,
            |x| x > 0.0 && x <= 1.0,
            "must be in (0, 1], a fraction of the extent",
        )?;
        check("goal_bias", p.goal_bias, |x| (0.0..=1.0).contains(&x), "must be a probability in [0, 1]")?;
        check("radius", p.radius, |x| x.is_finite() && x >= 0.0, "must be finite and ≥ 0 (0 = k nearest)")?;
        if p.max_iterations == Some(0) {
            return Err(bad(file, &key("max_iterations"), 0, "must be ≥ 1"));
        }
        let cfg = PlannerConfig {
            name: p.name.clone().unwrap_or_else(|| ompl_name(planner)),
            planner,
            sampler: name(file, &key("sampler"), &p.sampler)?,
            rng: name(file, &key("rng"), &p.rng)?,
            nn: name(file, &key("nn"), &p.nn)?,
            validation: name(file, &key("validation"), &p.validation)?,
            range: p.range,
            resolution: p.resolution,
            goal_bias: p.goal_bias,
            k: p.k,
            radius: p.radius,
            max_iterations: p.max_iterations,
            deterministic: p.deterministic,
            simplify: p.simplify.unwrap_or(true),
        };
        if cfg.name.trim().is_empty() {
            return Err(bad(file, &key("name"), "\"\"", "must not be empty"));
        }
        if planners.iter().any(|q| q.name == cfg.name) {
            return Err(bad(
                file,
                &key("name"),
                format!("\"{}\"", cfg.name),
                "two planner configs have this name (Planner Arena would merge them): name each one",
            ));
        }
        planners.push(cfg);
    }
    Ok(Config {
        file: file.to_string(),
        name: fc.name,
        description: fc.description.unwrap_or_default(),
        seeds,
        time_limit: fc.time_limit,
        memory_limit,
        max_vertices: fc.max_vertices.unwrap_or(0),
        problems,
        planners,
        notes: vec![],
    })
}

/// Loads problem `i` of the config.
fn load_problem(file: &str, i: usize, p: &FileProblem, dir: &Path) -> Result<Problem, BenchError> {
    let path = dir.join(&p.path);
    match p.kind {
        ProblemKind::Scene => {
            let scene = Scene::load(&path).map_err(|e| {
                bad(file, &format!("problems[{i}].path"), format!("\"{}\"", p.path), &e.to_string())
            })?;
            if scene.kino.is_some() {
                return Err(bad(
                    file,
                    &format!("problems[{i}].path"),
                    format!("\"{}\"", p.path),
                    "is a kinodynamic scene; cfree bench runs geometric scenes only for now",
                ));
            }
            Ok(Problem {
                name: p.name.clone().unwrap_or_else(|| scene.name.clone()),
                kind: p.kind,
                path,
                scene,
            })
        }
    }
}

/// A `/proc/self/status` field in kB (Linux; `None` elsewhere).
fn proc_status_kb(field: &str) -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with(field))?;
    line[field.len()..].trim().trim_end_matches("kB").trim().parse().ok()
}

/// Resets the peak resident set size to the current one (Linux ≥ 4.0); whether it worked.
fn reset_peak_rss() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// Iterations of the planner between two memory checks: [`StopHook`]s are asked every
/// [`cfree::plan::STOP_POLL_ITERATIONS`], the memory is read every this many.
const MEMORY_POLL_ITERATIONS: usize = 2048;

/// Runs one (problem, config, seed) and measures it: the row to record, and the error
/// message of a run that failed (its row then has the failure's status). Never panics: a
/// panic in planning is caught and recorded as `Crash`.
pub fn run_one(
    problem: &Problem,
    cfg: &PlannerConfig,
    bench: &Config,
    seed: u64,
) -> (RunRow, Option<String>) {
    let mut o = cfg.options(&problem.scene, bench, seed);
    let base_kb = proc_status_kb("VmRSS:");
    let peak_ok = reset_peak_rss();
    let memory_stop = Arc::new(AtomicBool::new(false));
    if bench.memory_limit > 0.0 {
        if let Some(base) = base_kb {
            let limit_kb = (bench.memory_limit * 1024.0) as u64;
            let (calls, fired) = (AtomicUsize::new(0), memory_stop.clone());
            let every = (MEMORY_POLL_ITERATIONS / cfree::plan::STOP_POLL_ITERATIONS).max(1);
            o.stop = Some(StopHook::new(move || {
                if calls.fetch_add(1, Ordering::Relaxed) % every != every - 1 {
                    return false;
                }
                let over = proc_status_kb("VmRSS:").is_some_and(|kb| kb.saturating_sub(base) > limit_kb);
                if over {
                    fired.store(true, Ordering::Relaxed);
                }
                over
            }));
        }
    }
    let t0 = Instant::now();
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| problem.scene.plan(&o)));
    let elapsed = t0.elapsed().as_secs_f64();
    let memory = match (peak_ok, base_kb, proc_status_kb("VmHWM:")) {
        (true, Some(base), Some(peak)) => Some(peak.saturating_sub(base) as f64 / 1024.0),
        _ => None,
    };
    let mut row = RunRow {
        time: elapsed,
        memory,
        seed: seed as i64,
        sampler: o.sampler.name().into(),
        engine: o.rng.name().into(),
        validation: o.validation.name().into(),
        ..Default::default()
    };
    match outcome {
        Ok(Ok(r)) => {
            fill(&mut row, problem, &o, &r, memory_stop.load(Ordering::Relaxed));
            (row, None)
        }
        Ok(Err(e)) => {
            let s = &problem.scene;
            row.status = if !s.is_valid(&s.start) {
                db::INVALID_START
            } else if !s.is_valid(&s.goal) {
                db::INVALID_GOAL
            } else {
                db::CRASH
            };
            (row, Some(e.to_string()))
        }
        Err(panic) => {
            row.status = db::CRASH;
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "a panic".into());
            (row, Some(format!("panicked: {msg}")))
        }
    }
}

/// The least clearance over a path's states (OMPL's `PathGeometric::clearance`).
fn path_clearance(scene: &Scene, r: &PlanResult) -> Option<f64> {
    let states = r.states();
    if states.is_empty() {
        return None;
    }
    Some(states.iter().map(|q| scene.clearance(q, f64::INFINITY)).fold(f64::INFINITY, f64::min))
}

/// The row of a run that returned a result.
fn fill(row: &mut RunRow, problem: &Problem, o: &PlanOptions, r: &PlanResult, memory_stop: bool) {
    row.time = r.time;
    row.solved = r.solved;
    row.status = if r.solved {
        db::EXACT_SOLUTION
    } else if memory_stop || r.vertex_limit_reached {
        db::ABORT
    } else {
        db::TIMEOUT
    };
    row.validation = r.validation.name().into();
    row.graph_states = Some(r.vertices as i64);
    row.graph_motions = Some(r.data.edges.len() as i64);
    row.iterations = Some(r.iterations as i64);
    row.collision_checks = Some(r.checks as i64);
    row.nn_queries = Some(r.nn_queries as i64);
    if r.solved {
        row.solution_length = Some(r.raw_length);
        let segments = Some(r.states().len().saturating_sub(1) as i64);
        let clearance = path_clearance(&problem.scene, r);
        if o.simplify {
            row.simplified_solution_length = Some(r.length);
            row.simplified_solution_segments = segments;
            row.simplified_solution_clearance = clearance;
        } else {
            row.solution_segments = segments;
            row.solution_clearance = clearance;
        }
    }
}

/// The machine's name.
fn hostname() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}

/// The CPU's model, the logical CPU count and the number of benchmark workers.
fn cpuinfo(workers: usize) -> String {
    let model = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    let n = std::thread::available_parallelism().map_or(1, |n| n.get());
    let w =
        if workers == 1 { "1 benchmark worker".to_string() } else { format!("{workers} benchmark workers") };
    format!("{model}; {n} logical CPUs; {w}")
}

/// Now, UTC, as `YYYY-MM-DD HH:MM:SS` (SQLite's DATETIME text).
fn utc_now() -> String {
    utc(std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs()))
}

/// `secs` after the Unix epoch, UTC, as `YYYY-MM-DD HH:MM:SS`.
fn utc(secs: u64) -> String {
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    // Howard Hinnant's civil_from_days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02}", rem / 3600, rem / 60 % 60, rem % 60)
}

/// One run still to do: indices into the config's problems and planners, the seed, and the
/// database ids its row is recorded under.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Job {
    pub problem: usize,
    pub planner: usize,
    pub seed: u64,
    /// `experiments.id` of the problem.
    pub experiment: i64,
    /// `plannerConfigs.id` of the planner config.
    pub planner_id: i64,
}

/// What [`prepare`] found: the jobs to run, in order, the runs already recorded, and every
/// (problem, planner config, experiment id, planner id) of the config.
#[derive(Debug, Clone, Default)]
pub struct Prepared {
    pub jobs: Vec<Job>,
    pub skipped: usize,
    pub pairs: Vec<(usize, usize, i64, i64)>,
}

/// Registers the config's experiments and planner configs in `db` (the experiments say that
/// `workers` run at once) and lists the runs it does not hold yet: problems, then planner
/// configs, then seeds.
pub fn prepare(bench: &Config, db: &Db, workers: usize) -> Result<Prepared, BenchError> {
    let date = utc_now();
    let (host, cpu) = (hostname(), cpuinfo(workers.max(1)));
    let version = format!("cfree {}", env!("CARGO_PKG_VERSION"));
    let mut out = Prepared::default();
    for (pi, p) in bench.problems.iter().enumerate() {
        let setup = format!(
            "benchmark: {} ({})\nproblem: {} ({}: {})\n{}\n{}",
            bench.name,
            bench.file,
            p.name,
            p.kind.name(),
            p.path.display(),
            p.scene.description,
            bench.description
        );
        let e = Experiment {
            name: p.name.clone(),
            benchmark: bench.name.clone(),
            timelimit: bench.time_limit,
            memorylimit: bench.memory_limit,
            runcount: bench.seeds.len() as i64,
            version: version.clone(),
            hostname: host.clone(),
            cpuinfo: format!("{cpu}\n"),
            date: date.clone(),
            seed: bench.seeds[0].to_string(),
            // OMPL's multi-line values end with a newline.
            setup: format!("{}\n", setup.trim_end()),
        };
        let eid = db.experiment(&e)?;
        for (ci, c) in bench.planners.iter().enumerate() {
            let pid = db.planner_config(&format!("geometric_{}", c.name), &c.settings(bench.max_vertices))?;
            let done = db.recorded_seeds(eid, pid)?;
            for &seed in &bench.seeds {
                if done.contains(&(seed as i64)) {
                    out.skipped += 1;
                } else {
                    out.jobs.push(Job { problem: pi, planner: ci, seed, experiment: eid, planner_id: pid });
                }
            }
            out.pairs.push((pi, ci, eid, pid));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(dir: &Path) -> String {
        let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
        let text = format!(
            "name = \"t\"\nruns = 2\ntime_limit = 5.0\n[[problems]]\npath = \"{}\"\n\
             [[planners]]\nplanner = \"rrtconnect\"\nvalidation = \"discrete\"\n[[planners]]\nplanner = \"RRT\"\nname = \"rrt\"\n",
            scenes.join("narrow_passage.toml").display()
        );
        let file = dir.join("t.toml");
        std::fs::write(&file, text).unwrap();
        file.display().to_string()
    }

    #[test]
    fn prepare_lists_what_the_database_lacks_and_run_one_fills_it() {
        let dir = std::env::temp_dir().join(format!("cfree-bench-prepare-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bench = load(&config(&dir)).unwrap();
        assert_eq!(bench.planners[0].name, "RRTConnect");
        let db_path = dir.join("t.db").display().to_string();
        let mut db = Db::open(&db_path).unwrap();
        let p = prepare(&bench, &db, 3).unwrap();
        assert_eq!((p.jobs.len(), p.skipped, p.pairs.len()), (4, 0, 2));
        let order: Vec<(usize, u64)> = p.jobs.iter().map(|j| (j.planner, j.seed)).collect();
        assert_eq!(order, [(0, 0), (0, 1), (1, 0), (1, 1)]);
        let j = p.jobs[1];
        let (row, err) = run_one(&bench.problems[j.problem], &bench.planners[j.planner], &bench, j.seed);
        assert_eq!(err, None);
        assert!(row.solved && row.status == db::EXACT_SOLUTION && row.seed == 1);
        assert!(db.record(j.experiment, j.planner_id, &row, row.time).unwrap());
        assert!(!db.record(j.experiment, j.planner_id, &row, row.time).unwrap(), "recorded once");
        let again = prepare(&bench, &db, 1).unwrap();
        assert_eq!((again.jobs.len(), again.skipped), (3, 1));
        assert!(!again.jobs.contains(&j));
        let cpu: String = rusqlite::Connection::open(&db_path)
            .unwrap()
            .query_row("SELECT cpuinfo FROM experiments", [], |r| r.get(0))
            .unwrap();
        assert!(cpu.contains("; 1 benchmark worker"), "{cpu}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn utc_dates_are_the_civil_calendar() {
        assert_eq!(super::utc(0), "1970-01-01 00:00:00");
        assert_eq!(super::utc(951_782_400 + 3_661), "2000-02-29 01:01:01");
        assert_eq!(super::utc(1_700_000_000), "2023-11-14 22:13:20");
        assert_eq!(super::utc_now().len(), 19);
    }
}
