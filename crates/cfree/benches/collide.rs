//! Detection and distance throughput, cfree against parry3d (f64) in the same process on the
//! same 1024 random pose pairs. Run: `cargo bench -p cfree --bench collide`.

use cfree::collide::{distance, intersects, Pose, Shape};
use cfree::sample::{Engine, Pcg64};
use cfree::space::{So3, Space};
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use glam::{DQuat, DVec3};
use parry3d_f64::math::{Pose as PPose, Rotation, Vector};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Shape as PShape};
use rand_core::SeedableRng;

const N: usize = 1024;

fn poses(seed: u64) -> Vec<Pose> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..N)
        .map(|_| {
            let mut q = [0.0; 4];
            So3.map_unit(&[rng.next_unit(), rng.next_unit(), rng.next_unit()], &mut q);
            let t = DVec3::new(rng.next_unit(), rng.next_unit(), rng.next_unit()) * 2.0 - 1.0;
            Pose { rotation: DQuat::from_xyzw(q[0], q[1], q[2], q[3]), translation: t }
        })
        .collect()
}

fn parry_pose(p: &Pose) -> PPose {
    let r = p.rotation;
    PPose::from_parts(Vector::from_array(p.translation.to_array()), Rotation::from_xyzw(r.x, r.y, r.z, r.w))
}

fn to_parry(s: &Shape) -> Box<dyn PShape> {
    match *s {
        Shape::Sphere { radius } => Box::new(Ball::new(radius)),
        Shape::Capsule { half_height, radius } => Box::new(Capsule::new_z(half_height, radius)),
        Shape::Cuboid { half_extents } => Box::new(Cuboid::new(Vector::from_array(half_extents))),
        Shape::Cylinder { half_height, radius } => {
            Box::new(parry3d_f64::shape::Cylinder::new(half_height, radius))
        }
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

/// parry's cylinder is along y, cfree's along z: turn the pose by R_x(90°) for parry.
fn parry_pose_for(s: &Shape, p: &Pose) -> PPose {
    match s {
        Shape::Cylinder { .. } => {
            let turn = Pose {
                rotation: glam::DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2),
                translation: glam::DVec3::ZERO,
            };
            parry_pose(&p.mul(&turn))
        }
        _ => parry_pose(p),
    }
}

/// A convex hull of `n` points on a sphere of radius `r` (all of them hull vertices).
fn hull(n: usize, r: f64) -> Shape {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let pts: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let rho = (1.0 - z * z).sqrt();
            let a = golden * i as f64;
            [r * rho * a.cos(), r * rho * a.sin(), r * z]
        })
        .collect();
    Shape::convex_hull(&pts).unwrap()
}

