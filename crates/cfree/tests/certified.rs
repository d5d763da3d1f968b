//! Certified motion validation against an independent exact oracle (issue #21): on the
//! narrow passage and the maze, (1) every path every planner returns with certified
//! validation, re-checked at 1e-4 spacing with an exact convex-polygon intersection written
//! here (separating axes), penetrates nothing, while discrete validation (measured) does
//! return some penetrating paths; (2) on random motions near the obstacles, the certified
//! validator never accepts a motion the oracle rejects, and accepts motions that stay well
//! clear; (3) on the other shipped geometric scenes (SE(2), SE(3) with boxes and meshes,
//! Dubins, Reeds–Shepp), every planner's certified paths pass a fine discrete re-check (every
//! 1e-4 of each component's extent, exact intersection tests), and whatever the certified
//! validator accepts there, the fine re-check accepts. Cost: a few seconds in
//! release. The long version: `CFREE_CERT_SEEDS=100 CFREE_CERT_MOTIONS=100000 cargo test
//! --release -p cfree --test certified` (seeds per planner and scene; random motions per
//! scene).

use cfree::collide::planar::{Pose, Shape};
use cfree::local::{CertifiedValidator, Known, MotionValidator};
use cfree::plan::{PlanOptions, PlannerKind, Validation};
use cfree::sample::{Engine, Mt19937};
use cfree::scene::Scene;
use cfree::space::{AnySpace, Metric, Space};

/// A count from the environment (the long run), or the quick default.
fn env_count(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn scene(name: &str) -> Scene {
    Scene::load(format!("{}/../../scenes/{name}.toml", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// The oracle's view of a scene: the robot's corners in its body frame and every obstacle's
/// corners in the world (all shapes of these scenes are rectangles).
struct Oracle {
    robot: Vec<[f64; 2]>,
    obstacles: Vec<Vec<[f64; 2]>>,
}

fn corners(shape: &Shape, pose: &Pose) -> Vec<[f64; 2]> {
    assert!(matches!(shape, Shape::Rectangle { .. }), "the oracle knows rectangles only");
    shape.outline(pose, 4).iter().map(|p| [p.x, p.y]).collect()
}

impl Oracle {
    fn new(s: &Scene) -> Oracle {
        let (w, r) = s.planar.as_ref().expect("a planar scene");
        let robot = r.parts.iter().flat_map(|(sh, p)| corners(sh, p)).collect();
        let obstacles = w.obstacles().map(|(sh, p)| corners(sh, p)).collect();
        Oracle { robot, obstacles }
    }

    /// Whether the robot at q = [x, y, θ] overlaps (or touches) an obstacle: separating axes
    /// of two convex polygons, the edge normals of both.
    fn collides(&self, q: &[f64]) -> bool {
        let (s, c) = q[2].sin_cos();
        let robot: Vec<[f64; 2]> =
            self.robot.iter().map(|p| [q[0] + c * p[0] - s * p[1], q[1] + s * p[0] + c * p[1]]).collect();
        self.obstacles.iter().any(|o| {
            let separated_on = |poly: &[[f64; 2]]| {
                (0..poly.len()).any(|i| {
                    let (p, r) = (poly[i], poly[(i + 1) % poly.len()]);
                    let n = [r[1] - p[1], p[0] - r[0]];
                    let proj = |v: &[f64; 2]| v[0] * n[0] + v[1] * n[1];
                    let (lo_a, hi_a) =
                        robot.iter().map(proj).fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(x), h.max(x)));
                    let (lo_b, hi_b) =
                        o.iter().map(proj).fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(x), h.max(x)));
                    hi_a < lo_b || hi_b < lo_a
                })
            };
            !(separated_on(&robot) || separated_on(o))
        })
    }

    /// Whether some state of the straight SE(2) motion a → b, sampled so that no robot
    /// point moves more than `spacing` between samples, collides.
    fn motion_collides(&self, space: &AnySpace, a: &[f64], b: &[f64], spacing: f64) -> bool {
        let r = self.robot.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
        let dth = cfree::space::wrap_angle(b[2] - a[2]).abs();
        let sweep = (b[0] - a[0]).hypot(b[1] - a[1]) + r * dth;
        let n = ((sweep / spacing).ceil() as usize).max(1);
        let mut q = vec![0.0; 3];
        (0..=n).any(|i| {
            space.interpolate(a, b, i as f64 / n as f64, &mut q);
            self.collides(&q)
        })
    }
}

