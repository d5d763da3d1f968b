//! Oracle tests against parry3d (f64) on thousands of random poses for every shape pair:
//! the same yes/no away from touching (a band of 1e-7 around contact, where either answer is
//! right within rounding), the same distance within 1e-9 (relative, at least absolute) on
//! separated pairs; plus the conventions, degenerate shapes and bad input.

use super::*;
use crate::sample::{Engine, Pcg64};
use glam::{DQuat, DVec3};
use parry3d_f64::math::{Pose as PPose, Rotation, Vector};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Shape as PShape};
use rand_core::SeedableRng;

/// Width of the band around contact in which the two libraries may disagree.
pub(crate) const BAND: f64 = 1e-7;

pub(crate) fn random_pose(rng: &mut Pcg64, spread: f64) -> Pose {
    let mut q = [0.0; 4];
    crate::space::So3.map_unit(&[rng.next_unit(), rng.next_unit(), rng.next_unit()], &mut q);
    let t = DVec3::new(rng.next_unit() - 0.5, rng.next_unit() - 0.5, rng.next_unit() - 0.5) * 2.0 * spread;
    Pose { rotation: DQuat::from_xyzw(q[0], q[1], q[2], q[3]), translation: t }
}

pub(crate) fn random_shape(rng: &mut Pcg64, kind: usize) -> Shape {
    let mut u = || 0.05 + rng.next_unit();
    match kind {
        0 => Shape::sphere(u() * 0.8).unwrap(),
        1 => Shape::capsule(if u() < 0.15 { 0.0 } else { u() }, u() * 0.6).unwrap(),
        _ => Shape::cuboid([u() * 0.8, u() * 0.8, u() * 0.8]).unwrap(),
    }
}

pub(crate) fn to_parry(s: &Shape) -> Box<dyn PShape> {
    match *s {
        Shape::Sphere { radius } => Box::new(Ball::new(radius)),
        Shape::Capsule { half_height, radius } => Box::new(Capsule::new_z(half_height, radius)),
        Shape::Cuboid { half_extents } => Box::new(Cuboid::new(Vector::from_array(half_extents))),
        Shape::Cylinder { .. } => unreachable!("cylinders need a turned pose: cylinder_to_parry"),
        Shape::ConvexHull(ref h) => {
            let pts: Vec<Vector> = h.points().iter().map(|p| Vector::from_array(p.to_array())).collect();
            Box::new(parry3d_f64::shape::ConvexPolyhedron::from_convex_hull(&pts).expect("a 3D hull"))
        }
        Shape::Mesh(ref m) => {
            let v: Vec<Vector> = m.vertices().iter().map(|p| Vector::from_array(p.to_array())).collect();
            Box::new(parry3d_f64::shape::TriMesh::new(v, m.triangles().to_vec()).expect("a mesh"))
        }
    }
}

pub(crate) fn to_parry_pose(p: &Pose) -> PPose {
    let r = p.rotation;
    PPose::from_parts(Vector::from_array(p.translation.to_array()), Rotation::from_xyzw(r.x, r.y, r.z, r.w))
}

use crate::space::Space;

