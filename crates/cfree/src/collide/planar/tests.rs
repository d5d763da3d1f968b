//! Oracle tests against parry2d (f64) on random poses for every pair of planar shapes: the
//! same yes/no away from touching, the same distance within 1e-9 on separated pairs, the
//! same penetration depth for convex pairs; every contact's depth is the exact distance
//! B must move along the normal to come free; plus polygons, hulls, the world and bad input.

use super::*;
use crate::sample::{Engine, Pcg64};
use glam::DVec2;
use parry2d_f64::math::{Pose as PPose, Vector};
use parry2d_f64::shape::{
    Ball, Capsule as PCapsule, Compound, ConvexPolygon as PConvex, Cuboid, Segment as PSegment,
    Shape as PShape, SharedShape, Triangle as PTriangle,
};
use rand_core::SeedableRng;

const BAND: f64 = 1e-7;
const KINDS: usize = 8;

fn u(rng: &mut Pcg64) -> f64 {
    rng.next_unit()
}

fn random_pose(rng: &mut Pcg64, spread: f64) -> Pose {
    Pose::new((u(rng) - 0.5) * 2.0 * spread, (u(rng) - 0.5) * 2.0 * spread, (u(rng) - 0.5) * 7.0)
}

/// A star-shaped (hence simple), usually non-convex polygon.
fn star(rng: &mut Pcg64, n: usize, size: f64) -> Vec<[f64; 2]> {
    // Angles a little jittered around even spacing: every gap is under π, so the polygon
    // is simple.
    let a: Vec<f64> = (0..n).map(|i| (i as f64 + 0.8 * u(rng)) / n as f64 * std::f64::consts::TAU).collect();
    a.iter()
        .map(|t| {
            let r = size * (0.3 + 0.7 * u(rng));
            [r * t.cos(), r * t.sin()]
        })
        .collect()
}

fn random_shape(rng: &mut Pcg64, kind: usize) -> Shape {
    let s = 0.1 + u(rng) * 0.7;
    match kind {
        0 => Shape::point(),
        1 => Shape::segment([-s, 0.1 * s], [s * 0.8, -0.3 * s]).unwrap(),
        2 => Shape::circle(s).unwrap(),
        3 => Shape::capsule(if u(rng) < 0.15 { 0.0 } else { s }, 0.5 * s * u(rng) + 0.05).unwrap(),
        4 => Shape::rectangle([s, 0.1 + 0.7 * u(rng)]).unwrap(),
        5 => Shape::triangle([0.0, 0.0], [s, 0.1], [0.2 * s, 0.9 * s]).unwrap(),
        6 => {
            let n = 3 + (u(rng) * 8.0) as usize;
            let pts: Vec<[f64; 2]> =
                (0..n.max(3)).map(|_| [(u(rng) - 0.5) * 2.0 * s, (u(rng) - 0.5) * 2.0 * s]).collect();
            Shape::convex_polygon(&pts).unwrap_or_else(|_| Shape::rectangle([s, s]).unwrap())
        }
        _ => {
            let n = 5 + (u(rng) * 10.0) as usize;
            Shape::polygon(&star(rng, n, s + 0.2)).unwrap()
        }
    }
}

fn v(p: DVec2) -> Vector {
    Vector::new(p.x, p.y)
}

fn to_parry(s: &Shape) -> Box<dyn PShape> {
    match s {
        Shape::Point => Box::new(Ball::new(0.0)),
        Shape::Segment { a, b } => Box::new(PSegment::new(v(*a), v(*b))),
        Shape::Circle { radius } => Box::new(Ball::new(*radius)),
        Shape::Capsule { half_length, radius } => Box::new(PCapsule::new_x(*half_length, *radius)),
        Shape::Rectangle { half_extents } => {
            Box::new(Cuboid::new(Vector::new(half_extents[0], half_extents[1])))
        }
        Shape::Triangle(c) => Box::new(PTriangle::new(v(c[0]), v(c[1]), v(c[2]))),
        Shape::ConvexPolygon(p) => {
            Box::new(PConvex::from_convex_hull(&p.iter().map(|q| v(*q)).collect::<Vec<_>>()).unwrap())
        }
        Shape::Polygon(p) => Box::new(Compound::new(
            (0..p.triangles().len())
                .map(|i| {
                    let t = p.triangle(i);
                    (PPose::IDENTITY, SharedShape::triangle(v(t[0]), v(t[1]), v(t[2])))
                })
                .collect(),
        )),
    }
}

