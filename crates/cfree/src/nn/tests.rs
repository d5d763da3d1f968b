//! Every structure × space × operation against the linear scan, on random, clustered,
//! duplicated and wrap-around data, with removals; the RRT-order cost test; bad input.

use super::*;
use crate::sample::{AnyEngine, Engine, SpaceSampler};
use crate::space::{Compound, FnMetric, Metric, RealVector, Se2, Se3, So2, So3, Space};
use proptest::prelude::*;
use rand_core::SeedableRng;

fn spaces() -> Vec<Box<dyn Space>> {
    vec![
        Box::new(RealVector::new(&[0.0; 3], &[1.0; 3], 2.0).unwrap()),
        Box::new(RealVector::new(&[-1.0; 5], &[1.0; 5], 1.0).unwrap()),
        Box::new(RealVector::new(&[0.0; 2], &[2.0, 1.0], f64::INFINITY).unwrap()),
        Box::new(RealVector::new(&[0.0; 3], &[1.0; 3], 3.0).unwrap()),
        Box::new(So2),
        Box::new(So3),
        Box::new(Se2::new(&[0.0; 2], &[1.0; 2]).unwrap()),
        Box::new(Se3::new(&[0.0; 3], &[1.0; 3]).unwrap()),
        Box::new(
            Compound::new(
                vec![
                    (Box::new(RealVector::new(&[0.0; 2], &[1.0; 2], 1.0).unwrap()), 2.0),
                    (Box::new(So2), 0.5),
                    (Box::new(So3), 1.0),
                ],
                2.0,
            )
            .unwrap(),
        ),
        Box::new(
            Compound::new(
                vec![(Box::new(Se2::new(&[0.0; 2], &[1.0; 2]).unwrap()), 1.0), (Box::new(So2), 3.0)],
                f64::INFINITY,
            )
            .unwrap(),
        ),
        // Four flat coordinates (the flat search at a run-time dimension).
        Box::new(
            Compound::new(
                vec![
                    (Box::new(RealVector::new(&[0.0; 2], &[1.0; 2], 2.0).unwrap()), 1.0),
                    (Box::new(So2), 0.5),
                    (Box::new(So2), 2.0),
                ],
                2.0,
            )
            .unwrap(),
        ),
        // Three flat coordinates with the angle first: the kd-tree's run-time angle mask at
        // a compile-time dimension (SE(2)'s own layout has its compile-time mask).
        Box::new(
            Compound::new(
                vec![
                    (Box::new(So2), 2.0),
                    (Box::new(RealVector::new(&[0.0; 2], &[1.0; 2], 2.0).unwrap()), 1.0),
                ],
                2.0,
            )
            .unwrap(),
        ),
    ]
}

/// How the test points are laid out.
#[derive(Debug, Clone, Copy)]
enum Layout {
    Uniform,
    Clustered,
    Duplicates,
    /// Angles on both sides of ±π, quaternions with both signs.
    WrapAround,
    /// Uniform points sorted by their first coordinate, so one-by-one insertion grows a
    /// single spine of the kd-tree (its partial rebuilds keep it shallow).
    Sorted,
}

fn points(space: &dyn Space, n: usize, layout: Layout, seed: u64) -> Vec<f64> {
    let d = space.dim();
    let mut s = SpaceSampler::new(space.boxed_clone(), AnyEngine::new("pcg64", seed).unwrap()).unwrap();
    let mut rng = crate::sample::Pcg64::seed_from_u64(seed ^ 0x5eed);
    let mut out = Vec::with_capacity(n * d);
    match layout {
        Layout::Uniform => out = s.sample_n(n),
        Layout::Clustered => {
            let centres = s.sample_n(4);
            let mut q = vec![0.0; d];
            let mut g = vec![0.0; d];
            for i in 0..n {
                s.sample(&mut q);
                let c = &centres[(i % 4) * d..(i % 4 + 1) * d];
                space.interpolate(c, &q, 0.02 * rng.next_unit(), &mut g);
                out.extend_from_slice(&g);
            }
        }
        Layout::Duplicates => {
            let base = s.sample_n(n / 4 + 1);
            for i in 0..n {
                let j = (rng.next_unit() * (n / 4 + 1) as f64) as usize;
                let _ = i;
                out.extend_from_slice(&base[j * d..(j + 1) * d]);
            }
        }
        Layout::Sorted => {
            let mut rows: Vec<Vec<f64>> = s.sample_n(n).chunks_exact(d).map(<[f64]>::to_vec).collect();
            rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
            out = rows.concat();
        }
        Layout::WrapAround => {
            let topo = space.topology();
            let mut q = vec![0.0; d];
            for _ in 0..n {
                s.sample(&mut q);
                push_wrapped(&topo, 0, &mut q, &mut rng);
                out.extend_from_slice(&q);
            }
        }
    }
    out
}

