//! Times a GNAT bulk build and its queries on uniform R^d data.
//! `cargo run --release -p cfree --example gnat_probe -- DIM`
use cfree::nn::{Gnat, NearestNeighbors};
use cfree::sample::{AnyEngine, SpaceSampler};
use cfree::space::RealVector;
fn main() {
    let d: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(3);
    let sp = RealVector::unit_cube(d).unwrap();
    let pts = SpaceSampler::new(sp.clone(), AnyEngine::new("pcg64", 1).unwrap()).unwrap().sample_n(100_000);
    let s = std::time::Instant::now();
    for _ in 0..5 {
        let mut g = Gnat::new(sp.clone());
        g.add_many(&pts).unwrap();
        std::hint::black_box(&g);
        if std::env::var("EVALS").is_ok() {
            println!("{} evals", g.distance_evaluations());
        }
    }
    println!("build {:.1} ms", s.elapsed().as_secs_f64() * 1e3 / 5.0);
}