fn to_parry_pose(p: &Pose) -> PPose {
    PPose::new(v(p.translation), p.angle())
}

fn moved(p: &Pose, d: DVec2) -> Pose {
    Pose { translation: p.translation + d, ..*p }
}

/// Whether the world point lies on or in the shape (within `tol`).
fn holds(s: &Shape, p: &Pose, q: DVec2, tol: f64) -> bool {
    distance(s, p, &Shape::point(), &Pose::from_translation(q.to_array())).unwrap() <= tol
}

#[test]
fn every_pair_agrees_with_parry() {
    let mut rng = Pcg64::seed_from_u64(2027);
    let mut checked = [[0usize; KINDS]; KINDS];
    let mut separated = [[0usize; KINDS]; KINDS];
    let mut depth_checked = 0;
    let mut distance_equal = 0;
    for _ in 0..40_000 {
        let (ka, kb) = ((u(&mut rng) * KINDS as f64) as usize, (u(&mut rng) * KINDS as f64) as usize);
        let (a, b) = (random_shape(&mut rng, ka), random_shape(&mut rng, kb));
        let (pa, pb) = (random_pose(&mut rng, 0.8), random_pose(&mut rng, 0.8));
        let (ga, gb) = (to_parry(&a), to_parry(&b));
        let (qa, qb) = (to_parry_pose(&pa), to_parry_pose(&pb));
        let pd = parry2d_f64::query::distance(&qa, ga.as_ref(), &qb, gb.as_ref()).unwrap().distance;
        let hit = intersects(&a, &pa, &b, &pb).unwrap();
        let cp = closest_points(&a, &pa, &b, &pb).unwrap();
        // The closed forms of `distance` agree with the general closest points.
        let d = distance(&a, &pa, &b, &pb).unwrap();
        assert!(
            (d - cp.distance).abs() <= 1e-12 * d.max(1.0),
            "{} vs {}: {d} vs {}",
            a.name(),
            b.name(),
            cp.distance
        );
        if pd > BAND {
            assert!(!hit, "{} vs {}: parry distance {pd}, we say they intersect", a.name(), b.name());
            // Our distance is realised by two points on the shapes, so it is an upper bound
            // of the true one; parry's GJK stops within ~1e-8 above it on round shapes.
            let tol = 1e-9 * pd.max(1.0);
            assert!(
                cp.distance <= pd + tol && cp.distance >= pd - 1e-7,
                "{} vs {}: distance {} vs parry {pd}",
                a.name(),
                b.name(),
                cp.distance
            );
            // Parry's capsule GJK stops up to 1e-8 early; every other pair agrees to 1e-9.
            let capsule = matches!(a, Shape::Capsule { .. }) || matches!(b, Shape::Capsule { .. });
            assert!(
                capsule || (cp.distance - pd).abs() <= tol,
                "{} vs {}: {} vs {pd}",
                a.name(),
                b.name(),
                cp.distance
            );
            distance_equal += usize::from((cp.distance - pd).abs() <= tol);
            assert!(holds(&a, &pa, cp.point_a, 1e-9) && holds(&b, &pb, cp.point_b, 1e-9));
            assert!((cp.point_a.distance(cp.point_b) - cp.distance).abs() <= 1e-9);
            assert!(contact(&a, &pa, &b, &pb).unwrap().is_none());
            separated[ka][kb] += 1;
        } else if pd == 0.0 {
            assert!(hit, "{} vs {}: parry says they intersect, we do not", a.name(), b.name());
            assert_eq!(cp.distance, 0.0);
            let c = contact(&a, &pa, &b, &pb).unwrap().expect("a contact for an overlapping pair");
            assert!((c.normal.length() - 1.0).abs() < 1e-12 && c.depth >= 0.0);
            assert!((c.point_a - c.point_b - c.normal * c.depth).length() <= 1e-9);
            let convex = !matches!(a, Shape::Polygon(_)) && !matches!(b, Shape::Polygon(_));
            if convex {
                // Exact depth: B comes free just past depth along the normal, not before.
                let out = moved(&pb, c.normal * (c.depth + 1e-7));
                assert!(
                    !intersects(&a, &pa, &b, &out).unwrap(),
                    "{} vs {}: still overlapping",
                    a.name(),
                    b.name()
                );
                if c.depth > 1e-6 {
                    let inside = moved(&pb, c.normal * (c.depth - 1e-7));
                    assert!(
                        intersects(&a, &pa, &b, &inside).unwrap(),
                        "{} vs {}: free too early",
                        a.name(),
                        b.name()
                    );
                }
                assert!(holds(&a, &pa, c.point_a, 1e-9), "{} vs {}: point_a off A", a.name(), b.name());
                assert!(holds(&b, &pb, c.point_b, 1e-9), "{} vs {}: point_b off B", a.name(), b.name());
                let pc = parry2d_f64::query::contact(&qa, ga.as_ref(), &qb, gb.as_ref(), 0.0).unwrap();
                if let Some(pc) = pc {
                    // Parry's depth is an upper bound (its normal also frees B); ours is
                    // the least, and they agree almost always.
                    assert!(
                        c.depth <= -pc.dist + 1e-9,
                        "{} vs {}: {} deeper than parry {}",
                        a.name(),
                        b.name(),
                        c.depth,
                        -pc.dist
                    );
                    depth_checked += usize::from((c.depth + pc.dist).abs() <= 1e-7);
                }
            }
        }
        checked[ka][kb] += 1;
    }
    for ka in 0..KINDS {
        for kb in 0..KINDS {
            assert!(
                checked[ka][kb] > 300 && separated[ka][kb] > 50,
                "pair {ka},{kb}: {} {}",
                checked[ka][kb],
                separated[ka][kb]
            );
        }
    }
    let total: usize = separated.iter().flatten().sum();
    assert!(distance_equal * 100 >= total * 90, "{distance_equal} of {total} distances equal to parry's");
    assert!(depth_checked > 8000, "{depth_checked} depths equal to parry's");
}

