//! 3D convex hulls: an incremental hull of a point set (faces with outward normals, the
//! vertices that are corners, each vertex's neighbours), the support function by
//! hill-climbing over the neighbours, and the separating-axis test for two convex polyhedra.
//!
//! **Construction.** A first tetrahedron from extreme points, then each remaining point is
//! added if it sees some face (distance above `eps` = 1e-10 × the extent): the visible faces
//! go, the horizon's edges are joined to the point. Points inside (or within `eps` of) the
//! hull are dropped. Sets without volume (fewer than four points, collinear or coplanar
//! within `eps`) keep all their distinct points and no faces. Cost O(n·f) for f faces
//! (fine for the hundreds of points of a robot link; GJK never needs the faces).
//!
//! **Support.** Greedy ascent along vertex–neighbour edges: on a convex polytope a vertex no
//! neighbour of which is farther along d is farthest of all (the simplex method's argument).
//! O(√n) steps on round hulls against the O(n) scan, which small hulls keep.
//!
//! **SAT.** Two polyhedra are apart iff some axis separates them among both sets of face
//! normals and the cross products of an edge of each. O(f·v + e²·v): a test and an oracle for
//! small hulls, not the default path (GJK is).

use glam::DVec3;
use std::collections::HashMap;

/// Faces, corners and neighbours of a convex polyhedron.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Polytope {
    /// Triangles (indices into the corners), counter-clockwise seen from outside.
    pub faces: Vec<[u32; 3]>,
    /// Outward unit normal of each face.
    pub normals: Vec<DVec3>,
    /// Each undirected edge once.
    pub edges: Vec<[u32; 2]>,
    /// Neighbours of vertex i: `adjacency[offsets[i]..offsets[i + 1]]`.
    pub offsets: Vec<u32>,
    /// See `offsets`.
    pub adjacency: Vec<u32>,
}

/// The hull's corners (the input's extreme points, in input order) and its polytope; for a
/// set without volume, its distinct points and an empty polytope.
pub fn hull(points: &[DVec3]) -> (Vec<DVec3>, Polytope) {
    let (lo, hi) =
        points.iter().fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(l, h), p| {
            (l.min(*p), h.max(*p))
        });
    let eps = 1e-10 * (hi - lo).max_element().max(f64::MIN_POSITIVE);
    let Some(tet) = first_tetrahedron(points, eps) else {
        return (points.to_vec(), Polytope::default());
    };
    // Faces as (a, b, c) into `points`; None once removed.
    let mut faces: Vec<Option<[usize; 3]>> = Vec::new();
    let [a, b, c, d] = tet;
    let plane = |f: [usize; 3]| {
        let n = (points[f[1]] - points[f[0]]).cross(points[f[2]] - points[f[0]]).normalize();
        (n, n.dot(points[f[0]]))
    };
    for f in [[a, b, c], [a, c, d], [a, d, b], [b, d, c]] {
        // Orient each face away from the fourth corner.
        let other = tet.iter().copied().find(|v| !f.contains(v)).expect("a tetrahedron");
        let (n, off) = plane(f);
        faces.push(Some(if n.dot(points[other]) > off { [f[0], f[2], f[1]] } else { f }));
    }
    let mut planes: Vec<(DVec3, f64)> = faces.iter().map(|f| plane(f.expect("live"))).collect();
    // Farthest from the centre first: extreme points come early, so the points inside a face
    // arrive after it and are dropped (and the hull grows in fewer, larger steps).
    let centre = (lo + hi) * 0.5;
    let mut order: Vec<usize> = (0..points.len()).filter(|i| !tet.contains(i)).collect();
    order.sort_by(|&i, &j| {
        (points[j] - centre).length_squared().total_cmp(&(points[i] - centre).length_squared())
    });
    for i in order {
        let p = &points[i];
        let visible: Vec<usize> = (0..faces.len())
            .filter(|&k| faces[k].is_some() && planes[k].0.dot(*p) - planes[k].1 > eps)
            .collect();
        if visible.is_empty() {
            continue;
        }
        // Horizon: directed edges of visible faces whose reverse is not on a visible face.
        let mut vis_edges: HashMap<(usize, usize), ()> = HashMap::new();
        for &k in &visible {
            let f = faces[k].expect("live");
            for e in 0..3 {
                vis_edges.insert((f[e], f[(e + 1) % 3]), ());
            }
        }
        let horizon: Vec<(usize, usize)> =
            vis_edges.keys().copied().filter(|&(u, v)| !vis_edges.contains_key(&(v, u))).collect();
        for &k in &visible {
            faces[k] = None;
        }
        for (u, v) in horizon {
            let f = [u, v, i];
            faces.push(Some(f));
            planes.push(plane(f));
        }
    }
    // Keep the corners, renumbered in input order.
    let live: Vec<[usize; 3]> = faces.into_iter().flatten().collect();
    let mut index = vec![u32::MAX; points.len()];
    for f in &live {
        for &v in f {
            index[v] = 0;
        }
    }
    let mut corners = Vec::new();
    for (i, slot) in index.iter_mut().enumerate() {
        if *slot == 0 {
            *slot = corners.len() as u32;
            corners.push(points[i]);
        }
    }
    let faces: Vec<[u32; 3]> = live.iter().map(|f| f.map(|v| index[v])).collect();
    let normals = faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|v| corners[v as usize]);
            (b - a).cross(c - a).normalize()
        })
        .collect();
    let mut edges: Vec<[u32; 2]> = faces
        .iter()
        .flat_map(|f| (0..3).map(move |e| [f[e].min(f[(e + 1) % 3]), f[e].max(f[(e + 1) % 3])]))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    let mut nbrs: Vec<Vec<u32>> = vec![vec![]; corners.len()];
    for &[u, v] in &edges {
        nbrs[u as usize].push(v);
        nbrs[v as usize].push(u);
    }
    let mut offsets = vec![0u32];
    let mut adjacency = Vec::with_capacity(2 * edges.len());
    for n in nbrs {
        adjacency.extend(n);
        offsets.push(adjacency.len() as u32);
    }
    (corners, Polytope { faces, normals, edges, offsets, adjacency })
}