/// Penetrating paths among those returned by every planner over `seeds`.
fn penetrations(s: &Scene, validation: Validation, seeds: u64) -> (usize, usize) {
    let oracle = Oracle::new(s);
    let (mut solved, mut bad) = (0, 0);
    for planner in PlannerKind::ALL {
        for seed in 0..seeds {
            let star = planner.optimizes();
            let o = PlanOptions {
                planner,
                seed,
                validation,
                simplify: true,
                time_limit: 5.0,
                max_iterations: if star { 1500 } else { 20_000 },
                ..s.planner.clone()
            };
            let r = s.plan(&o).unwrap();
            assert_eq!(r.validation, validation);
            if !r.solved {
                continue;
            }
            solved += 1;
            let states = r.states();
            if states.windows(2).any(|w| oracle.motion_collides(&s.space, w[0], w[1], 1e-4)) {
                bad += 1;
            }
        }
    }
    (solved, bad)
}

#[test]
fn certified_paths_of_every_planner_penetrate_nothing_and_discrete_ones_do() {
    let mut discrete_bad = 0;
    for name in ["narrow_passage", "maze"] {
        let s = scene(name);
        let seeds = env_count("CFREE_CERT_SEEDS", 4);
        let (solved, bad) = penetrations(&s, Validation::Certified, seeds);
        assert!(solved >= 10, "{name}: only {solved} solved");
        assert_eq!(bad, 0, "{name}: {bad} of {solved} certified paths penetrate an obstacle");
        let (dsolved, bad) = penetrations(&s, Validation::Discrete, seeds);
        eprintln!("{name}: certified 0 of {solved} paths penetrate; discrete {bad} of {dsolved}");
        discrete_bad += bad;
    }
    assert!(discrete_bad > 0, "discrete validation returned no penetrating path in this sample");
}

#[test]
fn certified_validation_never_accepts_what_the_oracle_rejects() {
    for name in ["narrow_passage", "maze"] {
        let s = scene(name);
        let oracle = Oracle::new(&s);
        let v = CertifiedValidator::new(s.space.clone());
        let discrete = MotionValidator::new(s.space.clone(), 0.01).unwrap();
        let mut c = s.clearance_query();
        let mut rng = Mt19937::new(11);
        let (mut accepted, mut rejected, mut discrete_wrong) = (0, 0, 0);
        let mut a = vec![0.0; 3];
        let mut tries = 0;
        let motions = env_count("CFREE_CERT_MOTIONS", 600) as usize;
        while accepted + rejected < motions && tries < 1000 * motions {
            tries += 1;
            let mut u = || rng.next_unit();
            s.space.map_unit(&[u(), u(), u()], &mut a);
            // Near obstacles: a free start within 0.03 of one.
            let d = s.clearance(&a, 0.03);
            if !(d > 0.0 && d < 0.03) {
                continue;
            }
            let b = [
                a[0] + 0.3 * (u() - 0.5),
                a[1] + 0.3 * (u() - 0.5),
                cfree::space::wrap_angle(a[2] + 2.0 * (u() - 0.5)),
            ];
            let hit = oracle.motion_collides(&s.space, &a, &b, 1e-4);
            let ok = v.check_known(&a, &b, Known::Start, &mut c);
            assert!(!(ok && hit), "{name}: certified accepted {a:?} → {b:?}, which the oracle rejects");
            if ok {
                accepted += 1;
            } else {
                rejected += 1;
            }
            discrete_wrong += (hit && discrete.check(&a, &b, &mut |q: &[f64]| s.is_valid(q))) as usize;
        }
        assert!(accepted > 50 && rejected > 50, "{name}: {accepted} accepted, {rejected} rejected");
        eprintln!(
            "{name}: {accepted} accepted, {rejected} rejected; discrete accepted {discrete_wrong} colliding"
        );
    }
}

#[test]
fn certified_validation_accepts_motions_that_stay_clear() {
    // The narrow passage's left room: a robot of half side 0.05 (radius 0.0707) with its
    // centre in [0.1, 0.35] × [0.1, 0.9] stays ≥ 0.029 from every wall, at any angle.
    let s = scene("narrow_passage");
    let v = CertifiedValidator::new(s.space.clone());
    let mut c = s.clearance_query();
    let mut rng = Mt19937::new(5);
    for _ in 0..2000 {
        let mut q =
            || [0.1 + 0.25 * rng.next_unit(), 0.1 + 0.8 * rng.next_unit(), 6.0 * rng.next_unit() - 3.0];
        let (a, b) = (q(), q());
        assert!(v.check(&a, &b, &mut c), "rejected {a:?} → {b:?}");
        assert!(v.check_known(&a, &b, Known::Both, &mut c), "rejected {a:?} → {b:?} (both known)");
    }
}

