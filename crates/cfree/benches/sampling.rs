//! Samples per second for every engine and sequence, in 2 and 7 dimensions.
//! Run: `cargo bench -p cfree --bench sampling`.

use cfree::sample::{AnySource, PointSource, SourceOptions, ENGINE_NAMES};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};

const BATCH: u64 = 1024;

fn sources(dim: usize) -> Vec<(String, AnySource)> {
    let opts = SourceOptions { seed: 1, n: 1 << 20, ..Default::default() };
    let mut v: Vec<(String, AnySource)> = ENGINE_NAMES
        .iter()
        .map(|e| (format!("random-{e}"), AnySource::new("random", e, dim, opts).unwrap()))
        .collect();
    for s in ["halton", "hammersley", "sobol"] {
        v.push((s.to_string(), AnySource::new(s, "pcg64", dim, opts).unwrap()));
    }
    v.push((
        "halton-scrambled".into(),
        AnySource::new("halton", "pcg64", dim, SourceOptions { scramble: true, ..opts }).unwrap(),
    ));
    v
}

fn bench(c: &mut Criterion) {
    for dim in [2usize, 7] {
        let mut g = c.benchmark_group(format!("sample/d{dim}"));
        g.throughput(Throughput::Elements(BATCH));
        for (name, mut src) in sources(dim) {
            let mut p = vec![0.0; dim];
            g.bench_function(&name, |b| {
                b.iter(|| {
                    for _ in 0..BATCH {
                        src.next_point(&mut p);
                        black_box(&p);
                    }
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
