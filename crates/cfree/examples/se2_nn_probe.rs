//! Cost of kd-tree nearest queries on SE(2) (the planners' space): a tree of N uniform points
//! inserted one by one, then 100k uniform queries (time, distance evaluations); with `RRTLIKE`
//! set, the RRT pattern instead (each point queried, then inserted).
//! `cargo run --release -p cfree --example se2_nn_probe -- N`
use cfree::nn::{KdTree, NearestNeighbors};
use cfree::sample::{AnyEngine, SpaceSampler};
use cfree::space::Se2;

fn main() {
    let n: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(3000);
    let sp = Se2::new(&[0.0, 0.0], &[1.0, 1.0]).unwrap();
    let pts = SpaceSampler::new(sp.clone(), AnyEngine::new("pcg64", 1).unwrap()).unwrap().sample_n(n);
    let mut t = KdTree::new(sp.clone());
    if std::env::var("RRTLIKE").is_ok() {
        let s = std::time::Instant::now();
        for p in pts.chunks_exact(3) {
            std::hint::black_box(t.nearest(p).unwrap());
            t.add(p).unwrap();
        }
        let us = s.elapsed().as_secs_f64() * 1e6 / n as f64;
        println!("rrt-like n={n} depth={} {us:.2} us/point", t.depth());
        return;
    }
    for p in pts.chunks_exact(3) {
        t.add(p).unwrap();
    }
    let qs = SpaceSampler::new(sp.clone(), AnyEngine::new("pcg64", 2).unwrap()).unwrap().sample_n(100_000);
    let e0 = t.distance_evaluations();
    let s = std::time::Instant::now();
    for q in qs.chunks_exact(3) {
        std::hint::black_box(t.nearest(q).unwrap());
    }
    println!(
        "n={n} depth={} {:.1} ns/query, {:.1} evals/query",
        t.depth(),
        s.elapsed().as_secs_f64() * 1e9 / 1e5,
        (t.distance_evaluations() - e0) as f64 / 1e5
    );
}