#[test]
fn flipped_queries_agree() {
    let mut rng = Pcg64::seed_from_u64(7);
    for _ in 0..5000 {
        let (ka, kb) = ((u(&mut rng) * 7.0) as usize, (u(&mut rng) * 7.0) as usize);
        let (a, b) = (random_shape(&mut rng, ka), random_shape(&mut rng, kb));
        let (pa, pb) = (random_pose(&mut rng, 0.6), random_pose(&mut rng, 0.6));
        assert_eq!(intersects(&a, &pa, &b, &pb).unwrap(), intersects(&b, &pb, &a, &pa).unwrap());
        let (d1, d2) = (distance(&a, &pa, &b, &pb).unwrap(), distance(&b, &pb, &a, &pa).unwrap());
        assert!((d1 - d2).abs() <= 1e-12);
        match (contact(&a, &pa, &b, &pb).unwrap(), contact(&b, &pb, &a, &pa).unwrap()) {
            (Some(x), Some(y)) => {
                assert!(
                    (x.depth - y.depth).abs() <= 1e-9,
                    "{} {}: {} vs {}",
                    a.name(),
                    b.name(),
                    x.depth,
                    y.depth
                );
                if x.depth > 1e-6 {
                    // Ties between axes may pick different normals of the same depth.
                    let out = moved(&pa, y.normal * (y.depth + 1e-7));
                    assert!(!intersects(&a, &out, &b, &pb).unwrap());
                }
            }
            (None, None) => {}
            other => panic!("{} vs {}: {other:?}", a.name(), b.name()),
        }
    }
}

