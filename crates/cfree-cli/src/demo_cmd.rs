//! `cfree demo`: the lecture's experiment. Solves the narrow-passage scene (a square robot
//! in SE(2), a wall with a gap of 0.11) with RRT-Connect for several sampler / engine pairs
//! over seeds 0..runs, and draws one tree and path. Does the random number generator change
//! planner performance?
//!
//! What a row measures: Halton and Sobol are randomised by the seed (scrambled), so their
//! rows are `runs` different runs like the engines' rows; the two `plain` rows take the
//! unscrambled sequences, one run repeated `runs` times. Per row the table gives the success
//! count, the number of distinct runs (distinct iteration counts), the median and the
//! interquartile range (IQR, linear interpolation between order statistics) of time and
//! vertices, and the median path length; one sentence under it says which rows the spread
//! separates. Cost: `runs` plans per row, nine rows.

use crate::plan_cmd::draw;
use crate::render::write_pictures;
use crate::CliError;
use cfree::plan::{PlanOptions, PlannerKind, Validation};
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
    /// Motion validation: certified (default: every returned path is proven free) or discrete
    /// (OMPL's: states checked at the resolution).
    #[arg(long, default_value = "certified")]
    pub validation: String,
    /// Picture of the first run's tree and path (PNG).
    #[arg(long, default_value = "demo.png")]
    pub png: String,
    /// The same picture as SVG.
    #[arg(long)]
    pub svg: Option<String>,
}

/// Sampler, engine, and whether the sequence is the plain (deterministic) one.
const ROWS: [(&str, &str, bool); 9] = [
    ("random", "lcg", false),
    ("random", "minstd", false),
    ("random", "mt19937", false),
    ("random", "pcg64", false),
    ("random", "xoshiro256pp", false),
    ("halton", "pcg64", false),
    ("sobol", "pcg64", false),
    ("halton", "pcg64", true),
    ("sobol", "pcg64", true),
];

/// The q-quantile of sorted `v` by linear interpolation between order statistics.
fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let h = q * (v.len() - 1) as f64;
    let (i, f) = (h.floor() as usize, h - h.floor());
    if i + 1 < v.len() {
        v[i] + f * (v[i + 1] - v[i])
    } else {
        v[i]
    }
}

/// Median and quartiles of a sample.
#[derive(Debug, Clone, Copy)]
struct Spread {
    q1: f64,
    median: f64,
    q3: f64,
}

impl Spread {
    fn of(mut v: Vec<f64>) -> Self {
        v.sort_by(f64::total_cmp);
        Spread { q1: quantile(&v, 0.25), median: quantile(&v, 0.5), q3: quantile(&v, 0.75) }
    }

    fn iqr(&self) -> f64 {
        self.q3 - self.q1
    }
}

/// One row of the table.
#[derive(Debug, Clone)]
struct Row {
    label: String,
    plain: bool,
    solved: u64,
    distinct: usize,
    ms: Spread,
    vertices: Spread,
    length: f64,
}

/// One sentence on what the rows show: which seeded rows' interquartile ranges of time lie
/// apart (a row faster than another over the middle half of both), which failed runs, and
/// that a plain row is one run.
fn conclusion(rows: &[Row], runs: u64, planner: &str) -> String {
    let plain = if rows.iter().any(|r| r.plain) {
        format!(
            "; each plain row is one run timed {runs} times, so its spread is the clock's, not the seeds'"
        )
    } else {
        String::new()
    };
    if runs < 4 {
        return format!(
            "With {runs} runs per row the quartiles say nothing yet: rerun with --runs 20{plain}."
        );
    }
    let seeded: Vec<&Row> = rows.iter().filter(|r| !r.plain).collect();
    let failed: Vec<String> = seeded
        .iter()
        .filter(|r| r.solved < runs)
        .map(|r| format!("{} solved only {} of its {runs} runs", r.label, r.solved))
        .collect();
    let failed = if failed.is_empty() { String::new() } else { format!(", though {}", failed.join(" and ")) };
    let mut apart = vec![];
    for a in &seeded {
        let slower: Vec<&str> =
            seeded.iter().filter(|b| a.ms.q3 < b.ms.q1).map(|b| b.label.as_str()).collect();
        if !slower.is_empty() {
            apart.push(format!("{} (faster than {})", a.label, slower.join(", ")));
        }
    }
    if apart.is_empty() {
        format!(
            "Over {runs} runs per row every seeded row's interquartile range of time overlaps every \
             other's, so on this scene the seed moves {planner}'s time more than the choice of engine or \
             scrambled sequence does{failed}{plain}."
        )
    } else {
        format!(
            "Over {runs} runs per row the interquartile ranges of time lie apart only for {}, and the \
             other seeded rows overlap{failed}{plain}.",
            apart.join("; ")
        )
    }
}

