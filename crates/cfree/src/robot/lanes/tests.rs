//! Tests of [`LaneChecker`]: its answers equal the f64 [`Checker`]'s on thousands of random
//! configurations per robot (random scenes and obstacles placed within the f32 margin of
//! contact), its f32 lanes never say "free" where f64 says "collision", the AVX2 and
//! baseline builds compute bit-identical sphere centres and flags, the f32 error stays well
//! inside the margin, and planning through it returns the same paths. A few seconds in all.

use super::*;
use crate::robot::tests::{chain, data, load, random_env, uniform, unpack, CHAIN};
use crate::robot::*;
use rand_core::SeedableRng;
use rand_pcg::Pcg64;
use std::path::Path;

fn random_q(robot: &Robot, rng: &mut Pcg64) -> Vec<f64> {
    (0..robot.group.dim())
        .map(|i| {
            let (lo, hi) = (robot.group.lower[i].max(-4.0), robot.group.upper[i].min(4.0));
            lo + uniform(rng) * (hi - lo)
        })
        .collect()
}

/// The f64 world centre of every sphere at `q`.
fn centers64(robot: &Robot, q: &[f64]) -> Vec<[f64; 3]> {
    let mut full = vec![0.0; robot.model.dof()];
    robot.group.expand(q, &mut full);
    let mut poses = vec![0.0; robot.model.links.len() * POSE_LEN];
    robot.model.fk(&full, &mut poses).unwrap();
    let s = &robot.spheres;
    let mut out = vec![[0.0; 3]; s.len()];
    for l in 0..robot.model.links.len() {
        let t: &Iso = poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().unwrap();
        for i in s.ranges[l].clone() {
            out[i] = pose::apply(t, [s.centers[3 * i], s.centers[3 * i + 1], s.centers[3 * i + 2]]);
        }
    }
    out
}

/// Checks 8 rows both ways and both builds; returns (valid rows, invalid rows).
fn compare(robot: &Robot, env: &Environment, qs: &[f64], what: &str) -> (usize, usize) {
    let d = robot.group.dim();
    let mut exact = Checker::new(robot, env);
    let mut fast = LaneChecker::new(robot, env);
    let mut base = LaneChecker::new(robot, env);
    base.force_baseline(true);
    assert!(!base.uses_avx2());
    let n = qs.len() / d;
    let want: Vec<bool> = qs.chunks_exact(d).map(|q| exact.is_valid(q)).collect();
    let (mut got, mut got_base) = (vec![false; n], vec![false; n]);
    fast.check_rows(qs, &mut got);
    base.check_rows(qs, &mut got_base);
    assert_eq!(got, want, "{what}: lanes against f64");
    assert_eq!(got_base, want, "{what}: baseline lanes against f64");
    assert_eq!(fast.all_valid(qs), want.iter().all(|&v| v), "{what}: all_valid");
    for rows in qs.chunks(LANES * d) {
        // The two builds: the same bits.
        assert_eq!(fast.flag_rows(rows), base.flag_rows(rows), "{what}: flags of the two builds");
        let (a, b) = (fast.sphere_centers(rows), base.sphere_centers(rows));
        for (x, y) in a.iter().zip(&b) {
            for k in 0..3 {
                for l in 0..LANES {
                    assert_eq!(x[k][l].to_bits(), y[k][l].to_bits(), "{what}: centres of the two builds");
                }
            }
        }
        // The f32 error against f64, far inside the margin.
        for (lane, q) in rows.chunks_exact(d).enumerate() {
            for (i, c) in centers64(robot, q).iter().enumerate() {
                for k in 0..3 {
                    let e = (a[i][k][lane] as f64 - c[k]).abs();
                    assert!(
                        e < fast.margin() / 8.0,
                        "{what}: f32 error {e:e} against margin {:e}",
                        fast.margin()
                    );
                }
            }
        }
    }
    // Conservative: a state in collision in f64 is flagged by the f32 lanes alone, and a
    // sure collision of the f32 lanes is one in f64.
    for (q, &ok) in qs.chunks_exact(d).zip(&want) {
        let (maybe, sure) = fast.flag_rows(q);
        if !ok {
            assert_ne!(maybe, 0, "{what}: f32 says free where f64 says collision, q = {q:?}");
        }
        if sure != 0 {
            assert!(!ok, "{what}: f32 says sure collision where f64 says free, q = {q:?}");
        }
    }
    let valid = want.iter().filter(|&&v| v).count();
    (valid, n - valid)
}

