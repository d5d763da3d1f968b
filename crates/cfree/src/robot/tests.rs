use super::*;
use std::path::PathBuf;

pub(super) fn data() -> Option<PathBuf> {
    // `../shared` beside the repository (CI's layout), or beside a folder above it (a
    // worktree's).
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let found = root
        .ancestors()
        .skip(1)
        .map(|a| a.join("shared/data/robots"))
        .find(|d| d.join("panda/panda.urdf").exists());
    if found.is_none() {
        println!("skipped: no shared/data/robots beside {} or a folder above it", root.display());
    }
    found
}

use crate::collide::{self, Pose};
use crate::space::{Metric, Space};
use glam::{DMat3, DQuat, DVec3};
use rand_core::{RngCore, SeedableRng};
use rand_pcg::Pcg64;
use std::path::Path;

pub(super) fn uniform(rng: &mut Pcg64) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

pub(super) const CHAIN: &str = r#"<robot name="chain">
  <link name="base"/>
  <link name="a"><collision><origin xyz="0 0 0.5"/><geometry><sphere radius="0.1"/></geometry></collision></link>
  <link name="b"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <link name="c"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="d"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="e"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="continuous"><parent link="a"/><child link="b"/><origin xyz="1 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="j3" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="0 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="b"/><child link="d"/><origin xyz="0 0.2 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j1" multiplier="2" offset="0.1"/></joint>
  <joint name="j5" type="fixed"><parent link="c"/><child link="e"/><origin xyz="0 0 0.3"/></joint>
</robot>"#;

pub(super) fn chain() -> Model {
    Model::from_urdf_str(CHAIN, Path::new("chain.urdf")).expect("the chain loads")
}

fn link_pose(m: &Model, poses: &[f64], name: &str) -> Iso {
    let l = m.link_index(name).expect("link exists");
    poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().expect("12 numbers")
}

fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol, "{what}[{i}]: {x} vs {y}");
    }
}

#[test]
fn robot_chain_fk_matches_hand_computation() {
    let m = chain();
    assert_eq!(m.variable_names(), ["j1", "j2", "j3"]);
    assert_eq!(m.joints[m.joint_index("j4").unwrap()].mimic, Some((0, 2.0, 0.1)));
    let (q1, q2, q3) = (0.7f64, -1.1f64, 0.3f64);
    let mut poses = vec![0.0; m.links.len() * POSE_LEN];
    m.fk(&[q1, q2, q3], &mut poses).unwrap();
    // a: rotate q1 about z at height 1.
    let (s1, c1) = q1.sin_cos();
    let a = link_pose(&m, &poses, "a");
    assert_close(&a, &[c1, -s1, 0.0, s1, c1, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0], 1e-15, "a");
    // b: at a's (1, 0, 0), frame rotated by Rx(π/2), then q2 about its z.
    let (s2, c2) = q2.sin_cos();
    let rx = [1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0];
    let rz2 = [c2, -s2, 0.0, s2, c2, 0.0, 0.0, 0.0, 1.0];
    let rz1 = [c1, -s1, 0.0, s1, c1, 0.0, 0.0, 0.0, 1.0];
    let m3 = |x: &[f64], y: &[f64]| -> Vec<f64> {
        (0..9).map(|k| (0..3).map(|t| x[3 * (k / 3) + t] * y[3 * t + k % 3]).sum()).collect()
    };
    let rb = m3(&m3(&rz1, &rx), &rz2);
    let b = link_pose(&m, &poses, "b");
    assert_close(&b[..9], &rb, 1e-15, "b rotation");
    assert_close(&b[9..], &[c1, s1, 1.0], 1e-15, "b translation");
    // c: q3 along b's x axis.
    let c = link_pose(&m, &poses, "c");
    assert_close(&c[9..], &[c1 + q3 * rb[0], s1 + q3 * rb[3], 1.0 + q3 * rb[6]], 1e-15, "c translation");
    // d mimics j1: 2 q1 + 0.1 about b's z at b's (0, 0.2, 0).
    let qd = 2.0 * q1 + 0.1;
    let (sd, cd) = qd.sin_cos();
    let rd = m3(&rb, &[cd, -sd, 0.0, sd, cd, 0.0, 0.0, 0.0, 1.0]);
    let d = link_pose(&m, &poses, "d");
    assert_close(&d[..9], &rd, 1e-15, "d rotation");
    assert_close(&d[9..], &[c1 + 0.2 * rb[1], s1 + 0.2 * rb[4], 1.0 + 0.2 * rb[7]], 1e-15, "d translation");
    // e: fixed 0.3 along c's z.
    let e = link_pose(&m, &poses, "e");
    assert_close(
        &e[9..],
        &[c[9] + 0.3 * c[2], c[10] + 0.3 * c[5], c[11] + 0.3 * c[8]],
        1e-15,
        "e translation",
    );
}