fn bench(c: &mut Criterion) {
    let (pa, pb) = (poses(1), poses(2));
    let pairs = [
        ("sphere-sphere", Shape::sphere(0.4).unwrap(), Shape::sphere(0.3).unwrap()),
        ("capsule-capsule", Shape::capsule(0.4, 0.2).unwrap(), Shape::capsule(0.3, 0.2).unwrap()),
        ("sphere-box", Shape::sphere(0.4).unwrap(), Shape::cuboid([0.3, 0.2, 0.4]).unwrap()),
        ("capsule-box", Shape::capsule(0.4, 0.2).unwrap(), Shape::cuboid([0.3, 0.2, 0.4]).unwrap()),
        ("box-box", Shape::cuboid([0.4, 0.3, 0.2]).unwrap(), Shape::cuboid([0.3, 0.2, 0.4]).unwrap()),
        ("cylinder-cylinder", Shape::cylinder(0.4, 0.2).unwrap(), Shape::cylinder(0.3, 0.2).unwrap()),
        ("cylinder-box", Shape::cylinder(0.4, 0.2).unwrap(), Shape::cuboid([0.3, 0.2, 0.4]).unwrap()),
        ("hull20-box", hull(20, 0.4), Shape::cuboid([0.3, 0.2, 0.4]).unwrap()),
        ("hull20-hull20", hull(20, 0.4), hull(20, 0.3)),
        // Past HULL_CLIMB_MIN corners the support function climbs the hull's neighbours.
        ("hull500-hull500", hull(500, 0.4), hull(500, 0.3)),
    ];
    let mut g = c.benchmark_group("collide");
    g.throughput(Throughput::Elements(N as u64));
    for (name, a, b) in pairs {
        let (ga, gb) = (to_parry(&a), to_parry(&b));
        let qa: Vec<PPose> = pa.iter().map(|p| parry_pose_for(&a, p)).collect();
        let qb: Vec<PPose> = pb.iter().map(|p| parry_pose_for(&b, p)).collect();
        g.bench_function(format!("intersects/{name}/cfree"), |bch| {
            bch.iter(|| (0..N).filter(|&i| intersects(&a, &pa[i], &b, &pb[i]).unwrap()).count())
        });
        g.bench_function(format!("intersects/{name}/parry3d"), |bch| {
            bch.iter(|| {
                (0..N)
                    .filter(|&i| {
                        parry3d_f64::query::intersection_test(&qa[i], ga.as_ref(), &qb[i], gb.as_ref())
                            .unwrap()
                            .intersecting
                    })
                    .count()
            })
        });
        {
            g.bench_function(format!("distance/{name}/cfree"), |bch| {
                bch.iter(|| (0..N).map(|i| distance(&a, &pa[i], &b, &pb[i]).unwrap()).sum::<f64>())
            });
            g.bench_function(format!("distance/{name}/parry3d"), |bch| {
                bch.iter(|| {
                    (0..N)
                        .map(|i| {
                            parry3d_f64::query::distance(&qa[i], ga.as_ref(), &qb[i], gb.as_ref())
                                .unwrap()
                                .distance
                        })
                        .sum::<f64>()
                })
            });
        }
        black_box(&a);
    }
    g.finish();
}

