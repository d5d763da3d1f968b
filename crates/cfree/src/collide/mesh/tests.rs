//! Meshes against parry3d's TriMesh on random poses (detection away from contact, distances
//! to 1e-9 relative), solid containment, the hierarchy, loading and bad input.

use crate::collide::tests_support::*;
use crate::collide::*;
use crate::sample::{Engine, Pcg64};
use glam::DVec3;
use rand_core::SeedableRng;

fn parry_mesh(m: &TriMesh) -> parry3d_f64::shape::TriMesh {
    let v: Vec<_> =
        m.vertices().iter().map(|p| parry3d_f64::math::Vector::from_array(p.to_array())).collect();
    parry3d_f64::shape::TriMesh::new(v, m.triangles().to_vec()).unwrap()
}

#[test]
fn mesh_against_primitives_agrees_with_parry() {
    let mut rng = Pcg64::seed_from_u64(11);
    let meshes = [icosphere(0.6, 2).unwrap(), torus(0.6, 0.2, 24, 12, 0.2).unwrap()];
    let (mut hits, mut checked) = (0, 0);
    for (mi, m) in meshes.iter().enumerate() {
        let ms = Shape::mesh(m.clone());
        let pm_mesh = parry_mesh(m);
        for kind in 0..3 {
            for _ in 0..1500 {
                let s = random_shape(&mut rng, kind);
                let (pa, pb) = (random_pose(&mut rng, 1.0), random_pose(&mut rng, 1.0));
                let ours = intersects(&ms, &pa, &s, &pb).unwrap();
                let d_parry = parry3d_f64::query::distance(
                    &to_parry_pose(&pa),
                    &pm_mesh,
                    &to_parry_pose(&pb),
                    to_parry(&s).as_ref(),
                )
                .unwrap()
                .distance;
                let theirs = parry3d_f64::query::intersection_test(
                    &to_parry_pose(&pa),
                    &pm_mesh,
                    &to_parry_pose(&pb),
                    to_parry(&s).as_ref(),
                )
                .unwrap()
                .intersecting;
                if d_parry > BAND || (theirs && d_parry == 0.0) {
                    assert_eq!(ours, theirs, "mesh {mi} vs {s:?}: parry distance {d_parry}");
                    checked += 1;
                }
                hits += ours as usize;
                let d = distance(&ms, &pa, &s, &pb).unwrap();
                if d_parry > BAND {
                    // Round shapes: an exact oracle (segment–triangle distances), since parry's
                    // GJK stops ~1e-7 early on curved supports; boxes: parry.
                    let want = match s {
                        Shape::Sphere { radius } => exact_round(m, &pa, 0.0, radius, &pb),
                        Shape::Capsule { half_height, radius } => {
                            exact_round(m, &pa, half_height, radius, &pb)
                        }
                        _ => d_parry,
                    };
                    assert!(
                        (d - want).abs() <= 1e-9 * (1.0 + want),
                        "mesh {mi} vs {s:?}: {d} vs {want} (parry {d_parry})"
                    );
                } else {
                    assert!(d < 1e-6, "{d} vs {d_parry}");
                }
                // Symmetric dispatch.
                assert_eq!(intersects(&s, &pb, &ms, &pa).unwrap(), ours);
            }
        }
    }
    assert!(checked > 6000 && hits > 1000 && hits < checked, "{checked} checked, {hits} hits");
}

/// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Exact distance from a capsule (segment ± half_height along its z, radius r) to a mesh,
/// for separated pairs: the least segment–triangle distance, minus r.
fn exact_round(m: &TriMesh, pm: &Pose, half_height: f64, r: f64, ps: &Pose) -> f64 {
    let rel = pm.inv_mul(ps);
    let (p0, p1) = (
        rel.transform_point(DVec3::new(0.0, 0.0, -half_height)),
        rel.transform_point(DVec3::new(0.0, 0.0, half_height)),
    );
    let mut best = f64::INFINITY;
    for i in 0..m.len() {
        let [a, b, c] = m.triangle(i);
        for p in [p0, p1] {
            best = best.min((closest_on_triangle(p, a, b, c) - p).length());
        }
        for (e0, e1) in [(a, b), (b, c), (c, a)] {
            let (x, y) = crate::collide::closest::segment_segment(p0, p1, e0, e1);
            best = best.min((x - y).length());
        }
        // (A segment crossing the triangle would be an intersection; separated pairs only.)
    }
    best - r
}

#[test]
fn mesh_against_mesh_agrees_with_parry() {
    let mut rng = Pcg64::seed_from_u64(12);
    let a = torus(0.6, 0.15, 32, 12, 0.3).unwrap();
    let b = icosphere(0.4, 2).unwrap();
    let (sa, sb) = (Shape::mesh(a.clone()), Shape::mesh(b.clone()));
    let (qa, qb) = (parry_mesh(&a), parry_mesh(&b));
    let mut hits = 0;
    for _ in 0..1500 {
        let (pa, pb) = (random_pose(&mut rng, 0.8), random_pose(&mut rng, 0.8));
        let ours = intersects(&sa, &pa, &sb, &pb).unwrap();
        let d = parry3d_f64::query::distance(&to_parry_pose(&pa), &qa, &to_parry_pose(&pb), &qb)
            .unwrap()
            .distance;
        let ours_d = distance(&sa, &pa, &sb, &pb).unwrap();
        let theirs =
            parry3d_f64::query::intersection_test(&to_parry_pose(&pa), &qa, &to_parry_pose(&pb), &qb)
                .unwrap()
                .intersecting;
        if d > BAND {
            assert!(!ours && !theirs, "parry distance {d}");
            assert!((ours_d - d).abs() <= 1e-9 * (1.0 + d), "{ours_d} vs {d}");
        } else if ours_d < 1e-12 {
            hits += 1;
        }
        if d == 0.0 {
            assert!(ours && theirs, "parry: intersecting {theirs}; ours {ours}");
        }
    }
    assert!(hits > 100, "{hits}");
}

#[test]
fn solid_meshes_contain_shapes_hollow_ones_do_not() {
    let ball = icosphere(1.0, 3).unwrap();
    let hollow = Shape::mesh(ball.clone());
    let solid = Shape::mesh(ball.clone().solid());
    let small = Shape::sphere(0.1).unwrap();
    let at = |x: f64| Pose::from_translation([x, 0.0, 0.0]);
    assert!(!intersects(&hollow, &Pose::IDENTITY, &small, &at(0.2)).unwrap());
    assert!(intersects(&solid, &Pose::IDENTITY, &small, &at(0.2)).unwrap());
    assert!(!intersects(&solid, &Pose::IDENTITY, &small, &at(1.5)).unwrap());
    assert_eq!(distance(&solid, &Pose::IDENTITY, &small, &at(0.2)).unwrap(), 0.0);
    let inner = Shape::mesh(icosphere(0.2, 1).unwrap());
    assert!(!intersects(&hollow, &Pose::IDENTITY, &inner, &at(0.1)).unwrap());
    assert!(intersects(&solid, &Pose::IDENTITY, &inner, &at(0.1)).unwrap());
    // Containment by parity on random points against the analytic sphere (icosphere
    // inscribed: points well inside the inscribed radius or well outside the unit one).
    let mut rng = Pcg64::seed_from_u64(3);
    for _ in 0..2000 {
        let p = random_pose(&mut rng, 1.3).translation;
        let r = p.length();
        if !(0.95..=1.0).contains(&r) {
            assert_eq!(ball.contains_point(p), r < 0.95, "{p:?}");
        }
    }
}