#[test]
fn polygon_triangulation_covers_the_region() {
    let mut rng = Pcg64::seed_from_u64(11);
    for n in [3usize, 4, 5, 8, 13, 40, 120] {
        let poly = Polygon::new(&star(&mut rng, n, 1.0)).unwrap();
        assert_eq!(poly.triangles().len(), poly.vertices().len() - 2);
        let sum: f64 = (0..poly.triangles().len())
            .map(|i| {
                let t = poly.triangle(i);
                let a = (t[1] - t[0]).perp_dot(t[2] - t[0]) / 2.0;
                assert!(a > 0.0, "triangle {i} of a {n}-gon is not counter-clockwise");
                a
            })
            .sum();
        assert!((sum - poly.area()).abs() <= 1e-12 * poly.area().max(1.0), "{sum} vs {}", poly.area());
        // A point is in some triangle exactly when the parity test puts it inside.
        let shape = Shape::Polygon(std::sync::Arc::new(poly.clone()));
        for _ in 0..2000 {
            let q = DVec2::new(u(&mut rng) * 2.4 - 1.2, u(&mut rng) * 2.4 - 1.2);
            let inside = poly.contains(q);
            let hit =
                intersects(&shape, &Pose::IDENTITY, &Shape::point(), &Pose::from_translation(q.to_array()))
                    .unwrap();
            assert_eq!(inside, hit, "{n}-gon, point {q}");
        }
    }
}

#[test]
fn nonconvex_polygons_hold_shapes_in_their_pockets() {
    // A U shape: a circle in the notch is free, one in an arm collides, one fully inside an
    // arm (touching no edge) collides too.
    let u_shape = Shape::polygon(&[
        [0.0, 0.0],
        [3.0, 0.0],
        [3.0, 3.0],
        [2.0, 3.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 3.0],
        [0.0, 3.0],
    ])
    .unwrap();
    let at = |x: f64, y: f64| Pose::new(x, y, 0.0);
    let c = Shape::circle(0.3).unwrap();
    assert!(!intersects(&u_shape, &Pose::IDENTITY, &c, &at(1.5, 2.0)).unwrap());
    assert!((distance(&u_shape, &Pose::IDENTITY, &c, &at(1.5, 2.0)).unwrap() - 0.2).abs() < 1e-12);
    assert!(intersects(&u_shape, &Pose::IDENTITY, &c, &at(0.5, 2.0)).unwrap());
    let tiny = Shape::circle(0.1).unwrap();
    assert!(intersects(&u_shape, &Pose::IDENTITY, &tiny, &at(0.5, 2.0)).unwrap());
    // A contact through the notch's floor: depth 0.3 − 0.2... the circle at (1.5, 1.1).
    let k = contact(&u_shape, &Pose::IDENTITY, &c, &at(1.5, 1.1)).unwrap().unwrap();
    assert!((k.depth - 0.2).abs() < 1e-12 && (k.normal - DVec2::Y).length() < 1e-12, "{k:?}");
    // Every contact names a triangle that really touches the circle.
    let all = contacts(&u_shape, &Pose::IDENTITY, &c, &at(1.5, 1.1), 0).unwrap();
    let Shape::Polygon(p) = &u_shape else { unreachable!() };
    let touching: Vec<u32> = (0..p.triangles().len() as u32)
        .filter(|&i| {
            let t = p.triangle(i as usize);
            let tri = Shape::triangle(t[0].to_array(), t[1].to_array(), t[2].to_array()).unwrap();
            intersects(&tri, &Pose::IDENTITY, &c, &at(1.5, 1.1)).unwrap()
        })
        .collect();
    let mut named: Vec<u32> = all.iter().map(|k| k.feature_a).collect();
    named.sort();
    assert_eq!(named, touching);
}