/// Moves angles next to ±π (either side, sometimes unwrapped) and flips quaternion signs.
fn push_wrapped(
    t: &crate::space::Topology,
    off: usize,
    q: &mut [f64],
    rng: &mut crate::sample::Pcg64,
) -> usize {
    use crate::space::Topology;
    use std::f64::consts::PI;
    match t {
        Topology::Angle => {
            let e = 0.05 * rng.next_unit();
            q[off] = if rng.next_unit() < 0.5 { PI - e } else { -PI + e };
            1
        }
        Topology::Quaternion => {
            if rng.next_unit() < 0.5 {
                for v in &mut q[off..off + 4] {
                    *v = -*v;
                }
            }
            4
        }
        Topology::Product { parts, .. } => {
            let mut o = off;
            for (p, _) in parts {
                o += push_wrapped(p, o, q, rng);
            }
            o - off
        }
        other => other.len(),
    }
}

fn structures(space: &dyn Space) -> Vec<(&'static str, Box<dyn NearestNeighbors>)> {
    vec![
        ("kdtree", Box::new(KdTree::with_leaf_size(space.boxed_clone(), 4))),
        ("kdtree-default", Box::new(KdTree::new(space.boxed_clone()))),
        ("gnat", Box::new(Gnat::with_params(space.boxed_clone(), 4, 5).unwrap())),
        ("gnat-default", Box::new(Gnat::new(space.boxed_clone()))),
    ]
}

fn assert_same(name: &str, what: &str, got: &[Neighbor], want: &[Neighbor]) {
    assert_eq!(got.len(), want.len(), "{name} {what}: {} results, want {}", got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        assert_eq!(
            (g.id, g.distance.to_bits()),
            (w.id, w.distance.to_bits()),
            "{name} {what}: {g:?} vs {w:?}"
        );
    }
}

fn compare_all(
    reference: &Linear<Box<dyn Space>>,
    s: &dyn NearestNeighbors,
    name: &str,
    queries: &[f64],
    d: usize,
) {
    assert_eq!(s.len(), reference.len(), "{name}: len");
    // Queries that return every point (k past the size, an unbounded radius) are asked of
    // the small sets only: on the larger ones they cost 90% of the time and test nothing
    // the small sets do not (the larger sets are there for deep trees and their rebuilds).
    let whole = reference.len() <= 1000;
    for q in queries.chunks_exact(d) {
        let want = reference.nearest(q).unwrap();
        let got = s.nearest(q).unwrap();
        assert_eq!(
            got.map(|n| (n.id, n.distance.to_bits())),
            want.map(|n| (n.id, n.distance.to_bits())),
            "{name}: nearest"
        );
        let ks: &[usize] = if whole { &[1, 3, 10, reference.len() + 3] } else { &[1, 3, 10, 40] };
        for &k in ks {
            assert_same(
                name,
                &format!("k_nearest({k})"),
                &s.k_nearest(q, k).unwrap(),
                &reference.k_nearest(q, k).unwrap(),
            );
        }
        let knn = reference.k_nearest(q, 5).unwrap();
        let mut radii = if whole { vec![0.0, 1e9] } else { vec![0.0] };
        if let Some(n) = knn.last() {
            radii.push(n.distance);
        }
        if let Some(n) = knn.first() {
            radii.push(n.distance);
        }
        for r in radii {
            let want = reference.within_radius(q, r).unwrap();
            assert_same(name, &format!("within_radius({r})"), &s.within_radius(q, r).unwrap(), &want);
            let mut unsorted = s.within_radius_unsorted(q, r).unwrap();
            super::sort_neighbors(&mut unsorted);
            assert_same(name, &format!("within_radius_unsorted({r})"), &unsorted, &want);
            // Appended after what the buffer held, which stays; a bad radius leaves it alone.
            let mut buf = vec![Neighbor { id: usize::MAX, distance: -1.0 }];
            s.within_radius_into(q, r, &mut buf).unwrap();
            assert_eq!((buf[0].id, buf[0].distance), (usize::MAX, -1.0), "{name}: within_radius_into kept");
            assert_same(name, &format!("within_radius_into({r})"), &buf[1..], &want);
            assert!(s.within_radius_into(q, f64::NAN, &mut buf).is_err());
            assert_eq!(buf.len(), want.len() + 1, "{name}: within_radius_into(NaN) changed the buffer");
            // The early exit: None exactly when more than `max` points are within r.
            for max in [0, 1, 2, want.len().saturating_sub(1), want.len(), want.len() + 1] {
                let got = s.within_radius_at_most(q, r, max).unwrap();
                match got {
                    None => {
                        assert!(want.len() > max, "{name}: at_most({r}, {max}) refused {} points", want.len())
                    }
                    Some(mut v) => {
                        assert!(want.len() <= max, "{name}: at_most({r}, {max}) gave {} points", v.len());
                        super::sort_neighbors(&mut v);
                        assert_same(name, &format!("within_radius_at_most({r}, {max})"), &v, &want);
                    }
                }
            }
        }
    }
}