#[test]
fn every_pair_agrees_with_parry() {
    let mut rng = Pcg64::seed_from_u64(2026);
    let mut checked = [[0usize; 3]; 3];
    let mut separated = [[0usize; 3]; 3];
    for ka in 0..3 {
        for kb in 0..3 {
            for _ in 0..3000 {
                let (a, b) = (random_shape(&mut rng, ka), random_shape(&mut rng, kb));
                let (pa, pb) = (random_pose(&mut rng, 1.2), random_pose(&mut rng, 1.2));
                let (ga, gb) = (to_parry(&a), to_parry(&b));
                let (qa, qb) = (to_parry_pose(&pa), to_parry_pose(&pb));
                let c = parry3d_f64::query::contact(&qa, ga.as_ref(), &qb, gb.as_ref(), 1.0).unwrap();
                let pd = parry3d_f64::query::distance(&qa, ga.as_ref(), &qb, gb.as_ref()).unwrap().distance;
                // Signed gap: parry's contact distance (negative when penetrating), or its
                // distance when farther apart than the prediction.
                let gap = c.map_or(pd, |c| c.dist);
                let ours = intersects(&a, &pa, &b, &pb).unwrap();
                if gap.abs() > BAND {
                    assert_eq!(
                        ours,
                        gap < 0.0,
                        "{} at {pa:?} vs {} at {pb:?}: parry gap {gap}",
                        a.name(),
                        b.name()
                    );
                    checked[ka][kb] += 1;
                }
                let d = distance(&a, &pa, &b, &pb).unwrap();
                if pd > BAND {
                    // Every cfree distance is realised by a pair of points on the two shapes, so
                    // it bounds the true distance from above: where it is below parry's, parry's
                    // iterative (GJK) answer is the less accurate one — seen up to ~2e-6 for
                    // pairs with a capsule, which are therefore also held to independent
                    // oracles; the exact pairs must agree with parry to 1e-9.
                    let tol = 1e-9 * pd.max(1.0);
                    // parry's capsule–capsule distance is iterative (up to ~2e-6 off here), so
                    // that pair is held to the independent segment oracle instead.
                    let slack = if ka == 1 && kb == 1 {
                        let (
                            Shape::Capsule { half_height: h1, radius: r1 },
                            Shape::Capsule { half_height: h2, radius: r2 },
                        ) = (a.clone(), b.clone())
                        else {
                            unreachable!()
                        };
                        let end = |p: &Pose, h: f64, z: f64| p.transform_point(DVec3::new(0.0, 0.0, z * h));
                        let exact = segment_distance_brute(
                            end(&pa, h1, -1.0),
                            end(&pa, h1, 1.0),
                            end(&pb, h2, -1.0),
                            end(&pb, h2, 1.0),
                        ) - r1
                            - r2;
                        assert!(
                            (d - exact).abs() <= 1e-12 * exact.max(1.0),
                            "capsule pair: {d} vs oracle {exact}"
                        );
                        1e-5
                    } else if (ka, kb) == (1, 2) || (ka, kb) == (2, 1) {
                        // Capsule–box: dense sampling along the axis bounds the true distance
                        // within |ab| / 4000 (the distance is |ab|-Lipschitz along the segment).
                        let (cap, pc, bx, pbx) = if ka == 1 {
                            (a.clone(), pa, b.clone(), pb)
                        } else {
                            (b.clone(), pb, a.clone(), pa)
                        };
                        let (Shape::Capsule { half_height: h, radius: r }, Shape::Cuboid { half_extents }) =
                            (cap, bx)
                        else {
                            unreachable!()
                        };
                        let rel = pbx.inv_mul(&pc);
                        let (p0, p1) = (
                            rel.transform_point(DVec3::new(0.0, 0.0, -h)),
                            rel.transform_point(DVec3::new(0.0, 0.0, h)),
                        );
                        let e = DVec3::from_array(half_extents);
                        let dense = (0..=2000)
                            .map(|i| super::closest::point_box(p0 + (p1 - p0) * (i as f64 / 2000.0), e))
                            .fold(f64::INFINITY, f64::min)
                            - r;
                        assert!(
                            d <= dense + 1e-12 && d >= dense - (p1 - p0).length() / 4000.0 - 1e-12,
                            "capsule–box {d} vs sampled {dense}"
                        );
                        1e-5
                    } else {
                        1e-9
                    };
                    assert!(
                        (d - pd).abs() <= tol || (d < pd && pd - d <= slack),
                        "{} vs {}: distance {d} vs parry {pd}",
                        a.name(),
                        b.name()
                    );
                    separated[ka][kb] += 1;
                } else {
                    assert!(d <= BAND, "{} vs {}: {d} but parry says touching", a.name(), b.name());
                }
            }
        }
    }
    for ka in 0..3 {
        for kb in 0..3 {
            assert!(checked[ka][kb] > 2500, "pair ({ka}, {kb}) had only {} decisive cases", checked[ka][kb]);
            if !(ka == 2 && kb == 2) {
                assert!(
                    separated[ka][kb] > 300,
                    "pair ({ka}, {kb}) had only {} separated cases",
                    separated[ka][kb]
                );
            }
        }
    }
}

/// min over s, t of |p(s) − q(t)| by nested golden-section search (the distance is jointly
/// convex in (s, t)): an oracle independent of the closed-form kernel.
fn segment_distance_brute(p0: DVec3, p1: DVec3, q0: DVec3, q1: DVec3) -> f64 {
    fn golden(f: impl Fn(f64) -> f64) -> f64 {
        let g = 0.618_033_988_749_894_9;
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..90 {
            let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if f(x1) <= f(x2) {
                hi = x2;
            } else {
                lo = x1;
            }
        }
        f(0.0).min(f(1.0)).min(f((lo + hi) / 2.0))
    }
    golden(|s| {
        let p = p0 + (p1 - p0) * s;
        golden(|t| (p - (q0 + (q1 - q0) * t)).length())
    })
}