#[test]
fn hierarchies_are_balanced_and_both_splits_answer_alike() {
    let t = torus(1.0, 0.3, 100, 50, 0.2).unwrap();
    assert_eq!(t.len(), 10_000);
    assert!(t.depth() <= 2 * (t.len() as f64).log2() as usize, "depth {}", t.depth());
    let v: Vec<[f64; 3]> = t.vertices().iter().map(|p| p.to_array()).collect();
    let median = TriMesh::with_split(v, t.triangles().to_vec(), Split::Median).unwrap();
    let (a, b) = (Shape::mesh(t), Shape::mesh(median));
    let mut rng = Pcg64::seed_from_u64(4);
    for _ in 0..500 {
        let s = random_shape(&mut rng, 2);
        let (pa, pb) = (random_pose(&mut rng, 1.0), random_pose(&mut rng, 1.5));
        assert_eq!(intersects(&a, &pa, &s, &pb).unwrap(), intersects(&b, &pa, &s, &pb).unwrap());
    }
}

#[test]
fn stl_and_obj_load_and_bad_files_name_the_line() {
    let m = icosphere(1.0, 1).unwrap();
    // Binary STL.
    let mut bin = vec![0u8; 80];
    bin.extend((m.len() as u32).to_le_bytes());
    let mut ascii = String::from("solid x\n");
    let mut obj = String::new();
    for p in m.vertices() {
        obj += &format!("v {} {} {}\n", p.x, p.y, p.z);
    }
    for (i, t) in m.triangles().iter().enumerate() {
        bin.extend([0u8; 12]);
        ascii += "facet normal 0 0 0\nouter loop\n";
        for k in t {
            let p = m.vertices()[*k as usize];
            for c in [p.x, p.y, p.z] {
                bin.extend((c as f32).to_le_bytes());
            }
            ascii += &format!("vertex {} {} {}\n", p.x, p.y, p.z);
        }
        bin.extend([0u8; 2]);
        ascii += "endloop\nendfacet\n";
        obj += &format!(
            "f {}/1 {} {}//3\n",
            t[0] + 1,
            t[1] + 1,
            if i % 2 == 0 { t[2] as i64 + 1 } else { t[2] as i64 - m.vertices().len() as i64 }
        );
    }
    ascii += "endsolid x\n";
    let from_bin = parse_stl(&bin, "a.stl").unwrap();
    let from_ascii = parse_stl(ascii.as_bytes(), "b.stl").unwrap();
    let from_obj = parse_obj(&obj, "c.obj").unwrap();
    assert_eq!((from_bin.len(), from_ascii.len(), from_obj.len()), (m.len(), m.len(), m.len()));
    assert_eq!(from_obj.triangles(), m.triangles());
    assert!((from_bin.vertices()[0] - m.vertices()[m.triangles()[0][0] as usize]).length() < 1e-6);
    let e = parse_obj("v 0 0 0\nv 1 0 0\nf 1 2 7\n", "bad.obj").unwrap_err().to_string();
    assert!(e.contains("bad.obj") && e.contains("line 3") && e.contains("7"), "{e}");
    let e = parse_obj("v 0 0 x\n", "bad.obj").unwrap_err().to_string();
    assert!(e.contains("line 1") && e.contains("vertex"), "{e}");
    let e = parse_obj("v 0 0 0\n", "empty.obj").unwrap_err().to_string();
    assert!(e.contains("empty.obj") && e.contains("triangle"), "{e}");
    let e = parse_stl(b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 nan\n", "bad.stl")
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.stl") && e.contains("line 5"), "{e}");
    let e = parse_stl(&bin[..100], "short.stl").unwrap_err().to_string();
    assert!(e.contains("short.stl") && e.contains("bytes"), "{e}");
    let e = load_mesh("no/such.stl").unwrap_err().to_string();
    assert!(e.contains("no/such.stl"), "{e}");
    // Degenerate input: zero-area triangles and repeated vertices are harmless.
    let d =
        TriMesh::new(vec![[0.0; 3], [0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], vec![[0, 1, 2], [0, 2, 3]])
            .unwrap();
    let s = Shape::mesh(d);
    assert!(intersects(
        &s,
        &Pose::IDENTITY,
        &Shape::sphere(0.1).unwrap(),
        &Pose::from_translation([0.2, 0.2, 0.05])
    )
    .unwrap());
    assert!(TriMesh::new(vec![[f64::NAN, 0.0, 0.0]; 3], vec![[0, 1, 2]]).is_err());
    assert!(TriMesh::new(vec![[0.0; 3]; 3], vec![[0, 1, 3]]).is_err());
    let bad = Pose { translation: DVec3::new(f64::NAN, 0.0, 0.0), ..Pose::IDENTITY };
    assert!(intersects(&s, &bad, &Shape::sphere(0.1).unwrap(), &Pose::IDENTITY).is_err());
}

#[test]
fn mesh_contacts_are_the_touching_triangles() {
    // Mesh–sphere: the contacts are exactly the triangles within r of the centre (brute
    // force, exact closest points), each with depth r − distance and the normal from the
    // triangle to the centre; mesh–mesh: exactly the intersecting triangle pairs.
    let mut rng = Pcg64::seed_from_u64(31);
    let m = torus(0.6, 0.2, 24, 12, 0.2).unwrap();
    let ms = Shape::mesh(m.clone());
    let mut seen = 0;
    for _ in 0..300 {
        let r = 0.05 + rng.next_unit() * 0.3;
        let (pm, ps) = (random_pose(&mut rng, 0.3), random_pose(&mut rng, 0.8));
        let s = Shape::sphere(r).unwrap();
        let cs = contacts(&ms, &pm, &s, &ps, 0).unwrap();
        let c = pm.inv_mul_point(ps.translation);
        let mut want = Vec::new();
        for i in 0..m.len() {
            let [a, b, cc] = m.triangle(i);
            let d = (closest_on_triangle(c, a, b, cc) - c).length();
            if (d - r).abs() > 1e-9 && d < r {
                want.push((i as u32, d));
            }
        }
        for &(i, d) in &want {
            let k = cs.iter().find(|k| k.feature_a == i).unwrap_or_else(|| panic!("triangle {i} missing"));
            assert!((k.depth - (r - d)).abs() < 1e-9, "{k:?} vs {}", r - d);
            assert_eq!(k.feature_b, 0);
            let p = pm.inv_mul_point(k.point_a);
            let [a, b, cc] = m.triangle(i as usize);
            if d > 1e-6 {
                let n = (c - closest_on_triangle(c, a, b, cc)) / d;
                assert!((pm.rotation.conjugate() * k.normal - n).length() < 1e-7, "{k:?}");
                assert!((p - closest_on_triangle(c, a, b, cc)).length() < 1e-7);
            }
        }
        for k in &cs {
            let [a, b, cc] = m.triangle(k.feature_a as usize);
            assert!((closest_on_triangle(c, a, b, cc) - c).length() <= r + 1e-9);
        }
        seen += want.len();
        // The deepest is contact(); the sphere on the other side flips it.
        if let Some(deepest) = contact(&ms, &pm, &s, &ps).unwrap() {
            assert!(cs.iter().all(|k| k.depth <= deepest.depth));
            let f = contact(&s, &ps, &ms, &pm).unwrap().unwrap();
            assert!((f.normal + deepest.normal).length() < 1e-12 && f.feature_b == deepest.feature_a);
        }
        if !cs.is_empty() {
            assert_eq!(contacts(&ms, &pm, &s, &ps, 1).unwrap().len(), 1);
        }
    }
    assert!(seen > 300, "{seen}");
    let (a, b) = (icosphere(0.5, 1).unwrap(), torus(0.5, 0.15, 12, 8, 0.2).unwrap());
    let (sa, sb) = (Shape::mesh(a.clone()), Shape::mesh(b.clone()));
    let mut pairs = 0;
    for _ in 0..100 {
        let (pa, pb) = (random_pose(&mut rng, 0.4), random_pose(&mut rng, 0.4));
        let rel = pa.inv_mul(&pb);
        let mut want = std::collections::BTreeSet::new();
        for i in 0..a.len() {
            for j in 0..b.len() {
                let tb = b.triangle(j).map(|p| rel.transform_point(p));
                if crate::collide::triangle::tri_tri(&a.triangle(i), &tb, 1e-12) {
                    want.insert((i as u32, j as u32));
                }
            }
        }
        let cs = contacts(&sa, &pa, &sb, &pb, 0).unwrap();
        let got: std::collections::BTreeSet<_> = cs.iter().map(|c| (c.feature_a, c.feature_b)).collect();
        assert_eq!(got, want, "intersects {}", intersects(&sa, &pa, &sb, &pb).unwrap());
        assert_eq!(cs.len(), got.len());
        for c in &cs {
            assert!(c.depth >= 0.0 && (c.normal.length() - 1.0).abs() < 1e-12);
        }
        assert_eq!(!cs.is_empty(), intersects(&sa, &pa, &sb, &pb).unwrap());
        pairs += want.len();
    }
    assert!(pairs > 200, "{pairs}");
}

#[test]
fn shapes_inside_solid_meshes_get_one_contact_through_the_nearest_face() {
    let ball = Shape::mesh(icosphere(1.0, 3).unwrap().solid());
    let small = Shape::sphere(0.1).unwrap();
    let at = |x: f64| Pose::from_translation([x, 0.0, 0.0]);
    let cs = contacts(&ball, &Pose::IDENTITY, &small, &at(0.5), 0).unwrap();
    assert_eq!(cs.len(), 1);
    let c = cs[0];
    // Out through the face nearest +x: depth ≈ 1 − 0.5 + 0.1 (the icosphere is inscribed).
    assert!(c.normal.x > 0.99 && c.depth > 0.55 && c.depth <= 0.6 + 1e-12, "{c:?}");
    assert!((c.point_b - DVec3::new(0.4, 0.0, 0.0)).length() < 0.02, "{c:?}");
    // Moving the sphere by depth along the normal puts it on the face's plane, touching.
    let moved = Pose { translation: at(0.5).translation + c.normal * (c.depth + 1e-9), ..Pose::IDENTITY };
    let d = distance(&Shape::mesh(icosphere(1.0, 3).unwrap()), &Pose::IDENTITY, &small, &moved).unwrap();
    assert!(d < 1e-6, "{d}");
    // A mesh inside a solid mesh; hollow meshes see nothing.
    let inner = Shape::mesh(icosphere(0.2, 1).unwrap());
    let cs = contacts(&ball, &Pose::IDENTITY, &inner, &at(-0.3), 0).unwrap();
    assert!(cs.len() == 1 && cs[0].normal.x < -0.9, "{cs:?}");
    let f = contacts(&inner, &at(-0.3), &ball, &Pose::IDENTITY, 0).unwrap();
    assert!(f.len() == 1 && f[0].normal.x > 0.9, "{f:?}");
    let hollow = Shape::mesh(icosphere(1.0, 3).unwrap());
    assert!(contacts(&hollow, &Pose::IDENTITY, &small, &at(0.5), 0).unwrap().is_empty());
}

#[test]
fn mesh_closest_points_lie_on_the_nearest_triangles() {
    let mut rng = Pcg64::seed_from_u64(32);
    let a = torus(0.6, 0.15, 32, 12, 0.3).unwrap();
    let b = icosphere(0.4, 2).unwrap();
    let (sa, sb) = (Shape::mesh(a.clone()), Shape::mesh(b.clone()));
    let cap = Shape::capsule(0.3, 0.1).unwrap();
    let dot = Shape::sphere(0.0).unwrap();
    let at = |p: DVec3| Pose { translation: p, ..Pose::IDENTITY };
    let mut n = 0;
    for _ in 0..300 {
        let (pa, pb) = (random_pose(&mut rng, 0.8), random_pose(&mut rng, 0.8));
        for (x, y) in [(&sa, &sb), (&sa, &cap), (&cap, &sa)] {
            let c = closest_points(x, &pa, y, &pb).unwrap();
            let d = distance(x, &pa, y, &pb).unwrap();
            assert!((c.distance - d).abs() < 1e-9 * (1.0 + d), "{c:?} vs {d}");
            if d > 1e-9 {
                assert!(((c.point_a - c.point_b).length() - d).abs() < 1e-9);
                assert!(distance(x, &pa, &dot, &at(c.point_a)).unwrap() < 1e-9, "{c:?}");
                assert!(distance(y, &pb, &dot, &at(c.point_b)).unwrap() < 1e-9, "{c:?}");
                if let Shape::Mesh(m) = x {
                    let t = m.triangle(c.feature_a as usize).map(|p| pa.transform_point(p));
                    let q = closest_on_triangle(c.point_a, t[0], t[1], t[2]);
                    assert!(
                        (q - c.point_a).length() < 1e-9,
                        "feature {} does not hold the point",
                        c.feature_a
                    );
                }
                n += 1;
            } else {
                assert_eq!(c.point_a, c.point_b);
            }
        }
    }
    assert!(n > 300, "{n}");
}

#[test]
fn every_bounding_volume_gives_the_brute_force_answer() {
    let mut rng = Pcg64::seed_from_u64(21);
    let a = torus(0.6, 0.15, 24, 10, 0.3).unwrap();
    let b = icosphere(0.35, 1).unwrap();
    let kinds = [Bv::Aabb, Bv::Obb, Bv::Sphere, Bv::Kdop18];
    let shapes: Vec<(Shape, Shape)> = kinds
        .iter()
        .map(|&k| (Shape::mesh(a.clone().with_bv(k)), Shape::mesh(b.clone().with_bv(k))))
        .collect();
    let eps = 1e-12 * (1.0 + 2.0);
    let (mut hits, mut checked_d) = (0, 0);
    for _ in 0..400 {
        let (pa, pb) = (random_pose(&mut rng, 0.8), random_pose(&mut rng, 0.8));
        // Brute force: every triangle pair in world coordinates.
        let ta: Vec<[DVec3; 3]> =
            (0..a.len()).map(|i| a.triangle(i).map(|p| pa.transform_point(p))).collect();
        let tb: Vec<[DVec3; 3]> =
            (0..b.len()).map(|i| b.triangle(i).map(|p| pb.transform_point(p))).collect();
        let brute = ta.iter().any(|x| tb.iter().any(|y| crate::collide::triangle::tri_tri(x, y, eps)));
        hits += brute as usize;
        for (k, (sa, sb)) in kinds.iter().zip(&shapes) {
            assert_eq!(intersects(sa, &pa, sb, &pb).unwrap(), brute, "{k:?}");
        }
        // Mixed kinds fall back to boxes, with the same answer.
        assert_eq!(intersects(&shapes[1].0, &pa, &shapes[2].1, &pb).unwrap(), brute);
        // Distance: the pruned branch and bound equals the least distance over all pairs.
        if !brute && checked_d < 120 {
            checked_d += 1;
            let least = ta
                .iter()
                .flat_map(|x| {
                    tb.iter().map(move |y| crate::collide::triangle::tri_tri_distance_sq(x, y, f64::INFINITY))
                })
                .map(|d2| d2.expect("finite bound").sqrt())
                .fold(f64::INFINITY, f64::min);
            let d = distance(&shapes[0].0, &pa, &shapes[0].1, &pb).unwrap();
            assert!((d - least).abs() <= 1e-12 * (1.0 + least), "{d} vs brute force {least}");
        }
    }
    assert!(checked_d >= 100, "{checked_d}");
    assert!(hits > 40 && hits < 360, "{hits} of 400 poses collide");
    assert_eq!(a.clone().with_bv(Bv::Kdop18).bv(), Bv::Kdop18);
    assert_eq!(a.bv(), Bv::Obb, "the default");
}

/// `distance_below` on mesh pairs against the brute-force oracle (every triangle pair:
/// Möller's test for crossings, else the feature distance): exact below the bound, the
/// bound itself otherwise, 0 for colliding poses; along short walks of nearby poses (the
/// warm start's case: the hint from the last query must never change an answer) and with
/// a fresh copy of the meshes (no hint) answering the same.
#[test]
fn bounded_mesh_clearance_equals_the_brute_force_oracle() {
    let mut rng = Pcg64::seed_from_u64(25);
    let a = torus(0.6, 0.15, 12, 6, 0.3).unwrap();
    let b = icosphere(0.35, 1).unwrap();
    let (sa, sb) = (Shape::mesh(a.clone()), Shape::mesh(b.clone()));
    let eps = 1e-12 * (1.0 + 2.0);
    let (mut exact, mut capped, mut hits) = (0, 0, 0);
    for _ in 0..30 {
        let (pa, mut pb) = (random_pose(&mut rng, 0.8), random_pose(&mut rng, 0.8));
        for _ in 0..5 {
            // A nearby pose: the next query of a walk.
            let step = random_pose(&mut rng, 0.05);
            pb = Pose {
                rotation: (step.rotation.slerp(glam::DQuat::IDENTITY, 0.9) * pb.rotation).normalize(),
                translation: pb.translation + step.translation,
            };
            let ta: Vec<[DVec3; 3]> =
                (0..a.len()).map(|i| a.triangle(i).map(|p| pa.transform_point(p))).collect();
            let tb: Vec<[DVec3; 3]> =
                (0..b.len()).map(|i| b.triangle(i).map(|p| pb.transform_point(p))).collect();
            let crossing = ta.iter().any(|x| tb.iter().any(|y| crate::collide::triangle::tri_tri(x, y, eps)));
            let least = if crossing {
                0.0
            } else {
                ta.iter()
                    .flat_map(|x| {
                        tb.iter()
                            .map(move |y| crate::collide::triangle::tri_tri_distance_sq(x, y, f64::INFINITY))
                    })
                    .map(|d2| d2.expect("finite bound").sqrt())
                    .fold(f64::INFINITY, f64::min)
            };
            hits += crossing as usize;
            assert_eq!(intersects(&sa, &pa, &sb, &pb).unwrap(), crossing);
            for bound in [f64::INFINITY, 2.0 * least, least * 0.5, 1e-9, rng.next_unit() * 0.3] {
                let d = distance_below(&sa, &pa, &sb, &pb, bound).unwrap();
                if least < bound {
                    exact += 1;
                    assert!(
                        (d - least).abs() <= 1e-12 * (1.0 + least),
                        "{d} vs brute force {least} (bound {bound})"
                    );
                } else {
                    capped += 1;
                    assert_eq!(d, bound, "nothing below the bound {bound} (least {least})");
                }
                // No hint (a fresh copy) gives the same answer, bit for bit.
                let fresh = distance_below(&Shape::mesh(a.clone()), &pa, &Shape::mesh(b.clone()), &pb, bound)
                    .unwrap();
                assert_eq!(fresh.to_bits(), d.to_bits());
            }
            assert_eq!(
                distance(&sa, &pa, &sb, &pb).unwrap(),
                distance_below(&sa, &pa, &sb, &pb, f64::INFINITY).unwrap()
            );
        }
    }
    assert!(hits > 5 && hits < 140, "{hits} of 150 poses collide");
    assert!(exact > 150 && capped > 100, "{exact} exact, {capped} capped");
}
