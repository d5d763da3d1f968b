//! `cfree demo`: the lecture's experiment. Solves the narrow-passage scene (a square robot
//! in SE(2), a wall with a gap of 0.11) with RRT-Connect for several sampler / engine pairs
//! over a number of seeds, prints a table (success, median time, vertices, checks), and
//! draws one tree and path. Does the random number generator change planner performance?

use crate::plan_cmd::draw;
use crate::render::write_pictures;
use crate::CliError;
use cfree::plan::{plan, PlanOptions, PlannerKind};
use cfree::scene::Scene;
use clap::Args;
use std::io::Write;

const NARROW_PASSAGE: &str = include_str!("../../../scenes/narrow_passage.toml");

/// Options of `cfree demo`.
#[derive(Args, Debug, Clone)]
pub struct DemoArgs {
    /// Runs per sampler / engine pair (seeds 0..runs).
    #[arg(long, default_value_t = 20)]
    pub runs: u64,
    /// The planner.
    #[arg(long, default_value = "rrtconnect")]
    pub planner: String,
    /// Time limit per run, seconds.
    #[arg(long, default_value_t = 10.0)]
    pub time_limit: f64,
    /// Picture of the first run's tree and path (PNG).
    #[arg(long, default_value = "demo.png")]
    pub png: String,
    /// The same picture as SVG.
    #[arg(long)]
    pub svg: Option<String>,
}

const PAIRS: [(&str, &str); 7] = [
    ("random", "lcg"),
    ("random", "minstd"),
    ("random", "mt19937"),
    ("random", "pcg64"),
    ("random", "xoshiro256pp"),
    ("halton", "pcg64"),
    ("sobol", "pcg64"),
];

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        f64::NAN
    } else if v.len() % 2 == 1 {
        v[v.len() / 2]
    } else {
        0.5 * (v[v.len() / 2 - 1] + v[v.len() / 2])
    }
}

pub fn run(a: DemoArgs) -> Result<(), CliError> {
    if a.runs == 0 {
        return Err(CliError("--runs: must be ≥ 1 (got 0)".into()));
    }
    let planner: PlannerKind = a.planner.parse()?;
    let scene = Scene::parse(NARROW_PASSAGE, "scenes/narrow_passage.toml", "narrow_passage")?;
    let problem = scene.problem();
    println!("{}: {}", scene.name, scene.description);
    println!("{} × {} runs per sampler/engine pair, time limit {} s\n", a.planner, a.runs, a.time_limit);
    println!(
        "{:<24} {:>8} {:>12} {:>10} {:>10} {:>10}",
        "sampler / engine", "solved", "median ms", "vertices", "checks", "length"
    );
    let mut first = None;
    let stderr = std::io::stderr();
    for (sampler, rng) in PAIRS {
        let (mut ms, mut verts, mut checks, mut len) = (vec![], vec![], vec![], vec![]);
        let mut solved = 0;
        for seed in 0..a.runs {
            // Quasi-random sequences have no seed: successive runs take successive stretches.
            let o = PlanOptions {
                planner,
                sampler: sampler.parse()?,
                rng: rng.parse()?,
                seed,
                time_limit: a.time_limit,
                simplify: true,
                ..scene.planner.clone()
            };
            let r = plan(&problem, |q| scene.is_valid(q), &o)?;
            if r.solved {
                solved += 1;
                len.push(r.length);
            }
            ms.push(r.time * 1e3);
            verts.push(r.vertices as f64);
            checks.push(r.checks as f64);
            if first.is_none() && r.solved {
                first = Some((r, o.clone()));
            }
            let _ = write!(stderr.lock(), "\r  {sampler}/{rng}: run {}/{}   ", seed + 1, a.runs);
        }
        let _ = write!(stderr.lock(), "\r{:60}\r", "");
        println!(
            "{:<24} {:>5}/{:<2} {:>12.2} {:>10.0} {:>10.0} {:>10.3}",
            format!("{sampler} / {rng}"),
            solved,
            a.runs,
            median(&mut ms),
            median(&mut verts),
            median(&mut checks),
            median(&mut len)
        );
    }
    if let Some((r, o)) = first {
        let caption = format!(
            "{} — {} ({} / {}), seed {}, {:.1} ms",
            scene.name,
            o.planner,
            o.sampler,
            o.rng,
            o.seed,
            r.time * 1e3
        );
        write_pictures(&draw(&scene, &r, &caption), a.svg.as_deref(), Some(&a.png))?;
        println!("\ntree and path of {} / {} seed {} → {}", o.sampler, o.rng, o.seed, a.png);
    }
    Ok(())
}