#[test]
fn robot_fk_batch_equals_single_and_general_axes_agree() {
    let m = chain();
    let mut rng = Pcg64::seed_from_u64(5);
    let n = 50;
    let qs: Vec<f64> = (0..n * 3).map(|_| 6.0 * uniform(&mut rng) - 3.0).collect();
    let per = m.links.len() * POSE_LEN;
    let mut batch = vec![0.0; n * per];
    m.fk_batch(&qs, &mut batch).unwrap();
    let mut one = vec![0.0; per];
    for i in 0..n {
        m.fk(&qs[3 * i..3 * i + 3], &mut one).unwrap();
        assert_eq!(&batch[i * per..(i + 1) * per], &one[..]);
        // The specialised axis-aligned rotation against Rodrigues' matrix composed in full.
        let mut full = pose::IDENTITY;
        let mut reference = vec![pose::IDENTITY; m.links.len()];
        for (k, j) in m.joints.iter().enumerate() {
            let v = m.joint_value(k, &qs[3 * i..3 * i + 3]);
            let motion = match j.kind {
                JointKind::Prismatic => pose::translation(j.axis, v),
                JointKind::Fixed => pose::IDENTITY,
                _ => pose::rotation(j.axis, v),
            };
            full = pose::mul(&pose::mul(&reference[j.parent], &j.origin), &motion);
            reference[j.child] = full;
        }
        let _ = full;
        for l in 0..m.links.len() {
            assert_close(&one[l * POSE_LEN..(l + 1) * POSE_LEN], &reference[l], 1e-14, "link pose");
        }
    }
    assert!(m.fk(&[0.0, f64::NAN, 0.0], &mut one).unwrap_err().to_string().contains("j2"));
    assert!(m.fk(&[0.0; 2], &mut one).is_err());
    assert!(m.fk_batch(&[0.0; 4], &mut batch).is_err());
}

fn err_of(text: &str) -> String {
    Model::from_urdf_str(text, Path::new("bad.urdf")).unwrap_err().to_string()
}

