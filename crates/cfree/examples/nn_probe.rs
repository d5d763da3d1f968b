//! Prints the cost of kd-tree queries (time and distance evaluations) on uniform R^d data.
//! `cargo run --release -p cfree --example nn_probe -- DIM LEAF_SIZE`
use cfree::nn::{KdTree, NearestNeighbors};
use cfree::sample::{AnyEngine, SpaceSampler};
use cfree::space::RealVector;
fn main() {
    let d: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(7);
    let leaf: usize = std::env::args().nth(2).map(|s| s.parse().unwrap()).unwrap_or(12);
    let sp = RealVector::unit_cube(d).unwrap();
    let pts = SpaceSampler::new(sp.clone(), AnyEngine::new("pcg64", 1).unwrap()).unwrap().sample_n(100_000);
    let qs = SpaceSampler::new(sp.clone(), AnyEngine::new("pcg64", 2).unwrap()).unwrap().sample_n(10_000);
    let mut t = KdTree::with_leaf_size(sp.clone(), leaf);
    t.add_many(&pts).unwrap();
    let e0 = t.distance_evaluations();
    let s = std::time::Instant::now();
    for q in qs.chunks_exact(d) {
        std::hint::black_box(t.nearest(q).unwrap());
    }
    println!(
        "d={d} leaf={leaf} depth={} {:.2} us/query, {:.0} evals/query",
        t.depth(),
        s.elapsed().as_secs_f64() * 1e6 / 1e4,
        (t.distance_evaluations() - e0) as f64 / 1e4
    );
}