#[test]
fn robot_lanes_answer_as_the_f64_checker() {
    let Some(d) = data() else { return };
    let mut rng = Pcg64::seed_from_u64(2318);
    for (r, g) in [("panda", "panda_arm"), ("ur5", "manipulator"), ("fetch", "arm_with_torso")] {
        let robot = load(&d, r, g);
        let dim = robot.group.dim();
        let (mut free, mut hit, mut near_free, mut near_hit) = (0, 0, 0, 0);
        // Random scenes: 2,400 configurations.
        for trial in 0..30 {
            let env = random_env(&mut rng, if trial % 5 == 0 { 0 } else { 8 });
            let qs: Vec<f64> = (0..80).flat_map(|_| random_q(&robot, &mut rng)).collect();
            let (f, h) = compare(&robot, &env, &qs, r);
            free += f;
            hit += h;
        }
        // Near contact: a sphere obstacle whose gap to the nearest robot sphere is ε (f64),
        // |ε| within twice the margin, so that f64 and f32 differ if the margin is too small.
        let margin = LaneChecker::new(&robot, &Environment::default()).margin();
        let mut placed = 0;
        while placed < 60 {
            let q = random_q(&robot, &mut rng);
            let c = centers64(&robot, &q);
            let i = (uniform(&mut rng) * c.len() as f64) as usize % c.len();
            let u = [uniform(&mut rng) - 0.5, uniform(&mut rng) - 0.5, uniform(&mut rng) - 0.5];
            let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt().max(1e-9);
            let dist = robot.spheres.radii[i] + 0.05 + 0.1 * uniform(&mut rng);
            let t = [c[i][0] + dist * u[0] / n, c[i][1] + dist * u[1] / n, c[i][2] + dist * u[2] / n];
            let gap = c
                .iter()
                .zip(&robot.spheres.radii)
                .map(|(p, r)| {
                    ((p[0] - t[0]).powi(2) + (p[1] - t[1]).powi(2) + (p[2] - t[2]).powi(2)).sqrt() - r
                })
                .fold(f64::INFINITY, f64::min);
            let eps = (4.0 * uniform(&mut rng) - 2.0) * margin;
            let rho = gap - eps;
            if rho < 0.005 {
                continue;
            }
            placed += 1;
            let mut env = Environment::default();
            env.obstacles.push(
                Obstacle::new("touch", pose::from_xyz_rpy(t, [0.0; 3]), Shape::Sphere { radius: rho })
                    .unwrap(),
            );
            // The state itself and 7 states around it.
            let mut qs = q.clone();
            for _ in 0..7 {
                qs.extend(q.iter().map(|x| x + 1e-5 * (uniform(&mut rng) - 0.5)));
            }
            let (f, h) = compare(&robot, &env, &qs, &format!("{r} near contact"));
            near_free += f;
            near_hit += h;
            assert_eq!(qs.len(), 8 * dim);
        }
        println!(
            "{r}: {free} free, {hit} in collision; near contact {near_free} free, {near_hit} in collision"
        );
        assert!(free > 200 && hit > 200, "{r}: both answers exercised ({free} free, {hit} in collision)");
        assert!(near_free > 20 && near_hit > 20, "{r}: near contact ({near_free} free, {near_hit} hit)");
    }
}

