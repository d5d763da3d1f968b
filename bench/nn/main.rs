//! `nn-compare`: cfree's nearest-neighbour structures against kiddo 6 (same process), on the
//! workloads of the nearest-neighbour issue, with the ratio peer/cfree (> 1: cfree faster).
//!
//! ```sh
//! cargo run --release -p cfree-bench-nn -- --n 10000,100000 --spaces r3,r7,se2,se3 [--dump DIR]
//! ```
//! - (a) RRT-like: N times { nearest(q_i); add(q_i) }, uniform q_i; then 10k `nearest` on the
//!   incrementally built structure ("after incremental insertion");
//! - (b) batch: build from N points, 10k `nearest`, 10k `k_nearest(10)`;
//! - (c) PRM-like: 10k `within_radius(r)` with r giving ~10 neighbours on average.
//!
//! `--no-gnat` skips cfree's GNAT and Linear rows (the kd-tree against kiddo only, a fifth of
//! the run). kiddo handles only the Euclidean R^n rows. `--dump DIR` writes each dataset (points and
//! queries, raw little-endian f64) for the OMPL and Python harnesses in this folder.

use cfree::nn::{Gnat, KdTree, Linear, NearestNeighbors};
use cfree::sample::{AnyEngine, SpaceSampler};
use cfree::space::{RealVector, Se2, Se3, Space};
use kiddo::{ImmutableKdTree, MutableKdTree, SquaredEuclidean};
use std::hint::black_box;
use std::num::NonZero;
use std::time::Instant;

const QUERIES: usize = 10_000;

fn draw(space: &dyn Space, n: usize, seed: u64) -> Vec<f64> {
    SpaceSampler::new(space.boxed_clone(), AnyEngine::new("pcg64", seed).unwrap()).unwrap().sample_n(n)
}

fn us_per(t: Instant, n: usize) -> f64 {
    t.elapsed().as_secs_f64() * 1e6 / n as f64
}

#[derive(Default, Clone)]
struct Row {
    rrt: f64,
    after_inc: f64,
    build_ms: f64,
    nearest: f64,
    knn: f64,
    radius: f64,
}

fn run_cfree(
    s: &mut dyn NearestNeighbors,
    mk: &dyn Fn() -> Box<dyn NearestNeighbors>,
    pts: &[f64],
    qs: &[f64],
    d: usize,
    r: f64,
    rrt: bool,
) -> Row {
    let mut row = Row::default();
    if rrt {
        let t = Instant::now();
        for q in pts.chunks_exact(d) {
            black_box(s.nearest(q).unwrap());
            s.add(q).unwrap();
        }
        row.rrt = us_per(t, pts.len() / d);
        let t = Instant::now();
        for q in qs.chunks_exact(d) {
            black_box(s.nearest(q).unwrap());
        }
        row.after_inc = us_per(t, QUERIES);
    }
    let mut b = mk();
    let t = Instant::now();
    b.add_many(pts).unwrap();
    row.build_ms = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    for q in qs.chunks_exact(d) {
        black_box(b.nearest(q).unwrap());
    }
    row.nearest = us_per(t, QUERIES);
    let t = Instant::now();
    for q in qs.chunks_exact(d) {
        black_box(b.k_nearest(q, 10).unwrap());
    }
    row.knn = us_per(t, QUERIES);
    let t = Instant::now();
    for q in qs.chunks_exact(d) {
        black_box(b.within_radius(q, r).unwrap());
    }
    row.radius = us_per(t, QUERIES);
    row
}

fn to_arrays<const K: usize>(flat: &[f64]) -> Vec<[f64; K]> {
    flat.chunks_exact(K).map(|c| c.try_into().unwrap()).collect()
}

fn run_kiddo<const K: usize>(pts: &[f64], qs: &[f64], r: f64, check: &dyn NearestNeighbors) -> (Row, Row) {
    let p = to_arrays::<K>(pts);
    let q = to_arrays::<K>(qs);
    // Mutable tree, RRT-like.
    let mut m = Row::default();
    let mut tree: MutableKdTree<f64, K> = MutableKdTree::default();
    let t = Instant::now();
    for (i, x) in p.iter().enumerate() {
        if i > 0 {
            black_box(tree.query(x).nearest_one::<SquaredEuclidean<f64>>().execute());
        }
        tree.add(x, i as u32).unwrap();
    }
    m.rrt = us_per(t, p.len());
    let t = Instant::now();
    for x in &q {
        black_box(tree.query(x).nearest_one::<SquaredEuclidean<f64>>().execute());
    }
    m.after_inc = us_per(t, QUERIES);
    // Immutable tree, batch.
    let mut im = Row::default();
    let t = Instant::now();
    let tree = ImmutableKdTree::<f64, K>::new_from_slice(&p).unwrap();
    im.build_ms = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    for x in &q {
        black_box(tree.query(x).nearest_one::<SquaredEuclidean<f64>>().execute());
    }
    im.nearest = us_per(t, QUERIES);
    let ten = NonZero::new(10).unwrap();
    let t = Instant::now();
    for x in &q {
        black_box(tree.query(x).nearest_n::<SquaredEuclidean<f64>>(ten).execute());
    }
    im.knn = us_per(t, QUERIES);
    let t = Instant::now();
    for x in &q {
        black_box(tree.query(x).within::<SquaredEuclidean<f64>>(r * r).execute());
    }
    im.radius = us_per(t, QUERIES);
    // Same answers (kiddo reports squared distances; ties may differ in id, so compare distances).
    for x in q.iter().take(200) {
        let k = tree.query(x).nearest_one::<SquaredEuclidean<f64>>().execute();
        let c = check.nearest(x).unwrap().unwrap();
        assert!(
            (k.distance.sqrt() - c.distance).abs() <= 1e-12,
            "kiddo and cfree disagree: {} vs {}",
            k.distance.sqrt(),
            c.distance
        );
    }
    (m, im)
}

