//! `cfree bench CONFIG.toml --db out.db [--log DIR]`: runs every (problem, planner config,
//! seed) of a benchmark config and records each run in a Planner Arena database
//! ([`crate::bench_db`]); `--log` also writes each problem's runs as an OMPL benchmark log
//! (`DIR/<benchmark>.<problem>.log`, which `ompl_benchmark_statistics.py` reads into the same
//! rows).
//!
//! # The config (TOML; `bench/configs/example.toml` shows every key)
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
//! Problems, then planner configs, then seeds, one at a time on this thread (a timing
//! benchmark must not share the CPU with itself). A run already in the database for the same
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

use crate::bench_db::{self, Db, Experiment, RunRow};
use crate::CliError;
use cfree::nn::NnKind;
use cfree::plan::{PlanOptions, PlanResult, PlannerKind, StopHook, Validation};
use cfree::sample::{EngineKind, SamplerKind};
use cfree::scene::Scene;
use clap::Args;
use serde::Deserialize;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Options of `cfree bench`.
#[derive(Args, Debug, Clone)]
pub struct BenchArgs {
    /// The benchmark config (TOML; see bench/configs/example.toml).
    pub config: String,
    /// The SQLite database to write (created if missing; runs already in it are skipped).
    #[arg(long)]
    pub db: String,
    /// Also write each problem's runs as an OMPL benchmark log, DIR/<benchmark>.<problem>.log
    /// (what `ompl_benchmark_statistics.py` reads).
    #[arg(long, value_name = "DIR")]
    pub log: Option<String>,
}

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
/// arm in [`load_problem`].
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
        other => other.into(),
    }
}

/// A TOML error as one line: the file, the line and column, the message and the line's text
/// (which names the key).
fn toml_error(file: &str, text: &str, e: &toml::de::Error) -> CliError {
    let msg = e.message().trim().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            let src = text.lines().nth(line - 1).unwrap_or("").trim();
            CliError(format!("{file}:{line}:{col}: {msg} (in `{src}`)"))
        }
        None => CliError(format!("{file}: {msg}")),
    }
}

fn bad(file: &str, key: &str, value: impl std::fmt::Display, why: &str) -> CliError {
    CliError(format!("{file}: {key} = {value}: {why}"))
}

/// Parses one name with the core's `FromStr`, naming the key on error.
fn name<T: std::str::FromStr<Err = cfree::Error>>(
    file: &str,
    key: &str,
    v: &Option<String>,
) -> Result<Option<T>, CliError> {
    v.as_ref()
        .map(|s| s.parse::<T>().map_err(|e| bad(file, key, format!("\"{s}\""), &e.to_string())))
        .transpose()
}

/// Reads and checks a benchmark config; problems are loaded (paths relative to its folder).
pub fn load(file: &str) -> Result<Config, CliError> {
    let text =
        std::fs::read_to_string(file).map_err(|e| CliError(format!("cannot read config '{file}': {e}")))?;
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
        (None, None, _) => return Err(CliError(format!("{file}: runs: missing (or give seeds = [..])"))),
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
        return Err(CliError(format!("{file}: problems: missing (add a [[problems]] table)")));
    }
    if fc.planners.is_empty() {
        return Err(CliError(format!("{file}: planners: missing (add a [[planners]] table)")));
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
    })
}