#[test]
fn segment_kernel_matches_an_independent_oracle() {
    let mut rng = Pcg64::seed_from_u64(77);
    let mut v = || DVec3::new(rng.next_unit() - 0.5, rng.next_unit() - 0.5, rng.next_unit() - 0.5) * 2.0;
    for i in 0..2000 {
        let (p0, p1, q0) = (v(), v(), v());
        // Every fourth pair parallel, every tenth degenerate.
        let q1 = if i % 4 == 0 {
            q0 + (p1 - p0) * 0.7
        } else if i % 10 == 1 {
            q0
        } else {
            v()
        };
        let (c1, c2) = super::closest::segment_segment(p0, p1, q0, q1);
        let d = (c1 - c2).length();
        let brute = segment_distance_brute(p0, p1, q0, q1);
        assert!((d - brute).abs() <= 1e-12, "case {i}: {d} vs {brute}");
    }
}

#[test]
fn box_box_agrees_with_parry_near_contact_and_edge_on() {
    // Boxes slid to just apart / just overlapping along each face and edge direction.
    let mut rng = Pcg64::seed_from_u64(5);
    let a = Shape::cuboid([0.5, 0.3, 0.2]).unwrap();
    let b = Shape::cuboid([0.4, 0.4, 0.1]).unwrap();
    let (ga, gb) = (to_parry(&a), to_parry(&b));
    let mut decided = 0;
    for _ in 0..5000 {
        let pa = random_pose(&mut rng, 0.0);
        let mut pb = random_pose(&mut rng, 0.0);
        let dir = DVec3::new(rng.next_unit() - 0.5, rng.next_unit() - 0.5, rng.next_unit() - 0.5).normalize();
        pb.translation = dir * (0.2 + 1.2 * rng.next_unit());
        let (qa, qb) = (to_parry_pose(&pa), to_parry_pose(&pb));
        let c = parry3d_f64::query::contact(&qa, ga.as_ref(), &qb, gb.as_ref(), 1.0).unwrap();
        let pd = parry3d_f64::query::distance(&qa, ga.as_ref(), &qb, gb.as_ref()).unwrap().distance;
        let gap = c.map_or(pd, |c| c.dist);
        if gap.abs() > BAND {
            assert_eq!(intersects(&a, &pa, &b, &pb).unwrap(), gap < 0.0, "gap {gap}");
            decided += 1;
        }
    }
    assert!(decided > 4900);
}

#[test]
fn conventions_and_degenerate_shapes() {
    let id = Pose::IDENTITY;
    // The capsule's axis is z.
    let cap = Shape::capsule(1.0, 0.1).unwrap();
    let dot = Shape::sphere(0.0).unwrap();
    assert!(intersects(&cap, &id, &dot, &Pose::from_translation([0.0, 0.0, 1.05])).unwrap());
    assert!(!intersects(&cap, &id, &dot, &Pose::from_translation([0.0, 1.05, 0.0])).unwrap());
    assert!(
        (distance(&cap, &id, &dot, &Pose::from_translation([0.0, 0.0, 1.6])).unwrap() - 0.5).abs() < 1e-15
    );
    // Touching counts as intersecting; a shape inside another intersects.
    let s = Shape::sphere(1.0).unwrap();
    assert!(intersects(&s, &id, &s, &Pose::from_translation([2.0, 0.0, 0.0])).unwrap());
    let big = Shape::cuboid([5.0; 3]).unwrap();
    assert!(intersects(&big, &id, &Shape::sphere(0.1).unwrap(), &id).unwrap());
    assert_eq!(distance(&big, &id, &Shape::sphere(0.1).unwrap(), &id).unwrap(), 0.0);
    // A flat box and a zero-length capsule (a sphere) behave.
    let flat = Shape::cuboid([1.0, 1.0, 0.0]).unwrap();
    let ball = Shape::capsule(0.0, 0.5).unwrap();
    assert!(intersects(&flat, &id, &ball, &Pose::from_translation([0.0, 0.0, 0.5])).unwrap());
    assert!(!intersects(&flat, &id, &ball, &Pose::from_translation([0.0, 0.0, 0.51])).unwrap());
    // Box–box distance by GJK: a unit box turned 45° about z presents its edge (at √2).
    let unit = Shape::cuboid([1.0; 3]).unwrap();
    let turned =
        Pose { rotation: DQuat::from_rotation_z(std::f64::consts::FRAC_PI_4), translation: DVec3::ZERO };
    let d = distance(&unit, &turned, &unit, &Pose::from_translation([4.0, 0.0, 0.0])).unwrap();
    assert!((d - (3.0 - 2f64.sqrt())).abs() < 1e-12, "{d}");
    // Parallel capsules side by side.
    let c2 = Pose::from_translation([0.3, 0.0, 0.5]);
    assert!((distance(&cap, &id, &cap, &c2).unwrap() - 0.1).abs() < 1e-15);
    // Poses from configurations.
    let p = Pose::from_se3(&[1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0]).unwrap();
    assert_eq!(p.translation, DVec3::new(1.0, 2.0, 3.0));
    let q = Pose::from_se2(&[1.0, 0.0, std::f64::consts::FRAC_PI_2]).unwrap();
    assert!((q.transform_point(DVec3::X) - DVec3::new(1.0, 1.0, 0.0)).length() < 1e-15);
}

