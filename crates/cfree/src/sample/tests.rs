//! Published values for every engine and sequence, structural properties (stratification,
//! (0, m, 2)-nets), and the quality measures against brute-force oracles.

use super::quality::voronoi_edges_2d;
use super::*;
use crate::space::{Metric, Norm, RealVector, Se3, So3, Space};
use rand_core::{RngCore, SeedableRng};

fn nth<R: RngCore>(mut r: R, n: usize) -> u32 {
    for _ in 1..n {
        r.next_u32();
    }
    r.next_u32()
}

#[test]
fn lcg_matches_the_c_standard_rand() {
    // The C standard's example rand() (RAND_MAX 32767) returns bits 16..30 of this state:
    // 16838, 5758, 10113, 17515, 31051 for seed 1.
    let mut l = Lcg::new(1);
    let raw: Vec<u32> = (0..5).map(|_| l.next_raw()).collect();
    assert_eq!(raw, [1103527590, 377401575, 662824084, 1147902781, 2035015474]);
    assert_eq!(raw.iter().map(|x| x >> 16).collect::<Vec<_>>(), [16838, 5758, 10113, 17515, 31051]);
    assert_eq!(Lcg::new(0), Lcg::new(1), "seed 0 behaves as seed 1, as glibc");
    let mut l = Lcg::new(1);
    assert_eq!(l.next_unit(), 1103527590.0 / 2147483648.0);
}

#[test]
fn minstd_matches_cpp() {
    let mut m = MinStd::new(1);
    for _ in 1..10000 {
        m.next_raw();
    }
    assert_eq!(m.next_raw(), 1043618065, "C++ minstd_rand0: 10000th output");
    let mut m = MinStd::new_48271(1);
    for _ in 1..10000 {
        m.next_raw();
    }
    assert_eq!(m.next_raw(), 399268537, "C++ minstd_rand: 10000th output");
}

#[test]
fn mt19937_matches_cpp() {
    assert_eq!(Mt19937::new(5489).next_u32(), 3499211612);
    assert_eq!(nth(Mt19937::new(5489), 10000), 4123659995);
    let mut e = AnyEngine::new("mt19937", 5489).unwrap();
    assert_eq!(nth(&mut e, 10000), 4123659995);
}

#[test]
fn pcg64_matches_reference_vectors() {
    // pcg-cpp's pcg64 with state 42 and stream 54.
    let mut r = rand_pcg::Lcg128Xsl64::new(42, 54);
    let want: [u64; 6] = [
        0x86b1da1d72062b68,
        0x1304aa46c9853d39,
        0xa3670e9e0dd50358,
        0xf9090e529a7dae00,
        0xc85b9fd837996f2c,
        0x606121f8e3919196,
    ];
    for w in want {
        assert_eq!(r.next_u64(), w);
    }
}

#[test]
fn xoshiro256pp_matches_reference() {
    // Reference implementation with state {1, 2, 3, 4}: ((s0 + s3) <<< 23) + s0.
    let mut seed = [0u8; 32];
    for (k, v) in [1u64, 2, 3, 4].iter().enumerate() {
        seed[8 * k..8 * k + 8].copy_from_slice(&v.to_le_bytes());
    }
    let mut r = Xoshiro256pp::from_seed(seed);
    assert_eq!(r.next_u64(), 41943041);
}

#[test]
fn engines_by_name_are_seeded_and_in_range() {
    for name in ENGINE_NAMES {
        let mut a = AnyEngine::new(name, 7).unwrap();
        let mut b = AnyEngine::new(name, 7).unwrap();
        let mut c = AnyEngine::new(name, 8).unwrap();
        let xa: Vec<f64> = (0..1000).map(|_| a.next_unit()).collect();
        let xb: Vec<f64> = (0..1000).map(|_| b.next_unit()).collect();
        let xc: Vec<f64> = (0..1000).map(|_| c.next_unit()).collect();
        assert_eq!(xa, xb, "{name}: same seed, same numbers");
        assert_ne!(xa, xc, "{name}: another seed, other numbers");
        assert!(xa.iter().all(|&x| (0.0..1.0).contains(&x)), "{name}: unit floats in [0, 1)");
        let mean = xa.iter().sum::<f64>() / 1000.0;
        assert!((mean - 0.5).abs() < 0.05, "{name}: mean {mean}");
        assert_eq!(a.name(), name);
        let mut bytes = [0u8; 13];
        a.fill_bytes(&mut bytes);
        assert!(bytes.iter().any(|&x| x != 0));
    }
    let e = AnyEngine::new("rand48", 0).unwrap_err().to_string();
    assert!(e.contains("rand48") && e.contains("mt19937"), "{e}");
}

