//! `cfree bench mbm --robot panda|ur5|fetch [--set NAME]... [--limit N] [--data DIR]
//! [--validation certified|discrete|both] [--time-limit S]`: plans MotionBenchMaker's problems
//! (`<data>/<robot>/problems.tar.bz2`, unpacked with `tar` into a temporary folder) with
//! RRT-Connect (or `--planner`) on the robot's sphere model, VAMP's settings (range 1.0, 1.5
//! for the UR5, 1,000,000 iterations, no time limit), motions discrete (the default: checked
//! every 1/32 rad, as VAMP checks them, so the times compare with VAMP's) or certified (every
//! state proven free; `cfree plan`'s default for arm scenes), and prints what VAMP's
//! evaluation script prints: valid / solved / total, median and mean planning time and
//! simplification time; plus the 95th percentile, the clearance queries per plan (certified)
//! and how many returned paths (raw and simplified) have a motion in collision at a re-check
//! every 1/1024 rad (`cfree plan` falls back to the raw path when the simplified one fails it).
//! `--validation both` plans every problem both ways, one after the other (so a loaded
//! machine slows both alike), and prints a block per mode and the ratio of the medians.
//!
//! Planning time is the wall time of the planner on the raw path (start and goal checks,
//! planning, the re-check of every returned motion); simplification time is the same plan
//! with simplification (same seed: the same search) less that time. A problem is valid when
//! its start and goal are free. Cost: two plans per valid problem and mode; the bar redraws at
//! most every 0.1 s and is hidden when stderr is not a terminal.

use crate::CliError;
use cfree::plan::{PlanOptions, PlannerKind, Validation};
use cfree::scene::{RobotFiles, Scene, MBM_ROBOTS};
use clap::Args;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

/// MotionBenchMaker's problem sets, in VAMP's order.
pub const MBM_SETS: [&str; 7] =
    ["table_pick", "table_under_pick", "box", "bookshelf_small", "bookshelf_tall", "bookshelf_thin", "cage"];

/// Options of `cfree bench mbm`.
#[derive(Args, Debug, Clone)]
pub struct MbmArgs {
    /// panda, ur5 or fetch.
    #[arg(long)]
    pub robot: String,
    /// A problem set (repeatable; default: all seven): table_pick, table_under_pick, box,
    /// bookshelf_small, bookshelf_tall, bookshelf_thin, cage.
    #[arg(long = "set", value_name = "NAME")]
    pub sets: Vec<String>,
    /// Problems per set (the first N of 100).
    #[arg(long, default_value_t = 100)]
    pub limit: usize,
    /// The robot data folder (default: $CFREE_ROBOT_DATA, else ../shared/data/robots).
    #[arg(long, value_name = "DIR")]
    pub data: Option<String>,
    /// The planner (default rrtconnect, VAMP's).
    #[arg(long, default_value = "rrtconnect")]
    pub planner: String,
    /// Seed of every plan.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Seconds per plan (default: none, VAMP's setting; a plan out of time is not solved).
    #[arg(long, default_value_t = f64::INFINITY)]
    pub time_limit: f64,
    /// Motion validation: discrete (states every 1/32 rad, VAMP's: the default, comparable
    /// with VAMP's times), certified (every state proven free) or both (each problem both
    /// ways, interleaved).
    #[arg(long, default_value = "discrete")]
    pub validation: String,
}

/// What one validation mode collects over the problems.
#[derive(Default)]
struct Tally {
    solved: usize,
    bad_raw: usize,
    bad_paths: usize,
    plan_t: Vec<f64>,
    simp_t: Vec<f64>,
    queries: Vec<f64>,
}

/// A temporary folder removed when dropped.
struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn stats(v: &mut [f64]) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    let mean = if v.is_empty() { f64::NAN } else { v.iter().sum::<f64>() / v.len() as f64 };
    (percentile(v, 0.5), mean, percentile(v, 0.95))
}