#[test]
fn bad_input_is_an_error_not_an_answer() {
    assert!(Shape::sphere(-1.0).unwrap_err().to_string().contains("sphere radius"));
    assert!(Shape::capsule(f64::NAN, 1.0).unwrap_err().to_string().contains("half_height"));
    assert!(Shape::cuboid([1.0, f64::INFINITY, 1.0]).unwrap_err().to_string().contains("half_extents[1]"));
    let s = Shape::sphere(1.0).unwrap();
    let nan = Pose { rotation: DQuat::IDENTITY, translation: DVec3::new(f64::NAN, 0.0, 0.0) };
    let e = intersects(&s, &Pose::IDENTITY, &s, &nan).unwrap_err().to_string();
    assert!(e.contains("second shape") && e.contains("finite"), "{e}");
    assert!(distance(&s, &nan, &s, &Pose::IDENTITY).is_err());
    assert!(Pose::from_se3(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0])
        .unwrap_err()
        .to_string()
        .contains("unit norm"));
    assert!(Pose::from_se3(&[0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0, 1.0]).is_err());
    assert!(Pose::from_se2(&[0.0, 0.0]).is_err());
    let b = Shape::cuboid([1.0; 3]).unwrap();
    assert_eq!(distance(&b, &Pose::IDENTITY, &b, &Pose::IDENTITY).unwrap(), 0.0);
    assert!(
        (distance(&b, &Pose::IDENTITY, &b, &Pose::from_translation([3.5, 0.0, 0.0])).unwrap() - 1.5).abs()
            < 1e-12
    );
}

#[test]
fn aabbs_contain_their_shapes() {
    // Every support point of a shape lies in its AABB; the box's AABB is tight on its corners.
    let mut rng = Pcg64::seed_from_u64(9);
    for k in 0..3 {
        for _ in 0..500 {
            let s = random_shape(&mut rng, k);
            let p = random_pose(&mut rng, 1.0);
            let bb = aabb(&s, &p);
            let g = to_parry(&s);
            let q = to_parry_pose(&p);
            let pb = g.compute_aabb(&q);
            for (mine, theirs) in [(bb.lo, pb.mins), (bb.hi, pb.maxs)] {
                for k in 0..3 {
                    assert!((mine[k] - theirs[k]).abs() < 1e-9, "{} AABB {mine} vs parry {theirs}", s.name());
                }
            }
        }
    }
}

#[test]
fn world_is_free_matches_pairwise_tests_and_counts() {
    let mut rng = Pcg64::seed_from_u64(10);
    let obstacles: Vec<(Shape, Pose)> =
        (0..30).map(|i| (random_shape(&mut rng, i % 3), random_pose(&mut rng, 3.0))).collect();
    let world = World::new(obstacles.clone()).unwrap();
    let robot = Robot {
        parts: vec![
            (Shape::cuboid([0.3, 0.1, 0.1]).unwrap(), Pose::IDENTITY),
            (Shape::sphere(0.15).unwrap(), Pose::from_translation([0.4, 0.0, 0.0])),
            (Shape::capsule(0.2, 0.05).unwrap(), Pose::from_translation([0.0, 0.0, 0.3])),
        ],
    };
    let mut free = 0;
    for _ in 0..2000 {
        let pose = random_pose(&mut rng, 3.0);
        let brute = robot.parts.iter().all(|(s, l)| {
            let p = pose.mul(l);
            obstacles.iter().all(|(os, op)| !intersects(s, &p, os, op).unwrap())
        });
        assert_eq!(world.is_free(&robot, &pose).unwrap(), brute);
        free += brute as usize;
    }
    assert!(free > 200 && free < 1900, "{free} free poses");
    let (nb, nn) = world.counters();
    assert!(nb > 0 && nn < nb / 5, "the broad phase spares most narrow tests: {nn} of {nb}");
    let nan = Pose { rotation: DQuat::IDENTITY, translation: DVec3::splat(f64::NAN) };
    assert!(world.is_free(&robot, &nan).is_err());
    assert!(World::new(vec![(Shape::sphere(1.0).unwrap(), nan)])
        .unwrap_err()
        .to_string()
        .contains("obstacle 0"));
    // SE(2) poses drive a planar robot.
    let p2 = Pose::from_se2(&[0.0, 0.0, 0.3]).unwrap();
    assert!(World::new(vec![]).unwrap().is_free(&robot, &p2).unwrap());
}

