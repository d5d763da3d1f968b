//! `cfree bench CONFIG.toml --db out.db [--log DIR]`: runs every (problem, planner config,
//! seed) of a benchmark config ([`cfree_bench`], whose docs give the config's keys and the
//! database) one at a time on this thread with a progress bar, and prints one line per
//! (problem, planner config). `--log` also writes each problem's runs as an OMPL benchmark
//! log (`DIR/<benchmark>.<problem>.log`).
//!
//! `cfree bench report DB --html report.html [--png DIR]` draws a database: it runs
//! `python3 -m cfree.bench report` (the plots are matplotlib's, from the Python package:
//! one implementation, see `python/cfree/bench.py`); `CFREE_PYTHON` names another interpreter.
//!
//! `cfree bench mbm --robot panda` plans MotionBenchMaker's problems (`bench_mbm.rs`).
//!
//! Cost: the runs; the bar redraws at most every 0.1 s and is hidden when stderr is not a
//! terminal.

use crate::CliError;
use cfree_bench::db::Db;
use clap::{Args, Subcommand};
use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;

/// Options of `cfree bench`.
#[derive(Args, Debug, Clone)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub command: Option<BenchCommand>,
    /// The benchmark config (TOML; see bench/configs/example.toml), or an OMPL.app problem
    /// `.cfg` run as `ompl_benchmark` runs it (its [benchmark] and [planner] sections).
    #[arg(required = true)]
    pub config: Option<String>,
    /// The SQLite database to write (created if missing; runs already in it are skipped).
    #[arg(long, required = true)]
    pub db: Option<String>,
    /// Also write each problem's runs as an OMPL benchmark log, DIR/<benchmark>.<problem>.log
    /// (what `ompl_benchmark_statistics.py` reads).
    #[arg(long, value_name = "DIR")]
    pub log: Option<String>,
}

/// `cfree bench`'s subcommands.
#[derive(Subcommand, Debug, Clone)]
pub enum BenchCommand {
    /// Plots and statistics of a benchmark database (time distributions, success against
    /// time, path length; medians with bootstrap intervals), drawn by the Python package.
    Report(ReportArgs),
    /// MotionBenchMaker's problems for panda, ur5 or fetch, planned on the sphere model
    /// (VAMP's settings); prints valid / solved / total and the planning and simplification
    /// times, as VAMP's evaluation does.
    Mbm(crate::bench_mbm::MbmArgs),
}

/// Options of `cfree bench report`.
#[derive(Args, Debug, Clone)]
pub struct ReportArgs {
    /// The database (`cfree bench --db`, or one OMPL's statistics script wrote).
    pub db: String,
    /// Write one self-contained HTML page (plots inline; opens offline).
    #[arg(long)]
    pub html: Option<String>,
    /// Write one PNG per figure into DIR.
    #[arg(long, value_name = "DIR")]
    pub png: Option<String>,
    /// A run column to draw as box plots (repeatable; default: time, path length, graph states).
    #[arg(long = "attribute", value_name = "COLUMN")]
    pub attributes: Vec<String>,
}

fn progress_bar(n: u64) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let style = indicatif::ProgressStyle::with_template("{bar:24} {pos}/{len} runs · {msg} · ETA {eta}")
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    indicatif::ProgressBar::new(n).with_style(style)
}

/// `cfree bench`: a run, or a subcommand.
pub fn run(a: BenchArgs) -> Result<(), CliError> {
    match (&a.command, &a.config, &a.db) {
        (Some(BenchCommand::Report(r)), _, _) => report(r),
        (Some(BenchCommand::Mbm(m)), _, _) => crate::bench_mbm::run(m),
        (None, Some(config), Some(db)) => run_config(config, db, a.log.as_deref()),
        _ => Err(CliError("cfree bench: give CONFIG and --db FILE (or `cfree bench report DB`)".into())),
    }
}

