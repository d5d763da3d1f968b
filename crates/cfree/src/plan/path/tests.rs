//! Tests of `plan::path`: OMPL's published definitions (smoothness of a right angle, the
//! state count of `interpolate`), and property tests over random disc worlds and random
//! planned paths: no operation makes a path longer, moves its ends or makes it invalid —
//! under the validator it used, and for certified validation under the exact oracle (the
//! distance from each segment to each disc) — and the same seed gives the same path.

use super::*;
use crate::local::{rigid_motion_bound, FnClearance, Known};
use crate::plan::{plan, PlanOptions, Problem};
use crate::sample::Engine;
use crate::sample::{AnyEngine, EngineKind};
use crate::space::{AnySpace, Metric, RealVector};
use proptest::prelude::*;

type Discs = Vec<([f64; 2], f64)>;

fn free(discs: &Discs, q: &[f64]) -> bool {
    discs.iter().all(|(c, r)| (q[0] - c[0]).hypot(q[1] - c[1]) > *r)
}

fn clearance(discs: &Discs, q: &[f64]) -> f64 {
    discs.iter().map(|(c, r)| (q[0] - c[0]).hypot(q[1] - c[1]) - r).fold(f64::INFINITY, f64::min)
}

/// The exact distance from segment a–b to point c.
fn segment_point(a: &[f64], b: &[f64], c: &[f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 { (((c[0] - a[0]) * dx + (c[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (a[0] + t * dx - c[0]).hypot(a[1] + t * dy - c[1])
}

/// Every segment of the path misses every disc (exactly).
fn exactly_free(discs: &Discs, p: &Path<RealVector>) -> bool {
    (1..p.len()).all(|i| discs.iter().all(|(c, r)| segment_point(p.state(i - 1), p.state(i), c) > *r))
}

fn unit_square() -> RealVector {
    RealVector::new(&[0.0, 0.0], &[1.0, 1.0], 2.0).unwrap()
}

/// Discs that leave the corners (0.05, 0.05) and (0.95, 0.95) free.
fn world(seed: u64, count: usize) -> Discs {
    let mut rng = AnyEngine::from_kind(EngineKind::Pcg64, seed);
    let mut out = vec![];
    while out.len() < count {
        let c = [rng.next_unit(), rng.next_unit()];
        let r = 0.03 + 0.09 * rng.next_unit();
        let d = ([0.05, 0.05], [0.95, 0.95]);
        if (c[0] - d.0[0]).hypot(c[1] - d.0[1]) > r + 0.02 && (c[0] - d.1[0]).hypot(c[1] - d.1[1]) > r + 0.02
        {
            out.push((c, r));
        }
    }
    out
}

/// An RRT path across the world (long and jagged: much to simplify), or None.
fn raw_path(discs: &Discs, seed: u64) -> Option<Path<RealVector>> {
    let problem = Problem::new(unit_square(), &[0.05, 0.05], &[0.95, 0.95]);
    let o = PlanOptions {
        planner: "rrt".parse().unwrap(),
        seed,
        range: 0.08,
        max_iterations: 20_000,
        ..Default::default()
    };
    let r = plan(&problem, |q| free(discs, q), &o).ok()?;
    r.solved.then(|| Path::new(unit_square(), r.path).unwrap())
}

fn certified(discs: &Discs) -> CertifiedPathValidator<RealVector, impl crate::local::Clearance + '_> {
    let any = AnySpace::Real(unit_square());
    CertifiedPathValidator::new(
        unit_square(),
        FnClearance {
            clearance: move |q: &[f64], _enough: f64| clearance(discs, q),
            bound: move |a: &[f64], b: &[f64]| rigid_motion_bound(&any, 0.0, a, b).unwrap(),
        },
    )
}

fn discrete(discs: &Discs) -> DiscretePathValidator<RealVector, impl FnMut(&[f64]) -> bool + '_> {
    DiscretePathValidator::new(unit_square(), 0.01, move |q: &[f64]| free(discs, q)).unwrap()
}

/// Each operation, by number, on `p`.
fn apply(op: u8, p: &mut Path<RealVector>, v: &mut impl PathValidator, rng: &mut AnyEngine) {
    match op % 8 {
        0 => {
            p.reduce_vertices(v, rng, 0, 0, 0.33);
        }
        1 => {
            p.shortcut(v, rng, 0, 0, 0.33, 0.005);
        }
        2 => {
            p.collapse_close_vertices(v, 0, 0);
        }
        3 => {
            p.smooth_bspline(v, 3, 0.0);
        }
        4 => {
            p.simplify(v, rng, None);
        }
        5 => {
            p.check_and_repair(v, rng, 50);
        }
        6 => {
            p.rope_shortcut(v, 0.02, DEFAULT_ROPE_EQUIVALENCE);
        }
        _ => {
            let space = unit_square();
            p.perturb(v, rng, &mut |a: &[f64], b: &[f64]| space.distance(a, b), 0.05, 0, 0, 0.005);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    #[test]
    fn operations_never_lengthen_move_the_ends_or_invalidate(
        world_seed in 0u64..1000, plan_seed in 0u64..1000, ops in prop::collection::vec(0u8..8, 1..5),
        cert in any::<bool>(),
    ) {
        let discs = world(world_seed, 8);
        let Some(raw) = raw_path(&discs, plan_seed) else { return Ok(()) };
        // The raw path is planned with discrete checks: under certified validation only a
        // path whose segments all miss the discs can be held to the exact oracle (an
        // operation keeps the segments it does not replace).
        prop_assume!(!cert || exactly_free(&discs, &raw));
        let mut p = raw.clone();
        let mut rng = AnyEngine::from_kind(EngineKind::Pcg64, plan_seed);
        let (first, last) = (raw.state(0).to_vec(), raw.state(raw.len() - 1).to_vec());
        for &op in &ops {
            let before = p.length();
            if cert {
                apply(op, &mut p, &mut certified(&discs), &mut rng);
                prop_assert!(exactly_free(&discs, &p), "op {op} left a segment through a disc");
                prop_assert!(p.check(&mut certified(&discs)));
            } else {
                apply(op, &mut p, &mut discrete(&discs), &mut rng);
                prop_assert!(p.check(&mut discrete(&discs)), "op {op} left an invalid motion");
            }
            // Not longer, up to the rounding of dropping collinear states.
            let slack = before * super::simplifier::LENGTH_SLACK;
            prop_assert!(p.length() <= before + slack, "op {op}: {} > {before}", p.length());
            prop_assert_eq!(p.state(0), &first[..]);
            prop_assert_eq!(p.state(p.len() - 1), &last[..]);
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_simplified_path(world_seed in 0u64..1000, plan_seed in 0u64..1000) {
        let discs = world(world_seed, 8);
        let Some(raw) = raw_path(&discs, plan_seed) else { return Ok(()) };
        let run = || {
            let mut p = raw.clone();
            let mut rng = AnyEngine::from_kind(EngineKind::Pcg64, 11);
            p.simplify_max(&mut certified(&discs), &mut rng);
            p
        };
        let a = run();
        let b = run();
        prop_assert_eq!(a.flat(), b.flat());
        prop_assert!(a.length() <= raw.length() * (1.0 + super::simplifier::LENGTH_SLACK));
    }

    #[test]
    fn interpolation_keeps_the_geometry(world_seed in 0u64..1000, extra in 0usize..60, step in 0.005f64..0.3) {
        let discs = world(world_seed, 4);
        let Some(raw) = raw_path(&discs, world_seed) else { return Ok(()) };
        let mut p = raw.clone();
        p.interpolate(raw.len() + extra);
        prop_assert_eq!(p.len(), raw.len() + extra);
        prop_assert!((p.length() - raw.length()).abs() <= 1e-9 * raw.length());
        let mut q = raw.clone();
        q.interpolate_step(step).unwrap();
        prop_assert!((1..q.len()).all(|i| q.space().distance(q.state(i - 1), q.state(i)) <= step * (1.0 + 1e-9)));
        prop_assert!((q.length() - raw.length()).abs() <= 1e-9 * raw.length());
        // Every original state is still on the path, in order.
        let mut k = 0;
        for i in 0..q.len() {
            if k < raw.len() && q.state(i) == raw.state(k) {
                k += 1;
            }
        }
        prop_assert_eq!(k, raw.len());
    }
}

#[test]
fn simplification_takes_random_rrt_paths_near_the_straight_line() {
    // RRT paths with range 0.08 wander (20–45% longer than the straight line here); most
    // of these worlds leave a nearly straight way, which the simplifier should find.
    let straight = (0.9f64 * 0.9 * 2.0).sqrt();
    let mut excess = vec![];
    for seed in 0..10 {
        let discs = world(seed, 8);
        let Some(raw) = raw_path(&discs, seed) else { continue };
        let mut p = raw.clone();
        let mut rng = AnyEngine::from_kind(EngineKind::Pcg64, seed);
        assert!(p.simplify_max(&mut certified(&discs), &mut rng));
        assert!(exactly_free(&discs, &p));
        assert!(p.length() >= straight - 1e-12 && p.length() < raw.length());
        excess.push(p.length() / straight - 1.0);
    }
    assert!(excess.len() >= 8, "only {} worlds solved", excess.len());
    excess.sort_by(f64::total_cmp);
    assert!(excess[excess.len() / 2] < 0.03, "excess over the straight line {excess:?}");
}

#[test]
fn smoothness_is_ompls_definition() {
    let s = |pts: &[[f64; 2]]| {
        let flat: Vec<f64> = pts.iter().flatten().copied().collect();
        Path::new(RealVector::new(&[-5.0, -5.0], &[5.0, 5.0], 2.0).unwrap(), flat).unwrap().smoothness()
    };
    assert_eq!(s(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]), 0.0);
    // A right angle between unit segments: θ = π/2, k = 2θ / (a + b) = π/2.
    let right = s(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]);
    assert!((right - std::f64::consts::PI.powi(2) / 4.0).abs() < 1e-12, "{right}");
    // Two right angles add up; a sharper turn is less smooth.
    assert!((s(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [2.0, 1.0]]) - 2.0 * right).abs() < 1e-12);
    assert!(s(&[[0.0, 0.0], [1.0, 0.0], [0.0, 0.1]]) > right);
    assert_eq!(s(&[[0.0, 0.0], [1.0, 0.0]]), 0.0);
}

#[test]
fn measures_and_edits() {
    let sp = RealVector::new(&[0.0, 0.0], &[4.0, 4.0], 2.0).unwrap();
    let mut p = Path::new(sp.clone(), vec![0.0, 0.0, 3.0, 0.0, 3.0, 4.0]).unwrap();
    assert_eq!(p.length(), 7.0);
    assert_eq!(p.clearance(|q| q[0] + q[1]), 0.0);
    assert_eq!(p.clearance(|q| 10.0 - q[1]), 6.0);
    p.reverse();
    assert_eq!(p.flat(), &[3.0, 4.0, 3.0, 0.0, 0.0, 0.0]);
    p.subdivide();
    assert_eq!(p.len(), 5);
    assert_eq!(p.state(1), &[3.0, 2.0]);
    assert_eq!(p.length(), 7.0);
    // OMPL's interpolate(count): states spread by length (4 : 3 here).
    let mut q = Path::new(sp.clone(), vec![0.0, 0.0, 3.0, 0.0, 3.0, 4.0]).unwrap();
    q.interpolate(9);
    assert_eq!(q.len(), 9);
    assert_eq!(q.state(4), &[3.0, 0.0]);
    q.interpolate(3);
    assert_eq!(q.len(), 9, "fewer states than it has: unchanged");
    assert!(Path::new(sp.clone(), vec![0.0, 0.0, 1.0]).is_err());
    let e = Path::new(sp.clone(), vec![0.0, 0.0, f64::NAN, 1.0]).unwrap_err().to_string();
    assert!(e.contains("path state 1") && e.contains("finite"), "{e}");
    assert!(Path::from_states(sp.clone(), &[vec![0.0, 0.0], vec![1.0]]).is_err());
    assert!(q.interpolate_step(0.0).is_err());
    assert!(q.interpolate_step(f64::NAN).is_err());
    let empty = Path::new(sp, vec![]).unwrap();
    assert!(empty.is_empty() && empty.length() == 0.0 && empty.clearance(|_| 1.0) == f64::INFINITY);
}

#[test]
fn short_paths_are_left_alone() {
    let discs = world(1, 4);
    let mut rng = AnyEngine::from_kind(EngineKind::Pcg64, 1);
    let mut p = Path::new(unit_square(), vec![0.05, 0.05, 0.95, 0.95]).unwrap();
    let v = &mut discrete(&discs);
    assert!(!p.reduce_vertices(v, &mut rng, 0, 0, 0.33));
    assert!(!p.shortcut(v, &mut rng, 0, 0, 0.33, 0.005));
    assert!(!p.collapse_close_vertices(v, 0, 0));
    assert!(!p.smooth_bspline(v, 3, 0.0));
    assert!(!p.simplify_max(v, &mut rng));
    assert_eq!(p.len(), 2);
}

#[test]
fn check_and_repair_moves_an_invalid_state_off_an_obstacle() {
    let discs: Discs = vec![([0.5, 0.5], 0.1)];
    let mut p = Path::new(unit_square(), vec![0.1, 0.1, 0.5, 0.5, 0.9, 0.1]).unwrap();
    let mut rng = AnyEngine::from_kind(EngineKind::Pcg64, 3);
    assert!(!p.check(&mut certified(&discs)));
    let (was, now) = p.check_and_repair(&mut certified(&discs), &mut rng, 200);
    assert!(!was && now);
    assert!(p.check(&mut certified(&discs)) && exactly_free(&discs, &p));
    assert_eq!((p.state(0), p.state(2)), (&[0.1, 0.1][..], &[0.9, 0.1][..]));
    // A valid path is reported valid and left alone; an invalid end cannot be repaired.
    let before = p.clone();
    assert_eq!(p.check_and_repair(&mut certified(&discs), &mut rng, 10), (true, true));
    assert_eq!(p, before);
    let mut bad = Path::new(unit_square(), vec![0.5, 0.5, 0.9, 0.1]).unwrap();
    assert_eq!(bad.check_and_repair(&mut certified(&discs), &mut rng, 10), (false, false));
}

#[test]
fn se2_paths_simplify_under_the_scenes_certified_validation() {
    // The shipped narrow passage: RRT-Connect's raw paths, simplified under certified
    // validation, re-checked at a resolution ten times finer than the scene's.
    let scene =
        crate::scene::Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/narrow_passage.toml"))
            .unwrap();
    for seed in 0..3 {
        let o = PlanOptions { seed, validation: crate::plan::Validation::Discrete, ..scene.planner.clone() };
        let r = scene.plan(&o).unwrap();
        assert!(r.solved);
        let mut p = Path::new(scene.space.clone(), r.path.clone()).unwrap();
        let mut v = CertifiedPathValidator::new(scene.space.clone(), scene.clearance_query());
        let mut rng = AnyEngine::from_kind(EngineKind::Pcg64, seed);
        p.simplify_max(&mut v, &mut rng);
        assert!(p.length() <= r.length);
        let fine = crate::local::MotionValidator::new(scene.space.clone(), 0.001).unwrap();
        for i in 1..p.len() {
            assert!(fine.check_known(p.state(i - 1), p.state(i), Known::Start, &mut |q| scene.is_valid(q)));
        }
    }
}

#[test]
fn rope_shortcut_straightens_a_detour_in_free_space_and_is_deterministic() {
    let space = unit_square();
    let states = vec![0.1, 0.1, 0.1, 0.9, 0.5, 0.9, 0.9, 0.9, 0.9, 0.1];
    let mut v = DiscretePathValidator::new(space.clone(), 0.01, |_: &[f64]| true).unwrap();
    let mut a = Path::new(space.clone(), states.clone()).unwrap();
    assert!(a.rope_shortcut(&mut v, 0.05, DEFAULT_ROPE_EQUIVALENCE));
    assert!((a.length() - 0.8).abs() < 1e-9, "{}", a.length());
    assert_eq!((a.state(0), a.state(a.len() - 1)), (&[0.1, 0.1][..], &[0.9, 0.1][..]));
    let mut b = Path::new(space.clone(), states).unwrap();
    b.rope_shortcut(&mut v, 0.05, DEFAULT_ROPE_EQUIVALENCE);
    assert_eq!(a.flat(), b.flat());
    // Around a wall at x = 0.5 (y < 0.7) it hugs the wall's top corner: within delta of
    // the shortest path (0.1,0.1) → (0.5,0.7) → (0.9,0.1).
    let wall = |q: &[f64]| !(q[0] > 0.48 && q[0] < 0.52 && q[1] < 0.7);
    let mut v = DiscretePathValidator::new(space.clone(), 0.002, wall).unwrap();
    let mut c = Path::new(space, vec![0.1, 0.1, 0.1, 0.9, 0.9, 0.9, 0.9, 0.1]).unwrap();
    assert!(c.rope_shortcut(&mut v, 0.01, DEFAULT_ROPE_EQUIVALENCE));
    let best = 2.0 * (0.4f64.hypot(0.6));
    assert!(c.length() >= best - 0.05 && c.length() < best + 0.05, "{} vs {best}", c.length());
    assert!(c.check(&mut v));
    // Bad deltas do nothing.
    assert!(!c.rope_shortcut(&mut v, 0.0, 0.1) && !c.rope_shortcut(&mut v, f64::NAN, 0.1));
}

#[test]
fn perturb_lowers_a_state_cost_the_metric_cannot_see() {
    // The straight path runs along a costly band (y ≈ 0.5); perturbing moves it off the
    // band, lowering the cost integral (Simpson's rule per motion) while the path stays valid.
    let space = unit_square();
    let peak = |q: &[f64]| 1.0 + 1000.0 * (-(q[1] - 0.5).powi(2) / 0.0005).exp();
    let mut cost = |a: &[f64], b: &[f64]| {
        let m = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
        space.distance(a, b) * (peak(a) + 4.0 * peak(&m) + peak(b)) / 6.0
    };
    let discs: Discs = vec![([0.2, 0.8], 0.1)];
    let mut v = discrete(&discs);
    let mut p = Path::new(unit_square(), vec![0.1, 0.5, 0.9, 0.5]).unwrap();
    p.interpolate(20);
    let total = |p: &Path<RealVector>, c: &mut dyn FnMut(&[f64], &[f64]) -> f64| {
        (1..p.len()).map(|i| c(p.state(i - 1), p.state(i))).sum::<f64>()
    };
    let before = total(&p, &mut cost);
    let mut rng = AnyEngine::from_kind(EngineKind::Pcg64, 5);
    let mut any = false;
    for _ in 0..20 {
        any |= p.perturb(&mut v, &mut rng, &mut cost, 0.05, 200, 0, 0.005);
    }
    let after = total(&p, &mut cost);
    assert!(any && after < 0.9 * before, "{before} -> {after}");
    assert!(p.check(&mut v));
    assert_eq!((p.state(0), p.state(p.len() - 1)), (&[0.1, 0.5][..], &[0.9, 0.5][..]));
    // The same seed gives the same path.
    let mut q = Path::new(unit_square(), vec![0.1, 0.5, 0.9, 0.5]).unwrap();
    q.interpolate(20);
    let mut rng = AnyEngine::from_kind(EngineKind::Pcg64, 5);
    for _ in 0..20 {
        q.perturb(&mut v, &mut rng, &mut cost, 0.05, 200, 0, 0.005);
    }
    assert_eq!(p.flat(), q.flat());
}