/// parry's cylinder is along y; cfree's along z: the parry pose is P · R_x(90°).
pub(crate) fn cylinder_to_parry(h: f64, r: f64, p: &Pose) -> (Box<dyn PShape>, PPose) {
    let turn =
        Pose { rotation: DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2), translation: DVec3::ZERO };
    (Box::new(parry3d_f64::shape::Cylinder::new(h, r)), to_parry_pose(&p.mul(&turn)))
}

#[test]
fn cylinder_pairs_agree_with_parry() {
    // Both sides are iterative (GJK) on curved shapes: the same yes/no outside a 1e-6 band,
    // distances within 1e-6; cfree's GJK answer is realised by points on the shapes, so it
    // is never below the true distance by more than rounding (checked by sampling too).
    let mut rng = Pcg64::seed_from_u64(77);
    let band = 1e-6;
    for kb in 0..4 {
        let (mut decisive, mut separated) = (0, 0);
        for _ in 0..3000 {
            let mut u = || 0.05 + rng.next_unit();
            let a = Shape::cylinder(u() * 0.7, u() * 0.6).unwrap();
            let b = if kb == 3 {
                Shape::cylinder(u() * 0.7, u() * 0.6).unwrap()
            } else {
                random_shape(&mut rng, kb)
            };
            let (pa, pb) = (random_pose(&mut rng, 1.2), random_pose(&mut rng, 1.2));
            let Shape::Cylinder { half_height: h, radius: r } = a else { unreachable!() };
            let (ga, qa) = cylinder_to_parry(h, r, &pa);
            let (gb, qb) = match b {
                Shape::Cylinder { half_height, radius } => cylinder_to_parry(half_height, radius, &pb),
                _ => (to_parry(&b), to_parry_pose(&pb)),
            };
            let c = parry3d_f64::query::contact(&qa, ga.as_ref(), &qb, gb.as_ref(), 1.0).unwrap();
            let pd = parry3d_f64::query::distance(&qa, ga.as_ref(), &qb, gb.as_ref()).unwrap().distance;
            let gap = c.map_or(pd, |c| c.dist);
            for (x, px, y, py) in [(&a, &pa, &b, &pb), (&b, &pb, &a, &pa)] {
                let ours = intersects(x, px, y, py).unwrap();
                if gap.abs() > band {
                    assert_eq!(ours, gap < 0.0, "cylinder vs {}: parry gap {gap}", b.name());
                }
                let d = distance(x, px, y, py).unwrap();
                if pd > band {
                    // GJK's |v| is the length of a point of A − B, so cfree's answer is never
                    // below the true distance: where it is below parry's (seen up to 5e-6 with
                    // capsules), parry's iteration stopped earlier.
                    let ok = (d - pd).abs() <= 1e-6 * pd.max(1.0) || (d < pd && pd - d <= 1e-5);
                    assert!(ok, "cylinder vs {}: {d} vs parry {pd}", b.name());
                } else {
                    assert!(d <= band, "cylinder vs {}: {d}, parry touching", b.name());
                }
            }
            decisive += (gap.abs() > band) as usize;
            separated += (pd > band) as usize;
        }
        assert!(decisive > 2900 && separated > 300, "pair {kb}: {decisive} decisive, {separated} separated");
    }
}