/// `cfree bench report`: hands the work to the Python package.
fn report(r: &ReportArgs) -> Result<(), CliError> {
    if r.html.is_none() && r.png.is_none() {
        return Err(CliError("cfree bench report: give --html FILE and/or --png DIR".into()));
    }
    if !Path::new(&r.db).is_file() {
        return Err(CliError(format!("cfree bench report: db '{}': no such file", r.db)));
    }
    let python = std::env::var("CFREE_PYTHON").unwrap_or_else(|_| "python3".into());
    let mut cmd = std::process::Command::new(&python);
    cmd.args(["-m", "cfree.bench", "report", &r.db]);
    if let Some(h) = &r.html {
        cmd.args(["--html", h]);
    }
    if let Some(p) = &r.png {
        cmd.args(["--png", p]);
    }
    for a in &r.attributes {
        cmd.args(["--attribute", a]);
    }
    let out = cmd.output().map_err(|e| {
        CliError(format!(
            "cfree bench report: cannot run Python '{python}' ({e}); the report is drawn by the cfree \
             Python package (pip install cfree matplotlib), CFREE_PYTHON names the interpreter"
        ))
    })?;
    print!("{}", String::from_utf8_lossy(&out.stdout));
    if out.status.success() {
        return Ok(());
    }
    let err = String::from_utf8_lossy(&out.stderr);
    let last = err.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("").trim();
    let last = last.strip_prefix("error: ").unwrap_or(last);
    if err.contains("No module named 'cfree") || err.contains("No module named cfree") {
        return Err(CliError(format!(
            "cfree bench report: Python '{python}' has no cfree package ({last}): pip install cfree \
             matplotlib there, or set CFREE_PYTHON to a Python that has them"
        )));
    }
    Err(CliError(format!("cfree bench report: {last}")))
}

/// Runs the benchmark; prints one line per (problem, planner config) and a total.
fn run_config(config: &str, db_path: &str, log: Option<&str>) -> Result<(), CliError> {
    let bench = cfree_bench::load(config)?;
    for n in &bench.notes {
        eprintln!("note: {n}");
    }
    if let Some(dir) = log {
        std::fs::create_dir_all(dir).map_err(|e| CliError(format!("--log: cannot create '{dir}': {e}")))?;
    }
    let mut db = Db::open(db_path)?;
    let prepared = cfree_bench::prepare(&bench, &db, 1)?;
    let mut skipped = prepared.skipped;
    let bar = progress_bar(prepared.jobs.len() as u64);
    let (mut unsolved, mut errors, mut ran) = (0usize, 0usize, 0usize);
    let mut first_error: Option<String> = None;
    bar.set_message("failed: 0 unsolved, 0 errors");
    let t0 = Instant::now();
    for job in &prepared.jobs {
        let (p, c) = (&bench.problems[job.problem], &bench.planners[job.planner]);
        let t = Instant::now();
        let (row, err) = cfree_bench::run_one(p, c, &bench, job.seed);
        if let Some(e) = err {
            errors += 1;
            first_error.get_or_insert_with(|| format!("{} / {} / seed {}: {e}", p.name, c.name, job.seed));
        } else if !row.solved {
            unsolved += 1;
        }
        if db.record(job.experiment, job.planner_id, &row, t.elapsed().as_secs_f64())? {
            ran += 1;
        } else {
            skipped += 1;
        }
        bar.inc(1);
        bar.set_message(format!("failed: {unsolved} unsolved, {errors} errors"));
    }
    bar.finish_and_clear();
    for &(pi, ci, eid, pid) in &prepared.pairs {
        let (n, solved, median) = db.summary(eid, pid)?;
        let median = median.map_or("-".into(), |m| format!("{:.3} ms", m * 1e3));
        println!(
            "{}  {}  {n} runs, solved {solved}/{n}, median time {median}",
            bench.problems[pi].name, bench.planners[ci].name
        );
    }
    println!(
        "{}: {ran} runs in {:.2} s ({skipped} already recorded, skipped; {unsolved} unsolved, {errors} errors) → {db_path}",
        bench.name,
        t0.elapsed().as_secs_f64(),
    );
    if let Some(dir) = log {
        let mut seen = std::collections::HashSet::new();
        for &(pi, _, eid, _) in &prepared.pairs {
            if seen.insert(eid) {
                let file = Path::new(dir)
                    .join(format!("{}.{}.log", bench.name, bench.problems[pi].name).replace(['/', ' '], "_"));
                std::fs::write(&file, db.ompl_log(eid)?)
                    .map_err(|e| CliError(format!("--log: cannot write '{}': {e}", file.display())))?;
            }
        }
    }
    if let Some(e) = first_error {
        eprintln!("warning: {errors} runs failed and are recorded with their status; the first: {e}");
    }
    Ok(())
}
