//! Triangle meshes: a [`TriMesh`] with its bounding-volume hierarchy, the queries that
//! [`super::intersects`], [`super::distance()`] and the contacts dispatch to, and generated
//! meshes. File formats (STL, OBJ) are read by [`crate::io`]; [`load_mesh`], [`parse_stl`]
//! and [`parse_obj`] build a mesh from what it reads.
//!
//! | file | what | cost |
//! |---|---|---|
//! | `mod.rs` | the mesh: vertices, triangles, leaf-ordered corners and balls, per-node volumes ([`Bv`]) | O(n log n) to build |
//! | `tree.rs` | the AABB tree: binned SAH or median split ([`Split`]), box queries, the simultaneous descent of two trees | O(log n + k) a query |
//! | `query.rs` | mesh–convex and mesh–mesh detection and distance, point containment by ray parity | see below |
//! | `clearance.rs` | mesh–mesh distance below a bound (what certified validation asks), warm-started, exact in collision | O(log n + k) for k pairs within the bound |
//! | `generate.rs` | icospheres and (bumpy) tori | O(n) |
//!
//! Detection: mesh–convex walks the tree with the convex shape's box in the mesh's frame
//! (triangle–box separating axes for a box, GJK per candidate triangle otherwise; first hit
//! ends it); mesh–mesh descends both trees, a pair of nodes kept when their bounding volumes
//! overlap — oriented boxes by default, or boxes, balls or 18-DOPs, see [`Bv`]; Möller's
//! triangle–triangle test on leaf pairs. Distance: nearest-first branch and bound with exact
//! triangle–triangle distances; below a bound (`clearance.rs`), node pairs that far apart
//! are never descended and the last query's nearest pair is measured first. A mesh declared solid (closed, consistently oriented) also
//! counts a shape fully inside it as colliding, by ray parity. Cost: build O(n log n); a
//! detection query O(log n + k) for k candidate triangles.

mod clearance;
mod generate;
mod query;
mod tree;

pub(crate) use clearance::mesh_mesh_clearance;
pub use generate::{icosphere, torus};
pub(crate) use query::{
    mesh_convex, mesh_convex_clearance, mesh_convex_distance, mesh_mesh, nearest_pair, nearest_to_convex,
};
pub(crate) use tree::{leaf_pairs, moved_box};

use crate::{Error, Result};
use glam::DVec3;

/// How the hierarchy splits a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Split {
    /// The surface-area heuristic over 12 bins along the widest axis of the centroids.
    Sah,
    /// The median of the centroids along the widest axis.
    Median,
}

/// The bounding volume that mesh–mesh detection tests at each pair of tree nodes. Every
/// kind shares one hierarchy (split on the triangles' boxes); only the per-node volume and
/// its overlap test differ, and the answer does not (leaf triangles decide). Measured on the
/// issue's torus pair (1k against 10k triangles, 1,024 random poses; `cargo bench -p cfree
/// --bench collide -- mesh/bv`, `bench/results/mesh-bv-2026-12-14.md`): OBB 131k tests/s,
/// AABB 98k, 18-DOP 76k, sphere 58k. OBBs reject the most node pairs per flop (a curved
/// surface patch is thin along its normal, which a box in the mesh's axes is not), so they
/// are the default; they are fitted on the first mesh–mesh query, not at build time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Bv {
    /// Axis-aligned boxes in the mesh's frame: a node pair is kept when each box overlaps
    /// the other re-boxed in its frame (the six face axes). ≈ 60 flops a pair.
    Aabb,
    /// Oriented boxes on the principal axes of each node's vertices, with the 15-axis
    /// separating-axis test. ≈ 200 flops a pair.
    #[default]
    Obb,
    /// Bounding balls (the box centre, radius to the farthest vertex). ≈ 15 flops a pair.
    Sphere,
    /// 18-DOPs (axes and face diagonals) in the mesh's frame, each tested against the other
    /// node's box moved into its frame, both ways. ≈ 150 flops a pair.
    Kdop18,
}

/// Per-node volumes beyond the box, fitted when a kind is chosen.
#[derive(Debug, Clone, Default)]
struct NodeVolumes {
    spheres: Vec<(DVec3, f64)>,
    kdops: Vec<[f64; 18]>,
}

#[derive(Debug, Clone, Copy)]
struct Node {
    lo: DVec3,
    hi: DVec3,
    /// Leaf: first triangle in `order`, count; inner: left child (right = left + 1) and 0.
    start: u32,
    count: u32,
}

