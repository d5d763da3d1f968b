//! `nn-probe`: the cost of one structure's queries (time and distance evaluations a query), a
//! short run to profile under `perf` or `valgrind --tool=cachegrind`; `nn-compare` (main.rs)
//! sets cfree against its peers instead.
//!
//! ```sh
//! cargo build --release -p cfree-bench-nn
//! target/release/nn-probe kdtree [DIM=7] [LEAF=12]   # R^DIM: 100k points built in bulk, 10k nearest queries
//! target/release/nn-probe se2 [N=3000] [LEAF]        # SE(2): N points inserted one by one, 100k nearest queries
//! target/release/nn-probe se2-rrt [N=6000] [LEAF]    # SE(2) as an RRT grows it: insert one, query one
//! target/release/nn-probe planner-tree [LEAF]        # SE(2): the vertices of an RRT-Connect run on the narrow passage
//! target/release/nn-probe gnat [DIM=3]               # GNAT bulk build of 100k points in R^DIM (mean of 5)
//! target/release/nn-probe build [DIM=3] [N=100000]    # kd-tree bulk build of N points in R^DIM (mean of 10)
//! target/release/nn-probe rrt [DIM=3] [N=100000]      # R^DIM as an RRT grows it: query one, insert it
//! ```
//! LEAF defaults to the kd-tree's own leaf size (12 for `kdtree`). Every run is seeded (points seed 1, queries
//! seed 2, engine pcg64), so two builds can be compared query for query.

use cfree::nn::{Gnat, KdTree, NearestNeighbors};
use cfree::plan::{plan, PlanOptions, Problem};
use cfree::sample::{AnyEngine, SpaceSampler};
use cfree::scene::Scene;
use cfree::space::{Metric, RealVector, Se2, Space};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Err(e) = run(&args) {
        eprintln!("error: {e}");
        eprintln!("usage: nn-probe kdtree [DIM] [LEAF] | se2 [N] [LEAF] | se2-rrt [N] [LEAF] | planner-tree [LEAF] | gnat [DIM] | build [DIM] [N] | rrt [DIM] [N]");
        std::process::exit(2);
    }
}

/// The `i`th argument as a number, `default` when absent.
fn arg(args: &[String], i: usize, name: &str, default: Option<usize>) -> Result<Option<usize>, String> {
    match args.get(i) {
        None => Ok(default),
        Some(s) => s.parse().map(Some).map_err(|_| format!("{name}: '{s}' is not a number")),
    }
}

fn draw(space: &dyn Space, n: usize, seed: u64) -> Result<Vec<f64>, String> {
    let rng = AnyEngine::new("pcg64", seed).map_err(|e| e.to_string())?;
    Ok(SpaceSampler::new(space.boxed_clone(), rng).map_err(|e| e.to_string())?.sample_n(n))
}

fn kd_tree<M: Metric>(space: M, leaf: Option<usize>) -> KdTree<M> {
    match leaf {
        Some(l) => KdTree::with_leaf_size(space, l),
        None => KdTree::new(space),
    }
}

/// Runs `nearest` on every query of `qs`; prints time and distance evaluations a query.
fn time_queries(label: &str, t: &KdTree<impl Metric>, qs: &[f64], d: usize) -> Result<(), String> {
    let n = qs.len() / d;
    let e0 = t.distance_evaluations();
    let s = Instant::now();
    for q in qs.chunks_exact(d) {
        black_box(t.nearest(q).map_err(|e| e.to_string())?);
    }
    println!(
        "{label} depth={}: {:.1} ns/query, {:.1} evals/query",
        t.depth(),
        s.elapsed().as_secs_f64() * 1e9 / n as f64,
        (t.distance_evaluations() - e0) as f64 / n as f64
    );
    Ok(())
}

