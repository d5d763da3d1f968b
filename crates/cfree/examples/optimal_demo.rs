//! OMPL's OptimalPlanning demo problem (the unit square, a disc of radius 0.25 at (0.5, 0.5),
//! start (0, 0), goal (1, 1), path length) with a Rust checker: per seed, the time,
//! iterations, vertices, state checks and nearest queries until the cost threshold
//! (default 1.51), or the cost after the time limit when THRESHOLD=none.
//! `cargo run --release -p cfree --example optimal_demo [PLANNER] [TIME_LIMIT_S] [SEEDS]`
use cfree::plan::{plan, PlanOptions, PlannerKind, Problem};
use cfree::space::RealVector;

fn main() {
    let planner = std::env::args().nth(1).unwrap_or_else(|| "informedrrtstar".into());
    let kind: PlannerKind = planner.parse().unwrap();
    let limit: f64 = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let seeds: u64 = std::env::args().nth(3).and_then(|s| s.parse().ok()).unwrap_or(10);
    let threshold = match std::env::var("THRESHOLD").as_deref() {
        Ok("none") => None,
        Ok(s) => Some(s.parse().unwrap()),
        Err(_) => Some(1.51),
    };
    let space = RealVector::unit_cube(2).unwrap();
    let problem = Problem::new(space, &[0.0, 0.0], &[1.0, 1.0]);
    let valid = |q: &[f64]| ((q[0] - 0.5).powi(2) + (q[1] - 0.5).powi(2)).sqrt() > 0.25;
    let mut rows = vec![];
    for seed in 0..seeds {
        let o = PlanOptions {
            planner: kind,
            seed,
            time_limit: limit,
            max_iterations: usize::MAX,
            cost_threshold: threshold,
            ..Default::default()
        };
        let r = plan(&problem, valid, &o).unwrap();
        println!(
            "seed {seed}: {:.2} ms, {} iterations, {} vertices, {} checks, {} nn queries, cost {:.4}, met {}, {} improvements",
            r.time * 1e3,
            r.iterations,
            r.vertices,
            r.checks,
            r.nn_queries,
            r.raw_cost,
            r.threshold_met,
            r.best_costs.len()
        );
        rows.push((r.time, r.iterations, r.checks, r.raw_cost));
    }
    let med = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "median: {:.2} ms, {} iterations, {} checks, cost {:.4}",
        med(rows.iter().map(|r| r.0).collect()) * 1e3,
        med(rows.iter().map(|r| r.1 as f64).collect()),
        med(rows.iter().map(|r| r.2 as f64).collect()),
        med(rows.iter().map(|r| r.3).collect())
    );
}