/// The other shipped geometric scenes (SE(2) bug trap, SE(3) boxes and meshes, the car
/// spaces): every planner's certified paths pass a fine discrete re-check (every 1e-4 of each
/// component's extent, the scene's exact intersection tests).
#[test]
fn certified_paths_of_every_planner_pass_a_fine_recheck_on_every_scene() {
    for name in ["bug_trap", "rigid_3d", "mesh_ring", "dubins_parking", "reeds_shepp_parallel"] {
        let s = scene(name);
        let fine = MotionValidator::new(s.space.clone(), 1e-4).unwrap();
        let mut solved = 0;
        for planner in PlannerKind::ALL {
            for seed in 0..env_count("CFREE_CERT_SEEDS", 1) {
                let star = planner.optimizes();
                let o = PlanOptions {
                    planner,
                    seed,
                    simplify: true,
                    time_limit: 5.0,
                    max_iterations: if star { 1500 } else { 100_000 },
                    ..s.planner.clone()
                };
                assert_eq!(o.validation, Validation::Certified, "{name} certifies by default");
                let r = s.plan(&o).unwrap();
                if !r.solved {
                    continue;
                }
                solved += 1;
                for w in r.states().windows(2) {
                    assert!(
                        fine.check_known(w[0], w[1], Known::Both, &mut |q: &[f64]| s.is_valid(q)),
                        "{name}, {planner}, seed {seed}: a certified motion {:?} → {:?} fails the fine re-check",
                        w[0],
                        w[1]
                    );
                }
            }
        }
        eprintln!("{name}: {solved} certified paths re-checked");
        assert!(solved >= 3, "{name}: only {solved} solved");
    }
}

/// Every shipped geometric scene: random motions from free states near obstacles (clearance
/// below a tenth of the extent); whatever the certified validator accepts, a fine discrete
/// re-check (1e-4 of each component's extent, the scene's exact intersection tests) accepts
/// too, and the validator is not trivial (it accepts and rejects some).
#[test]
fn on_every_geometric_scene_certified_accepts_only_what_a_fine_recheck_accepts() {
    let motions = env_count("CFREE_CERT_MOTIONS", 300) as usize;
    for name in [
        "narrow_passage",
        "maze",
        "bug_trap",
        "rigid_3d",
        "mesh_ring",
        "dubins_parking",
        "reeds_shepp_parallel",
    ] {
        let s = scene(name);
        assert!(s.kino.is_none());
        let v = CertifiedValidator::new(s.space.clone());
        let fine = MotionValidator::new(s.space.clone(), 1e-4).unwrap();
        let mut c = s.clearance_query();
        let mut rng = Mt19937::new(3);
        let (dim, udim) = (s.space.dim(), s.space.unit_dim());
        let (mut a, mut b) = (vec![0.0; dim], vec![0.0; dim]);
        let (mut accepted, mut rejected, mut tries) = (0, 0, 0);
        let near = 0.1 * s.space.max_extent();
        while accepted + rejected < motions && tries < 1000 * motions {
            tries += 1;
            let u: Vec<f64> = (0..udim).map(|_| rng.next_unit()).collect();
            s.space.map_unit(&u, &mut a);
            let d = s.clearance(&a, near);
            if !(d > 0.0 && d < near) {
                continue;
            }
            // b: a short step towards a random state (a few times the clearance).
            let u: Vec<f64> = (0..udim).map(|_| rng.next_unit()).collect();
            s.space.map_unit(&u, &mut b);
            let t = (4.0 * d / s.space.distance(&a, &b).max(1e-12)).min(1.0);
            let target = b.clone();
            s.space.interpolate(&a, &target, t, &mut b);
            if v.check_known(&a, &b, Known::Start, &mut c) {
                accepted += 1;
                assert!(
                    fine.check_known(&a, &b, Known::Start, &mut |q: &[f64]| s.is_valid(q)),
                    "{name}: certified accepted {a:?} → {b:?}, which the fine re-check rejects"
                );
            } else {
                rejected += 1;
            }
        }
        eprintln!("{name}: {accepted} accepted, {rejected} rejected ({tries} tries)");
        assert!(accepted > motions / 20 && rejected > 0, "{name}: {accepted} accepted, {rejected} rejected");
    }
}