#[test]
fn halton_matches_published_radical_inverses() {
    let mut h = Halton::new(3).unwrap();
    let b2 = [0.0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875, 0.0625];
    let b3 = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0 / 9.0, 4.0 / 9.0, 7.0 / 9.0, 2.0 / 9.0, 5.0 / 9.0, 8.0 / 9.0];
    let b5 = [0.0, 0.2, 0.4, 0.6, 0.8, 0.04, 0.24, 0.44, 0.64];
    let mut p = [0.0; 3];
    for i in 0..9 {
        h.next_point(&mut p);
        assert_eq!(p, [b2[i], b3[i], b5[i]], "point {i}");
    }
    assert_eq!(radical_inverse(2, 0b1011), 0.8125);
    assert_eq!(radical_inverse(3, 10), 1.0 / 3.0 + 1.0 / 27.0); // 10 = 101₃
    assert_eq!(radical_inverse(7, 1234), (2.0 * 343.0 + 1.0 * 49.0 + 4.0 * 7.0 + 3.0) / 2401.0); // 1234 = 3412₇
                                                                                                 // 32 and more dimensions: the 32nd base is 131, the 100th 541.
    let h = Halton::new(100).unwrap();
    assert_eq!(h.bases()[31], 131);
    assert_eq!(h.bases()[99], 541);
    let mut p = vec![0.0; 100];
    h.point(1, &mut p);
    assert_eq!(p[31], 1.0 / 131.0);
    // Start index.
    let mut s = Halton::new(2).unwrap().with_start(5);
    let mut q = [0.0; 2];
    s.next_point(&mut q);
    assert_eq!(q, [b2[5], b3[5]]);
    assert!(Halton::new(0).is_err() && Halton::new(MAX_HALTON_DIM + 1).is_err());
}

#[test]
fn scrambled_halton_is_stratified_and_seeded() {
    let dim = 8;
    let h = Halton::new(dim).unwrap().scrambled(3);
    let bases = h.bases().to_vec();
    let mut p = vec![0.0; dim];
    // The first b^2 points of each coordinate fall one per interval of width b^-2.
    for (k, &b) in bases.iter().enumerate() {
        let m = (b * b) as usize;
        let mut seen = vec![false; m];
        for i in 0..m as u64 {
            h.point(i, &mut p);
            assert!((0.0..1.0).contains(&p[k]));
            let cell = (p[k] * m as f64) as usize;
            assert!(!seen[cell], "base {b}: two points in cell {cell}");
            seen[cell] = true;
        }
    }
    let other = Halton::new(dim).unwrap().scrambled(4);
    let mut q = vec![0.0; dim];
    h.point(10, &mut p);
    other.point(10, &mut q);
    assert_ne!(p, q);
    let again = Halton::new(dim).unwrap().scrambled(3);
    again.point(10, &mut q);
    assert_eq!(p, q);
}

#[test]
fn hammersley_first_coordinate_is_i_over_n() {
    let mut h = Hammersley::new(10, 3).unwrap();
    let mut p = [0.0; 3];
    for i in 0..10u64 {
        h.next_point(&mut p);
        assert_eq!(p, [i as f64 / 10.0, radical_inverse(2, i), radical_inverse(3, i)]);
    }
    h.next_point(&mut p);
    assert_eq!(p[0], 0.0, "starts over after n points");
    assert!(Hammersley::new(0, 2).is_err());
}