/// Four points spanning a volume (the extremes of x, then farthest from the line, then from
/// the plane), or None when the set is flat within `eps`.
fn first_tetrahedron(p: &[DVec3], eps: f64) -> Option<[usize; 4]> {
    if p.len() < 4 {
        return None;
    }
    let arg_max = |f: &dyn Fn(DVec3) -> f64| {
        (0..p.len()).max_by(|&i, &j| f(p[i]).total_cmp(&f(p[j]))).expect("non-empty")
    };
    let a = arg_max(&|q| -q.x);
    let b = arg_max(&|q| (q - p[a]).length_squared());
    let ab = p[b] - p[a];
    if ab.length() <= eps {
        return None;
    }
    let c = arg_max(&|q| ab.cross(q - p[a]).length_squared());
    let n = ab.cross(p[c] - p[a]);
    if n.length() <= eps * ab.length() {
        return None;
    }
    let n = n.normalize();
    let d = arg_max(&|q| n.dot(q - p[a]).abs());
    if n.dot(p[d] - p[a]).abs() <= eps {
        return None;
    }
    Some([a, b, c, d])
}

/// The corner farthest along `d` by greedy ascent from corner `start` (a polytope with faces).
pub fn support_climb(corners: &[DVec3], poly: &Polytope, d: DVec3, start: usize) -> usize {
    let mut v = start;
    let mut best = corners[v].dot(d);
    loop {
        let mut moved = false;
        for &w in &poly.adjacency[poly.offsets[v] as usize..poly.offsets[v + 1] as usize] {
            let x = corners[w as usize].dot(d);
            if x > best {
                (best, v, moved) = (x, w as usize, true);
            }
        }
        if !moved {
            return v;
        }
    }
}