/// The mesh figures: a bumpy torus of ~1k triangles against one of ~10k at random
/// poses (cfree and parry3d on the same poses), and building the hierarchy of ~11k triangles.
fn meshes(c: &mut Criterion) {
    let small = cfree::collide::torus(0.5, 0.15, 25, 20, 0.3).unwrap(); // 1000 triangles
    let big = cfree::collide::torus(0.8, 0.25, 100, 50, 0.3).unwrap(); // 10000 triangles
    let (a, b) = (Shape::mesh(small.clone()), Shape::mesh(big.clone()));
    let (ga, gb) = (to_parry(&a), to_parry(&b));
    let (pa, pb) = (poses(3), poses(4));
    let (qa, qb): (Vec<PPose>, Vec<PPose>) =
        (pa.iter().map(parry_pose).collect(), pb.iter().map(parry_pose).collect());
    let mut g = c.benchmark_group("mesh");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("intersects/torus1k-torus10k/cfree", |bch| {
        bch.iter(|| (0..N).filter(|&i| intersects(&a, &pa[i], &b, &pb[i]).unwrap()).count())
    });
    g.bench_function("intersects/torus1k-torus10k/parry3d", |bch| {
        bch.iter(|| {
            (0..N)
                .filter(|&i| {
                    parry3d_f64::query::intersection_test(&qa[i], ga.as_ref(), &qb[i], gb.as_ref())
                        .unwrap()
                        .intersecting
                })
                .count()
        })
    });
    // Each bounding volume on the same pair and poses (the same answers; the default is the
    // fastest).
    for bv in [
        cfree::collide::Bv::Aabb,
        cfree::collide::Bv::Obb,
        cfree::collide::Bv::Sphere,
        cfree::collide::Bv::Kdop18,
    ] {
        let (a, b) = (Shape::mesh(small.clone().with_bv(bv)), Shape::mesh(big.clone().with_bv(bv)));
        g.bench_function(format!("bv/intersects/torus1k-torus10k/{bv:?}"), |bch| {
            bch.iter(|| (0..N).filter(|&i| intersects(&a, &pa[i], &b, &pb[i]).unwrap()).count())
        });
    }
    const ND: usize = 256;
    g.throughput(Throughput::Elements(ND as u64));
    g.bench_function("distance/torus1k-torus10k/cfree", |bch| {
        bch.iter(|| (0..ND).map(|i| distance(&a, &pa[i], &b, &pb[i]).unwrap()).sum::<f64>())
    });
    // parry's mesh–mesh distance is ~30× slower: a sixteenth of the poses keeps the run short.
    g.throughput(Throughput::Elements(ND as u64 / 16));
    g.bench_function("distance/torus1k-torus10k/parry3d", |bch| {
        bch.iter(|| {
            (0..ND / 16)
                .map(|i| {
                    parry3d_f64::query::distance(&qa[i], ga.as_ref(), &qb[i], gb.as_ref()).unwrap().distance
                })
                .sum::<f64>()
        })
    });
    g.throughput(Throughput::Elements(1));
    let ico = cfree::collide::icosphere(1.0, 4).unwrap(); // 5120 triangles
    let v: Vec<[f64; 3]> = big.vertices().iter().chain(ico.vertices()).map(|p| p.to_array()).collect();
    let off = big.vertices().len() as u32;
    let t: Vec<[u32; 3]> = big
        .triangles()
        .iter()
        .copied()
        .chain(ico.triangles().iter().map(|t| t.map(|k| k + off)))
        .take(11_000)
        .collect();
    g.bench_function("build/11k/cfree_sah", |bch| {
        bch.iter(|| cfree::collide::TriMesh::new(v.clone(), t.clone()).unwrap())
    });
    // With the oriented boxes the default detection tests fitted too (they are fitted on the
    // first mesh–mesh query otherwise).
    g.bench_function("build/11k/cfree_sah_with_obbs", |bch| {
        bch.iter(|| {
            cfree::collide::TriMesh::new(v.clone(), t.clone()).unwrap().with_bv(cfree::collide::Bv::Obb)
        })
    });
    g.bench_function("build/11k/cfree_median", |bch| {
        bch.iter(|| {
            cfree::collide::TriMesh::with_split(v.clone(), t.clone(), cfree::collide::Split::Median).unwrap()
        })
    });
    let pv: Vec<Vector> = v.iter().map(|p| Vector::from_array(*p)).collect();
    g.bench_function("build/11k/parry3d", |bch| {
        bch.iter(|| parry3d_f64::shape::TriMesh::new(pv.clone(), t.clone()).unwrap())
    });
    g.finish();
}

/// Broad phase: 2,000 boxes in a 10³ cube, a tenth moved a little each step, then every
/// overlapping pair: sweep and prune against the all-pairs scan.
fn broad_phase(c: &mut Criterion) {
    use cfree::collide::{Aabb, SweepAndPrune};
    let mut rng = Pcg64::seed_from_u64(5);
    let mut boxes: Vec<Aabb> = (0..2000)
        .map(|_| {
            let c = DVec3::new(rng.next_unit(), rng.next_unit(), rng.next_unit()) * 10.0;
            Aabb { lo: c - 0.3, hi: c + 0.3 }
        })
        .collect();
    let mut sap = SweepAndPrune::new(boxes.clone()).unwrap();
    let mut g = c.benchmark_group("broadphase");
    let mut step = 0usize;
    g.bench_function("pairs/2000/sap", |bch| {
        bch.iter(|| {
            for k in 0..200 {
                let i = (k * 10 + step) % boxes.len();
                let d = DVec3::splat(if step.is_multiple_of(2) { 0.01 } else { -0.01 });
                boxes[i] = Aabb { lo: boxes[i].lo + d, hi: boxes[i].hi + d };
                sap.set(i, boxes[i]).unwrap();
            }
            step += 1;
            sap.pairs().len()
        })
    });
    g.bench_function("pairs/2000/all_pairs", |bch| {
        bch.iter(|| {
            let mut n = 0;
            for i in 0..boxes.len() {
                for j in i + 1..boxes.len() {
                    n += boxes[i].overlaps(&boxes[j]) as usize;
                }
            }
            black_box(n)
        })
    });
    g.finish();
}

criterion_group!(benches, bench, meshes, broad_phase);
criterion_main!(benches);