#[test]
fn scrambled_hammersley_is_stratified_shifted_and_seeded() {
    let (n, dim) = (125u64, 3);
    let h = Hammersley::new(n, dim).unwrap().scrambled(7);
    let mut p = [0.0; 3];
    // First coordinate: one point per interval [k/n, (k+1)/n), rotated away from i/n.
    let mut seen = vec![false; n as usize];
    let mut rotated = false;
    for i in 0..n {
        h.point(i, &mut p);
        assert!(p.iter().all(|x| (0.0..1.0).contains(x)), "{p:?}");
        let cell = (p[0] * n as f64) as usize;
        assert!(!seen[cell], "two points in cell {cell}");
        seen[cell] = true;
        rotated |= p[0] != i as f64 / n as f64;
    }
    assert!(rotated);
    // The radical-inverse coordinates: the first b^2 points, one per interval of width b^-2.
    for (k, b) in [(1, 2u64), (2, 3)] {
        let m = (b * b) as usize;
        let mut seen = vec![false; m];
        for i in 0..m as u64 {
            h.point(i, &mut p);
            let cell = (p[k] * m as f64) as usize;
            assert!(!seen[cell], "base {b}: two points in cell {cell}");
            seen[cell] = true;
        }
    }
    let (mut q, mut r) = ([0.0; 3], [0.0; 3]);
    h.point(10, &mut p);
    Hammersley::new(n, dim).unwrap().scrambled(8).point(10, &mut q);
    Hammersley::new(n, dim).unwrap().scrambled(7).point(10, &mut r);
    assert_ne!(p, q);
    assert_eq!(p, r);
}

#[test]
fn sobol_matches_published_points() {
    // SciPy's unscrambled Sobol (Joe–Kuo), first 8 points in 3D.
    let want = [
        [0.0, 0.0, 0.0],
        [0.5, 0.5, 0.5],
        [0.75, 0.25, 0.25],
        [0.25, 0.75, 0.75],
        [0.375, 0.375, 0.625],
        [0.875, 0.875, 0.125],
        [0.625, 0.125, 0.875],
        [0.125, 0.625, 0.375],
    ];
    let mut s = Sobol::new(3).unwrap();
    let mut p = [0.0; 3];
    for w in want {
        s.next_point(&mut p);
        assert_eq!(p, w);
    }
    let mut t = Sobol::new(3).unwrap().with_start(5);
    t.next_point(&mut p);
    assert_eq!(p, want[5]);
    assert!(Sobol::new(0).is_err() && Sobol::new(MAX_SOBOL_DIM + 1).is_err());
}

/// Whether the first 2^m points of a 2D sequence form a (0, m, 2)-net: every elementary box
/// of area 2^−m holds exactly one point.
fn is_02_net(points: &[[f64; 2]], m: u32) -> bool {
    (0..=m).all(|a| {
        let (nx, ny) = (1usize << a, 1usize << (m - a));
        let mut count = vec![0u8; nx * ny];
        for p in points {
            count[(p[1] * ny as f64) as usize * nx + (p[0] * nx as f64) as usize] += 1;
        }
        count.iter().all(|&c| c == 1)
    })
}

#[test]
fn sobol_2d_is_a_0_m_2_net_scrambled_or_not() {
    for s in
        [Sobol::new(2).unwrap(), Sobol::new(2).unwrap().scrambled(11), Sobol::new(2).unwrap().scrambled(12)]
    {
        let mut s = s;
        let pts: Vec<[f64; 2]> = (0..256)
            .map(|_| {
                let mut p = [0.0; 2];
                s.next_point(&mut p);
                p
            })
            .collect();
        assert!(is_02_net(&pts, 8));
    }
    // Every Sobol dimension alone is stratified: 2^k points, one per interval.
    let mut s = Sobol::new(MAX_SOBOL_DIM).unwrap().scrambled(5);
    let mut seen = vec![vec![false; 64]; MAX_SOBOL_DIM];
    let mut p = vec![0.0; MAX_SOBOL_DIM];
    for _ in 0..64 {
        s.next_point(&mut p);
        for (k, &x) in p.iter().enumerate() {
            let c = (x * 64.0) as usize;
            assert!(!seen[k][c], "dimension {k} not stratified");
            seen[k][c] = true;
        }
    }
}

