//! Prints the cost of kd-tree nearest queries on SE(2) trees grown the way an RRT grows them
//! (insert one, query one), for a few tree sizes.
//! `cargo run --release -p cfree --example se2_probe -- [LEAF_SIZE]`
use cfree::nn::{KdTree, Linear, NearestNeighbors};
use cfree::sample::{AnyEngine, SpaceSampler};
use cfree::space::Se2;
fn main() {
    let leaf: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(24);
    let sp = Se2::new(&[0.0, 0.0], &[1.0, 1.0]).unwrap();
    let pts = SpaceSampler::new(sp.clone(), AnyEngine::new("pcg64", 1).unwrap()).unwrap().sample_n(6000);
    let qs = SpaceSampler::new(sp.clone(), AnyEngine::new("pcg64", 2).unwrap()).unwrap().sample_n(6000);
    let mut lin = Linear::new(sp.clone());
    lin.add_many(&pts).unwrap();
    let s = std::time::Instant::now();
    for q in qs.chunks_exact(3).take(500) {
        std::hint::black_box(lin.nearest(q).unwrap());
    }
    println!("linear scan: {:.2} ns per distance", s.elapsed().as_secs_f64() * 1e9 / 500.0 / 6000.0);
    r3(leaf);
    planner_tree(leaf);
    planner_tree(leaf);
    for rep in 0..5 {
        let mut t = KdTree::with_leaf_size(sp.clone(), leaf);
        let s = std::time::Instant::now();
        for (p, q) in pts.chunks_exact(3).zip(qs.chunks_exact(3)) {
            t.add(p).unwrap();
            std::hint::black_box(t.nearest(q).unwrap());
        }
        println!(
            "rep {rep} leaf={leaf} n=6000: {:.3} us per insert+query, {:.1} evals/query",
            s.elapsed().as_secs_f64() * 1e6 / 6000.0,
            t.distance_evaluations() as f64 / 6000.0
        );
        let e0 = t.distance_evaluations();
        let s = std::time::Instant::now();
        for q in qs.chunks_exact(3) {
            std::hint::black_box(t.nearest(q).unwrap());
        }
        println!(
            "      queries on the full tree: {:.3} us per query, {:.1} evals/query",
            s.elapsed().as_secs_f64() * 1e6 / 6000.0,
            (t.distance_evaluations() - e0) as f64 / 6000.0
        );
    }
}

/// The same on R^3 (the Euclidean incremental path), for comparison.
#[allow(dead_code)]
fn r3(leaf: usize) {
    let sp = cfree::space::RealVector::unit_cube(3).unwrap();
    let pts = SpaceSampler::new(sp.clone(), AnyEngine::new("pcg64", 1).unwrap()).unwrap().sample_n(6000);
    let qs = SpaceSampler::new(sp.clone(), AnyEngine::new("pcg64", 2).unwrap()).unwrap().sample_n(6000);
    let mut t = KdTree::with_leaf_size(sp.clone(), leaf);
    t.add_many(&pts).unwrap();
    let e0 = t.distance_evaluations();
    let s = std::time::Instant::now();
    for q in qs.chunks_exact(3) {
        std::hint::black_box(t.nearest(q).unwrap());
    }
    println!(
        "R^3 queries on the full tree: {:.3} us per query, {:.1} evals/query",
        s.elapsed().as_secs_f64() * 1e6 / 6000.0,
        (t.distance_evaluations() - e0) as f64 / 6000.0
    );
}

/// Queries on the vertices of an RRT-Connect run on the narrow passage (clustered data).
#[allow(dead_code)]
fn planner_tree(leaf: usize) {
    use cfree::plan::{plan, PlanOptions, PlannerKind, Problem};
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/narrow_passage.toml");
    let scene = cfree::scene::Scene::load(path).unwrap();
    let problem = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
    let sol = plan(
        &problem,
        |q| scene.is_valid(q),
        &PlanOptions { planner: PlannerKind::RrtConnect, ..Default::default() },
    )
    .unwrap();
    let v = &sol.data.vertices;
    let sp = Se2::new(&[0.0, 0.0], &[1.0, 1.0]).unwrap();
    let qs = SpaceSampler::new(sp.clone(), AnyEngine::new("pcg64", 2).unwrap()).unwrap().sample_n(20000);
    let half = v.len() / 6 * 3;
    for (name, pts) in [("all", &v[..]), ("first half", &v[..half])] {
        let mut t = KdTree::with_leaf_size(sp.clone(), leaf);
        for p in pts.chunks_exact(3) {
            t.add(p).unwrap();
        }
        let e0 = t.distance_evaluations();
        let s = std::time::Instant::now();
        for q in qs.chunks_exact(3) {
            std::hint::black_box(t.nearest(q).unwrap());
        }
        println!(
            "planner vertices ({name}, {}): {:.3} us per query, {:.1} evals/query, depth {}",
            pts.len() / 3,
            s.elapsed().as_secs_f64() * 1e6 / 20000.0,
            (t.distance_evaluations() - e0) as f64 / 20000.0,
            t.depth()
        );
    }
}