fn run(args: &[String]) -> Result<(), String> {
    let err = |e: cfree::Error| e.to_string();
    let se2 = || Se2::new(&[0.0, 0.0], &[1.0, 1.0]).map_err(err);
    match args.first().map(String::as_str) {
        Some("kdtree") => {
            let d = arg(args, 1, "DIM", Some(7))?.unwrap_or(7);
            let leaf = arg(args, 2, "LEAF", Some(12))?.unwrap_or(12);
            let sp = RealVector::unit_cube(d).map_err(err)?;
            let (pts, qs) = (draw(&sp, 100_000, 1)?, draw(&sp, 10_000, 2)?);
            let mut t = KdTree::with_leaf_size(sp, leaf);
            t.add_many(&pts).map_err(err)?;
            time_queries(&format!("R^{d} n=100000 leaf={leaf}"), &t, &qs, d)
        }
        Some("se2") => {
            let n = arg(args, 1, "N", Some(3000))?.unwrap_or(3000);
            let sp = se2()?;
            let (pts, qs) = (draw(&sp, n, 1)?, draw(&sp, 100_000, 2)?);
            let mut t = kd_tree(sp, arg(args, 2, "LEAF", None)?);
            for p in pts.chunks_exact(3) {
                t.add(p).map_err(err)?;
            }
            time_queries(&format!("SE(2) n={n}"), &t, &qs, 3)
        }
        Some("se2-rrt") => {
            let n = arg(args, 1, "N", Some(6000))?.unwrap_or(6000);
            let sp = se2()?;
            let (pts, qs) = (draw(&sp, n, 1)?, draw(&sp, n, 2)?);
            let mut t = kd_tree(sp, arg(args, 2, "LEAF", None)?);
            let s = Instant::now();
            for (p, q) in pts.chunks_exact(3).zip(qs.chunks_exact(3)) {
                t.add(p).map_err(err)?;
                black_box(t.nearest(q).map_err(err)?);
            }
            println!(
                "SE(2) rrt-like n={n} depth={}: {:.1} ns per insert + query, {:.1} evals/query",
                t.depth(),
                s.elapsed().as_secs_f64() * 1e9 / n as f64,
                t.distance_evaluations() as f64 / n as f64
            );
            time_queries("  then on the full tree", &t, &qs, 3)
        }
        Some("planner-tree") => {
            let leaf = arg(args, 1, "LEAF", None)?;
            let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/narrow_passage.toml");
            let scene = Scene::load(file).map_err(err)?;
            let problem = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
            let sol = plan(&problem, |q| scene.is_valid(q), &PlanOptions::default()).map_err(err)?;
            let v = &sol.data.vertices;
            let sp = se2()?;
            let qs = draw(&sp, 20_000, 2)?;
            let half = v.len() / 6 * 3;
            for (name, pts) in [("all", &v[..]), ("first half", &v[..half])] {
                let mut t = kd_tree(sp.clone(), leaf);
                for p in pts.chunks_exact(3) {
                    t.add(p).map_err(err)?;
                }
                time_queries(&format!("RRT-Connect vertices ({name}, {})", pts.len() / 3), &t, &qs, 3)?;
            }
            Ok(())
        }
        Some("gnat") => {
            let d = arg(args, 1, "DIM", Some(3))?.unwrap_or(3);
            let sp = RealVector::unit_cube(d).map_err(err)?;
            let pts = draw(&sp, 100_000, 1)?;
            let s = Instant::now();
            let mut evals = 0;
            for _ in 0..5 {
                let mut g = Gnat::new(sp.clone());
                g.add_many(&pts).map_err(err)?;
                evals = g.distance_evaluations();
                black_box(&g);
            }
            println!(
                "GNAT R^{d} n=100000: build {:.1} ms, {evals} distance evaluations",
                s.elapsed().as_secs_f64() * 1e3 / 5.0
            );
            Ok(())
        }
        Some("build") => {
            let d = arg(args, 1, "DIM", Some(3))?.unwrap_or(3);
            let n = arg(args, 2, "N", Some(100_000))?.unwrap_or(100_000);
            let sp = RealVector::unit_cube(d).map_err(err)?;
            let pts = draw(&sp, n, 1)?;
            let s = Instant::now();
            for _ in 0..10 {
                let mut t = KdTree::new(sp.clone());
                t.add_many(&pts).map_err(err)?;
                black_box(&t);
            }
            println!("kd-tree R^{d} n={n}: bulk build {:.2} ms", s.elapsed().as_secs_f64() * 1e3 / 10.0);
            Ok(())
        }
        Some("rrt") => {
            let d = arg(args, 1, "DIM", Some(3))?.unwrap_or(3);
            let n = arg(args, 2, "N", Some(100_000))?.unwrap_or(100_000);
            let sp = RealVector::unit_cube(d).map_err(err)?;
            let pts = draw(&sp, n, 1)?;
            let mut t = KdTree::new(sp);
            let s = Instant::now();
            for p in pts.chunks_exact(d) {
                black_box(t.nearest(p).map_err(err)?);
                t.add(p).map_err(err)?;
            }
            println!(
                "R^{d} rrt-like n={n} depth={}: {:.1} ns per query + insert, {:.1} evals/query",
                t.depth(),
                s.elapsed().as_secs_f64() * 1e9 / n as f64,
                t.distance_evaluations() as f64 / n as f64
            );
            Ok(())
        }
        Some(other) => Err(format!("'{other}' is not a probe")),
        None => Err("name a probe".into()),
    }
}