pub fn run(a: DemoArgs) -> Result<(), CliError> {
    // The pictures' files are checked before the runs, not after minutes of planning.
    crate::render::check_outputs(&[("--svg", a.svg.as_deref()), ("--png", Some(&a.png))])?;
    if a.runs == 0 {
        return Err(CliError("--runs: must be ≥ 1 (got 0)".into()));
    }
    let planner: PlannerKind = a.planner.parse()?;
    let scene = Scene::parse(NARROW_PASSAGE, "scenes/narrow_passage.toml", "narrow_passage")?;
    let validation: Validation = a.validation.parse()?;
    println!("{}: {}", scene.name, scene.description);
    println!(
        "{} × {} runs per sampler/engine pair (seeds 0–{}), time limit {} s, {validation} validation; \
         halton and sobol are scrambled by the seed, plain rows are not\n",
        a.planner,
        a.runs,
        a.runs - 1,
        a.time_limit
    );
    println!(
        "{:<24} {:>7} {:>10} {:>10} {:>9} {:>9} {:>8} {:>8}",
        "sampler / engine", "solved", "distinct", "median ms", "IQR ms", "vertices", "IQR", "length"
    );
    let mut first = None;
    let mut rows = vec![];
    let stderr = std::io::stderr();
    for (sampler, rng, deterministic) in ROWS {
        let label =
            if deterministic { format!("{sampler} plain / {rng}") } else { format!("{sampler} / {rng}") };
        let (mut ms, mut verts, mut len, mut iterations) = (vec![], vec![], vec![], vec![]);
        let mut solved = 0;
        for seed in 0..a.runs {
            let o = PlanOptions {
                planner,
                sampler: sampler.parse()?,
                rng: rng.parse()?,
                seed,
                deterministic,
                time_limit: a.time_limit,
                simplify: true,
                validation,
                ..scene.planner.clone()
            };
            let r = scene.plan(&o)?;
            if r.solved {
                solved += 1;
                len.push(r.length);
            }
            ms.push(r.time * 1e3);
            verts.push(r.vertices as f64);
            iterations.push(r.iterations);
            if first.is_none() && r.solved {
                first = Some((r, o.clone()));
            }
            let _ = write!(stderr.lock(), "\r  {label}: run {}/{}   ", seed + 1, a.runs);
        }
        let _ = write!(stderr.lock(), "\r{:60}\r", "");
        iterations.sort_unstable();
        iterations.dedup();
        let row = Row {
            label,
            plain: deterministic,
            solved,
            distinct: iterations.len(),
            ms: Spread::of(ms),
            vertices: Spread::of(verts),
            length: Spread::of(len).median,
        };
        let distinct =
            if row.plain && row.distinct == 1 { "1 (plain)".into() } else { row.distinct.to_string() };
        println!(
            "{:<24} {:>4}/{:<2} {:>10} {:>10.2} {:>9.2} {:>9.0} {:>8.0} {:>8.3}",
            row.label,
            row.solved,
            a.runs,
            distinct,
            row.ms.median,
            row.ms.iqr(),
            row.vertices.median,
            row.vertices.iqr(),
            row.length
        );
        rows.push(row);
    }
    println!("\n{}", conclusion(&rows, a.runs, &a.planner));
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

#[cfg(test)]
mod tests {
    use super::*;

    fn row(label: &str, plain: bool, q1: f64, q3: f64) -> Row {
        let s = Spread { q1, median: 0.5 * (q1 + q3), q3 };
        Row { label: label.into(), plain, solved: 20, distinct: 20, ms: s, vertices: s, length: 1.0 }
    }

    #[test]
    fn quartiles_interpolate_between_order_statistics() {
        let s = Spread::of(vec![4.0, 1.0, 3.0, 2.0, 5.0]);
        assert_eq!((s.q1, s.median, s.q3), (2.0, 3.0, 4.0));
        let s = Spread::of(vec![1.0, 2.0, 3.0, 4.0]);
        assert_eq!((s.q1, s.median, s.q3), (1.75, 2.5, 3.25));
        assert!(Spread::of(vec![]).median.is_nan());
    }

    #[test]
    fn the_conclusion_claims_only_what_the_quartiles_separate() {
        let overlap = [row("a", false, 10.0, 30.0), row("b", false, 20.0, 40.0), row("p", true, 1.0, 1.1)];
        let s = conclusion(&overlap, 20, "rrtconnect");
        assert!(s.contains("overlaps every") && s.contains("plain row is one run"), "{s}");
        assert!(!s.contains("solved only"), "{s}");
        let mut apart =
            [row("a", false, 10.0, 15.0), row("b", false, 20.0, 40.0), row("c", false, 12.0, 30.0)];
        apart[2].solved = 11;
        let s = conclusion(&apart, 20, "rrtconnect");
        assert!(s.contains("only for a (faster than b)") && !s.contains("plain"), "{s}");
        assert!(s.contains("c solved only 11 of its 20 runs"), "{s}");
        assert!(conclusion(&apart, 2, "rrtconnect").contains("say nothing yet"));
    }
}