#[test]
fn sources_by_name() {
    let opts = SourceOptions { seed: 1, n: 16, ..Default::default() };
    for name in SAMPLER_NAMES {
        let mut s = AnySource::new(name, "pcg64", 3, opts).unwrap();
        let mut p = [0.0; 3];
        for _ in 0..16 {
            s.next_point(&mut p);
            assert!(p.iter().all(|x| (0.0..1.0).contains(x)), "{name}");
        }
    }
    let e = AnySource::new("latin", "pcg64", 2, opts).unwrap_err().to_string();
    assert!(e.contains("latin") && e.contains("halton"), "{e}");
    assert!(AnySource::new("sobol", "pcg64", 41, opts).is_err());
    assert!(AnySource::new("random", "pcg64", 0, opts).is_err());
}

#[test]
fn space_sampler_maps_every_source_into_the_space() {
    let se3 = Se3::new(&[0.0; 3], &[2.0, 2.0, 1.0]).unwrap();
    for name in SAMPLER_NAMES {
        let src = AnySource::new(
            name,
            "xoshiro256pp",
            se3.unit_dim(),
            SourceOptions { n: 100, ..Default::default() },
        )
        .unwrap();
        let mut s = SpaceSampler::new(se3.clone(), src).unwrap();
        let flat = s.sample_n(100);
        for q in flat.chunks_exact(7) {
            assert!(se3.satisfies_bounds(q), "{name}: {q:?}");
        }
    }
    let e = SpaceSampler::new(se3.clone(), Halton::new(7).unwrap()).unwrap_err().to_string();
    assert!(e.contains("needs 6"), "{e}");
}

#[test]
fn so3_samples_are_haar_uniform() {
    // Under the Haar measure the rotation angle θ has density (1 − cos θ)/π on [0, π] and
    // mean π/2 + 2/π.
    let want = std::f64::consts::FRAC_PI_2 + 2.0 / std::f64::consts::PI;
    let id = [0.0, 0.0, 0.0, 1.0];
    for src in [
        AnySource::new("random", "pcg64", 3, SourceOptions::default()).unwrap(),
        AnySource::Sobol(Sobol::new(3).unwrap()),
    ] {
        let mut s = SpaceSampler::new(So3, src).unwrap();
        let n = 20000;
        let mean = (0..n)
            .map(|_| {
                let mut q = [0.0; 4];
                s.sample(&mut q);
                So3.distance(&id, &q)
            })
            .sum::<f64>()
            / n as f64;
        assert!((mean - want).abs() < 0.02, "mean angle {mean}, want {want}");
    }
}

/// max over a grid of the distance to the nearest point: a lower bound on the dispersion
/// that is within h/√2 of it (the distance function is 1-Lipschitz).
fn grid_dispersion(points: &[f64], h: usize) -> f64 {
    let mut best: f64 = 0.0;
    for i in 0..=h {
        for j in 0..=h {
            let q = [i as f64 / h as f64, j as f64 / h as f64];
            let d = points.chunks_exact(2).map(|p| Norm::L2.distance(p, &q)).fold(f64::INFINITY, f64::min);
            best = best.max(d);
        }
    }
    best
}

#[test]
fn exact_2d_dispersion_matches_a_grid_oracle() {
    let mut rng = Pcg64::seed_from_u64(99);
    let cases: Vec<Vec<f64>> = vec![
        (0..60).map(|_| rng.next_unit()).collect(),
        vec![0.5, 0.5],
        vec![0.2, 0.2, 0.2, 0.2, 0.8, 0.7],
        (1..=9).flat_map(|i| [i as f64 / 10.0, 0.5]).collect(),
        vec![0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.5, 0.5],
    ];
    let h = 400;
    for pts in cases {
        let d = dispersion(&pts, 2, &[0.0, 0.0], &[1.0, 1.0], Norm::L2).unwrap();
        assert!(d.exact);
        let g = grid_dispersion(&pts, h);
        assert!(g <= d.radius + 1e-12, "grid {g} beats exact {}", d.radius);
        assert!(d.radius <= g + 0.5f64.sqrt() / h as f64 + 1e-12, "exact {} vs grid {g}", d.radius);
        // The centre is a point of the box with that distance to the nearest point.
        let c = &d.center;
        let nn = pts.chunks_exact(2).map(|p| Norm::L2.distance(p, c)).fold(f64::INFINITY, f64::min);
        assert!((nn - d.radius).abs() < 1e-12);
    }
    let one = dispersion(&[0.5, 0.5], 2, &[0.0, 0.0], &[1.0, 1.0], Norm::L2).unwrap();
    assert!((one.radius - 0.5f64.sqrt()).abs() < 1e-15);
}