/// Loads problem `i` of the config.
fn load_problem(file: &str, i: usize, p: &FileProblem, dir: &Path) -> Result<Problem, CliError> {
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

/// Runs one (problem, config, seed) and measures it.
fn run_one(problem: &Problem, cfg: &PlannerConfig, bench: &Config, seed: u64) -> (RunRow, Option<String>) {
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
                bench_db::INVALID_START
            } else if !s.is_valid(&s.goal) {
                bench_db::INVALID_GOAL
            } else {
                bench_db::CRASH
            };
            (row, Some(e.to_string()))
        }
        Err(panic) => {
            row.status = bench_db::CRASH;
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
        bench_db::EXACT_SOLUTION
    } else if memory_stop || r.vertex_limit_reached {
        bench_db::ABORT
    } else {
        bench_db::TIMEOUT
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

/// The CPU's model and the logical CPU count.
fn cpuinfo() -> String {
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
    format!("{model}; {n} logical CPUs; 1 benchmark worker")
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

fn progress_bar(n: u64) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let style = indicatif::ProgressStyle::with_template("{bar:24} {pos}/{len} runs · {msg} · ETA {eta}")
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    indicatif::ProgressBar::new(n).with_style(style)
}

/// Runs the benchmark; prints one line per (problem, planner config) and a total.
pub fn run(a: BenchArgs) -> Result<(), CliError> {
    let bench = load(&a.config)?;
    if let Some(dir) = &a.log {
        std::fs::create_dir_all(dir).map_err(|e| CliError(format!("--log: cannot create '{dir}': {e}")))?;
    }
    let mut db = Db::open(&a.db)?;
    let date = utc_now();
    let (host, cpu) = (hostname(), cpuinfo());
    let version = format!("cfree {}", env!("CARGO_PKG_VERSION"));
    // Every (experiment id, planner id, seeds to run), before anything runs.
    let mut plan = Vec::new();
    let mut skipped = 0usize;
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
            let todo: Vec<u64> =
                bench.seeds.iter().copied().filter(|s| !done.contains(&(*s as i64))).collect();
            skipped += bench.seeds.len() - todo.len();
            plan.push((pi, ci, eid, pid, todo));
        }
    }
    let total: usize = plan.iter().map(|p| p.4.len()).sum();
    let bar = progress_bar(total as u64);
    let (mut unsolved, mut errors, mut ran) = (0usize, 0usize, 0usize);
    let mut first_error: Option<String> = None;
    bar.set_message("failed: 0 unsolved, 0 errors");
    let t0 = Instant::now();
    for (pi, ci, eid, pid, todo) in &plan {
        let (p, c) = (&bench.problems[*pi], &bench.planners[*ci]);
        for &seed in todo {
            let t = Instant::now();
            let (row, err) = run_one(p, c, &bench, seed);
            if let Some(e) = err {
                errors += 1;
                first_error.get_or_insert_with(|| format!("{} / {} / seed {seed}: {e}", p.name, c.name));
            } else if !row.solved {
                unsolved += 1;
            }
            if db.record(*eid, *pid, &row, t.elapsed().as_secs_f64())? {
                ran += 1;
            } else {
                skipped += 1;
            }
            bar.inc(1);
            bar.set_message(format!("failed: {unsolved} unsolved, {errors} errors"));
        }
    }
    bar.finish_and_clear();
    for (pi, ci, eid, pid, _) in &plan {
        let (n, solved, median) = db.summary(*eid, *pid)?;
        let median = median.map_or("-".into(), |m| format!("{:.3} ms", m * 1e3));
        println!(
            "{}  {}  {n} runs, solved {solved}/{n}, median time {median}",
            bench.problems[*pi].name, bench.planners[*ci].name
        );
    }
    println!(
        "{}: {ran} runs in {:.2} s ({skipped} already recorded, skipped; {unsolved} unsolved, {errors} errors) → {}",
        bench.name,
        t0.elapsed().as_secs_f64(),
        a.db
    );
    if let Some(dir) = &a.log {
        let mut seen = std::collections::HashSet::new();
        for (pi, _, eid, _, _) in &plan {
            if seen.insert(*eid) {
                let file = Path::new(dir).join(
                    format!("{}.{}.log", bench.name, bench.problems[*pi].name).replace(['/', ' '], "_"),
                );
                std::fs::write(&file, db.ompl_log(*eid)?)
                    .map_err(|e| CliError(format!("--log: cannot write '{}': {e}", file.display())))?;
            }
        }
    }
    if let Some(e) = first_error {
        eprintln!("warning: {errors} runs failed and are recorded with their status; the first: {e}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn utc_dates_are_the_civil_calendar() {
        assert_eq!(super::utc(0), "1970-01-01 00:00:00");
        assert_eq!(super::utc(951_782_400 + 3_661), "2000-02-29 01:01:01");
        assert_eq!(super::utc(1_700_000_000), "2023-11-14 22:13:20");
        assert_eq!(super::utc_now().len(), 19);
    }
}