#[test]
fn bad_polygons_are_refused_with_the_reason() {
    let err = |v: &[[f64; 2]]| Polygon::new(v).unwrap_err().to_string();
    assert!(err(&[[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 1.0]]).contains("edges 0"), "a bow tie");
    assert!(err(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]).contains("area"), "a balanced bow tie");
    assert!(err(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]).contains("at least 3"));
    assert!(err(&[[0.0, 0.0], [f64::NAN, 0.0], [0.0, 1.0]]).contains("polygon vertex 1"));
    assert!(err(&[[0.0, 0.0], [1.0, 0.0]]).contains("at least 3"));
    assert!(err(&[]).contains("at least 3"));
    // A spike back along an edge.
    assert!(err(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]]).contains("simple"));
    // Repeated vertices, a closing repeat, a clockwise order and a straight run are fine.
    let p =
        Polygon::new(&[[0.0, 0.0], [0.0, 1.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.5], [1.0, 0.0], [0.0, 0.0]])
            .unwrap();
    assert_eq!(p.vertices().len(), 4);
    assert!((p.area() - 1.0).abs() < 1e-15 && p.is_convex());
    assert!(Shape::convex_polygon(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]).is_err());
    assert!(Shape::triangle([0.0, 0.0], [1.0, 1.0], [2.0, 2.0]).is_err());
    assert!(Shape::circle(-1.0).is_err() && Shape::rectangle([1.0, f64::INFINITY]).is_err());
    assert!(Shape::capsule(f64::NAN, 1.0).unwrap_err().to_string().contains("half_length"));
    let c = Shape::circle(1.0).unwrap();
    let bad = Pose::new(f64::NAN, 0.0, 0.0);
    assert!(intersects(&c, &bad, &c, &Pose::IDENTITY).unwrap_err().to_string().contains("first shape"));
    assert!(distance(&c, &Pose::IDENTITY, &c, &bad).unwrap_err().to_string().contains("second shape"));
    assert!(contact(&c, &Pose::IDENTITY, &c, &bad).is_err());
    assert!(Pose::from_se2(&[0.0, 1.0]).is_err());
}

#[test]
fn hulls_hold_their_points() {
    let mut rng = Pcg64::seed_from_u64(5);
    for _ in 0..200 {
        let n = 3 + (u(&mut rng) * 40.0) as usize;
        let pts: Vec<[f64; 2]> = (0..n).map(|_| [u(&mut rng), u(&mut rng)]).collect();
        let Ok(Shape::ConvexPolygon(h)) = Shape::convex_polygon(&pts) else { continue };
        let m = h.len();
        for i in 0..m {
            let (a, b) = (h[i], h[(i + 1) % m]);
            for p in &pts {
                assert!((b - a).perp_dot(DVec2::from_array(*p) - a) >= -1e-15, "a point outside edge {i}");
            }
            assert!((b - a).perp_dot(h[(i + 2) % m] - b) > 0.0, "a collinear or reflex hull vertex");
        }
    }
}

#[test]
fn degenerate_shapes() {
    let at = |x: f64, y: f64| Pose::new(x, y, 0.3);
    let flat = Shape::rectangle([1.0, 0.0]).unwrap();
    let dot = Shape::rectangle([0.0, 0.0]).unwrap();
    let c0 = Shape::circle(0.0).unwrap();
    let cap0 = Shape::capsule(0.0, 0.0).unwrap();
    assert!(intersects(&dot, &at(0.0, 0.0), &c0, &at(0.0, 0.0)).unwrap());
    assert!(!intersects(&cap0, &at(0.0, 0.0), &c0, &at(0.1, 0.0)).unwrap());
    assert!((distance(&cap0, &at(0.0, 0.0), &c0, &at(0.1, 0.0)).unwrap() - 0.1).abs() < 1e-15);
    assert!(intersects(
        &flat,
        &at(0.0, 0.0),
        &Shape::segment([0.0, -1.0], [0.0, 1.0]).unwrap(),
        &Pose::IDENTITY
    )
    .unwrap());
    assert!(!intersects(&flat, &Pose::IDENTITY, &flat, &Pose::new(0.0, 0.1, 0.0)).unwrap());
    // Collinear segments: overlapping, then apart along their line.
    let s = Shape::segment([0.0, 0.0], [1.0, 0.0]).unwrap();
    assert!(intersects(&s, &Pose::IDENTITY, &s, &Pose::new(0.5, 0.0, 0.0)).unwrap());
    assert!(!intersects(&s, &Pose::IDENTITY, &s, &Pose::new(1.5, 0.0, 0.0)).unwrap());
    assert!((distance(&s, &Pose::IDENTITY, &s, &Pose::new(1.5, 0.0, 0.0)).unwrap() - 0.5).abs() < 1e-15);
    // Coincident circles: depth is the sum of radii.
    let c = Shape::circle(0.5).unwrap();
    let k = contact(&c, &Pose::IDENTITY, &c, &Pose::IDENTITY).unwrap().unwrap();
    assert!((k.depth - 1.0).abs() < 1e-15);
    // Huge coordinates still give the right answer.
    let big = Pose::new(1e12, -1e12, 0.0);
    assert!(intersects(&c, &big, &c, &Pose::new(1e12 + 0.9, -1e12, 0.0)).unwrap());
    assert!(!intersects(&c, &big, &c, &Pose::new(1e12 + 1.1, -1e12, 0.0)).unwrap());
}