#[test]
fn dispersion_estimate_is_a_close_lower_bound() {
    let mut rng = Pcg64::seed_from_u64(5);
    let pts: Vec<f64> = (0..80).map(|_| rng.next_unit()).collect();
    let exact = dispersion(&pts, 2, &[0.0; 2], &[1.0; 2], Norm::L2).unwrap().radius;
    let est = super::quality::dispersion_estimate_for_tests(&pts, 2, &[0.0; 2], &[1.0; 2], Norm::L2);
    assert!(est <= exact + 1e-12 && est >= 0.97 * exact, "estimate {est} vs exact {exact}");
    // L∞ in 2D and L2 in 3D go through the estimate.
    let d = dispersion(&pts, 2, &[0.0; 2], &[1.0; 2], Norm::LInf).unwrap();
    assert!(!d.exact && d.radius > 0.0 && d.radius <= exact + 1e-12);
    let d3 = dispersion(&[0.5, 0.5, 0.5], 3, &[0.0; 3], &[1.0; 3], Norm::L2).unwrap();
    assert!((d3.radius - 0.75f64.sqrt()).abs() < 1e-12, "one point in the centre: corner at √3/2");
}

#[test]
fn discrepancy_matches_closed_forms_and_brute_force() {
    // One point at 1/2 in 1D: ∫ (F_n(t) − t)² dt = 1/12.
    let t = discrepancy_l2_star(&[0.5], 1, &[0.0], &[1.0]).unwrap();
    assert!((t - (1.0f64 / 12.0).sqrt()).abs() < 1e-15);
    // Brute-force midpoint integration of (fraction inside [0, t) − t1 t2)² in 2D.
    let mut rng = Pcg64::seed_from_u64(1);
    let pts: Vec<f64> = (0..20).map(|_| rng.next_unit()).collect();
    let m = 400;
    let mut s = 0.0;
    for i in 0..m {
        for j in 0..m {
            let (tx, ty) = ((i as f64 + 0.5) / m as f64, (j as f64 + 0.5) / m as f64);
            let inside = pts.chunks_exact(2).filter(|p| p[0] < tx && p[1] < ty).count() as f64 / 10.0;
            s += (inside - tx * ty).powi(2);
        }
    }
    let brute = (s / (m * m) as f64).sqrt();
    let t = discrepancy_l2_star(&pts, 2, &[0.0; 2], &[1.0; 2]).unwrap();
    assert!((t - brute).abs() < 2e-3, "warnock {t} vs brute {brute}");
    // Scaling the box scales nothing.
    let scaled: Vec<f64> = pts.iter().map(|x| 3.0 * x - 1.0).collect();
    let t2 = discrepancy_l2_star(&scaled, 2, &[-1.0; 2], &[2.0; 2]).unwrap();
    assert!((t - t2).abs() < 1e-12);
}