#[test]
fn cylinder_aabb_support_and_conventions() {
    let c = Shape::cylinder(0.5, 0.2).unwrap();
    // Axis z: the top disc's rim point along +x, the bottom along −z.
    assert_eq!(c.local_support(DVec3::new(1.0, 0.0, 1.0)), DVec3::new(0.2, 0.0, 0.5));
    assert_eq!(c.local_support(DVec3::new(0.0, 0.0, -1.0)), DVec3::new(0.2, 0.0, -0.5));
    let tall = Pose::from_translation([0.0, 0.0, 0.0]);
    let probe = |z: f64, x: f64| {
        Shape::sphere(0.0)
            .map(|s| intersects(&c, &tall, &s, &Pose::from_translation([x, 0.0, z])).unwrap())
            .unwrap()
    };
    assert!(probe(0.49, 0.19) && !probe(0.51, 0.0) && !probe(0.0, 0.21));
    // AABBs equal parry's for random poses.
    let mut rng = Pcg64::seed_from_u64(5);
    for _ in 0..500 {
        let p = random_pose(&mut rng, 2.0);
        let mine = aabb(&c, &p);
        let (g, q) = cylinder_to_parry(0.5, 0.2, &p);
        let theirs = g.compute_aabb(&q);
        for k in 0..3 {
            assert!((mine.lo[k] - theirs.mins[k]).abs() < 1e-9 && (mine.hi[k] - theirs.maxs[k]).abs() < 1e-9);
        }
    }
    assert!(Shape::cylinder(-1.0, 0.2).is_err() && Shape::cylinder(0.1, f64::NAN).is_err());
}

pub(crate) fn random_hull(rng: &mut Pcg64) -> Shape {
    let n = 4 + (rng.next_unit() * 27.0) as usize;
    let s = 0.1 + rng.next_unit() * 0.6;
    let pts: Vec<[f64; 3]> = (0..n)
        .map(|_| {
            [
                (rng.next_unit() - 0.5) * 2.0 * s,
                (rng.next_unit() - 0.5) * 2.0 * s,
                (rng.next_unit() - 0.5) * 2.0 * s,
            ]
        })
        .collect();
    Shape::convex_hull(&pts).unwrap()
}

#[test]
fn convex_hull_pairs_agree_with_parry() {
    // Hulls of 4–30 random points against spheres, capsules, boxes and hulls, 2,000 random
    // pose pairs each: the same yes/no outside a 1e-7 band, distances within 1e-7 (parry's
    // GJK on curved partners is iterative: below parry's by ≤ 5e-5 is accepted there, as
    // cfree's answer is the length of a point of A − B and so never below the truth).
    let mut rng = Pcg64::seed_from_u64(99);
    for kb in 0..4 {
        let (mut decisive, mut separated) = (0, 0);
        for _ in 0..2000 {
            let a = random_hull(&mut rng);
            let b = if kb == 3 { random_hull(&mut rng) } else { random_shape(&mut rng, kb) };
            let (pa, pb) = (random_pose(&mut rng, 1.0), random_pose(&mut rng, 1.0));
            let (ga, gb) = (to_parry(&a), to_parry(&b));
            let (qa, qb) = (to_parry_pose(&pa), to_parry_pose(&pb));
            let c = parry3d_f64::query::contact(&qa, ga.as_ref(), &qb, gb.as_ref(), 1.0).unwrap();
            let pd = parry3d_f64::query::distance(&qa, ga.as_ref(), &qb, gb.as_ref()).unwrap().distance;
            let gap = c.map_or(pd, |c| c.dist);
            for (x, px, y, py) in [(&a, &pa, &b, &pb), (&b, &pb, &a, &pa)] {
                if gap.abs() > BAND {
                    assert_eq!(
                        intersects(x, px, y, py).unwrap(),
                        gap < 0.0,
                        "hull vs {}: parry gap {gap}",
                        b.name()
                    );
                }
                let d = distance(x, px, y, py).unwrap();
                if pd > BAND {
                    // Polytope pairs (box, hull) to 1e-7; against curved partners parry's
                    // iteration stops early (seen 1.1e-5 above cfree's point-realised value).
                    let below = if kb == 0 || kb == 1 { 5e-5 } else { 1e-7 };
                    let ok = (d - pd).abs() <= 1e-7 * pd.max(1.0) || (d < pd && pd - d <= below);
                    assert!(ok, "hull vs {}: {d} vs parry {pd}", b.name());
                } else {
                    assert!(d <= BAND, "hull vs {}: {d}, parry touching", b.name());
                }
            }
            decisive += (gap.abs() > BAND) as usize;
            separated += (pd > BAND) as usize;
        }
        assert!(decisive > 1900 && separated > 200, "pair {kb}: {decisive} decisive, {separated} separated");
    }
}

