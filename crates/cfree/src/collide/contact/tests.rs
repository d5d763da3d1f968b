//! Determination against parry3d and against its own definition: on thousands of random
//! overlapping pairs of spheres, capsules, boxes, cylinders and hulls the depth agrees with
//! parry's contact, and moving B by (depth + δ)·normal separates the pair while
//! (depth − δ)·normal does not (the depth is the least translation, the normal its
//! direction); closest points agree with parry's distance and lie on their shapes.

use crate::collide::tests_support::*;
use crate::collide::*;
use crate::sample::{Engine, Pcg64};
use glam::DVec3;
use rand_core::SeedableRng;

fn shape(rng: &mut Pcg64, kind: usize) -> Shape {
    match kind {
        0..=2 => random_shape(rng, kind),
        3 => random_hull(rng),
        _ => Shape::cylinder(0.05 + rng.next_unit() * 0.6, 0.05 + rng.next_unit() * 0.5).unwrap(),
    }
}

fn parry_of(s: &Shape, p: &Pose) -> (Box<dyn parry3d_f64::shape::Shape>, parry3d_f64::math::Pose) {
    match *s {
        Shape::Cylinder { half_height, radius } => cylinder_to_parry(half_height, radius, p),
        _ => (to_parry(s), to_parry_pose(p)),
    }
}

fn shifted(p: &Pose, by: DVec3) -> Pose {
    Pose { translation: p.translation + by, ..*p }
}

#[test]
fn contacts_agree_with_parry_and_are_least_translations() {
    let mut rng = Pcg64::seed_from_u64(404);
    for ka in 0..5 {
        for kb in ka..5 {
            // Cylinders are curved: EPA and parry both stop at a tolerance.
            let tol = if ka == 4 || kb == 4 {
                1e-5
            } else if ka <= 1 {
                1e-6
            } else {
                1e-8
            };
            let (mut deep, mut apart, mut agree) = (0, 0, 0);
            let mut worst: f64 = 0.0;
            for _ in 0..600 {
                let (a, b) = (shape(&mut rng, ka), shape(&mut rng, kb));
                let (pa, pb) = (random_pose(&mut rng, 0.5), random_pose(&mut rng, 0.5));
                let ((ga, qa), (gb, qb)) = (parry_of(&a, &pa), parry_of(&b, &pb));
                let pc = parry3d_f64::query::contact(&qa, ga.as_ref(), &qb, gb.as_ref(), 0.0).unwrap();
                let pd = parry3d_f64::query::distance(&qa, ga.as_ref(), &qb, gb.as_ref()).unwrap().distance;
                let ours = contact(&a, &pa, &b, &pb).unwrap();
                let what = format!("{} vs {}", a.name(), b.name());
                if pd > BAND {
                    assert!(ours.is_none(), "{what}: parry distance {pd}, ours {ours:?}");
                    apart += 1;
                    continue;
                }
                let Some(pc) = pc else { continue };
                let depth = -pc.dist;
                if depth < 1e-6 {
                    continue;
                }
                let c = ours.unwrap_or_else(|| panic!("{what}: parry depth {depth}, ours none"));
                assert!((c.normal.length() - 1.0).abs() < 1e-12, "{what}: {c:?}");
                let err = (c.point_a - c.point_b - c.normal * c.depth).length();
                assert!(err <= tol * (1.0 + c.depth), "{what}: {c:?} off by {err}");
                // The exact exit distance along the normal, by bisection on detection.
                let (mut lo, mut hi) = (0.0, c.depth + 1.0);
                for _ in 0..60 {
                    let m = 0.5 * (lo + hi);
                    if intersects(&a, &pa, &b, &shifted(&pb, c.normal * m)).unwrap() {
                        lo = m;
                    } else {
                        hi = m;
                    }
                }
                worst = worst.max((lo - c.depth).abs());
                let exit = |n: DVec3| {
                    let (mut lo, mut hi) = (0.0, 3.0);
                    for _ in 0..60 {
                        let m = 0.5 * (lo + hi);
                        if intersects(&a, &pa, &b, &shifted(&pb, n * m)).unwrap() {
                            lo = m;
                        } else {
                            hi = m;
                        }
                    }
                    lo
                };
                let parry_exit = exit(DVec3::from_array(pc.normal1.to_array()));
                // Ours is the exit distance along our normal, and no worse than parry's normal:
                // parry's own depth is not always its normal's exit (deep capsule pairs stop
                // up to 2e-3 short; a box–hull pair was seen reporting 0.057 for 0.074).
                let msg = format!("{what}: depth {} vs parry {depth}, exits {lo} / {parry_exit}", c.depth);
                assert!((lo - c.depth).abs() <= tol * (1.0 + depth), "{msg}");
                assert!(c.depth <= parry_exit + tol * (1.0 + depth), "{msg}");
                agree += ((c.depth - depth).abs() <= 1e-6 * (1.0 + depth)) as usize;
                let out = shifted(&pb, c.normal * (c.depth + 1e-6 + tol));
                assert!(!intersects(&a, &pa, &b, &out).unwrap(), "{what}: still touching after {c:?}");
                if c.depth > 1e-4 {
                    let inn = shifted(&pb, c.normal * (c.depth - 1e-6 - tol));
                    assert!(intersects(&a, &pa, &b, &inn).unwrap(), "{what}: separated early {c:?}");
                }
                // The reversed query is the same contact, flipped.
                let r = contact(&b, &pb, &a, &pa).unwrap().unwrap();
                assert!((r.depth - c.depth).abs() <= tol * (1.0 + depth), "{what}: {r:?} vs {c:?}");
                deep += 1;
            }
            eprintln!("{ka}-{kb}: worst exit error {worst:e}, {agree}/{deep} within 1e-6 of parry's depth");
            assert!(deep > 100 && apart > 30, "{ka}-{kb}: {deep} deep, {apart} apart");
            assert!(agree * 10 >= deep * 9, "{ka}-{kb}: only {agree}/{deep} agree with parry");
        }
    }
}