#[test]
fn robot_lanes_on_a_general_axis_with_mimic_and_prismatic_joints() {
    // The chain (mimic, prismatic, continuous joints) with j2 about a general axis.
    let text = CHAIN.replacen(r#"<axis xyz="0 0 1"/></joint>"#, r#"<axis xyz="0.6 0 0.8"/></joint>"#, 1);
    let m = Model::from_urdf_str(&text, Path::new("chain.urdf")).unwrap();
    assert_ne!(m.joints[1].axis, chain().joints[1].axis);
    let names = m.variable_names();
    let group = Group::from_joints(&m, "all", &names).unwrap();
    let spheres = SphereModel::new(&m, &m, None).unwrap();
    let robot = Robot::new(m, group, spheres);
    let mut rng = Pcg64::seed_from_u64(7);
    let (mut free, mut hit) = (0, 0);
    for _ in 0..40 {
        let env = random_env(&mut rng, 10);
        let qs: Vec<f64> = (0..24).flat_map(|_| random_q(&robot, &mut rng)).collect();
        let (f, h) = compare(&robot, &env, &qs, "chain");
        free += f;
        hit += h;
    }
    assert!(free > 50 && hit > 20, "{free} free, {hit} in collision");
    // Rows of the wrong length, non-finite values: invalid, as the f64 checker says.
    let env = Environment::default();
    let mut c = LaneChecker::new(&robot, &env);
    assert!(c.is_valid(&[0.1, 0.2, 0.3]));
    assert!(!c.is_valid(&[0.1, f64::NAN, 0.3]));
    assert!(!c.is_valid(&[0.1, 0.2]));
    let mut out = [true; 2];
    c.check_rows(&[0.0; 5], &mut out);
    assert_eq!(out, [false, false]);
    assert!(!c.all_valid(&[0.0; 5]));
}

#[test]
fn robot_planning_through_lanes_returns_the_same_paths() {
    use crate::plan::{plan, plan_chunked, PlanOptions, PlannerKind, Problem};
    use std::cell::RefCell;
    let Some(d) = data() else { return };
    for (r, g) in [("panda", "panda_arm"), ("ur5", "manipulator"), ("fetch", "arm_with_torso")] {
        let Some(dir) = unpack(&d, r) else { return };
        let base = load(&d, r, g);
        let mut solved = 0;
        for (set, i) in [("table_pick", 1), ("bookshelf_small", 2), ("cage", 3)] {
            let f = dir.join(format!("{set}_{r}"));
            let env = mbm::load_scene(f.join(format!("scene{i:04}.yaml"))).unwrap();
            let mut robot = base.clone();
            let req = mbm::load_request(f.join(format!("request{i:04}.yaml")), &mut robot).unwrap();
            let space = robot.group.space().unwrap();
            let problem = Problem::new(space.clone(), &req.start, &req.goal);
            for planner in [PlannerKind::RrtConnect, PlannerKind::Prm] {
                let opts = PlanOptions {
                    planner,
                    range: 1.0,
                    max_step: 1.0 / 32.0,
                    seed: 3,
                    max_iterations: 3000,
                    simplify: true,
                    ..PlanOptions::default()
                };
                let mut c = Checker::new(&robot, &env);
                let one = plan(&problem, |q: &[f64]| c.is_valid(q), &opts);
                for baseline in [false, true] {
                    let mut lc = LaneChecker::new(&robot, &env);
                    lc.force_baseline(baseline);
                    let lc = RefCell::new(lc);
                    let lanes = plan_chunked(
                        &problem,
                        |q: &[f64]| lc.borrow_mut().is_valid(q),
                        |s: &[f64], o: &mut [bool]| lc.borrow_mut().motion_rows(s, o),
                        LANES,
                        &opts,
                    );
                    match (&one, lanes) {
                        (Ok(a), Ok(b)) => {
                            assert_eq!(a.path, b.path, "{r} {set} {i} {planner:?}");
                            assert_eq!(a.solved, b.solved);
                            solved += usize::from(a.solved);
                        }
                        (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                        (a, b) => panic!("{r} {set} {i}: {:?} against {:?}", a.is_ok(), b.is_ok()),
                    }
                }
            }
        }
        let _ = std::fs::remove_dir_all(dir.parent().unwrap());
        assert!(solved >= 4, "{r}: {solved} solved");
    }
}

/// Every vector operation of the explicit AVX2 kernels against the baseline loops, on random
/// numbers and the special values (±0, ±∞, NaN, subnormals, ties of the compare): the same
/// bits and the same masks.
#[test]
#[cfg(target_arch = "x86_64")]
fn robot_lanes_simd_ops_give_the_baseline_bits() {
    use super::simd::{Avx2, Baseline, Isa};
    if !std::is_x86_feature_detected!("avx2") {
        return;
    }
    #[target_feature(enable = "avx2")]
    fn ops_avx2(a: &F, b: &F) -> ([F; 8], Mask) {
        ops::<Avx2>(a, b)
    }
    #[inline(always)]
    fn ops<I: Isa>(a: &F, b: &F) -> ([F; 8], Mask) {
        let (x, y) = (I::load(a), I::load(b));
        let vs =
            [I::add(x, y), I::sub(x, y), I::mul(x, y), I::sqrt(x), I::abs(x), I::max0(x), I::splat(a[3]), y];
        let mut out = [ZERO; 8];
        for (v, o) in vs.into_iter().zip(&mut out) {
            I::store(v, o);
        }
        let m = I::or(I::le(x, y), I::none());
        (out, I::bits(m) | I::bits(I::le(y, x)) << 8)
    }
    let special =
        [0.0, -0.0, 1.0, -1.0, f32::INFINITY, f32::NEG_INFINITY, f32::NAN, 1e-40, -1e-40, f32::MAX, 0.5];
    let mut rng = Pcg64::seed_from_u64(23);
    for round in 0..2000 {
        let mut pick = |i: usize| -> f32 {
            if round % 2 == 0 {
                special[(i * 7 + round / 2) % special.len()]
            } else {
                ((uniform(&mut rng) - 0.5) * 8.0) as f32
            }
        };
        let a: F = std::array::from_fn(&mut pick);
        let mut b: F = std::array::from_fn(|i| pick(i + 3));
        b[0] = a[0]; // a tie: ≤ holds both ways
        let (va, ma) = ops::<Baseline>(&a, &b);
        // SAFETY: AVX2 was detected above.
        let (vb, mb) = unsafe { ops_avx2(&a, &b) };
        assert_eq!(ma, mb, "masks of {a:?} {b:?}");
        for (k, (x, y)) in va.iter().zip(&vb).enumerate() {
            assert_eq!(x.map(f32::to_bits), y.map(f32::to_bits), "operation {k} of {a:?} {b:?}");
        }
    }
}

/// The culling boxes of `flag` hold their obstacles: every sphere that meets an obstacle
/// (the f64 test) has its box overlapping the obstacle's padded box, even with no padding;
/// and spheres far from it (beyond the box by more than the padding) are culled.
#[test]
fn robot_lanes_obstacle_boxes_hold_every_sphere_that_meets_the_obstacle() {
    let mut rng = Pcg64::seed_from_u64(24);
    let (mut met, mut culled) = (0, 0);
    for _ in 0..40 {
        let env = random_env(&mut rng, 6);
        for o in &env.obstacles {
            let b = super::cull::padded_aabb(o, 0.0);
            for _ in 0..400 {
                let c = [
                    2.4 * uniform(&mut rng) - 1.2,
                    2.4 * uniform(&mut rng) - 1.2,
                    1.8 * uniform(&mut rng) - 0.2,
                ];
                let r = 0.2 * uniform(&mut rng);
                let sphere_box = [c[0] - r, c[1] - r, c[2] - r, c[0] + r, c[1] + r, c[2] + r];
                let overlap =
                    (0..3).all(|i| sphere_box[i] <= b[3 + i] as f64 && b[i] as f64 <= sphere_box[3 + i]);
                if o.hits_sphere(c, r) {
                    met += 1;
                    assert!(
                        overlap,
                        "{o:?}: the sphere at {c:?}, radius {r}, meets it outside its box {b:?}"
                    );
                } else if !overlap {
                    culled += 1;
                }
            }
        }
    }
    assert!(met > 100 && culled > 10_000, "met {met}, culled {culled}");
}