#[test]
fn low_discrepancy_beats_rand_as_the_lecture_says() {
    let n = 1000;
    let sets: Vec<(&str, Vec<f64>)> = ["random", "halton", "hammersley", "sobol"]
        .iter()
        .map(|&name| {
            let mut s =
                AnySource::new(name, "lcg", 2, SourceOptions { seed: 1, n: n as u64, ..Default::default() })
                    .unwrap();
            let mut v = vec![0.0; 2 * n];
            for p in v.chunks_exact_mut(2) {
                s.next_point(p);
            }
            (name, v)
        })
        .collect();
    let disp: Vec<f64> =
        sets.iter().map(|(_, v)| dispersion(v, 2, &[0.0; 2], &[1.0; 2], Norm::L2).unwrap().radius).collect();
    let disc: Vec<f64> =
        sets.iter().map(|(_, v)| discrepancy_l2_star(v, 2, &[0.0; 2], &[1.0; 2]).unwrap()).collect();
    for k in 1..4 {
        assert!(disp[k] < disp[0], "{}: dispersion {} not below lcg's {}", sets[k].0, disp[k], disp[0]);
        assert!(
            disc[k] < disc[0] / 2.0,
            "{}: discrepancy {} not well below lcg's {}",
            sets[k].0,
            disc[k],
            disc[0]
        );
    }
}

/// `n` points of `source` in `dim` dimensions, flat.
fn draw_points(mut source: impl PointSource, n: usize, dim: usize) -> Vec<f64> {
    let mut v = vec![0.0; n * dim];
    for p in v.chunks_exact_mut(dim) {
        source.next_point(p);
    }
    v
}

#[test]
fn scrambled_sequences_keep_their_low_discrepancy() {
    // At n = 1000, every seeded scramble of every sequence stays well below the best of five
    // seeds of every random engine (in 2 and in 3 dimensions, SE(2)'s unit dimension).
    let n = 1000;
    for dim in [2, 3] {
        let (lo, hi) = (vec![0.0; dim], vec![1.0; dim]);
        let disc = |v: &[f64]| discrepancy_l2_star(v, dim, &lo, &hi).unwrap();
        let best_random = ENGINE_NAMES
            .iter()
            .flat_map(|&e| (0..5).map(move |seed| (e, seed)))
            .map(|(e, seed)| {
                let src = AnySource::new("random", e, dim, SourceOptions { seed, ..Default::default() });
                disc(&draw_points(src.unwrap(), n, dim))
            })
            .fold(f64::INFINITY, f64::min);
        for name in ["halton", "hammersley", "sobol"] {
            let mut seen = vec![];
            for seed in 0..5 {
                let o = SourceOptions { seed, scramble: true, n: n as u64, ..Default::default() };
                let pts = draw_points(AnySource::new(name, "pcg64", dim, o).unwrap(), n, dim);
                let d = disc(&pts);
                assert!(
                    d < best_random / 2.0,
                    "{name} seed {seed}, {dim}D: discrepancy {d} not well below random's best {best_random}"
                );
                assert!(!seen.contains(&pts), "{name}: seed {seed} repeats another seed's points");
                seen.push(pts);
            }
        }
    }
}

#[test]
fn planner_randomises_quasi_random_samplers_per_seed() {
    // Scrambled Halton fails on this scene for about half the seeds: its base-2 coordinate
    // (x) alternates halves with the sample index, as RRT-Connect alternates its trees, and
    // a scramble that flips the first digit sends every start-tree sample beyond the wall.
    // So runs are compared by iterations and vertices, solved or not, within 20,000
    // iterations.
    use crate::plan::{plan, PlanOptions, Problem};
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/narrow_passage.toml");
    let scene = crate::scene::Scene::load(file).unwrap();
    let problem = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
    let run = |sampler: &str, seed: u64, deterministic: bool| {
        let o = PlanOptions {
            sampler: sampler.parse().unwrap(),
            seed,
            deterministic,
            max_iterations: 20_000,
            ..Default::default()
        };
        plan(&problem, |q| scene.is_valid(q), &o).unwrap()
    };
    for sampler in ["halton", "sobol"] {
        let runs: Vec<_> = (0..5).map(|seed| run(sampler, seed, false)).collect();
        let mut iterations: Vec<usize> = runs.iter().map(|r| r.iterations).collect();
        let mut outcomes: Vec<(usize, usize)> = runs.iter().map(|r| (r.iterations, r.vertices)).collect();
        iterations.sort_unstable();
        iterations.dedup();
        outcomes.sort_unstable();
        outcomes.dedup();
        assert!(iterations.len() >= 2 && outcomes.len() >= 3, "{sampler}: 5 seeds, {outcomes:?}");
        let again = run(sampler, 3, false);
        assert_eq!(
            (again.iterations, again.vertices, &again.path),
            (runs[3].iterations, runs[3].vertices, &runs[3].path),
            "{sampler}: same seed, same run"
        );
        // The plain sequence: one run, whatever the seed (RRT-Connect makes no random choice
        // of its own before its path is found).
        let plain: Vec<_> = (0..3).map(|seed| run(sampler, seed, true)).collect();
        assert!(plain[0].solved, "{sampler}: plain");
        for r in &plain {
            assert_eq!(
                (r.iterations, r.vertices, r.raw_length),
                (plain[0].iterations, plain[0].vertices, plain[0].raw_length)
            );
        }
    }
}