#[test]
fn world_equals_the_brute_force() {
    let mut rng = Pcg64::seed_from_u64(9);
    // 3 and 12 obstacles: the column broad phase (odd: a padding lane); 13 and 40: the tree.
    for count in [3usize, 12, 13, 40] {
        let obstacles: Vec<(Shape, Pose)> = (0..count)
            .map(|i| {
                let s = random_shape(&mut rng, 2 + i % 6);
                (s, Pose::new(u(&mut rng) * 10.0, u(&mut rng) * 10.0, u(&mut rng) * 6.0))
            })
            .collect();
        let world = World::new(obstacles.clone()).unwrap();
        let robot = Robot {
            parts: vec![
                (Shape::rectangle([0.3, 0.1]).unwrap(), Pose::new(0.2, 0.0, 0.0)),
                (Shape::circle(0.15).unwrap(), Pose::new(-0.3, 0.1, 0.0)),
            ],
        };
        let mut free = 0;
        for _ in 0..3000 {
            let q = Pose::new(u(&mut rng) * 10.0, u(&mut rng) * 10.0, u(&mut rng) * 6.0);
            let brute = robot.parts.iter().all(|(s, local)| {
                obstacles.iter().all(|(o, po)| !intersects(s, &q.mul(local), o, po).unwrap())
            });
            assert_eq!(world.is_free(&robot, &q).unwrap(), brute);
            free += usize::from(brute);
        }
        assert!(free > 100 && free < 2990, "{free} free of 3000");
        let (boxes, narrow) = world.counters();
        assert!(boxes > 0 && narrow > 0);
        assert!(world.is_free(&robot, &Pose::new(f64::NAN, 0.0, 0.0)).is_err());
    }
    let bad = World::new(vec![(Shape::circle(1.0).unwrap(), Pose::new(0.0, f64::INFINITY, 0.0))]);
    assert!(bad.unwrap_err().to_string().contains("obstacle 0"));
}

#[test]
fn poses_compose_and_invert() {
    let mut rng = Pcg64::seed_from_u64(3);
    for _ in 0..1000 {
        let (a, b) = (random_pose(&mut rng, 3.0), random_pose(&mut rng, 3.0));
        let p = DVec2::new(u(&mut rng), u(&mut rng));
        assert!((a.mul(&b).transform_point(p) - a.transform_point(b.transform_point(p))).length() < 1e-12);
        assert!((a.inv_mul(&b).transform_point(p) - a.inv_mul_point(b.transform_point(p))).length() < 1e-12);
        assert!((a.inv_mul_point(a.transform_point(p)) - p).length() < 1e-12);
    }
}