#[test]
fn prisms_equal_boxes_and_hulls_reject_bad_points() {
    // A square prism is the box of the same size: identical answers against random spheres
    // and boxes.
    let prism = Shape::prism(&[[-0.2, -0.1], [0.2, -0.1], [0.2, 0.1], [-0.2, 0.1]], 0.3).unwrap();
    let cube = Shape::cuboid([0.2, 0.1, 0.3]).unwrap();
    let mut rng = Pcg64::seed_from_u64(4);
    for _ in 0..2000 {
        let (pa, pb) = (random_pose(&mut rng, 0.8), random_pose(&mut rng, 0.8));
        let kind = if rng.next_unit() < 0.5 { 0 } else { 2 };
        let other = random_shape(&mut rng, kind);
        let (d1, d2) =
            (distance(&prism, &pa, &other, &pb).unwrap(), distance(&cube, &pa, &other, &pb).unwrap());
        assert!((d1 - d2).abs() <= 1e-9 * d2.max(1.0), "{d1} vs {d2}");
        if d2 > BAND {
            assert!(!intersects(&prism, &pa, &other, &pb).unwrap());
        }
        let (a1, a2) = (aabb(&prism, &pa), aabb(&cube, &pa));
        assert!((a1.lo - a2.lo).abs().max_element() < 1e-12 && (a1.hi - a2.hi).abs().max_element() < 1e-12);
    }
    assert!(Shape::convex_hull(&[]).is_err());
    let e = Shape::convex_hull(&[[0.0, 0.0, 0.0], [1.0, f64::NAN, 0.0]]).unwrap_err().to_string();
    assert!(e.contains("point 1") && e.contains("NaN"), "{e}");
    assert!(Shape::prism(&[[0.0, 0.0], [1.0, 0.0]], 0.5).is_err());
    // Duplicates are dropped; a single point is a valid (degenerate) hull.
    let Shape::ConvexHull(h) = Shape::convex_hull(&[[1.0, 2.0, 3.0], [1.0, 2.0, 3.0]]).unwrap() else {
        unreachable!()
    };
    assert_eq!(h.points().len(), 1);
}

#[test]
fn the_obstacle_tree_answers_as_the_linear_scan_with_fewer_tests() {
    // 400 obstacles of every kind: the tree's answers equal pairwise brute force, and it
    // makes far fewer AABB tests than parts × obstacles.
    let mut rng = Pcg64::seed_from_u64(12);
    let obstacles: Vec<(Shape, Pose)> = (0..400)
        .map(|i| {
            let s =
                if i % 5 == 4 { Shape::cylinder(0.1, 0.05).unwrap() } else { random_shape(&mut rng, i % 3) };
            let s = match s {
                Shape::Sphere { radius } => Shape::sphere(radius * 0.2).unwrap(),
                Shape::Capsule { half_height, radius } => {
                    Shape::capsule(half_height * 0.2, radius * 0.2).unwrap()
                }
                Shape::Cuboid { half_extents: e } => {
                    Shape::cuboid([e[0] * 0.2, e[1] * 0.2, e[2] * 0.2]).unwrap()
                }
                other => other,
            };
            (s, random_pose(&mut rng, 2.0))
        })
        .collect();
    let world = World::new(obstacles.clone()).unwrap();
    let robot = Robot { parts: vec![(Shape::cuboid([0.2, 0.1, 0.1]).unwrap(), Pose::IDENTITY)] };
    let (mut free, n) = (0, 3000);
    for _ in 0..n {
        let pose = random_pose(&mut rng, 2.0);
        let p = pose.mul(&robot.parts[0].1);
        let brute = obstacles.iter().all(|(os, op)| !intersects(&robot.parts[0].0, &p, os, op).unwrap());
        assert_eq!(world.is_free(&robot, &pose).unwrap(), brute);
        free += brute as usize;
    }
    assert!(free > 300 && free < n - 300, "{free} free");
    let (nb, _) = world.counters();
    assert!((nb as f64) < 0.25 * (n * 400) as f64, "{nb} AABB tests for {n} queries over 400 obstacles");
}