/// Runs `cfree bench mbm`.
pub fn run(a: &MbmArgs) -> Result<(), CliError> {
    if !MBM_ROBOTS.contains(&a.robot.as_str()) {
        return Err(CliError(format!("--robot: '{}' is not one of {}", a.robot, MBM_ROBOTS.join(", "))));
    }
    let sets: Vec<&str> =
        if a.sets.is_empty() { MBM_SETS.to_vec() } else { a.sets.iter().map(String::as_str).collect() };
    if let Some(s) = sets.iter().find(|s| !MBM_SETS.contains(s)) {
        return Err(CliError(format!("--set: '{s}' is not one of {}", MBM_SETS.join(", "))));
    }
    let planner: PlannerKind = a.planner.parse()?;
    let modes: Vec<Validation> = match a.validation.as_str() {
        "both" => vec![Validation::Discrete, Validation::Certified],
        v => vec![v.parse().map_err(|e: cfree::Error| {
            CliError(format!("--validation: {e} (or 'both': each problem both ways)"))
        })?],
    };
    let data = a.data.as_ref().map(PathBuf::from).unwrap_or_else(cfree::scene::robot_data_dir);
    let archive = data.join(&a.robot).join("problems.tar.bz2");
    if !archive.is_file() {
        return Err(CliError(format!(
            "--data: {} not found (give --data DIR or set {})",
            archive.display(),
            cfree::scene::ROBOT_DATA_ENV
        )));
    }
    let files = RobotFiles::named(&a.robot, &data);
    let robot = files.load()?; // a missing or bad model is named once, before unpacking
    let tmp =
        TempDir(std::env::temp_dir().join(format!("cfree-bench-mbm-{}-{}", a.robot, std::process::id())));
    std::fs::create_dir_all(&tmp.0)
        .map_err(|e| CliError(format!("cannot create {}: {e}", tmp.0.display())))?;
    let mut tar = std::process::Command::new("tar");
    tar.arg("xjf").arg(&archive).arg("-C").arg(&tmp.0);
    for s in &sets {
        tar.arg(format!("problems/{s}_{}", a.robot));
    }
    let st =
        tar.status().map_err(|e| CliError(format!("cannot run tar to unpack {}: {e}", archive.display())))?;
    if !st.success() {
        return Err(CliError(format!("tar could not unpack {}", archive.display())));
    }
    let per_set = a.limit.min(100);
    let n = (sets.len() * per_set) as u64;
    let bar = if std::io::stderr().is_terminal() {
        let style =
            indicatif::ProgressStyle::with_template("{bar:24} {pos}/{len} problems · {msg} · ETA {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
        indicatif::ProgressBar::new(n).with_style(style)
    } else {
        indicatif::ProgressBar::hidden()
    };
    let (mut total, mut valid) = (0usize, 0usize);
    let mut tallies: Vec<Tally> = modes.iter().map(|_| Tally::default()).collect();
    let t_all = Instant::now();
    for set in &sets {
        let folder = tmp.0.join("problems").join(format!("{set}_{}", a.robot));
        for i in 1..=per_set {
            total += 1;
            bar.inc(1);
            let (sy, ry) =
                (folder.join(format!("scene{i:04}.yaml")), folder.join(format!("request{i:04}.yaml")));
            let scene = match Scene::from_mbm_robot(&sy, &ry, robot.clone(), files.range) {
                Ok(s) => s,
                // A start or goal in collision: not a valid problem (VAMP skips it too).
                Err(e) if e.to_string().contains("is in collision") => continue,
                Err(e) => return Err(CliError(format!("{set} {i}: {e}"))),
            };
            valid += 1;
            let arm = scene.arm.as_ref().expect("an MBM scene is an arm scene");
            let problem = scene.problem();
            for (&validation, t) in modes.iter().zip(tallies.iter_mut()) {
                let raw = PlanOptions {
                    planner,
                    seed: a.seed,
                    time_limit: a.time_limit,
                    max_iterations: 1_000_000,
                    simplify: false,
                    validation,
                    ..scene.planner.clone()
                };
                let t0 = Instant::now();
                let (r, queries) = arm.plan_counted(&problem, &raw)?;
                let dt = t0.elapsed().as_secs_f64();
                if !r.solved {
                    continue;
                }
                let t0 = Instant::now();
                let rs = arm.plan(&problem, &PlanOptions { simplify: true, ..raw.clone() })?;
                let ds = t0.elapsed().as_secs_f64();
                t.solved += 1;
                t.plan_t.push(dt);
                t.simp_t.push((ds - dt).max(0.0));
                t.queries.push(queries as f64);
                let step = crate::plan_cmd::ARM_RECHECK_STEP;
                t.bad_raw += usize::from(arm.bad_motions(&scene.space, &r.path, step) > 0);
                t.bad_paths += usize::from(arm.bad_motions(&scene.space, &rs.path, step) > 0);
            }
            bar.set_message(format!("solved {}/{valid} valid", tallies[0].solved));
        }
    }
    bar.finish_and_clear();
    let mut medians = Vec::new();
    for (&validation, t) in modes.iter().zip(tallies.iter_mut()) {
        let (pm, pa, p95) = stats(&mut t.plan_t);
        let (sm, sa, _) = stats(&mut t.simp_t);
        let (qm, qa, q95) = stats(&mut t.queries);
        medians.push(pm);
        let solved = t.solved;
        println!(
            "cfree bench mbm {} ({}, sphere model, {} motions, seed {}): valid {valid} / solved {solved} / total {total}",
            a.robot,
            planner.name(),
            validation.name(),
            a.seed
        );
        println!(
            "planning time: median {:.1} us, mean {:.1} us, p95 {:.1} us",
            pm * 1e6,
            pa * 1e6,
            p95 * 1e6
        );
        println!("simplification time: median {:.1} us, mean {:.1} us", sm * 1e6, sa * 1e6);
        if validation == Validation::Certified {
            println!("clearance queries per plan (raw): median {qm:.0}, mean {qa:.0}, p95 {q95:.0}");
        }
        println!(
            "paths with a motion in collision at a re-check every 1/1024 rad: raw {} of {solved}, simplified {} of {solved}",
            t.bad_raw, t.bad_paths
        );
    }
    if medians.len() == 2 {
        println!("median planning time, certified / discrete: {:.2}", medians[1] / medians[0]);
    }
    println!("all {:.2} s", t_all.elapsed().as_secs_f64());
    Ok(())
}
