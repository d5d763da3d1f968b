//! Oracles for certified arm motions: exact point–obstacle distances against GJK and a sampled
//! surface, [`ArmClearance`] against a brute-force minimum and the checker, the motion bound
//! against the sphere centres' observed displacement, and certified motions against a fine
//! re-check.

use super::tests::{chain, data, load, random_env, uniform};
use super::*;
use crate::collide::{self, Pose};
use crate::local::{CertifiedValidator, Clearance};
use crate::space::{Metric, Space};
use glam::{DMat3, DQuat, DVec3};
use rand_core::SeedableRng;
use rand_pcg::Pcg64;

fn cpose(t: &Iso) -> Pose {
    let r = DMat3::from_cols(
        DVec3::new(t[0], t[3], t[6]),
        DVec3::new(t[1], t[4], t[7]),
        DVec3::new(t[2], t[5], t[8]),
    );
    Pose { rotation: DQuat::from_mat3(&r).normalize(), translation: DVec3::new(t[9], t[10], t[11]) }
}

fn d3(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Points on the obstacle's surface, in the world: a grid of `n` × `n` per box face, `n`
/// rings of `n` on a cylinder's side and caps, a latitude–longitude grid on a sphere.
fn surface(o: &Obstacle, n: usize) -> Vec<[f64; 3]> {
    let mut pts = Vec::new();
    let u = |i: usize| i as f64 / (n - 1) as f64;
    match o.shape {
        Shape::Box { half } => {
            for axis in 0..3 {
                let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
                for side in [-1.0, 1.0] {
                    for i in 0..n {
                        for k in 0..n {
                            let mut p = [0.0; 3];
                            p[axis] = side * half[axis];
                            p[b] = (2.0 * u(i) - 1.0) * half[b];
                            p[c] = (2.0 * u(k) - 1.0) * half[c];
                            pts.push(p);
                        }
                    }
                }
            }
        }
        Shape::Cylinder { radius, half_length } => {
            for i in 0..n {
                let th = std::f64::consts::TAU * i as f64 / n as f64;
                for k in 0..n {
                    pts.push([radius * th.cos(), radius * th.sin(), (2.0 * u(k) - 1.0) * half_length]);
                    for z in [-half_length, half_length] {
                        pts.push([u(k) * radius * th.cos(), u(k) * radius * th.sin(), z]);
                    }
                }
            }
        }
        Shape::Sphere { radius } => {
            for i in 0..n {
                let ph = std::f64::consts::PI * u(i);
                for k in 0..n {
                    let th = std::f64::consts::TAU * k as f64 / n as f64;
                    pts.push([radius * ph.sin() * th.cos(), radius * ph.sin() * th.sin(), radius * ph.cos()]);
                }
            }
        }
    }
    pts.iter().map(|&p| pose::apply(&o.pose, p)).collect()
}

#[test]
fn obstacle_distance_matches_gjk_and_a_sampled_surface() {
    let mut rng = Pcg64::seed_from_u64(5);
    let (mut outside, mut inside) = (0, 0);
    for trial in 0..12 {
        let env = random_env(&mut rng, 3);
        for o in &env.obstacles {
            let pts = surface(o, 48);
            // The sampling's worst gap: a grid cell's diagonal on the largest face or ring.
            let size = match o.shape {
                Shape::Box { half } => half.iter().fold(0.0f64, |a, &b| a.max(b)) * 2.0,
                Shape::Cylinder { radius, half_length } => {
                    (std::f64::consts::TAU * radius).max(2.0 * half_length)
                }
                Shape::Sphere { radius } => std::f64::consts::TAU * radius,
            };
            let gap = size / 47.0 * 2f64.sqrt();
            let shape = match o.shape {
                Shape::Box { half } => collide::Shape::Cuboid { half_extents: half },
                Shape::Cylinder { radius, half_length } => {
                    collide::Shape::Cylinder { half_height: half_length, radius }
                }
                Shape::Sphere { radius } => collide::Shape::Sphere { radius },
            };
            for _ in 0..40 {
                // Points near the obstacle: inside, on the surface's scale, and farther away.
                let t = [o.pose[9], o.pose[10], o.pose[11]];
                let s =
                    o.bound * (0.2 + 1.8 * uniform(&mut rng)) + 0.3 * uniform(&mut rng) * (trial % 2) as f64;
                let dir = [uniform(&mut rng) - 0.5, uniform(&mut rng) - 0.5, uniform(&mut rng) - 0.5];
                let nd = d3(dir, [0.0; 3]).max(1e-9);
                let c = [t[0] + s * dir[0] / nd, t[1] + s * dir[1] / nd, t[2] + s * dir[2] / nd];
                let d = o.distance(c);
                let sampled = pts.iter().map(|&p| d3(p, c)).fold(f64::INFINITY, f64::min);
                assert!(d >= 0.0 && d <= o.bound_distance(c).max(0.0) + o.bound * 2.0 + 1e-12);
                assert!(o.bound_distance(c) <= d + 1e-12, "the bounding sphere bounds it below");
                // A tiny probe sphere: GJK's distance (0 when it meets) plus its radius.
                let r = 1e-3;
                let g = collide::distance(
                    &collide::Shape::Sphere { radius: r },
                    &Pose::from_translation(c),
                    &shape,
                    &cpose(&o.pose),
                )
                .unwrap();
                if d > 2.0 * r {
                    outside += 1;
                    // Every surface point is at least d away; some is within the grid's gap.
                    assert!(d <= sampled + 1e-12, "{:?}: exact {d} > sampled {sampled}", o.shape);
                    assert!(sampled <= d + gap, "{:?}: sampled {sampled} vs exact {d} (gap {gap})", o.shape);
                    assert!(
                        (g + r - d).abs() <= 1e-6 * (1.0 + d),
                        "{:?}: GJK {} vs exact {d}",
                        o.shape,
                        g + r
                    );
                } else if d == 0.0 {
                    inside += 1;
                    assert!(g <= 1e-9, "{:?}: the centre is inside, GJK says {g}", o.shape);
                    assert!(o.hits_sphere(c, 0.0));
                }
                assert_eq!(o.hits_sphere(c, 0.5 * d + 1e-3), d <= 0.5 * d + 1e-3);
            }
        }
    }
    assert!(outside > 500 && inside > 50, "{outside} outside, {inside} inside");
}

/// The clearance by brute force: every sphere against every obstacle, every sphere pair of
/// every self-collision pair (halved), no culling.
fn brute(robot: &Robot, env: &Environment, q: &[f64]) -> f64 {
    let s = &robot.spheres;
    let centres = |q: &[f64]| -> Vec<[f64; 3]> {
        let mut full = vec![0.0; robot.model.dof()];
        robot.group.expand(q, &mut full);
        let mut poses = vec![0.0; robot.model.links.len() * POSE_LEN];
        robot.model.fk(&full, &mut poses).unwrap();
        (0..s.len())
            .map(|i| {
                let l = s.ranges.iter().position(|r| r.contains(&i)).unwrap();
                let t: Iso = poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().unwrap();
                pose::apply(&t, [s.centers[3 * i], s.centers[3 * i + 1], s.centers[3 * i + 2]])
            })
            .collect()
    };
    let world = centres(q);
    // A sphere whose centre is the same at the limits and halfway is one that never moves:
    // its obstacle terms are left out when > 0 (see the module doc).
    let g = &robot.group;
    let mid: Vec<f64> =
        (0..g.dim()).map(|i| if g.continuous[i] { 1.0 } else { 0.5 * (g.lower[i] + g.upper[i]) }).collect();
    let lo: Vec<f64> = (0..g.dim()).map(|i| if g.continuous[i] { -2.0 } else { g.lower[i] }).collect();
    let (w1, w2) = (centres(&mid), centres(&lo));
    let mut best = f64::INFINITY;
    for i in 0..s.len() {
        let still = d3(world[i], w1[i]) < 1e-12 && d3(world[i], w2[i]) < 1e-12;
        for o in &env.obstacles {
            let d = o.distance(world[i]) - s.radii[i];
            if !(still && d > 0.0) {
                best = best.min(d);
            }
        }
    }
    // Pairs that no joint of the group moves apart are left out (when free: see the module
    // doc); the chains to the root, compared, say which those are.
    let m = &robot.model;
    let moving: Vec<bool> = (0..m.joints.len())
        .map(|j| {
            let jt = &m.joints[j];
            let v = jt.variable.or(jt.mimic.map(|x| x.0));
            jt.kind != JointKind::Fixed && v.is_some_and(|v| robot.group.active.contains(&v))
        })
        .collect();
    let chain = |mut l: usize| {
        let mut joints = std::collections::BTreeSet::new();
        while let Some(j) = m.links[l].parent_joint {
            joints.insert(j);
            l = m.joints[j].parent;
        }
        joints
    };
    for &(a, b) in &s.self_pairs {
        let (ca, cb) = (chain(a), chain(b));
        let rigid = ca.symmetric_difference(&cb).all(|&j| !moving[j]);
        for i in s.ranges[a].clone() {
            for k in s.ranges[b].clone() {
                let d = 0.5 * (d3(world[i], world[k]) - s.radii[i] - s.radii[k]);
                if !(rigid && d > 0.0) {
                    best = best.min(d);
                }
            }
        }
    }
    best
}

fn random_q(robot: &Robot, rng: &mut Pcg64) -> Vec<f64> {
    let g = &robot.group;
    (0..g.dim())
        .map(|i| {
            if g.continuous[i] {
                std::f64::consts::TAU * uniform(rng) - std::f64::consts::PI
            } else {
                g.lower[i] + uniform(rng) * (g.upper[i] - g.lower[i])
            }
        })
        .collect()
}

#[test]
fn arm_clearance_equals_brute_force_and_agrees_with_the_checker() {
    let Some(d) = data() else { return };
    let mut rng = Pcg64::seed_from_u64(41);
    for (r, g) in [("panda", "panda_arm"), ("ur5", "manipulator"), ("fetch", "arm_with_torso")] {
        let robot = load(&d, r, g);
        let (mut free, mut hit, mut culled) = (0, 0, 0);
        for trial in 0..8 {
            let env = random_env(&mut rng, if trial == 0 { 0 } else { 6 });
            let mut cl = ArmClearance::new(&robot, &env);
            let mut checker = Checker::new(&robot, &env);
            for _ in 0..25 {
                let q = random_q(&robot, &mut rng);
                let truth = brute(&robot, &env, &q);
                let exact = cl.clearance(&q, f64::INFINITY);
                assert!((exact - truth).abs() <= 1e-12, "{r}: {exact} vs brute force {truth}, q = {q:?}");
                for enough in [-0.05, 0.0, 1e-9, 0.02, 0.1, 0.4] {
                    let v = cl.clearance(&q, enough);
                    assert!(v <= truth + 1e-12, "{r}: {v} above the truth {truth} (enough {enough})");
                    assert!(v >= truth.min(enough) - 1e-12, "{r}: {v} below min({truth}, {enough})");
                    culled += usize::from(v != truth);
                }
                if truth.abs() > 1e-9 {
                    assert_eq!(truth > 0.0, checker.is_valid(&q), "{r}: clearance {truth} at q = {q:?}");
                    if truth > 0.0 {
                        free += 1
                    } else {
                        hit += 1
                    }
                }
            }
        }
        println!("{r}: {free} free, {hit} in collision, {culled} early answers");
        assert!(free > 20 && hit > 20 && culled > 50, "{r}: {free} free, {hit} hit, {culled} culled");
        let empty = Environment::default();
        let mut cl = ArmClearance::new(&robot, &empty);
        // Self-collision only: no constant few-millimetre gap bounds a free state's clearance.
        let mut ch = Checker::new(&robot, &empty);
        let free: Vec<f64> = (0..200)
            .filter_map(|_| Some(random_q(&robot, &mut rng)).filter(|q| ch.is_valid(q)))
            .map(|q| cl.clearance(&q, f64::INFINITY))
            .collect();
        let mut sorted = free.clone();
        sorted.sort_by(f64::total_cmp);
        println!("{r}: median self clearance of free states {:.4}", sorted[sorted.len() / 2]);
        assert!(sorted[sorted.len() / 2] > 0.0, "{r}: {:?}", &sorted[..5]);
        assert_eq!(cl.clearance(&vec![f64::NAN; robot.group.dim()], 1.0), f64::NEG_INFINITY);
        assert_eq!(cl.clearance(&[0.0], 1.0), f64::NEG_INFINITY);
    }
}

/// The largest displacement of any sphere centre between two group configurations.
fn displacement(robot: &Robot, a: &[f64], b: &[f64]) -> f64 {
    let centres = |q: &[f64]| {
        let mut full = vec![0.0; robot.model.dof()];
        robot.group.expand(q, &mut full);
        let mut poses = vec![0.0; robot.model.links.len() * POSE_LEN];
        robot.model.fk(&full, &mut poses).unwrap();
        let s = &robot.spheres;
        let mut out = Vec::new();
        for (l, r) in s.ranges.iter().enumerate() {
            let t: Iso = poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().unwrap();
            for i in r.clone() {
                out.push(pose::apply(&t, [s.centers[3 * i], s.centers[3 * i + 1], s.centers[3 * i + 2]]));
            }
        }
        out
    };
    centres(a).iter().zip(centres(b)).map(|(p, q)| d3(*p, q)).fold(0.0, f64::max)
}

/// The test chain (revolute, continuous, prismatic, a mimic, a fixed joint) as a robot: all
/// three variables planned, or j1 and j2 with the prismatic j3 held.
fn chain_robots() -> Vec<(&'static str, Robot)> {
    let m = chain();
    let spheres = SphereModel::new(&m, &m, None).unwrap();
    let all = Group::from_joints(&m, "all", &["j1", "j2", "j3"]).unwrap();
    let mut two = Group::from_joints(&m, "two", &["j2", "j1"]).unwrap();
    two.set_held(&m, "j3", 0.4).unwrap();
    vec![
        ("chain", Robot::new(m.clone(), all, spheres.clone())),
        ("chain, j3 held", Robot::new(m, two, spheres)),
    ]
}

#[test]
fn the_motion_bound_covers_every_sphere_centres_motion() {
    let mut robots = chain_robots();
    if let Some(d) = data() {
        for (r, g) in [("panda", "panda_arm"), ("ur5", "manipulator"), ("fetch", "arm_with_torso")] {
            robots.push((r, load(&d, r, g)));
        }
    }
    let mut rng = Pcg64::seed_from_u64(17);
    let env = Environment::default();
    for (name, robot) in &robots {
        let space = robot.group.space().unwrap();
        let cl = ArmClearance::new(robot, &env);
        let (mut worst, mut wrapped) = (0.0f64, 0);
        for trial in 0..30 {
            let a = random_q(robot, &mut rng);
            let mut b = random_q(robot, &mut rng);
            if trial % 3 == 0 {
                // A short motion (most planner motions are short).
                for (x, y) in b.iter_mut().zip(&a) {
                    *x = y + 0.05 * (*x - y);
                }
                space.enforce_bounds(&mut b);
            }
            wrapped += (0..a.len())
                .filter(|&i| robot.group.continuous[i] && (b[i] - a[i]).abs() > std::f64::consts::PI)
                .count();
            let rate = cl.motion_bound(&a, &b);
            assert!(rate.is_finite() && rate >= 0.0, "{name}: {rate}");
            let n = 256;
            let (mut prev, mut q) = (a.clone(), vec![0.0; a.len()]);
            let mut moved = 0.0f64;
            for k in 1..=n {
                space.interpolate(&a, &b, k as f64 / n as f64, &mut q);
                let step = displacement(robot, &prev, &q) * n as f64;
                assert!(step <= rate * (1.0 + 1e-9) + 1e-12, "{name}: moved {step} per unit, bound {rate}");
                moved = moved.max(step);
                prev.copy_from_slice(&q);
            }
            worst = worst.max(moved / rate.max(1e-300));
        }
        println!(
            "{name}: the fastest centre reaches {:.0}% of the bound; {wrapped} wrapped joints",
            100.0 * worst
        );
        if robot.group.continuous.iter().any(|&c| c) {
            assert!(wrapped > 0, "{name}: a continuous joint wrapped in some motion");
        }
        // A motion that does not move has bound 0; a bad state has none.
        let a = random_q(robot, &mut rng);
        assert_eq!(cl.motion_bound(&a, &a), 0.0);
        assert_eq!(cl.motion_bound(&a, &vec![f64::NAN; a.len()]), f64::INFINITY);
    }
}

/// `env` without the obstacles that meet the robot in every one of 64 sampled states free of
/// self-collision: those overlap a link no group joint moves (the Fetch's base and torso
/// column stand where `random_env` puts obstacles), and with one of them no state is free.
fn reachable(robot: &Robot, env: Environment, rng: &mut Pcg64) -> Environment {
    let none = Environment::default();
    let mut own = Checker::new(robot, &none);
    let qs: Vec<Vec<f64>> = (0..64).map(|_| random_q(robot, rng)).filter(|q| own.is_valid(q)).collect();
    let mut out = Environment::default();
    for o in env.obstacles {
        let one = Environment { obstacles: vec![o.clone()] };
        let mut c = Checker::new(robot, &one);
        if qs.iter().any(|q| c.is_valid(q)) {
            out.obstacles.push(o);
        }
    }
    out
}

#[test]
fn certified_motions_never_contain_a_colliding_state() {
    let Some(d) = data() else { return };
    let mut rng = Pcg64::seed_from_u64(3);
    let started = std::time::Instant::now();
    for (r, g) in [("panda", "panda_arm"), ("ur5", "manipulator"), ("fetch", "arm_with_torso")] {
        let robot = load(&d, r, g);
        let space = robot.group.space().unwrap();
        let (mut accepted, mut rejected, mut discrete_only) = (0, 0, 0);
        // Until both answers are seen often enough (at most 12 random worlds).
        for trial in 0..12 {
            if accepted >= 20 && rejected >= 6 {
                break;
            }
            let env = reachable(&robot, random_env(&mut rng, 9), &mut rng);
            let mut checker = Checker::new(&robot, &env);
            let mut cl = ArmClearance::new(&robot, &env);
            let mut v = CertifiedValidator::new(space.clone());
            // Time-boxed: a motion that needs more queries is rejected (never wrongly accepted).
            v.max_queries = 5_000;
            for _ in 0..12 {
                // A free start, and a motion of 0.2 to 1.2 rad from it towards a random state.
                // (Bounded: an obstacle over the fixed base leaves no state free.)
                let Some(a) = (0..200).map(|_| random_q(&robot, &mut rng)).find(|q| checker.is_valid(q))
                else {
                    continue;
                };
                let far = random_q(&robot, &mut rng);
                let len = 0.2 + uniform(&mut rng);
                let t = (len / space.distance(&a, &far).max(1e-9)).min(1.0);
                let mut b = vec![0.0; a.len()];
                space.interpolate(&a, &far, t, &mut b);
                let ok = v.check(&a, &b, &mut cl);
                let fine = (space.distance(&a, &b) * 2048.0).ceil() as usize;
                let mut q = vec![0.0; a.len()];
                let free = (0..=fine).all(|k| {
                    space.interpolate(&a, &b, k as f64 / fine as f64, &mut q);
                    checker.is_valid(&q)
                });
                if ok {
                    accepted += 1;
                    assert!(free, "{r} (trial {trial}): a certified motion has a state in collision");
                } else {
                    rejected += 1;
                    discrete_only += usize::from(free);
                }
            }
        }
        println!("{r}: {accepted} certified, {rejected} rejected ({discrete_only} of them free at 1/2048)");
        assert!(accepted > 5 && rejected > 5, "{r}: both answers exercised");
    }
    println!("{:.2} s", started.elapsed().as_secs_f64());
}
