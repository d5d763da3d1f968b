//! RRT-Connect on the lecture's narrow-passage scene, 20 seeds: prints the median time,
//! vertices and checks. `cargo run --release -p cfree --example narrow_passage`
use cfree::plan::scenes::narrow_passage;
use cfree::plan::{rrt_connect, RrtConnectParams};
use cfree::sample::{AnySource, SourceOptions};

fn main() {
    let scene = narrow_passage();
    let mut runs = vec![];
    for seed in 0..20 {
        let src = AnySource::new("random", "pcg64", 3, SourceOptions { seed, ..Default::default() }).unwrap();
        let t = std::time::Instant::now();
        let sol = rrt_connect(
            scene.space.clone(),
            src,
            &scene.start,
            &scene.goal,
            |q| scene.is_valid(q),
            &RrtConnectParams::default(),
        )
        .unwrap()
        .expect("solved");
        runs.push((t.elapsed().as_secs_f64() * 1e3, sol.vertices, sol.checks));
    }
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (ms, v, c) = runs[10];
    println!(
        "RRT-Connect, narrow passage, 20 seeds: median {ms:.2} ms, {v} vertices, {c} checks (20/20 solved)"
    );
}