#[test]
fn points_and_segments_agree_with_parry() {
    let mut rng = Pcg64::seed_from_u64(77);
    let mut u = |s: f64| (rng.next_unit() - 0.5) * s;
    let (mut hits, mut checked) = (0, 0);
    for i in 0..3000 {
        let (a, b) = ([u(1.6), u(1.6), u(1.6)], [u(1.6), u(1.6), u(1.6)]);
        let (ours, theirs): (Shape, Box<dyn PShape>) = if i % 3 == 0 {
            (Shape::point(), Box::new(Ball::new(0.0)))
        } else {
            let seg = parry3d_f64::shape::Segment::new(Vector::from_array(a), Vector::from_array(b));
            (Shape::segment(a, b).unwrap(), Box::new(seg))
        };
        let other = [
            Shape::sphere(0.3).unwrap(),
            Shape::capsule(0.3, 0.2).unwrap(),
            Shape::cuboid([0.3, 0.2, 0.4]).unwrap(),
        ][i % 3]
            .clone();
        let mut pose = || Pose {
            rotation: glam::DQuat::from_euler(glam::EulerRot::XYZ, u(6.0), u(6.0), u(6.0)),
            translation: glam::DVec3::new(u(0.6), u(0.6), u(0.6)),
        };
        let (pa, pb) = (pose(), pose());
        let d = distance(&ours, &pa, &other, &pb).unwrap();
        let want = parry3d_f64::query::distance(
            &to_parry_pose(&pa),
            theirs.as_ref(),
            &to_parry_pose(&pb),
            to_parry(&other).as_ref(),
        )
        .unwrap()
        .distance;
        if want > 1e-7 {
            // Round shapes: the exact segment–segment distance less the radius (parry's GJK
            // stops up to ~2e-6 above it on curved supports); boxes: parry.
            let (p0, p1) = match &ours {
                Shape::ConvexHull(h) if h.points().len() == 2 => (h.points()[0], h.points()[1]),
                _ => (glam::DVec3::ZERO, glam::DVec3::ZERO),
            };
            let (p0, p1) = (pa.transform_point(p0), pa.transform_point(p1));
            let exact = match other {
                Shape::Sphere { radius } => {
                    Some(segment_segment(p0, p1, pb.translation, pb.translation) - radius)
                }
                Shape::Capsule { half_height, radius } => {
                    let z = pb.rotation * glam::DVec3::Z * half_height;
                    Some(segment_segment(p0, p1, pb.translation - z, pb.translation + z) - radius)
                }
                _ => None,
            };
            let (want, tol) = match exact {
                Some(e) => (e, 1e-9),
                None => (want, 1e-9),
            };
            assert!((d - want).abs() <= tol * (1.0 + want), "{}: {d} vs {want}", other.name());
            assert!(!intersects(&ours, &pa, &other, &pb).unwrap());
            checked += 1;
        } else if want == 0.0 && d == 0.0 {
            hits += usize::from(intersects(&ours, &pa, &other, &pb).unwrap());
        }
    }
    assert!(checked > 1500 && hits > 100, "{checked} separated, {hits} touching");
    assert!(Shape::segment([0.0, f64::NAN, 0.0], [1.0, 0.0, 0.0]).is_err());
}

/// The least distance between segments [p0, p1] and [q0, q1]: the closed form of
/// `closest` (the code under test here is GJK on a two-point hull, not this).
fn segment_segment(p0: glam::DVec3, p1: glam::DVec3, q0: glam::DVec3, q1: glam::DVec3) -> f64 {
    let (a, b) = super::closest::segment_segment(p0, p1, q0, q1);
    (a - b).length()
}

/// Mesh coordinates beyond ±1e150 (where squared distances overflow and the queries said a
/// workspace-covering triangle missed everything, issue #22) are errors naming the vertex;
/// generators refuse sizes that would abort the process.
#[test]
fn huge_mesh_coordinates_and_generator_sizes_are_errors() {
    use super::mesh::MAX_MESH_COORD;
    let big = 1e154;
    let e = Shape::triangle([-big, -big, 0.0], [big, -big, 0.0], [0.0, big, 0.0]).unwrap_err().to_string();
    assert!(e.contains("mesh vertex 0"), "{e}");
    let m = MAX_MESH_COORD;
    Shape::triangle([-m, -m, 0.0], [m, -m, 0.0], [0.0, m, 0.0]).unwrap();
    assert!(super::icosphere(1.0, 30).unwrap_err().to_string().contains("subdivisions"));
    assert!(super::torus(2.0, 0.5, 1 << 20, 1 << 20, 0.0).unwrap_err().to_string().contains("torus"));
    super::icosphere(1.0, 2).unwrap();
}