fn run_case(n: usize, layout: Layout, seed: u64, removals: usize, bulk: bool) {
    for space in spaces() {
        let d = space.dim();
        let pts = points(space.as_ref(), n, layout, seed);
        let mut queries = points(space.as_ref(), 12, Layout::Uniform, seed + 1);
        queries.extend_from_slice(&pts[..(3 * d).min(pts.len())]);
        queries.extend(points(space.as_ref(), 6, Layout::WrapAround, seed + 2));
        let mut reference = Linear::new(space.boxed_clone());
        reference.add_many(&pts).unwrap();
        let mut rng = crate::sample::Pcg64::seed_from_u64(seed);
        let victims: Vec<usize> =
            (0..removals.min(n)).map(|_| (rng.next_unit() * n as f64) as usize).collect();
        for (name, mut s) in structures(space.as_ref()) {
            let name = format!("{name} on {} ({layout:?}, n={n}, bulk={bulk})", space.name());
            let ids = if bulk {
                s.add_many(&pts).unwrap()
            } else {
                pts.chunks_exact(d).map(|q| s.add(q).unwrap()).collect()
            };
            assert_eq!(ids, (0..n).collect::<Vec<_>>(), "{name}: ids");
            compare_all(&reference, s.as_ref(), &name, &queries, d);
            let mut r2 = Linear::new(space.boxed_clone());
            r2.add_many(&pts).unwrap();
            for &v in &victims {
                if r2.point(v).is_some() {
                    r2.remove(v).unwrap();
                    s.remove(v).unwrap();
                }
            }
            compare_all(&r2, s.as_ref(), &format!("{name} after removals"), &queries, d);
            // Insert again after removals: ids keep counting.
            let extra = points(space.as_ref(), 5, Layout::Clustered, seed + 3);
            for q in extra.chunks_exact(d) {
                assert_eq!(s.add(q).unwrap(), r2.add(q).unwrap());
            }
            compare_all(&r2, s.as_ref(), &format!("{name} after re-insertion"), &queries, d);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn uniform_matches_linear(n in 1usize..400, seed in 0u64..1000, removals in 0usize..150, bulk in any::<bool>()) {
        run_case(n, Layout::Uniform, seed, removals, bulk);
    }

    #[test]
    fn clustered_matches_linear(n in 1usize..400, seed in 0u64..1000, removals in 0usize..150, bulk in any::<bool>()) {
        run_case(n, Layout::Clustered, seed, removals, bulk);
    }

    #[test]
    fn duplicates_match_linear(n in 1usize..300, seed in 0u64..1000, removals in 0usize..100, bulk in any::<bool>()) {
        run_case(n, Layout::Duplicates, seed, removals, bulk);
    }

    #[test]
    fn wrap_around_matches_linear(n in 1usize..300, seed in 0u64..1000, removals in 0usize..100, bulk in any::<bool>()) {
        run_case(n, Layout::WrapAround, seed, removals, bulk);
    }

    #[test]
    fn sorted_matches_linear(n in 1usize..400, seed in 0u64..1000, removals in 0usize..150) {
        run_case(n, Layout::Sorted, seed, removals, false);
    }
}

#[test]
fn larger_sets_match_linear() {
    run_case(3000, Layout::Uniform, 7, 1000, false);
    run_case(3000, Layout::Clustered, 8, 200, true);
    run_case(3000, Layout::Sorted, 9, 300, false);
}

/// Sorted insertion (points along a line) used to grow one spine a level per half leaf:
/// 10⁵ points gave depth 3,765 and O(n²) inserts. Partial rebuilds keep the depth within a
/// small multiple of log2(n / leaf), and the answers stay the linear scan's.
#[test]
fn the_test_spaces_reach_every_kd_tree_search() {
    let kinds: std::collections::BTreeSet<&str> =
        spaces().into_iter().map(|s| KdTree::new(s).search_kind()).collect();
    assert_eq!(kinds.into_iter().collect::<Vec<_>>(), ["euclidean", "flat", "flat3", "general", "se2"]);
}

/// The SE(2) leaf sweep (small trees, on AVX2) against the linear scan after every change,
/// bit for bit: insertions past the sweep's leaf limit (it hands over to the walk),
/// removals, and the rebuilds they trigger.
#[test]
fn the_se2_leaf_sweep_matches_linear_through_its_limits() {
    let space = Se2::new(&[0.0; 2], &[1.0; 2]).unwrap();
    let pts = points(&space, 8000, Layout::Uniform, 11);
    let qs = points(&space, 64, Layout::WrapAround, 12);
    let mut tree = KdTree::new(space.clone());
    let mut lin = Linear::new(space.boxed_clone());
    let mut rng = crate::sample::Pcg64::seed_from_u64(13);
    let (mut swept, mut walked) = (0, 0);
    let key = |n: Option<Neighbor>| n.map(|n| (n.id, n.distance.to_bits()));
    for (i, p) in pts.chunks_exact(3).enumerate() {
        assert_eq!(tree.add(p).unwrap(), lin.add(p).unwrap());
        if i % 5 == 2 {
            let v = (rng.next_unit() * i as f64) as usize;
            if lin.point(v).is_some() {
                lin.remove(v).unwrap();
                tree.remove(v).unwrap();
            }
        }
        match tree.sweeping() {
            Some(true) => swept += 1,
            Some(false) => walked += 1,
            None => {}
        }
        let q = &qs[(i % 64) * 3..(i % 64) * 3 + 3];
        assert_eq!(key(tree.nearest(q).unwrap()), key(lin.nearest(q).unwrap()), "after {i} insertions");
    }
    if tree.sweeping().is_some() {
        assert!(
            swept > 1000 && walked > 500,
            "swept {swept} times, walked {walked}; {} leaves at the end",
            tree.leaf_count()
        );
    }
}

#[test]
fn the_kd_tree_answers_the_same_with_and_without_avx2() {
    for space in spaces() {
        let d = space.dim();
        let pts = points(space.as_ref(), 3000, Layout::Uniform, 5);
        let qs = points(space.as_ref(), 300, Layout::Uniform, 6);
        let mut a = KdTree::new(space.boxed_clone());
        let mut b = KdTree::new(space.boxed_clone()).without_avx2();
        for p in pts.chunks_exact(d) {
            a.add(p).unwrap();
            b.add(p).unwrap();
        }
        let key = |v: Vec<Neighbor>| v.into_iter().map(|n| (n.id, n.distance.to_bits())).collect::<Vec<_>>();
        for q in qs.chunks_exact(d) {
            let (x, y) = (a.nearest(q).unwrap().unwrap(), b.nearest(q).unwrap().unwrap());
            assert_eq!((x.id, x.distance.to_bits()), (y.id, y.distance.to_bits()), "{}", a.search_kind());
            assert_eq!(key(a.k_nearest(q, 7).unwrap()), key(b.k_nearest(q, 7).unwrap()));
            let r = x.distance * 3.0;
            assert_eq!(key(a.within_radius(q, r).unwrap()), key(b.within_radius(q, r).unwrap()));
        }
    }
}

#[test]
fn sorted_insertion_keeps_the_kd_tree_shallow() {
    for (n, reverse) in [(20_000usize, false), (20_000, true)] {
        let r = RealVector::unit_cube(3).unwrap();
        let mut t = KdTree::new(r.clone());
        let mut lin = Linear::new(r);
        for i in 0..n {
            let x = if reverse { (n - i) as f64 } else { i as f64 } / n as f64;
            let q = [x, 0.5, 0.25 + 0.5 * x];
            t.add(&q).unwrap();
            lin.add(&q).unwrap();
        }
        let bound = 3.0 * ((n / KDTREE_DEFAULT_LEAF_SIZE) as f64).log2() + 4.0;
        assert!((t.depth() as f64) <= bound, "depth {} for {n} sorted points (bound {bound})", t.depth());
        for q in [[0.0, 0.5, 0.25], [1.0, 0.5, 0.75], [0.5, 0.1, 0.9], [0.37, 0.5, 0.435]] {
            let (a, b) = (t.nearest(&q).unwrap().unwrap(), lin.nearest(&q).unwrap().unwrap());
            assert_eq!((a.id, a.distance.to_bits()), (b.id, b.distance.to_bits()));
            assert_same(
                "sorted kd-tree",
                "k_nearest(7)",
                &t.k_nearest(&q, 7).unwrap(),
                &lin.k_nearest(&q, 7).unwrap(),
            );
        }
    }
}

#[test]
fn empty_structures_answer_empty() {
    for space in spaces() {
        let q = points(space.as_ref(), 1, Layout::Uniform, 1);
        let mut all: Vec<(&str, Box<dyn NearestNeighbors>)> = structures(space.as_ref());
        all.push(("linear", Box::new(Linear::new(space.boxed_clone()))));
        for (name, mut s) in all {
            assert!(s.is_empty());
            assert_eq!(s.nearest(&q).unwrap(), None, "{name}");
            assert!(s.k_nearest(&q, 3).unwrap().is_empty());
            assert!(s.within_radius(&q, 10.0).unwrap().is_empty());
            let id = s.add(&q).unwrap();
            s.remove(id).unwrap();
            assert_eq!(s.nearest(&q).unwrap(), None, "{name} after add and remove");
            s.add(&q).unwrap();
            s.clear();
            assert_eq!(s.len(), 0);
            assert_eq!(s.add(&q).unwrap(), 0, "{name}: ids restart after clear");
            assert_eq!(s.point(0), Some(&q[..]));
        }
    }
}

#[test]
fn user_metric_works_in_gnat_and_the_kdtree_falls_back() {
    // A weighted L1 metric the structures know nothing about.
    let f = FnMetric::new(3, |a: &[f64], b: &[f64]| {
        (a[0] - b[0]).abs() + 2.0 * (a[1] - b[1]).abs() + (a[2] - b[2]).abs()
    });
    let f2 = FnMetric::new(3, |a: &[f64], b: &[f64]| {
        (a[0] - b[0]).abs() + 2.0 * (a[1] - b[1]).abs() + (a[2] - b[2]).abs()
    });
    let f3 = FnMetric::new(3, |a: &[f64], b: &[f64]| {
        (a[0] - b[0]).abs() + 2.0 * (a[1] - b[1]).abs() + (a[2] - b[2]).abs()
    });
    let pts = points(&RealVector::unit_cube(3).unwrap(), 500, Layout::Uniform, 3);
    let mut lin = Linear::new(f);
    let mut g = Gnat::new(f2);
    let mut k = KdTree::new(f3);
    assert!(!k.prunes());
    lin.add_many(&pts).unwrap();
    g.add_many(&pts).unwrap();
    k.add_many(&pts).unwrap();
    for q in points(&RealVector::unit_cube(3).unwrap(), 20, Layout::Uniform, 4).chunks_exact(3) {
        assert_same("gnat(fn)", "knn", &g.k_nearest(q, 7).unwrap(), &lin.k_nearest(q, 7).unwrap());
        assert_same("kdtree(fn)", "knn", &k.k_nearest(q, 7).unwrap(), &lin.k_nearest(q, 7).unwrap());
    }
    assert_eq!(lin.metric().dim(), 3);
}

/// Inserts n points the way an RRT does — each a short step from its nearest neighbour
/// towards a random sample — and returns the mean distance evaluations per `nearest` over
/// the last 200 insertions.
fn rrt_order_cost(s: &mut dyn NearestNeighbors, space: &dyn Space, n: usize) -> f64 {
    let d = space.dim();
    let mut sampler = SpaceSampler::new(space.boxed_clone(), AnyEngine::new("pcg64", 11).unwrap()).unwrap();
    let mut start = vec![0.0; d];
    space.map_unit(&vec![0.5; space.unit_dim()], &mut start);
    s.add(&start).unwrap();
    let (mut q, mut step) = (vec![0.0; d], vec![0.0; d]);
    let mut before = 0;
    for i in 1..n {
        if i == n - 200 {
            before = s.distance_evaluations();
        }
        sampler.sample(&mut q);
        let near = s.nearest(&q).unwrap().unwrap();
        let from = s.point(near.id).unwrap().to_vec();
        let t = if near.distance > 0.05 { 0.05 / near.distance } else { 1.0 };
        space.interpolate(&from, &q, t, &mut step);
        s.add(&step).unwrap();
    }
    (s.distance_evaluations() - before) as f64 / 200.0
}

#[test]
fn rrt_order_insertion_keeps_queries_logarithmic() {
    let spaces: Vec<Box<dyn Space>> =
        vec![Box::new(RealVector::unit_cube(3).unwrap()), Box::new(Se2::new(&[0.0; 2], &[1.0; 2]).unwrap())];
    for space in spaces {
        for name in ["kdtree", "gnat"] {
            let mk = || -> Box<dyn NearestNeighbors> {
                match name {
                    "kdtree" => Box::new(KdTree::new(space.boxed_clone())),
                    _ => Box::new(Gnat::new(space.boxed_clone())),
                }
            };
            let small = rrt_order_cost(mk().as_mut(), space.as_ref(), 1000);
            let large = rrt_order_cost(mk().as_mut(), space.as_ref(), 16000);
            // A linear scan would cost 16× more; logarithmic growth is well under 3×.
            assert!(
                large < 3.0 * small,
                "{name} on {}: {small:.0} → {large:.0} evaluations per query",
                space.name()
            );
            assert!(
                large < 16000.0 / 10.0,
                "{name} on {}: {large:.0} evaluations per query at n = 16000",
                space.name()
            );
        }
    }
}

#[test]
fn kdtree_depth_stays_logarithmic_under_rrt_order() {
    let space = RealVector::unit_cube(2).unwrap();
    let mut t = KdTree::new(space.clone());
    rrt_order_cost(&mut t, &space, 20000);
    let depth = t.depth();
    let ideal = (20000.0f64 / KDTREE_DEFAULT_LEAF_SIZE as f64).log2();
    assert!((depth as f64) < 2.0 * ideal + 4.0, "depth {depth}, ideal {ideal:.1}");
}

#[test]
fn bad_input_is_rejected_and_the_structure_still_answers() {
    let se3: Box<dyn Space> = Box::new(Se3::new(&[0.0; 3], &[1.0; 3]).unwrap());
    let pts = points(se3.as_ref(), 200, Layout::Uniform, 9);
    let mut reference = Linear::new(se3.clone());
    reference.add_many(&pts).unwrap();
    let mut all = structures(se3.as_ref());
    all.push(("linear", Box::new(Linear::new(se3.clone()))));
    let good = &pts[..7];
    for (name, mut s) in all {
        s.add_many(&pts).unwrap();
        let msg = |r: Result<()>| r.unwrap_err().to_string();
        let e = msg(s.add(&[0.0; 6]).map(|_| ()));
        assert!(e.contains("dimension 7"), "{name}: {e}");
        let e = msg(s.add(&[0.5, f64::NAN, 0.5, 0.0, 0.0, 0.0, 1.0]).map(|_| ()));
        assert!(e.contains("q[1]") && e.contains("NaN"), "{name}: {e}");
        let e = msg(s.add(&[0.5, 0.5, f64::INFINITY, 0.0, 0.0, 0.0, 1.0]).map(|_| ()));
        assert!(e.contains("q[2]") && e.contains("inf"), "{name}: {e}");
        let e = msg(s.add(&[0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 1.1]).map(|_| ()));
        assert!(e.contains("unit norm"), "{name}: {e}");
        let e = msg(s.nearest(&[0.5; 3]).map(|_| ()));
        assert!(e.contains("length"), "{name}: {e}");
        let e = msg(s.k_nearest(good, 0).map(|_| ()));
        assert!(e.contains('k'), "{name}: {e}");
        let e = msg(s.within_radius(good, -1.0).map(|_| ()));
        assert!(e.contains("radius") && e.contains("-1"), "{name}: {e}");
        assert!(s.within_radius(good, f64::NAN).is_err());
        let e = msg(s.remove(10_000));
        assert!(e.contains("10000"), "{name}: {e}");
        s.remove(3).unwrap();
        let e = msg(s.remove(3));
        assert!(e.contains("removed already"), "{name}: {e}");
        let mut bad_batch = pts[..14].to_vec();
        bad_batch[9] = f64::NAN;
        let e = msg(s.add_many(&bad_batch).map(|_| ()));
        assert!(e.contains("point 1"), "{name}: {e}");
        assert_eq!(s.len(), 199, "{name}: nothing inserted by failed calls");
        // A batch removal with one bad id removes nothing (issue #22, class 4).
        let e = msg(s.remove_many(&[0, 1_000_000_000]));
        assert!(e.contains("ids[1]") && e.contains("1000000000"), "{name}: {e}");
        let e = msg(s.remove_many(&[0, 5, 0]));
        assert!(e.contains("listed twice"), "{name}: {e}");
        let e = msg(s.remove_many(&[0, 3]));
        assert!(e.contains("ids[1]") && e.contains("removed already"), "{name}: {e}");
        assert!(s.point(0).is_some() && s.point(5).is_some(), "{name}: failed batches removed nothing");
        assert_eq!(s.len(), 199, "{name}: nothing removed by failed calls");
        s.remove_many(&[]).unwrap();
        let mut r2 = Linear::new(se3.clone());
        r2.add_many(&pts).unwrap();
        r2.remove(3).unwrap();
        compare_all(&r2, s.as_ref(), &format!("{name} after bad input"), &pts[..70], 7);
    }
    let _ = reference;
    assert!(Gnat::with_params(So2, 3, 50).is_err());
    assert!(Gnat::with_params(So2, 13, 50).is_err());
    assert!(Gnat::with_params(So2, 8, 0).is_err());
    let e = AnyNearestNeighbors::new("octree", So2).err().unwrap().to_string();
    assert!(e.contains("octree") && e.contains("gnat"), "{e}");
}

#[test]
fn structures_by_name() {
    for name in NN_NAMES {
        let mut s = AnyNearestNeighbors::new(name, So2).unwrap();
        s.add_many(&[0.1, 3.1, -3.1]).unwrap();
        let n = s.nearest(&[3.13]).unwrap().unwrap();
        assert_eq!(n.id, 1, "{name}");
        let n = s.nearest(&[-3.13]).unwrap().unwrap();
        assert_eq!(n.id, 2, "{name}");
        // Across ±π: 3.1 and −3.1 are 2π − 6.2 ≈ 0.083 apart.
        let r = s.within_radius(&[3.1], 0.1).unwrap();
        assert_eq!(r.iter().map(|n| n.id).collect::<Vec<_>>(), vec![1, 2], "{name}");
        assert_eq!(s.dim(), 1);
        assert!(s.point(0).is_some());
        assert!(s.distance_evaluations() > 0 || name == "linear");
    }
    let _ = So3.dim();
}