fn ratio(peer: f64, ours: f64) -> String {
    if peer > 0.0 && ours > 0.0 {
        format!("{:.2}×", peer / ours)
    } else {
        "—".into()
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let get = |flag: &str, default: &str| -> String {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
            .cloned()
            .unwrap_or(default.to_string())
    };
    let ns: Vec<usize> =
        get("--n", "10000,100000").split(',').map(|s| s.parse().expect("--n: numbers")).collect();
    let spaces: Vec<String> = get("--spaces", "r3,r7,se2,se3").split(',').map(String::from).collect();
    let dump = args.iter().position(|a| a == "--dump").and_then(|i| args.get(i + 1)).cloned();
    let rrt_max: usize = get("--rrt-max", "1000000").parse().unwrap();
    let gnat = !args.iter().any(|a| a == "--no-gnat");
    println!("| space | N | structure | RRT-like µs/iter | nearest after incremental µs | build ms | nearest µs | knn(10) µs | radius µs |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for sname in &spaces {
        let opts = Opts { ns: &ns, dump: dump.as_deref(), rrt_max, gnat };
        match sname.as_str() {
            "r3" => run_space(sname, RealVector::unit_cube(3).unwrap(), &opts),
            "r6" => run_space(sname, RealVector::unit_cube(6).unwrap(), &opts),
            "r7" => run_space(sname, RealVector::unit_cube(7).unwrap(), &opts),
            "se2" => run_space(sname, Se2::new(&[0.0; 2], &[1.0; 2]).unwrap(), &opts),
            "se3" => run_space(sname, Se3::new(&[0.0; 3], &[1.0; 3]).unwrap(), &opts),
            other => panic!("unknown space {other}"),
        }
    }
}

struct Opts<'a> {
    ns: &'a [usize],
    dump: Option<&'a str>,
    rrt_max: usize,
    gnat: bool,
}

fn run_space<S: Space + Clone + 'static>(sname: &str, sp: S, o: &Opts) {
    let d = sp.dim();
    for &n in o.ns {
        let pts = draw(&sp, n, 1);
        let qs = draw(&sp, QUERIES, 2);
        // Radius with ~10 neighbours: median 10th-neighbour distance of 101 queries.
        let mut probe = KdTree::new(sp.clone());
        probe.add_many(&pts).unwrap();
        let mut tenth: Vec<f64> =
            qs.chunks_exact(d).take(101).map(|q| probe.k_nearest(q, 10).unwrap()[9].distance).collect();
        tenth.sort_by(f64::total_cmp);
        let r = tenth[50];
        if let Some(dir) = o.dump {
            std::fs::create_dir_all(dir).unwrap();
            let bytes = |v: &[f64]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
            std::fs::write(format!("{dir}/{sname}-{n}.points"), bytes(&pts)).unwrap();
            std::fs::write(format!("{dir}/{sname}-{n}.queries"), bytes(&qs)).unwrap();
            std::fs::write(format!("{dir}/{sname}-{n}.meta"), format!("{d} {n} {QUERIES} {r}\n")).unwrap();
        }
        let rrt = n <= o.rrt_max;
        let kd = run_cfree(
            &mut KdTree::new(sp.clone()),
            &|| Box::new(KdTree::new(sp.clone())),
            &pts,
            &qs,
            d,
            r,
            rrt,
        );
        let mut rows = vec![("cfree KdTree".to_string(), kd.clone())];
        if o.gnat {
            let gn = run_cfree(
                &mut Gnat::new(sp.clone()),
                &|| Box::new(Gnat::new(sp.clone())),
                &pts,
                &qs,
                d,
                r,
                rrt,
            );
            rows.push(("cfree GNAT".to_string(), gn));
        }
        if o.gnat && n <= 10_000 {
            rows.push((
                "cfree Linear".into(),
                run_cfree(
                    &mut Linear::new(sp.clone()),
                    &|| Box::new(Linear::new(sp.clone())),
                    &pts,
                    &qs,
                    d,
                    r,
                    rrt,
                ),
            ));
        }
        let kiddo = match sname {
            "r3" => Some(run_kiddo::<3>(&pts, &qs, r, &probe)),
            "r6" => Some(run_kiddo::<6>(&pts, &qs, r, &probe)),
            "r7" => Some(run_kiddo::<7>(&pts, &qs, r, &probe)),
            _ => None,
        };
        if let Some((m, im)) = &kiddo {
            rows.push(("kiddo 6.3 mutable".into(), m.clone()));
            rows.push(("kiddo 6.3 immutable".into(), im.clone()));
        }
        let f = |x: f64| if x > 0.0 { format!("{x:.2}") } else { "—".to_string() };
        for (name, r) in &rows {
            println!(
                "| {sname} | {n} | {name} | {} | {} | {} | {} | {} | {} |",
                f(r.rrt),
                f(r.after_inc),
                f(r.build_ms),
                f(r.nearest),
                f(r.knn),
                f(r.radius)
            );
        }
        if let Some((m, im)) = &kiddo {
            println!(
                "| {sname} | {n} | ratio kiddo/cfree KdTree | {} | {} | {} | {} | {} | {} |",
                ratio(m.rrt, kd.rrt),
                ratio(m.after_inc, kd.after_inc),
                ratio(im.build_ms, kd.build_ms),
                ratio(im.nearest, kd.nearest),
                ratio(im.knn, kd.knn),
                ratio(im.radius, kd.radius)
            );
        }
    }
}