#[test]
fn quality_rejects_bad_input() {
    let e = dispersion(&[], 2, &[0.0; 2], &[1.0; 2], Norm::L2).unwrap_err().to_string();
    assert!(e.contains("at least one point"), "{e}");
    let e = dispersion(&[0.1, f64::NAN], 2, &[0.0; 2], &[1.0; 2], Norm::L2).unwrap_err().to_string();
    assert!(e.contains("points[0][1]") && e.contains("NaN"), "{e}");
    assert!(dispersion(&[0.1, 0.2, 0.3], 2, &[0.0; 2], &[1.0; 2], Norm::L2).is_err());
    assert!(dispersion(&[0.1, 0.2], 2, &[1.0; 2], &[0.0; 2], Norm::L2).is_err());
    assert!(discrepancy_l2_star(&[0.1], 0, &[], &[]).is_err());
    let _ = RealVector::unit_cube(2).unwrap();
}

#[test]
fn voronoi_edges_lie_in_the_box_and_are_equidistant() {
    let mut rng = Pcg64::seed_from_u64(3);
    let pts: Vec<f64> = (0..40).map(|_| rng.next_unit()).collect();
    let edges = voronoi_edges_2d(&pts, &[0.0; 2], &[1.0; 2]).unwrap();
    assert!(edges.len() > 20);
    for e in &edges {
        for k in 0..4 {
            assert!((-1e-12..=1.0 + 1e-12).contains(&e[k]));
        }
        // The midpoint of a Voronoi edge has two nearest points at the same distance.
        let m = [(e[0] + e[2]) / 2.0, (e[1] + e[3]) / 2.0];
        let mut d: Vec<f64> = pts.chunks_exact(2).map(|p| Norm::L2.distance(p, &m)).collect();
        d.sort_by(f64::total_cmp);
        assert!((d[1] - d[0]).abs() < 1e-9, "{:?}", &d[..2]);
    }
}

#[test]
fn se3_sampler_is_deterministic_per_seed() {
    let se3 = Se3::new(&[0.0; 3], &[1.0; 3]).unwrap();
    let draw = |seed| {
        let src =
            AnySource::new("random", "mt19937", 6, SourceOptions { seed, ..Default::default() }).unwrap();
        SpaceSampler::new(se3.clone(), src).unwrap().sample_n(10)
    };
    assert_eq!(draw(1), draw(1));
    assert_ne!(draw(1), draw(2));
    let _ = So3;
}

#[test]
fn radical_inverse_fast_paths_agree_with_exact_rationals() {
    // Base 2 by bit reversal, other bases in 64-bit, the widest in 128-bit.
    for i in [0u64, 1, 2, 3, 1000, 123_456_789, (1 << 52) + 12345] {
        let mut rev = 0u128;
        let mut den = 1u128;
        let mut j = i;
        while j > 0 {
            rev = rev * 2 + (j % 2) as u128;
            den *= 2;
            j /= 2;
        }
        assert_eq!(radical_inverse(2, i), rev as f64 / den as f64, "i = {i}");
    }
    let big = u64::MAX - 5;
    let v = radical_inverse(7919, big);
    assert!((0.0..1.0).contains(&v));
    assert_eq!(radical_inverse(3, 3u64.pow(40)), 3f64.powi(-41));
}
