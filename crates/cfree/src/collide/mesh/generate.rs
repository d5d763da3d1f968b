//! Generated meshes: icospheres (a refined icosahedron, closed) and tori about z (closed,
//! optionally "bumpy"). Cost: O(n) in the triangles made.

use super::TriMesh;
use crate::{Error, Result};
use glam::DVec3;

/// A closed icosphere of `radius`, `subdivisions` times refined (20·4^s triangles).
pub fn icosphere(radius: f64, subdivisions: u32) -> Result<TriMesh> {
    if subdivisions > 12 || 20u64 << (2 * subdivisions) > super::MAX_GENERATED_TRIANGLES {
        return Err(Error::invalid(
            "icosphere subdivisions",
            subdivisions,
            format!("20·4^s triangles must be at most {}", super::MAX_GENERATED_TRIANGLES),
        ));
    }
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<DVec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| DVec3::from_array(*p).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions.min(8) {
        let mut mid = std::collections::HashMap::new();
        let mut next = Vec::with_capacity(f.len() * 4);
        let mut m = |a: u32, b: u32, v: &mut Vec<DVec3>| -> u32 {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                v.push(((v[a as usize] + v[b as usize]) * 0.5).normalize());
                (v.len() - 1) as u32
            })
        };
        for [a, b, c] in f {
            let (ab, bc, ca) = (m(a, b, &mut v), m(b, c, &mut v), m(c, a, &mut v));
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = next;
    }
    TriMesh::new(v.into_iter().map(|p| (p * radius).to_array()).collect(), f)
}

/// A closed torus about z: tube of radius `r` around a circle of radius `big_r`, with `n`
/// segments around and `m` around the tube; `bump` > 0 ripples the tube (a "bumpy" torus).
pub fn torus(big_r: f64, r: f64, n: u32, m: u32, bump: f64) -> Result<TriMesh> {
    if n < 3 || m < 3 {
        return Err(Error::invalid("torus segments", format!("{n} × {m}"), "need at least 3 × 3"));
    }
    if 2 * n as u64 * m as u64 > super::MAX_GENERATED_TRIANGLES {
        return Err(Error::invalid(
            "torus segments",
            format!("{n} × {m}"),
            format!("2·n·m triangles must be at most {}", super::MAX_GENERATED_TRIANGLES),
        ));
    }
    let mut v = Vec::with_capacity((n * m) as usize);
    for i in 0..n {
        let u = i as f64 / n as f64 * std::f64::consts::TAU;
        for j in 0..m {
            let w = j as f64 / m as f64 * std::f64::consts::TAU;
            let rr = r * (1.0 + bump * (5.0 * u).sin() * (3.0 * w).cos());
            let c = big_r + rr * w.cos();
            v.push([c * u.cos(), c * u.sin(), rr * w.sin()]);
        }
    }
    let id = |i: u32, j: u32| (i % n) * m + (j % m);
    let mut f = Vec::with_capacity((2 * n * m) as usize);
    for i in 0..n {
        for j in 0..m {
            f.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            f.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    TriMesh::new(v, f)
}