/// Whether two convex polyhedra (corners and polytopes in their own frames, `b` placed by
/// rotation `rb` and translation `tb` in a's frame) overlap, by separating axes: touching
/// counts as overlapping.
pub fn polytopes_overlap(
    ca: &[DVec3],
    pa: &Polytope,
    cb: &[DVec3],
    pb: &Polytope,
    rb: glam::DMat3,
    tb: DVec3,
) -> bool {
    let cbw: Vec<DVec3> = cb.iter().map(|p| rb * *p + tb).collect();
    let range = |pts: &[DVec3], n: DVec3| {
        pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
            let x = n.dot(*p);
            (l.min(x), h.max(x))
        })
    };
    let apart = |n: DVec3| {
        let (la, ha) = range(ca, n);
        let (lb, hb) = range(&cbw, n);
        let tol = 1e-12 * (1.0 + ha.abs().max(hb.abs()));
        la > hb + tol || lb > ha + tol
    };
    if pa.normals.iter().any(|n| apart(*n)) || pb.normals.iter().any(|n| apart(rb * *n)) {
        return false;
    }
    for ea in &pa.edges {
        let da = ca[ea[1] as usize] - ca[ea[0] as usize];
        for eb in &pb.edges {
            let db = cbw[eb[1] as usize] - cbw[eb[0] as usize];
            let n = da.cross(db);
            let len = n.length();
            if len > 1e-9 * da.length() * db.length() && apart(n / len) {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::{distance, intersects, Pose, Shape};
    use crate::sample::{Engine, Pcg64};
    use rand_core::SeedableRng;

    fn cloud(rng: &mut Pcg64, kind: usize, n: usize) -> Vec<DVec3> {
        let mut u = || rng.next_unit() * 2.0 - 1.0;
        (0..n)
            .map(|i| match kind {
                0 => DVec3::new(u(), u(), u()),
                1 => DVec3::new(u(), u(), u()).normalize_or(DVec3::X),
                // A cube's corners and points on its faces (coplanar sets) and duplicates.
                _ => {
                    let mut p = DVec3::new(u(), u(), u());
                    p[i % 3] = if u() > 0.0 { 1.0 } else { -1.0 };
                    if i % 7 == 0 {
                        p = DVec3::new(1.0, -1.0, 1.0);
                    }
                    p
                }
            })
            .collect()
    }

    #[test]
    fn hulls_hold_their_points_and_match_parry() {
        let mut rng = Pcg64::seed_from_u64(3);
        for kind in 0..3 {
            for &n in &[4usize, 9, 60, 400] {
                let pts = cloud(&mut rng, kind, n);
                let (corners, poly) = hull(&pts);
                if poly.faces.is_empty() {
                    continue;
                }
                let (v, e, f) = (corners.len() as i64, poly.edges.len() as i64, poly.faces.len() as i64);
                assert_eq!(v - e + f, 2, "Euler: {v} - {e} + {f}");
                for (face, n) in poly.faces.iter().zip(&poly.normals) {
                    let off = n.dot(corners[face[0] as usize]);
                    for p in &pts {
                        assert!(n.dot(*p) - off <= 1e-9, "a point outside face {face:?}");
                    }
                }
                // Every corner is a corner of parry's hull; for points in general position
                // (kind 0, 1) the two sets are equal.
                let ppts: Vec<_> =
                    pts.iter().map(|p| parry3d_f64::math::Vector::from_array(p.to_array())).collect();
                let (theirs, _) = parry3d_f64::transformation::convex_hull(&ppts);
                for c in &corners {
                    let near = theirs.iter().any(|t| (DVec3::from_array(t.to_array()) - *c).length() < 1e-9);
                    assert!(near || kind == 2, "corner {c} not on parry's hull");
                }
                if kind < 2 {
                    assert_eq!(corners.len(), theirs.len(), "kind {kind}, n {n}");
                }
                // Climbing finds the scan's support value.
                for _ in 0..200 {
                    let d = cloud(&mut rng, 0, 1)[0];
                    let best = pts.iter().map(|p| p.dot(d)).fold(f64::NEG_INFINITY, f64::max);
                    let v = support_climb(&corners, &poly, d, 0);
                    assert!((corners[v].dot(d) - best).abs() <= 1e-12 * (1.0 + best.abs()));
                }
            }
        }
        // Flat sets keep their distinct points and no faces.
        let flat = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1.0, 1.0, 0.0), DVec3::new(0.5, 0.5, 0.0)];
        let (c, p) = hull(&flat);
        assert!(p.faces.is_empty() && c.len() == 5);
        let (c, p) = hull(&[DVec3::ZERO, DVec3::X]);
        assert!(p.faces.is_empty() && c.len() == 2);
    }

    #[test]
    fn separating_axes_agree_with_gjk() {
        let mut rng = Pcg64::seed_from_u64(4);
        let (mut hits, mut checked) = (0, 0);
        for i in 0..600 {
            let n = [8usize, 20, 60][i % 3];
            let a = Shape::convex_hull(
                &cloud(&mut rng, i % 2, n).iter().map(|p| (*p * 0.5).to_array()).collect::<Vec<_>>(),
            )
            .unwrap();
            let b = Shape::convex_hull(
                &cloud(&mut rng, 0, n).iter().map(|p| (*p * 0.4).to_array()).collect::<Vec<_>>(),
            )
            .unwrap();
            let mut u = || rng.next_unit() * 2.0 - 1.0;
            let pose = |u: &mut dyn FnMut() -> f64| Pose {
                translation: DVec3::new(u(), u(), u()) * 0.8,
                rotation: glam::DQuat::from_euler(glam::EulerRot::XYZ, u() * 3.0, u() * 3.0, u() * 3.0),
            };
            let (pa, pb) = (pose(&mut u), pose(&mut u));
            let (Shape::ConvexHull(ha), Shape::ConvexHull(hb)) = (&a, &b) else { unreachable!() };
            let sat = ha.sat_overlaps(&pa, hb, &pb).unwrap();
            let d = distance(&a, &pa, &b, &pb).unwrap();
            if d > 1e-7 || (d == 0.0 && intersects(&a, &pa, &b, &pb).unwrap()) {
                assert_eq!(sat, d == 0.0, "SAT {sat}, GJK distance {d}");
                checked += 1;
            }
            hits += sat as usize;
        }
        assert!(checked > 550 && hits > 100 && hits < 500, "{checked} checked, {hits} overlapping");
        let flat = Shape::convex_hull(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]).unwrap();
        let Shape::ConvexHull(h) = &flat else { unreachable!() };
        assert!(h.sat_overlaps(&Pose::IDENTITY, h, &Pose::IDENTITY).is_err());
    }
}