#[test]
fn closest_points_agree_with_parry_and_lie_on_the_shapes() {
    let mut rng = Pcg64::seed_from_u64(405);
    let dot = Shape::sphere(0.0).unwrap();
    let at = |p: DVec3| Pose { translation: p, ..Pose::IDENTITY };
    for ka in 0..5 {
        for kb in ka..5 {
            let tol = if ka == 4 || kb == 4 { 1e-6 } else { 1e-9 };
            let mut n = 0;
            for _ in 0..500 {
                let (a, b) = (shape(&mut rng, ka), shape(&mut rng, kb));
                let (pa, pb) = (random_pose(&mut rng, 1.0), random_pose(&mut rng, 1.0));
                let ((ga, qa), (gb, qb)) = (parry_of(&a, &pa), parry_of(&b, &pb));
                let pd = parry3d_f64::query::distance(&qa, ga.as_ref(), &qb, gb.as_ref()).unwrap().distance;
                let c = closest_points(&a, &pa, &b, &pb).unwrap();
                let what = format!("{} vs {}: {c:?}, parry {pd}", a.name(), b.name());
                if pd <= BAND {
                    assert!(c.distance < 1e-6, "{what}");
                    continue;
                }
                // parry's GJK stops early on round shapes (up to ~1e-6 above the truth); our
                // closed-form distance is the oracle there.
                let want = distance(&a, &pa, &b, &pb).unwrap();
                assert!((c.distance - want).abs() <= tol * (1.0 + pd), "{what}, ours {want}");
                assert!((c.distance - pd).abs() <= 1e-5 * (1.0 + pd), "{what}");
                assert!(((c.point_a - c.point_b).length() - c.distance).abs() < 1e-9, "{what}");
                assert!(distance(&a, &pa, &dot, &at(c.point_a)).unwrap() < 1e-7, "{what}");
                assert!(distance(&b, &pb, &dot, &at(c.point_b)).unwrap() < 1e-7, "{what}");
                let f = closest_points(&b, &pb, &a, &pa).unwrap();
                assert!((f.point_a - c.point_b).length() < 1e-6 && (f.distance - c.distance).abs() < 1e-9);
                n += 1;
            }
            assert!(n > 100, "{ka}-{kb}: {n}");
        }
    }
}

#[test]
fn contacts_in_closed_form_and_bad_poses() {
    let s = Shape::sphere(0.5).unwrap();
    let c = contact(&s, &Pose::IDENTITY, &s, &Pose::from_translation([0.8, 0.0, 0.0])).unwrap().unwrap();
    assert!((c.depth - 0.2).abs() < 1e-15 && (c.normal - DVec3::X).length() < 1e-15);
    assert!((c.point_a - DVec3::new(0.5, 0.0, 0.0)).length() < 1e-15);
    assert!((c.point() - DVec3::new(0.4, 0.0, 0.0)).length() < 1e-15);
    assert!(contact(&s, &Pose::IDENTITY, &s, &Pose::from_translation([1.1, 0.0, 0.0])).unwrap().is_none());
    // Touching counts, with depth 0.
    let t = contact(&s, &Pose::IDENTITY, &s, &Pose::from_translation([1.0, 0.0, 0.0])).unwrap().unwrap();
    assert!(t.depth.abs() < 1e-15);
    // Box resting on a box: depth along z, normal +z.
    let b = Shape::cuboid([1.0, 1.0, 0.5]).unwrap();
    let c = contact(&b, &Pose::IDENTITY, &b, &Pose::from_translation([0.3, -0.2, 0.99])).unwrap().unwrap();
    assert!((c.depth - 0.01).abs() < 1e-12 && (c.normal - DVec3::Z).length() < 1e-12, "{c:?}");
    // Crossed capsules: cores intersect, EPA on the rounded shapes.
    let cap = Shape::capsule(1.0, 0.1).unwrap();
    let turned =
        Pose { rotation: glam::DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2), ..Pose::IDENTITY };
    let c = contact(&cap, &Pose::IDENTITY, &cap, &turned).unwrap().unwrap();
    assert!((c.depth - 0.2).abs() < 1e-6, "{c:?}");
    // A triangle (a one-face mesh) under a sphere: depth along its normal, feature 0.
    let tri = Shape::triangle([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]).unwrap();
    let c = contact(&tri, &Pose::IDENTITY, &s, &Pose::from_translation([0.2, 0.2, 0.4])).unwrap().unwrap();
    assert!((c.depth - 0.1).abs() < 1e-12 && (c.normal - DVec3::Z).length() < 1e-12, "{c:?}");
    assert!(Shape::triangle([0.0; 3], [f64::NAN, 0.0, 0.0], [0.0; 3]).is_err());
    let bad = Pose { translation: DVec3::new(f64::NAN, 0.0, 0.0), ..Pose::IDENTITY };
    assert!(contact(&s, &bad, &s, &Pose::IDENTITY).is_err());
    assert!(closest_points(&s, &Pose::IDENTITY, &s, &bad).unwrap_err().to_string().contains("second shape"));
    assert!(contacts(&s, &bad, &s, &Pose::IDENTITY, 0).is_err());
}