/// A triangle mesh with its AABB tree.
#[derive(Debug, Clone)]
pub struct TriMesh {
    vertices: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    order: Vec<u32>,
    /// The triangles' corners in `order` (leaf order), so a leaf reads them contiguously.
    corners: Vec<[DVec3; 3]>,
    /// Each leaf triangle's bounding ball (centroid, radius): a cheap distance bound.
    balls: Vec<(DVec3, f64)>,
    nodes: Vec<Node>,
    /// Each node's oriented box, fitted on the first distance query (detection never needs
    /// them, so building the tree does not pay for them).
    obbs: std::sync::OnceLock<Vec<super::obb::Obb>>,
    bv: Bv,
    volumes: NodeVolumes,
    solid: bool,
    /// The nearest leaf pair of the last clearance query: its warm start.
    hint: clearance::Hint,
}

const LEAF: usize = 4;

/// The largest coordinate magnitude of a mesh vertex: squared distances and cross products
/// of coordinates up to 1e150 stay finite (1e154 and beyond overflow to ∞ and the queries
/// answer nonsense), so larger vertices are an error.
pub const MAX_MESH_COORD: f64 = 1e150;

/// The most triangles a generator makes (2^26, ~6 GB of hierarchy); more is an error.
pub const MAX_GENERATED_TRIANGLES: u64 = 1 << 26;

impl PartialEq for TriMesh {
    fn eq(&self, o: &Self) -> bool {
        self.vertices == o.vertices && self.triangles == o.triangles && self.solid == o.solid
    }
}

