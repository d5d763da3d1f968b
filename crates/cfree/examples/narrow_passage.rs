//! A planner (default RRT-Connect) on the lecture's narrow-passage scene, 20 seeds: prints the
//! median time, vertices and checks. `cargo run --release -p cfree --example narrow_passage [PLANNER]`
use cfree::plan::scenes::narrow_passage;
use cfree::plan::{plan, PlanOptions, Problem};

fn main() {
    let scene = narrow_passage();
    let mut runs = vec![];
    let problem = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
    let planner = std::env::args().nth(1).unwrap_or_else(|| "rrtconnect".into());
    for seed in 0..20 {
        let t = std::time::Instant::now();
        let opts = PlanOptions { planner: planner.clone(), seed, ..Default::default() };
        let sol = plan(&problem, |q| scene.is_valid(q), &opts).unwrap();
        assert!(sol.solved);
        runs.push((t.elapsed().as_secs_f64() * 1e3, sol.vertices, sol.checks));
    }
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (ms, v, c) = runs[10];
    println!(
        "{planner}, narrow passage, 20 seeds: median {ms:.2} ms, {v} vertices, {c} checks (20/20 solved)"
    );
}
