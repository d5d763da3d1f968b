//! Nearest-neighbour workloads at N = 10k (the side-by-side runs at 100k and 1M are in
//! `bench/nn/run.sh`): RRT-like insert + nearest, batch nearest and k-nearest(10), radius.
//! Run: `cargo bench -p cfree --bench nn`.

use cfree::nn::{Gnat, KdTree, Linear, NearestNeighbors};
use cfree::sample::{AnyEngine, SpaceSampler};
use cfree::space::{RealVector, Se2, Se3, Space};
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

const N: usize = 10_000;
const Q: usize = 1_000;

fn draw<S: Space + Clone>(s: &S, n: usize, seed: u64) -> Vec<f64> {
    SpaceSampler::new(s.clone(), AnyEngine::new("pcg64", seed).unwrap()).unwrap().sample_n(n)
}

type Maker = Box<dyn Fn() -> Box<dyn NearestNeighbors>>;

fn structures<S: Space + Clone + 'static>(s: &S) -> Vec<(&'static str, Maker)> {
    let (a, b, c) = (s.clone(), s.clone(), s.clone());
    vec![
        ("kdtree", Box::new(move || Box::new(KdTree::new(a.clone())) as Box<dyn NearestNeighbors>)),
        ("gnat", Box::new(move || Box::new(Gnat::new(b.clone())) as Box<dyn NearestNeighbors>)),
        ("linear", Box::new(move || Box::new(Linear::new(c.clone())) as Box<dyn NearestNeighbors>)),
    ]
}

fn workloads<S: Space + Clone + 'static>(c: &mut Criterion, name: &str, s: S) {
    let d = s.dim();
    let pts = draw(&s, N, 1);
    let qs = draw(&s, Q, 2);
    let mut g = c.benchmark_group(format!("nn/{name}"));
    g.sample_size(10);
    for (sname, mk) in structures(&s) {
        g.throughput(Throughput::Elements(N as u64));
        g.bench_function(BenchmarkId::new("rrt-like", sname), |b| {
            b.iter(|| {
                let mut t = mk();
                for q in pts.chunks_exact(d) {
                    black_box(t.nearest(q).unwrap());
                    t.add(q).unwrap();
                }
            })
        });
        let mut t = mk();
        t.add_many(&pts).unwrap();
        g.throughput(Throughput::Elements(Q as u64));
        g.bench_function(BenchmarkId::new("nearest", sname), |b| {
            b.iter(|| {
                qs.chunks_exact(d).for_each(|q| {
                    black_box(t.nearest(q).unwrap());
                })
            })
        });
        g.bench_function(BenchmarkId::new("knn10", sname), |b| {
            b.iter(|| {
                qs.chunks_exact(d).for_each(|q| {
                    black_box(t.k_nearest(q, 10).unwrap());
                })
            })
        });
        let r = t.k_nearest(&qs[..d], 10).unwrap()[9].distance;
        g.bench_function(BenchmarkId::new("radius", sname), |b| {
            b.iter(|| {
                qs.chunks_exact(d).for_each(|q| {
                    black_box(t.within_radius(q, r).unwrap());
                })
            })
        });
    }
    g.finish();
}

fn bench(c: &mut Criterion) {
    workloads(c, "R3", RealVector::unit_cube(3).unwrap());
    workloads(c, "R7", RealVector::unit_cube(7).unwrap());
    workloads(c, "SE2", Se2::new(&[0.0; 2], &[1.0; 2]).unwrap());
    workloads(c, "SE3", Se3::new(&[0.0; 3], &[1.0; 3]).unwrap());
}

criterion_group!(benches, bench);
criterion_main!(benches);