impl TriMesh {
    /// A mesh of `vertices` and `triangles` (indices into the vertices), hierarchy by SAH.
    /// Errors on a non-finite vertex or one beyond ±[`MAX_MESH_COORD`], an index out of
    /// range or no triangles; zero-area
    /// triangles and repeated vertices are kept (they are harmless to the queries).
    pub fn new(vertices: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Result<Self> {
        Self::with_split(vertices, triangles, Split::Sah)
    }

    /// As [`TriMesh::new`] with the split rule chosen.
    pub fn with_split(vertices: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>, split: Split) -> Result<Self> {
        if triangles.is_empty() {
            return Err(Error::invalid("mesh", "0 triangles", "a mesh needs at least one triangle"));
        }
        for (i, v) in vertices.iter().enumerate() {
            if v.iter().any(|c| !c.is_finite()) {
                return Err(Error::invalid(format!("mesh vertex {i}"), format!("{v:?}"), "must be finite"));
            }
            if v.iter().any(|c| c.abs() > MAX_MESH_COORD) {
                return Err(Error::invalid(
                    format!("mesh vertex {i}"),
                    format!("{v:?}"),
                    format!(
                        "coordinates must be within ±{MAX_MESH_COORD:e} (squared distances overflow beyond)"
                    ),
                ));
            }
        }
        let n = vertices.len() as u32;
        for (i, t) in triangles.iter().enumerate() {
            if t.iter().any(|&k| k >= n) {
                return Err(Error::invalid(
                    format!("mesh triangle {i}"),
                    format!("{t:?}"),
                    format!("indices must be < {n} vertices"),
                ));
            }
        }
        let vertices: Vec<DVec3> = vertices.into_iter().map(DVec3::from_array).collect();
        let mut m = TriMesh {
            vertices,
            triangles,
            order: vec![],
            corners: vec![],
            balls: vec![],
            nodes: vec![],
            obbs: std::sync::OnceLock::new(),
            bv: Bv::default(),
            volumes: NodeVolumes::default(),
            solid: false,
            hint: clearance::Hint::new(),
        };
        m.build(split);
        m.corners = m.order.iter().map(|&t| m.triangle(t as usize)).collect();
        m.balls = m
            .corners
            .iter()
            .map(|t| {
                let c = (t[0] + t[1] + t[2]) / 3.0;
                (c, t.iter().map(|p| (*p - c).length()).fold(0.0, f64::max))
            })
            .collect();
        Ok(m)
    }

    /// Declares the mesh closed, so a shape fully inside it collides (ray parity). The
    /// caller vouches that it is closed; an open mesh gives arbitrary inside answers.
    pub fn solid(mut self) -> Self {
        self.solid = true;
        self
    }

    /// Chooses the bounding volume that mesh–mesh detection tests (see [`Bv`]), fitting it
    /// to every node now: O(n log n).
    pub fn with_bv(mut self, bv: Bv) -> Self {
        self.bv = bv;
        self.volumes = NodeVolumes::default();
        match bv {
            Bv::Aabb => {}
            Bv::Obb => {
                self.obbs();
            }
            Bv::Sphere => {
                self.volumes.spheres = (0..self.nodes.len())
                    .map(|i| {
                        let n = self.nodes[i];
                        let c = (n.lo + n.hi) * 0.5;
                        let (s, e) = self.node_range(i);
                        let r = self.corners[s..e]
                            .iter()
                            .flatten()
                            .map(|p| (*p - c).length())
                            .fold(0.0, f64::max);
                        (c, r)
                    })
                    .collect()
            }
            Bv::Kdop18 => {
                let dirs = super::kdop::directions_3d(18).expect("k = 18");
                self.volumes.kdops = (0..self.nodes.len())
                    .map(|i| {
                        let (s, e) = self.node_range(i);
                        let mut k = [0.0; 18];
                        for (d, dir) in dirs.iter().enumerate() {
                            let (lo, hi) = self.corners[s..e]
                                .iter()
                                .flatten()
                                .map(|p| dir.dot(*p))
                                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)));
                            (k[d], k[9 + d]) = (lo, hi);
                        }
                        k
                    })
                    .collect()
            }
        }
        self
    }

    /// The bounding volume mesh–mesh detection tests.
    pub fn bv(&self) -> Bv {
        self.bv
    }

    /// A node's triangles: a contiguous range of leaf positions.
    fn node_range(&self, i: usize) -> (usize, usize) {
        let n = self.nodes[i];
        if n.count > 0 {
            (n.start as usize, (n.start + n.count) as usize)
        } else {
            (self.node_range(n.start as usize).0, self.node_range(n.start as usize + 1).1)
        }
    }

    /// The index (into [`TriMesh::triangles`]) of the triangle at leaf position `k`.
    pub(crate) fn leaf_triangle(&self, k: usize) -> u32 {
        self.order[k]
    }

    /// The corners of the triangle at leaf position `k`.
    pub(crate) fn leaf_corners(&self, k: usize) -> &[DVec3; 3] {
        &self.corners[k]
    }

    /// +1 when the triangles wind counter-clockwise seen from outside (positive signed
    /// volume), −1 when they face inwards: the sign that makes (b − a) × (c − a) outward.
    pub(crate) fn outward_sign(&self) -> f64 {
        let vol: f64 = self.corners.iter().map(|t| t[0].dot(t[1].cross(t[2]))).sum();
        if vol < 0.0 {
            -1.0
        } else {
            1.0
        }
    }

    /// The vertex farthest along `d` (the support of the mesh's convex hull). O(n).
    pub fn support(&self, d: DVec3) -> DVec3 {
        let mut best = (f64::NEG_INFINITY, self.vertices[0]);
        for &p in &self.vertices {
            let v = p.dot(d);
            if v > best.0 {
                best = (v, p);
            }
        }
        best.1
    }

    /// The nodes' oriented boxes (fitted once, on first use): O(n log n).
    fn obbs(&self) -> &[super::obb::Obb] {
        self.obbs.get_or_init(|| {
            let mut out = vec![
                super::obb::Obb { c: DVec3::ZERO, axes: glam::DMat3::IDENTITY, e: DVec3::ZERO };
                self.nodes.len()
            ];
            for (i, o) in out.iter_mut().enumerate() {
                let (s, e) = self.node_range(i);
                *o = super::obb::Obb::fit(self.corners[s..e].iter().flat_map(|t| t.iter().copied()));
            }
            out
        })
    }

    /// Whether the mesh is declared solid.
    pub fn is_solid(&self) -> bool {
        self.solid
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// Never true for a constructed mesh.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }

    /// The vertices.
    pub fn vertices(&self) -> &[DVec3] {
        &self.vertices
    }

    /// The triangles.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The corners of triangle `i`.
    pub fn triangle(&self, i: usize) -> [DVec3; 3] {
        let t = self.triangles[i];
        [self.vertices[t[0] as usize], self.vertices[t[1] as usize], self.vertices[t[2] as usize]]
    }

    /// The mesh's bounding box in its own frame.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        (self.nodes[0].lo, self.nodes[0].hi)
    }

    /// Depth of the hierarchy (1 for a single leaf).
    pub fn depth(&self) -> usize {
        fn d(m: &TriMesh, i: usize) -> usize {
            let n = m.nodes[i];
            if n.count > 0 {
                1
            } else {
                1 + d(m, n.start as usize).max(d(m, n.start as usize + 1))
            }
        }
        d(self, 0)
    }
}

/// Loads an STL (binary or ASCII) or OBJ file by its extension (see [`crate::io`]).
pub fn load_mesh(path: impl AsRef<std::path::Path>) -> Result<TriMesh> {
    crate::io::load_mesh(path, TriMesh::new)
}

/// Parses STL bytes into a mesh (see [`crate::io::stl`]); vertices are not merged.
pub fn parse_stl(bytes: &[u8], origin: &str) -> Result<TriMesh> {
    crate::io::stl::parse(bytes, origin, TriMesh::new)
}

/// Parses OBJ text into a mesh (see [`crate::io::obj`]).
pub fn parse_obj(text: &str, origin: &str) -> Result<TriMesh> {
    crate::io::obj::parse(text, origin, TriMesh::new)
}

#[cfg(test)]
mod tests;
