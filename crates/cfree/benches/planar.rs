//! Planar detection, distance and contact throughput, cfree against parry2d (f64) in the
//! same process on the same 1024 random pose pairs. Run: `cargo bench -p cfree --bench planar`.

use cfree::collide::planar::{contact, distance, intersects, Pose, Shape};
use cfree::sample::{Engine, Pcg64};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use parry2d_f64::math::{Pose as PPose, Vector};
use parry2d_f64::shape::{
    Ball, Capsule, Compound, ConvexPolygon, Cuboid, Shape as PShape, SharedShape, Triangle,
};
use rand_core::SeedableRng;

const N: usize = 1024;

fn poses(seed: u64) -> Vec<Pose> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..N)
        .map(|_| Pose::new(rng.next_unit() * 2.0 - 1.0, rng.next_unit() * 2.0 - 1.0, rng.next_unit() * 6.3))
        .collect()
}

fn v(p: glam::DVec2) -> Vector {
    Vector::new(p.x, p.y)
}

fn to_parry(s: &Shape) -> Box<dyn PShape> {
    match s {
        Shape::Circle { radius } => Box::new(Ball::new(*radius)),
        Shape::Capsule { half_length, radius } => Box::new(Capsule::new_x(*half_length, *radius)),
        Shape::Rectangle { half_extents } => {
            Box::new(Cuboid::new(Vector::new(half_extents[0], half_extents[1])))
        }
        Shape::Triangle(c) => Box::new(Triangle::new(v(c[0]), v(c[1]), v(c[2]))),
        Shape::ConvexPolygon(p) => {
            Box::new(ConvexPolygon::from_convex_hull(&p.iter().map(|q| v(*q)).collect::<Vec<_>>()).unwrap())
        }
        Shape::Polygon(p) => Box::new(Compound::new(
            (0..p.triangles().len())
                .map(|i| {
                    let t = p.triangle(i);
                    (PPose::IDENTITY, SharedShape::triangle(v(t[0]), v(t[1]), v(t[2])))
                })
                .collect(),
        )),
        _ => unreachable!("not benchmarked"),
    }
}

fn regular(n: usize, r: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64 * std::f64::consts::TAU;
            let k = if i % 2 == 0 { r } else { r * 0.5 };
            [k * t.cos(), k * t.sin()]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let (pa, pb) = (poses(1), poses(2));
    let octagon: Vec<[f64; 2]> =
        (0..8).map(|i| [0.4 * (i as f64 * 0.785).cos(), 0.4 * (i as f64 * 0.785).sin()]).collect();
    let pairs = [
        ("circle-circle", Shape::circle(0.4).unwrap(), Shape::circle(0.3).unwrap()),
        ("circle-rect", Shape::circle(0.4).unwrap(), Shape::rectangle([0.3, 0.2]).unwrap()),
        ("rect-rect", Shape::rectangle([0.4, 0.3]).unwrap(), Shape::rectangle([0.3, 0.2]).unwrap()),
        ("capsule-rect", Shape::capsule(0.4, 0.2).unwrap(), Shape::rectangle([0.3, 0.2]).unwrap()),
        (
            "triangle-rect",
            Shape::triangle([0.0, 0.0], [0.5, 0.1], [0.1, 0.6]).unwrap(),
            Shape::rectangle([0.3, 0.2]).unwrap(),
        ),
        (
            "octagon-octagon",
            Shape::convex_polygon(&octagon).unwrap(),
            Shape::convex_polygon(&octagon).unwrap(),
        ),
        ("star20-rect", Shape::polygon(&regular(20, 0.6)).unwrap(), Shape::rectangle([0.3, 0.2]).unwrap()),
    ];
    let mut g = c.benchmark_group("planar");
    g.throughput(Throughput::Elements(N as u64));
    for (name, a, b) in pairs {
        let (ga, gb) = (to_parry(&a), to_parry(&b));
        let qa: Vec<PPose> = pa.iter().map(|p| PPose::new(v(p.translation), p.angle())).collect();
        let qb: Vec<PPose> = pb.iter().map(|p| PPose::new(v(p.translation), p.angle())).collect();
        g.bench_function(format!("intersects/{name}/cfree"), |bch| {
            bch.iter(|| (0..N).filter(|&i| intersects(&a, &pa[i], &b, &pb[i]).unwrap()).count())
        });
        g.bench_function(format!("intersects/{name}/parry2d"), |bch| {
            bch.iter(|| {
                (0..N)
                    .filter(|&i| {
                        parry2d_f64::query::intersection_test(&qa[i], ga.as_ref(), &qb[i], gb.as_ref())
                            .unwrap()
                            .intersecting
                    })
                    .count()
            })
        });
        g.bench_function(format!("distance/{name}/cfree"), |bch| {
            bch.iter(|| (0..N).map(|i| distance(&a, &pa[i], &b, &pb[i]).unwrap()).sum::<f64>())
        });
        g.bench_function(format!("distance/{name}/parry2d"), |bch| {
            bch.iter(|| {
                (0..N)
                    .map(|i| {
                        parry2d_f64::query::distance(&qa[i], ga.as_ref(), &qb[i], gb.as_ref())
                            .unwrap()
                            .distance
                    })
                    .sum::<f64>()
            })
        });
        g.bench_function(format!("contact/{name}/cfree"), |bch| {
            bch.iter(|| (0..N).filter(|&i| contact(&a, &pa[i], &b, &pb[i]).unwrap().is_some()).count())
        });
        g.bench_function(format!("contact/{name}/parry2d"), |bch| {
            bch.iter(|| {
                (0..N)
                    .filter(|&i| {
                        parry2d_f64::query::contact(&qa[i], ga.as_ref(), &qb[i], gb.as_ref(), 0.0)
                            .unwrap()
                            .is_some()
                    })
                    .count()
            })
        });
        black_box(&a);
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