#[test]
fn sections_of_symmetric_bodies_intersect_as_the_bodies_do() {
    use crate::collide::{intersects as intersects3, Pose as Pose3, Shape as Shape3};
    let mut rng = Pcg64::seed_from_u64(21);
    let random3 = |rng: &mut Pcg64| -> Shape3 {
        let s = 0.1 + u(rng) * 0.6;
        match (u(rng) * 5.0) as usize {
            0 => Shape3::sphere(s).unwrap(),
            1 => Shape3::capsule(u(rng), s).unwrap(),
            2 => Shape3::cylinder(u(rng) + 0.01, s).unwrap(),
            3 => Shape3::cuboid([s, 0.1 + u(rng) * 0.5, u(rng) + 0.01]).unwrap(),
            _ => {
                let pts: Vec<[f64; 2]> = (0..6).map(|_| [u(rng) - 0.5, u(rng) - 0.5]).collect();
                Shape3::prism(&pts, u(rng) + 0.01).unwrap_or_else(|_| Shape3::sphere(s).unwrap())
            }
        }
    };
    let (mut hits, mut checked) = (0, 0);
    for _ in 0..20_000 {
        let (a, b) = (random3(&mut rng), random3(&mut rng));
        let pa = Pose3::from_se2(&[u(&mut rng) - 0.5, u(&mut rng) - 0.5, u(&mut rng) * 7.0]).unwrap();
        let pb = Pose3::from_se2(&[u(&mut rng) - 0.5, u(&mut rng) - 0.5, u(&mut rng) * 7.0]).unwrap();
        let ((sa, qa), (sb, qb)) = (section(&a, &pa).unwrap(), section(&b, &pb).unwrap());
        let gap = distance(&sa, &qa, &sb, &qb).unwrap();
        let d3 = crate::collide::distance(&a, &pa, &b, &pb).unwrap();
        assert!((gap - d3).abs() <= 1e-7 * d3.max(1.0), "{} {}: {gap} vs {d3}", a.name(), b.name());
        if gap > BAND || gap == 0.0 && contact(&sa, &qa, &sb, &qb).unwrap().is_some_and(|c| c.depth > BAND) {
            let two = intersects(&sa, &qa, &sb, &qb).unwrap();
            assert_eq!(two, intersects3(&a, &pa, &b, &pb).unwrap(), "{} vs {}", a.name(), b.name());
            hits += usize::from(two);
            checked += 1;
        }
    }
    assert!(hits > 2000 && checked - hits > 2000, "{hits} of {checked}");
    // Off the plane or tilted: no section.
    let tilted = Pose3 { rotation: glam::DQuat::from_rotation_x(0.1), ..Pose3::IDENTITY };
    assert!(section(&Shape3::sphere(1.0).unwrap(), &tilted).is_none());
    assert!(section(&Shape3::sphere(1.0).unwrap(), &Pose3::from_translation([0.0, 0.0, 0.1])).is_none());
}

#[test]
fn outlines_lie_on_the_boundary() {
    let mut rng = Pcg64::seed_from_u64(41);
    for kind in 0..KINDS {
        for _ in 0..50 {
            let s = random_shape(&mut rng, kind);
            let p = random_pose(&mut rng, 2.0);
            let out = s.outline(&p, 24);
            assert!(!out.is_empty(), "{s:?}");
            let c = out.iter().copied().sum::<DVec2>() / out.len() as f64;
            for q in &out {
                let at = Pose::from_translation(q.to_array());
                // On the shape, and a step outward (away from the outline's centre) leaves it.
                let d = distance(&Shape::point(), &at, &s, &p).unwrap();
                assert!(d <= 1e-9, "{s:?}: outline point {q} at distance {d}");
                if kind >= 2 && (*q - c).length() > 1e-6 {
                    let away = *q + (*q - c).normalize() * 1e-6;
                    let convex = !matches!(s, Shape::Polygon(_));
                    let out_d =
                        distance(&Shape::point(), &Pose::from_translation(away.to_array()), &s, &p).unwrap();
                    assert!(!convex || out_d > 0.0, "{s:?}: {away} just outside {q} is inside");
                }
            }
            // Polygonal outlines enclose exactly the shape's area (counter-clockwise).
            let area =
                |v: &[DVec2]| (0..v.len()).map(|i| v[i].perp_dot(v[(i + 1) % v.len()])).sum::<f64>() / 2.0;
            match &s {
                Shape::Rectangle { half_extents: [x, y] } => {
                    assert!((area(&out) - 4.0 * x * y).abs() < 1e-9 * (1.0 + x * y))
                }
                Shape::Polygon(poly) => {
                    assert!((area(&out) - poly.area()).abs() < 1e-9 * (1.0 + poly.area()))
                }
                Shape::Circle { radius } => {
                    let r2 = radius * radius;
                    let regular = 0.5 * 24.0 * r2 * (std::f64::consts::TAU / 24.0).sin();
                    assert!((area(&out) - regular).abs() < 1e-9 * (1.0 + r2));
                }
                _ => {}
            }
        }
    }
}