#[test]
fn robot_bad_urdfs_are_named_errors() {
    let e = Model::from_urdf_file("/nonexistent/robot.urdf").unwrap_err().to_string();
    assert!(e.contains("/nonexistent/robot.urdf") && e.contains("cannot be read"), "{e}");
    let e = err_of(&CHAIN.replace(r#"name="j3" type="prismatic""#, r#"name="j3" type="twisty""#));
    assert!(e.contains("j3") && e.contains("twisty") && e.contains("bad.urdf"), "{e}");
    let e = err_of(&CHAIN.replace(r#"name="j2" type="continuous""#, r#"name="j2" type="floating""#));
    assert!(e.contains("j2") && e.contains("floating"), "{e}");
    let e = err_of(&CHAIN.replace(r#"name="j2" type="continuous""#, r#"name="j2" type="planar""#));
    assert!(e.contains("j2") && e.contains("planar"), "{e}");
    // Two roots: j5 removed leaves e without a parent.
    let two = CHAIN.replace(
        r#"<joint name="j5" type="fixed"><parent link="c"/><child link="e"/><origin xyz="0 0 0.3"/></joint>"#,
        "",
    );
    let e = err_of(&two);
    assert!(e.contains("2 root links") && e.contains("base") && e.contains("e"), "{e}");
    // A loop: e also the child of a second joint.
    let looped = CHAIN.replace(
        "</robot>",
        r#"<joint name="j6" type="fixed"><parent link="d"/><child link="e"/></joint></robot>"#,
    );
    let e = err_of(&looped);
    assert!(e.contains("kinematic loop") && e.contains("j5") && e.contains("j6"), "{e}");
    let e = err_of(&CHAIN.replace(r#"<child link="b"/>"#, r#"<child link="nowhere"/>"#));
    assert!(e.contains("j2") && e.contains("nowhere"), "{e}");
    let e = err_of(&CHAIN.replace(r#"<mimic joint="j1""#, r#"<mimic joint="j9""#));
    assert!(e.contains("j4") && e.contains("j9"), "{e}");
    let e = err_of(&CHAIN.replace(r#"lower="0" upper="0.5""#, r#"lower="1" upper="0.5""#));
    assert!(e.contains("j3") && e.contains("limits"), "{e}");
    assert!(err_of("<robot name='x'><link name='a'>").contains("XML"));
}

#[test]
fn robot_groups_and_unknown_joints() {
    let m = chain();
    let g = Group::from_joints(&m, "g", &["j2", "j1"]).unwrap();
    assert_eq!(g.active, vec![1, 0]);
    let e = Group::from_joints(&m, "g", &["j1", "elbow"]).unwrap_err().to_string();
    assert!(e.contains("elbow") && e.contains("chain.urdf"), "{e}");
    assert!(Group::from_joints(&m, "g", &["j4"]).unwrap_err().to_string().contains("mimics"));
    assert!(Group::from_joints(&m, "g", &["j5"]).unwrap_err().to_string().contains("fixed"));
    let c = Group::chain(&m, "base", "c").unwrap();
    assert_eq!(c.joint_names, ["j1", "j2", "j3"]);
    assert!(Group::chain(&m, "c", "base").is_err());
    // A continuous joint makes a compound space whose angle wraps.
    let s = c.space().unwrap();
    assert!(s.name().contains("SO(2)"), "{}", s.name());
    let d = s.distance(&[0.0, 3.1, 0.0], &[0.0, -3.1, 0.0]);
    assert!((d - (2.0 * std::f64::consts::PI - 6.2)).abs() < 1e-12, "{d}");
    let mut full = vec![0.0; m.dof()];
    let mut g = Group::from_joints(&m, "g", &["j1"]).unwrap();
    g.set_held(&m, "j3", 0.25).unwrap();
    assert!(g.set_held(&m, "j7", 0.25).is_err());
    assert!(g.set_held(&m, "j3", f64::NAN).is_err());
    g.expand(&[0.5], &mut full);
    assert_eq!(full, vec![0.5, 0.0, 0.25]);
}

#[test]
fn robot_srdf_groups_of_the_three_robots() {
    let Some(d) = data() else { return };
    for (r, g, n) in [("panda", "panda_arm", 7), ("ur5", "manipulator", 6), ("fetch", "arm_with_torso", 8)] {
        let rb = load(&d, r, g);
        assert_eq!(rb.group.dim(), n, "{r}");
        assert!(!rb.spheres.self_pairs.is_empty());
    }
    let m = Model::from_urdf_file(d.join("panda/panda.urdf")).unwrap();
    let s = Srdf::from_file(d.join("panda/panda.srdf")).unwrap();
    let e = Group::from_srdf(&m, &s, "no_such_group").unwrap_err().to_string();
    assert!(e.contains("no_such_group") && e.contains("panda_arm"), "{e}");
}

pub(super) fn load(d: &Path, r: &str, g: &str) -> Robot {
    Robot::from_urdf(
        d.join(format!("{r}/{r}.urdf")),
        Some(&d.join(format!("{r}/{r}.srdf"))),
        Some(g),
        Some(&d.join(format!("{r}/{r}_spherized.urdf"))),
    )
    .expect("the robot loads")
}

fn cpose(t: &Iso) -> Pose {
    let r = DMat3::from_cols(
        DVec3::new(t[0], t[3], t[6]),
        DVec3::new(t[1], t[4], t[7]),
        DVec3::new(t[2], t[5], t[8]),
    );
    Pose { rotation: DQuat::from_mat3(&r).normalize(), translation: DVec3::new(t[9], t[10], t[11]) }
}

/// Validity by brute force: every sphere against every obstacle with `collide::intersects`
/// (GJK for cylinders), every sphere pair of every self-collision pair; radii grown by `dr`.
fn brute(robot: &Robot, env: &Environment, poses: &[f64], dr: f64) -> bool {
    let s = &robot.spheres;
    let mut world = Vec::new();
    for l in 0..robot.model.links.len() {
        let t: Iso = poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().unwrap();
        for i in s.ranges[l].clone() {
            world.push((
                l,
                pose::apply(&t, [s.centers[3 * i], s.centers[3 * i + 1], s.centers[3 * i + 2]]),
                s.radii[i] + dr,
            ));
        }
    }
    for &(_, c, r) in &world {
        let sp = collide::Shape::Sphere { radius: r };
        let ps = Pose::from_translation(c);
        for o in &env.obstacles {
            let shape = match o.shape {
                Shape::Box { half } => collide::Shape::Cuboid { half_extents: half },
                Shape::Cylinder { radius, half_length } => {
                    collide::Shape::Cylinder { half_height: half_length, radius }
                }
                Shape::Sphere { radius } => collide::Shape::Sphere { radius },
            };
            if collide::intersects(&sp, &ps, &shape, &cpose(&o.pose)).unwrap() {
                return false;
            }
        }
    }
    for &(a, b) in &s.self_pairs {
        for &(la, ca, ra) in &world {
            for &(lb, cb, rb) in &world {
                if la == a && lb == b {
                    let d2 = (ca[0] - cb[0]).powi(2) + (ca[1] - cb[1]).powi(2) + (ca[2] - cb[2]).powi(2);
                    if d2 <= (ra + rb) * (ra + rb) {
                        return false;
                    }
                }
            }
        }
    }
    true
}

/// Random boxes, cylinders and spheres within reach of the arm.
pub(super) fn random_env(rng: &mut Pcg64, n: usize) -> Environment {
    let mut env = Environment::default();
    for k in 0..n {
        let t = [1.6 * uniform(rng) - 0.8, 1.6 * uniform(rng) - 0.8, 1.4 * uniform(rng)];
        let q = [uniform(rng) - 0.5, uniform(rng) - 0.5, uniform(rng) - 0.5, uniform(rng) - 0.5];
        let p = pose::from_quat_translation(q, t);
        let shape = match k % 3 {
            0 => Shape::Box {
                half: [0.05 + 0.15 * uniform(rng), 0.05 + 0.15 * uniform(rng), 0.05 + 0.15 * uniform(rng)],
            },
            1 => {
                Shape::Cylinder { radius: 0.03 + 0.1 * uniform(rng), half_length: 0.05 + 0.2 * uniform(rng) }
            }
            _ => Shape::Sphere { radius: 0.03 + 0.1 * uniform(rng) },
        };
        env.obstacles.push(Obstacle::new(format!("o{k}"), p, shape).unwrap());
    }
    env
}

#[test]
fn robot_sphere_validity_equals_brute_force() {
    let Some(d) = data() else { return };
    let mut rng = Pcg64::seed_from_u64(23);
    for (r, g) in [("panda", "panda_arm"), ("ur5", "manipulator"), ("fetch", "arm_with_torso")] {
        let robot = load(&d, r, g);
        let (mut free, mut hit, mut near) = (0, 0, 0);
        for trial in 0..40 {
            let env = random_env(&mut rng, if trial % 4 == 0 { 0 } else { 6 });
            let mut checker = Checker::new(&robot, &env);
            let mut q = vec![0.0; robot.group.dim()];
            for _ in 0..50 {
                for (i, x) in q.iter_mut().enumerate() {
                    *x = robot.group.lower[i]
                        + uniform(&mut rng) * (robot.group.upper[i] - robot.group.lower[i]);
                }
                let fast = checker.is_valid(&q);
                let mut full = vec![0.0; robot.model.dof()];
                robot.group.expand(&q, &mut full);
                let mut poses = vec![0.0; robot.model.links.len() * POSE_LEN];
                robot.model.fk(&full, &mut poses).unwrap();
                let (lo, hi) = (brute(&robot, &env, &poses, -1e-7), brute(&robot, &env, &poses, 1e-7));
                if lo != hi {
                    near += 1; // within 1e-7 of contact: either answer is right
                    continue;
                }
                assert_eq!(fast, lo, "{r}: q = {q:?}");
                if fast {
                    free += 1
                } else {
                    hit += 1
                }
            }
        }
        println!("{r}: {free} free, {hit} in collision, {near} at contact");
        assert!(free > 100 && hit > 100, "{r}: both answers exercised ({free} free, {hit} in collision)");
    }
}

#[test]
fn robot_checker_rejects_bad_configurations() {
    let Some(d) = data() else { return };
    let robot = load(&d, "panda", "panda_arm");
    let env = Environment::default();
    let mut c = Checker::new(&robot, &env);
    assert!(c.is_valid(&[0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]));
    assert!(!c.is_valid(&[0.0, f64::NAN, 0.0, -2.356, 0.0, 1.571, 0.785]));
    assert!(!c.is_valid(&[0.0; 6]));
    let mut out = [false; 2];
    assert!(c.is_valid_batch(&[0.0; 7], &mut out).is_err());
}

/// Unpacks `<robot>/problems.tar.bz2` into a fresh temporary folder with `tar`.
pub(super) fn unpack(d: &Path, robot: &str) -> Option<PathBuf> {
    // One folder per call: tests running at once each remove their own.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = std::env::temp_dir().join(format!("cfree-test-mbm-{robot}-{}-{k}", std::process::id()));
    std::fs::create_dir_all(&tmp).ok()?;
    let ok = std::process::Command::new("tar")
        .arg("xjf")
        .arg(d.join(robot).join("problems.tar.bz2"))
        .arg("-C")
        .arg(&tmp)
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        println!("skipped: tar could not unpack the {robot} problems");
        return None;
    }
    Some(tmp.join("problems"))
}

pub(super) const SETS: [&str; 7] =
    ["table_pick", "table_under_pick", "box", "bookshelf_small", "bookshelf_tall", "bookshelf_thin", "cage"];

#[test]
fn robot_mbm_loads_all_problems_and_plans_one_per_set() {
    use crate::plan::{plan, PlanOptions, Problem};
    let Some(d) = data() else { return };
    for (r, g) in [("panda", "panda_arm"), ("ur5", "manipulator"), ("fetch", "arm_with_torso")] {
        let Some(dir) = unpack(&d, r) else { return };
        let base = load(&d, r, g);
        let mut valid = 0;
        for set in SETS {
            for i in 1..=100 {
                let f = dir.join(format!("{set}_{r}"));
                let env = mbm::load_scene(f.join(format!("scene{i:04}.yaml"))).unwrap();
                assert!(!env.obstacles.is_empty());
                let mut robot = base.clone();
                let req = mbm::load_request(f.join(format!("request{i:04}.yaml")), &mut robot).unwrap();
                let mut c = Checker::new(&robot, &env);
                let ok = c.is_valid(&req.start) && c.is_valid(&req.goal);
                valid += usize::from(ok);
                if r == "panda" && i == 1 && ok {
                    // One plan per set, re-checked at 1/1024 rad.
                    let space = robot.group.space().unwrap();
                    let opts =
                        PlanOptions { range: 2.0, max_step: 1.0 / 32.0, seed: 1, ..PlanOptions::default() };
                    let res = plan(
                        &Problem::new(space.clone(), &req.start, &req.goal),
                        |q: &[f64]| c.is_valid(q),
                        &opts,
                    )
                    .unwrap();
                    assert!(res.solved, "{set} 1");
                    let again = plan(
                        &Problem::new(space.clone(), &req.start, &req.goal),
                        |q: &[f64]| c.is_valid(q),
                        &opts,
                    )
                    .unwrap();
                    assert_eq!(res.path, again.path, "same seed, same path");
                    let mut q = vec![0.0; 7];
                    for w in res.states().windows(2) {
                        let n = (space.distance(w[0], w[1]) * 1024.0).ceil() as usize;
                        for k in 0..=n {
                            space.interpolate(w[0], w[1], k as f64 / n.max(1) as f64, &mut q);
                            assert!(c.is_valid(&q), "{set} 1: a returned motion collides");
                        }
                    }
                }
            }
        }
        let _ = std::fs::remove_dir_all(dir.parent().unwrap());
        println!("{r}: {valid} of 700 problems valid");
        assert!(valid >= 650, "{r}: {valid} valid");
    }
}

#[test]
fn robot_request_errors_name_the_joint() {
    let Some(d) = data() else { return };
    let mut robot = load(&d, "panda", "panda_arm");
    let start = "start_state:\n  joint_state:\n    name: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7, wheel]\n    position: [0, 0, 0, -1, 0, 1, 0, 0]\n";
    let req = format!("{start}goal_constraints:\n  - joint_constraints:\n      - {{joint_name: elbow_of_another_robot, position: 0}}\n");
    let e = mbm::request_from_str(&req, Path::new("r.yaml"), &mut robot).unwrap_err().to_string();
    assert!(e.contains("elbow_of_another_robot") && e.contains("r.yaml"), "{e}");
    let goal = "goal_constraints:\n  - joint_constraints:\n      - {joint_name: panda_joint1, position: 0.5}\n      - {joint_name: panda_joint2, position: 0.5}\n      - {joint_name: panda_joint3, position: 0.5}\n      - {joint_name: panda_joint4, position: -1}\n      - {joint_name: panda_joint5, position: 0.5}\n      - {joint_name: panda_joint6, position: 1}\n      - {joint_name: panda_joint7, position: 0.5}\n";
    let ok = mbm::request_from_str(&format!("{start}{goal}"), Path::new("r.yaml"), &mut robot).unwrap();
    assert_eq!(ok.start, [0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0]);
    assert_eq!(ok.goal, [0.5, 0.5, 0.5, -1.0, 0.5, 1.0, 0.5]);
    assert_eq!(ok.unknown_joints, ["wheel"]);
    // A goal past a limit by rounding is the limit; farther, it is kept (the planner refuses it).
    let hi = robot.group.upper[0];
    let past = goal.replace("panda_joint1, position: 0.5", &format!("panda_joint1, position: {}", hi + 3e-6));
    let near = mbm::request_from_str(&format!("{start}{past}"), Path::new("r.yaml"), &mut robot).unwrap();
    assert_eq!(near.goal[0], hi);
    let far = goal.replace("panda_joint1, position: 0.5", &format!("panda_joint1, position: {}", hi + 0.1));
    let far = mbm::request_from_str(&format!("{start}{far}"), Path::new("r.yaml"), &mut robot).unwrap();
    assert_eq!(far.goal[0], hi + 0.1);
    let req = "start_state:\n  joint_state:\n    name: [panda_joint1]\n    position: [0]\ngoal_constraints:\n  - joint_constraints:\n      - {joint_name: panda_joint1, position: 0}\n";
    let e = mbm::request_from_str(req, Path::new("r.yaml"), &mut robot).unwrap_err().to_string();
    assert!(e.contains("panda_joint2"), "{e}");
    let scene = "world:\n  collision_objects:\n    - id: thing\n      primitives: [{type: cone, dimensions: [1, 2]}]\n      primitive_poses: [{position: [0, 0, 0], orientation: [0, 0, 0, 1]}]\n";
    let e = mbm::scene_from_str(scene, Path::new("s.yaml")).unwrap_err().to_string();
    assert!(e.contains("cone") && e.contains("thing") && e.contains("s.yaml"), "{e}");
    // Object pose: primitive poses are relative to it.
    let scene = "world:\n  collision_objects:\n    - id: thing\n      pose: {position: [1, 0, 0], orientation: [0, 0, 0.7071067811865476, 0.7071067811865476]}\n      primitives: [{type: box, dimensions: [0.2, 0.2, 0.2]}]\n      primitive_poses: [{position: [1, 0, 0], orientation: [0, 0, 0, 1]}]\n";
    let env = mbm::scene_from_str(scene, Path::new("s.yaml")).unwrap();
    assert_close(&env.obstacles[0].pose[9..], &[1.0, 1.0, 0.0], 1e-12, "composed pose");
}

#[test]
fn robot_every_planner_solves_an_arm_problem() {
    use crate::plan::{plan, PlanOptions, PlannerKind, Problem, PLANNER_NAMES};
    let Some(d) = data() else { return };
    let Some(dir) = unpack(&d, "panda") else { return };
    let mut robot = load(&d, "panda", "panda_arm");
    let f = dir.join("table_pick_panda");
    let req = mbm::load_request(f.join("request0002.yaml"), &mut robot).unwrap();
    // A box behind the arm: single-tree RRT reaches an exact goal among the table's
    // obstacles too rarely for a test, so the table itself is left out.
    let mut env = Environment::default();
    env.obstacles.push(
        Obstacle::new(
            "post",
            pose::from_xyz_rpy([-0.5, 0.3, 0.5], [0.0; 3]),
            Shape::Box { half: [0.1, 0.1, 0.5] },
        )
        .unwrap(),
    );
    let space = robot.group.space().unwrap();
    let problem = Problem::new(space.clone(), &req.start, &req.goal);
    let mut c = Checker::new(&robot, &env);
    for name in PLANNER_NAMES {
        let planner: PlannerKind = name.parse().unwrap();
        let optimising = matches!(planner, PlannerKind::RrtStar | PlannerKind::PrmStar);
        let opts = PlanOptions {
            planner,
            range: 1.0,
            max_step: 1.0 / 32.0,
            simplify: true,
            max_iterations: if optimising { 3000 } else { 200_000 },
            goal_bias: Some(0.2),
            time_limit: 20.0,
            ..PlanOptions::default()
        };
        let res = plan(&problem, |q: &[f64]| c.is_valid(q), &opts).unwrap();
        println!("{name}: solved {} in {:.3} s, {} iterations", res.solved, res.time, res.iterations);
        assert!(res.solved, "{name}");
        let mut q = vec![0.0; 7];
        for w in res.states().windows(2) {
            let n = (space.distance(w[0], w[1]) * 1024.0).ceil() as usize;
            for k in 0..=n {
                space.interpolate(w[0], w[1], k as f64 / n.max(1) as f64, &mut q);
                assert!(c.is_valid(&q), "{name}: a returned motion collides");
            }
        }
    }
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

#[test]
fn robot_static_links_and_far_obstacles() {
    let Some(d) = data() else { return };
    let robot = load(&d, "panda", "panda_arm");
    let q = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    // A box around the fixed base link: every state is in collision.
    let mut env = Environment::default();
    env.obstacles.push(
        Obstacle::new("base", pose::from_xyz_rpy([0.0, 0.0, 0.05], [0.0; 3]), Shape::Sphere { radius: 0.01 })
            .unwrap(),
    );
    assert!(!Checker::new(&robot, &env).is_valid(&q));
    // Obstacles beyond the arm's reach never collide and are culled for every link; one within
    // reach of the hand only is tested against it.
    let mut env = Environment::default();
    env.obstacles.push(
        Obstacle::new("far", pose::from_xyz_rpy([5.0, 0.0, 0.5], [0.0; 3]), Shape::Box { half: [0.5; 3] })
            .unwrap(),
    );
    let mut c = Checker::new(&robot, &env);
    assert!(c.is_valid(&q));
    assert!(c.plan.iter().all(|(_, near)| near.is_empty()));
    let mut rng = Pcg64::seed_from_u64(9);
    let mut env = random_env(&mut rng, 0);
    for k in 0..30 {
        // Obstacles on a shell 0.3 to 1.6 m from the base: some within reach, some not.
        let r = 0.3 + 1.3 * uniform(&mut rng);
        let (th, z) = (std::f64::consts::TAU * uniform(&mut rng), 1.2 * uniform(&mut rng));
        let t = [r * th.cos(), r * th.sin(), z];
        env.obstacles.push(
            Obstacle::new(format!("s{k}"), pose::from_xyz_rpy(t, [0.0; 3]), Shape::Sphere { radius: 0.05 })
                .unwrap(),
        );
    }
    let mut c = Checker::new(&robot, &env);
    let (mut agree, mut culled) = (0, 0);
    for _ in 0..500 {
        let q: Vec<f64> = (0..7)
            .map(|i| robot.group.lower[i] + uniform(&mut rng) * (robot.group.upper[i] - robot.group.lower[i]))
            .collect();
        let fast = c.is_valid(&q);
        let mut full = vec![0.0; robot.model.dof()];
        robot.group.expand(&q, &mut full);
        let mut poses = vec![0.0; robot.model.links.len() * POSE_LEN];
        robot.model.fk(&full, &mut poses).unwrap();
        let (lo, hi) = (brute(&robot, &env, &poses, -1e-7), brute(&robot, &env, &poses, 1e-7));
        if lo == hi {
            assert_eq!(fast, lo, "q = {q:?}");
            agree += 1;
        }
    }
    culled += c.plan.iter().map(|(_, near)| env.obstacles.len() - near.len()).sum::<usize>();
    assert!(agree > 490 && culled > 0, "{agree} compared, {culled} link-obstacle pairs culled");
}
