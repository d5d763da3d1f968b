//! Distance evaluations per second: R^7 (L2, L1, L∞), SO(2), SO(3), SE(2), SE(3), and a
//! generic compound for comparison with the specialised SE(3).
//! Run: `cargo bench -p cfree --bench metrics`.

use cfree::sample::{AnyEngine, SpaceSampler};
use cfree::space::{Compound, RealVector, Se2, Se3, So2, So3, Space};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

const N: usize = 1024;

fn configs(space: &dyn Space) -> Vec<f64> {
    let mut s = SpaceSampler::new(space.boxed_clone(), AnyEngine::new("pcg64", 3).unwrap()).unwrap();
    s.sample_n(N + 1)
}

fn run<S: Space>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    space: S,
) {
    let d = space.dim();
    let q = configs(&space);
    g.bench_function(name, |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for i in 0..N {
                acc += space.distance(&q[i * d..(i + 1) * d], &q[(i + 1) * d..(i + 2) * d]);
            }
            black_box(acc)
        })
    });
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("distance");
    g.throughput(Throughput::Elements(N as u64));
    let (lo, hi) = ([0.0; 7], [1.0; 7]);
    run(&mut g, "R7-L2", RealVector::new(&lo, &hi, 2.0).unwrap());
    run(&mut g, "R7-L1", RealVector::new(&lo, &hi, 1.0).unwrap());
    run(&mut g, "R7-Linf", RealVector::new(&lo, &hi, f64::INFINITY).unwrap());
    run(&mut g, "R7-L3", RealVector::new(&lo, &hi, 3.0).unwrap());
    run(&mut g, "SO2", So2);
    run(&mut g, "SO3", So3);
    run(&mut g, "SE2", Se2::new(&[0.0; 2], &[1.0; 2]).unwrap());
    run(&mut g, "SE3", Se3::new(&[0.0; 3], &[1.0; 3]).unwrap());
    let compound =
        Compound::new(vec![(Box::new(RealVector::unit_cube(3).unwrap()), 1.0), (Box::new(So3), 0.25)], 2.0)
            .unwrap();
    run(&mut g, "SE3-as-Compound", compound);
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
