//! Triangle meshes: a [`TriMesh`] with its bounding-volume hierarchy (AABBs, built top-down
//! by binned SAH or median split; oriented boxes fitted lazily for distance queries),
//! loading from STL (binary and ASCII) and OBJ with errors naming the file and line,
//! generated icospheres and tori, and the queries that [`super::intersects`] and
//! [`super::distance`] dispatch to: mesh–convex (the convex shape's box in the mesh's frame
//! walks the tree; triangle–box separating axes for a box, GJK per candidate triangle
//! otherwise; first hit ends it), mesh–mesh (simultaneous descent of both trees, a pair of
//! nodes kept when their bounding volumes overlap — oriented boxes by default, or boxes,
//! balls or 18-DOPs, see [`Bv`]; Möller's triangle–triangle test on leaf pairs) and their distances (nearest-first branch and
//! bound; exact triangle–triangle distance). A mesh declared solid (closed, consistently
//! oriented) also counts a shape fully inside it as colliding, by ray parity. Cost: build
//! O(n log n); a detection query O(log n + k) for k candidate triangles.

use super::gjk::{gjk_distance, gjk_intersects};
use super::triangle::{tri_box as triangle_box, tri_support, tri_tri, tri_tri_distance_sq};
use super::{Pose, Shape};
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
}

const LEAF: usize = 4;

impl PartialEq for TriMesh {
    fn eq(&self, o: &Self) -> bool {
        self.vertices == o.vertices && self.triangles == o.triangles && self.solid == o.solid
    }
}

fn tri_box(v: &[DVec3; 3]) -> (DVec3, DVec3) {
    (v[0].min(v[1]).min(v[2]), v[0].max(v[1]).max(v[2]))
}

fn area(lo: DVec3, hi: DVec3) -> f64 {
    let e = (hi - lo).max(DVec3::ZERO);
    e.x * e.y + e.y * e.z + e.z * e.x
}

impl TriMesh {
    /// A mesh of `vertices` and `triangles` (indices into the vertices), hierarchy by SAH.
    /// Errors on a non-finite vertex, an index out of range or no triangles; zero-area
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

    fn build(&mut self, split: Split) {
        let boxes: Vec<(DVec3, DVec3)> = (0..self.len()).map(|i| tri_box(&self.triangle(i))).collect();
        let cent: Vec<DVec3> = boxes.iter().map(|(a, b)| (*a + *b) * 0.5).collect();
        self.order = (0..self.len() as u32).collect();
        self.nodes = vec![Node { lo: DVec3::ZERO, hi: DVec3::ZERO, start: 0, count: 0 }];
        let mut stack = vec![(0usize, 0usize, self.len())];
        while let Some((node, s, e)) = stack.pop() {
            let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            let (mut clo, mut chi) = (lo, hi);
            for &t in &self.order[s..e] {
                let (a, b) = boxes[t as usize];
                lo = lo.min(a);
                hi = hi.max(b);
                clo = clo.min(cent[t as usize]);
                chi = chi.max(cent[t as usize]);
            }
            let ext = chi - clo;
            let axis = if ext.x >= ext.y && ext.x >= ext.z {
                0
            } else if ext.y >= ext.z {
                1
            } else {
                2
            };
            if e - s <= LEAF || ext[axis] <= 0.0 {
                self.nodes[node] = Node { lo, hi, start: s as u32, count: (e - s) as u32 };
                continue;
            }
            let slice = &mut self.order[s..e];
            let mid = match split {
                Split::Median => {
                    let k = slice.len() / 2;
                    slice.select_nth_unstable_by(k, |a, b| {
                        cent[*a as usize][axis].total_cmp(&cent[*b as usize][axis])
                    });
                    k
                }
                Split::Sah => {
                    const BINS: usize = 12;
                    let bin = |t: u32| {
                        (((cent[t as usize][axis] - clo[axis]) / ext[axis] * BINS as f64) as usize)
                            .min(BINS - 1)
                    };
                    let mut bl =
                        [(DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY), 0usize); BINS];
                    for &t in slice.iter() {
                        let b = &mut bl[bin(t)];
                        b.0 = b.0.min(boxes[t as usize].0);
                        b.1 = b.1.max(boxes[t as usize].1);
                        b.2 += 1;
                    }
                    // Cost of splitting after bin k: area(left)·n_left + area(right)·n_right.
                    let (mut best, mut best_k) = (f64::INFINITY, BINS / 2);
                    for k in 1..BINS {
                        let f = |r: std::ops::Range<usize>| {
                            r.fold(
                                (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY), 0usize),
                                |acc, i| (acc.0.min(bl[i].0), acc.1.max(bl[i].1), acc.2 + bl[i].2),
                            )
                        };
                        let (l, r) = (f(0..k), f(k..BINS));
                        if l.2 == 0 || r.2 == 0 {
                            continue;
                        }
                        let c = area(l.0, l.1) * l.2 as f64 + area(r.0, r.1) * r.2 as f64;
                        if c < best {
                            best = c;
                            best_k = k;
                        }
                    }
                    let mut i = 0;
                    for j in 0..slice.len() {
                        if bin(slice[j]) < best_k {
                            slice.swap(i, j);
                            i += 1;
                        }
                    }
                    if i == 0 || i == slice.len() {
                        slice.len() / 2
                    } else {
                        i
                    }
                }
            };
            let left = self.nodes.len();
            self.nodes.push(Node { lo: DVec3::ZERO, hi: DVec3::ZERO, start: 0, count: 0 });
            self.nodes.push(Node { lo: DVec3::ZERO, hi: DVec3::ZERO, start: 0, count: 0 });
            self.nodes[node] = Node { lo, hi, start: left as u32, count: 0 };
            stack.push((left, s, s + mid));
            stack.push((left + 1, s + mid, e));
        }
    }

    /// Visits the triangles whose boxes overlap [lo, hi] (mesh frame) until `f` returns true.
    fn any_in_box(&self, lo: DVec3, hi: DVec3, mut f: impl FnMut(&[DVec3; 3]) -> bool) -> bool {
        self.leaves_in_box(lo, hi, |_, t| f(t))
    }

    /// As `any_in_box`, with each triangle's leaf position (see [`TriMesh::leaf_triangle`]).
    pub(crate) fn leaves_in_box(
        &self,
        lo: DVec3,
        hi: DVec3,
        mut f: impl FnMut(usize, &[DVec3; 3]) -> bool,
    ) -> bool {
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let n = self.nodes[i];
            if n.lo.cmpgt(hi).any() || n.hi.cmplt(lo).any() {
                continue;
            }
            if n.count > 0 {
                let s = n.start as usize;
                for (k, t) in self.corners[s..s + n.count as usize].iter().enumerate() {
                    if f(s + k, t) {
                        return true;
                    }
                }
            } else {
                stack.push(n.start as usize);
                stack.push(n.start as usize + 1);
            }
        }
        false
    }

    /// Whether point `p` (mesh frame) is inside the closed mesh: the parity of the crossings
    /// of a ray from p (a fixed irrational direction, so edges and vertices are not hit in
    /// practice).
    pub fn contains_point(&self, p: DVec3) -> bool {
        let d = DVec3::new(0.577_350_269_189_625_8, 0.577_350_269_189_625_8, 0.577_350_269_189_625_7)
            .normalize()
            + DVec3::new(1e-3, 2e-3, 0.0);
        let d = d.normalize();
        let mut crossings = 0usize;
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let n = self.nodes[i];
            if !ray_box(p, d, n.lo, n.hi) {
                continue;
            }
            if n.count > 0 {
                for &t in &self.order[n.start as usize..(n.start + n.count) as usize] {
                    if ray_triangle(p, d, &self.triangle(t as usize)) {
                        crossings += 1;
                    }
                }
            } else {
                stack.push(n.start as usize);
                stack.push(n.start as usize + 1);
            }
        }
        crossings % 2 == 1
    }
}

fn ray_box(o: DVec3, d: DVec3, lo: DVec3, hi: DVec3) -> bool {
    let inv = d.recip();
    let (t1, t2) = ((lo - o) * inv, (hi - o) * inv);
    let tmin = t1.min(t2).max_element().max(0.0);
    let tmax = t1.max(t2).min_element();
    tmin <= tmax
}

/// Möller–Trumbore: does the ray o + t d, t > 0, cross the triangle?
fn ray_triangle(o: DVec3, d: DVec3, v: &[DVec3; 3]) -> bool {
    let (e1, e2) = (v[1] - v[0], v[2] - v[0]);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return false;
    }
    let inv = 1.0 / det;
    let s = o - v[0];
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return false;
    }
    let q = s.cross(e1);
    let w = d.dot(q) * inv;
    if w < 0.0 || u + w > 1.0 {
        return false;
    }
    e2.dot(q) * inv > 0.0
}

/// The box of `shape` at `pose` expressed in a frame `frame` (both world poses).
fn box_in(frame: &Pose, shape: &Shape, pose: &Pose) -> (DVec3, DVec3) {
    let b = super::aabb(shape, &frame.inv_mul(pose));
    (b.lo, b.hi)
}

/// Mesh at `pm` against a convex shape at `ps`.
pub(crate) fn mesh_convex(m: &TriMesh, pm: &Pose, s: &Shape, ps: &Pose) -> bool {
    let rel = pm.inv_mul(ps); // the shape in the mesh's frame
    let (lo, hi) = box_in(pm, s, ps);
    let size = (hi - lo).max_element();
    let eps = 1e-12 * (1.0 + size);
    let support_s = |d: DVec3| rel.transform_point(s.local_support(rel.rotation.conjugate() * d));
    let hit = if let Shape::Cuboid { half_extents } = *s {
        // Separating axes in the box's frame.
        let e = DVec3::from_array(half_extents);
        let inv = rel.rotation.conjugate();
        m.any_in_box(lo, hi, |t| {
            let v = t.map(|p| inv * (p - rel.translation));
            triangle_box(&v, e, eps)
        })
    } else {
        m.any_in_box(lo, hi, |v| {
            gjk_intersects(|d| tri_support(v, d), support_s, v[0] - rel.translation, eps)
        })
    };
    hit || (m.solid && m.contains_point(rel.translation))
}

/// The box [lo, hi] of one frame moved by `pose` (whose rotation matrix is `r`), boxed
/// again: centre moved, half extents through |R|.
pub(crate) fn moved_box(pose: &Pose, r: &glam::DMat3, lo: DVec3, hi: DVec3) -> (DVec3, DVec3) {
    Mover::new(pose, r).boxed(lo, hi)
}

/// A rigid motion as matrix rows and their absolute values, for boxing many boxes.
struct Mover {
    rows: [DVec3; 3],
    abs: [DVec3; 3],
    t: DVec3,
}

impl Mover {
    fn new(pose: &Pose, r: &glam::DMat3) -> Self {
        let rows = [r.row(0), r.row(1), r.row(2)];
        Mover { rows, abs: rows.map(|v| v.abs()), t: pose.translation }
    }

    #[inline]
    fn boxed(&self, lo: DVec3, hi: DVec3) -> (DVec3, DVec3) {
        let (c, e) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
        let c = DVec3::new(self.rows[0].dot(c), self.rows[1].dot(c), self.rows[2].dot(c)) + self.t;
        let ext = DVec3::new(self.abs[0].dot(e), self.abs[1].dot(e), self.abs[2].dot(e));
        (c - ext, c + ext)
    }

    #[inline]
    fn point(&self, p: DVec3) -> DVec3 {
        DVec3::new(self.rows[0].dot(p), self.rows[1].dot(p), self.rows[2].dot(p)) + self.t
    }
}

/// Visits the pairs of leaf triangles of `a` and `b` whose boxes overlap (b at `rel` in a's
/// frame): `f(ka, tri_a, kb, tri_b)` with leaf positions and corners in a's frame, until it
/// returns true. Simultaneous descent; a pair of nodes is kept when each box overlaps the
/// other boxed in its frame (the six face axes of the boxes' separating-axis test).
/// Both meshes test with the same kind of volume when they agree on it, else boxes.
pub(crate) fn leaf_pairs(
    a: &TriMesh,
    b: &TriMesh,
    rel: &Pose,
    f: impl FnMut(usize, &[DVec3; 3], usize, &[DVec3; 3]) -> bool,
) -> bool {
    let r = glam::DMat3::from_quat(rel.rotation);
    let back = rel.inv_mul(&Pose::IDENTITY);
    let (to_a, to_b) = (Mover::new(rel, &r), Mover::new(&back, &r.transpose()));
    let boxes = |i: usize, j: usize| {
        let (na, nb) = (&a.nodes[i], &b.nodes[j]);
        let (lo, hi) = to_a.boxed(nb.lo, nb.hi);
        if na.lo.cmpgt(hi).any() || na.hi.cmplt(lo).any() {
            return false;
        }
        let (lo, hi) = to_b.boxed(na.lo, na.hi);
        !(nb.lo.cmpgt(hi).any() || nb.hi.cmplt(lo).any())
    };
    match (a.bv, b.bv) {
        (Bv::Obb, Bv::Obb) => {
            let (oa, ob) = (a.obbs(), b.obbs());
            descend(a, b, &to_a, |i, j| oa[i].overlaps(to_a.point(ob[j].c), &(r * ob[j].axes), ob[j].e), f)
        }
        (Bv::Sphere, Bv::Sphere) => {
            let (sa, sb) = (&a.volumes.spheres, &b.volumes.spheres);
            descend(
                a,
                b,
                &to_a,
                |i, j| (sa[i].0 - to_a.point(sb[j].0)).length_squared() <= (sa[i].1 + sb[j].1).powi(2),
                f,
            )
        }
        (Bv::Kdop18, Bv::Kdop18) => {
            // Each side's slab directions seen from the other's frame, with |·| for box radii.
            let dirs = super::kdop::directions_3d(18).expect("k = 18");
            let rt = r.transpose();
            let in_b: Vec<(DVec3, DVec3)> = dirs.iter().map(|d| (rt * *d, (rt * *d).abs())).collect();
            let in_a: Vec<(DVec3, DVec3)> = dirs.iter().map(|d| (r * *d, (r * *d).abs())).collect();
            let (ka, kb) = (&a.volumes.kdops, &b.volumes.kdops);
            // The k-DOP `k` (own frame) against the box [lo, hi] of the other node, whose
            // frame maps to this one by `shift` and directions `dv` (direction in the box's
            // frame, its absolute value).
            let slabs = |k: &[f64; 18], lo: DVec3, hi: DVec3, dv: &[(DVec3, DVec3)], shift: Slabs9| {
                let (c, e) = ((lo + hi) * 0.5, (hi - lo) * 0.5);
                (0..9).all(|d| {
                    let (m, rad) = (dv[d].0.dot(c) + shift[d], dv[d].1.dot(e));
                    m - rad <= k[9 + d] && m + rad >= k[d]
                })
            };
            let (ta, tb) = (rel.translation, back.translation);
            let sa: Slabs9 = std::array::from_fn(|d| dirs[d].dot(ta));
            let sb: Slabs9 = std::array::from_fn(|d| dirs[d].dot(tb));
            descend(
                a,
                b,
                &to_a,
                |i, j| {
                    let (na, nb) = (&a.nodes[i], &b.nodes[j]);
                    slabs(&ka[i], nb.lo, nb.hi, &in_b, sa) && slabs(&kb[j], na.lo, na.hi, &in_a, sb)
                },
                f,
            )
        }
        _ => descend(a, b, &to_a, boxes, f),
    }
}

type Slabs9 = [f64; 9];

/// The simultaneous descent of [`leaf_pairs`], keeping node pairs that `keep(i, j)` passes.
#[inline(always)]
fn descend(
    a: &TriMesh,
    b: &TriMesh,
    to_a: &Mover,
    keep: impl Fn(usize, usize) -> bool,
    mut f: impl FnMut(usize, &[DVec3; 3], usize, &[DVec3; 3]) -> bool,
) -> bool {
    let mut stack = vec![(0usize, 0usize)];
    while let Some((i, j)) = stack.pop() {
        let (na, nb) = (a.nodes[i], b.nodes[j]);
        if !keep(i, j) {
            continue;
        }
        match (na.count > 0, nb.count > 0) {
            (true, true) => {
                // Each of b's triangles moved once into a's frame.
                let (sa, sb) = (na.start as usize, nb.start as usize);
                let ta = &a.corners[sa..sa + na.count as usize];
                for (jb, tb) in b.corners[sb..sb + nb.count as usize].iter().enumerate() {
                    let vb = tb.map(|p| to_a.point(p));
                    for (ia, va) in ta.iter().enumerate() {
                        if f(sa + ia, va, sb + jb, &vb) {
                            return true;
                        }
                    }
                }
            }
            // Descend the larger node (or the inner one).
            (false, true) => stack.extend([(na.start as usize, j), (na.start as usize + 1, j)]),
            (true, false) => stack.extend([(i, nb.start as usize), (i, nb.start as usize + 1)]),
            (false, false) => {
                if area(na.lo, na.hi) >= area(nb.lo, nb.hi) {
                    stack.extend([(na.start as usize, j), (na.start as usize + 1, j)]);
                } else {
                    stack.extend([(i, nb.start as usize), (i, nb.start as usize + 1)]);
                }
            }
        }
    }
    false
}

/// Two meshes.
pub(crate) fn mesh_mesh(a: &TriMesh, pa: &Pose, b: &TriMesh, pb: &Pose) -> bool {
    let rel = pa.inv_mul(pb); // b's frame in a's
    let eps = 1e-12 * (1.0 + (a.nodes[0].hi - a.nodes[0].lo).max_element());
    if leaf_pairs(a, b, &rel, |_, va, _, vb| tri_tri(va, vb, eps)) {
        return true;
    }
    // No surfaces cross: one may still lie inside the other.
    (a.solid && a.contains_point(rel.transform_point(b.vertices[b.triangles[0][0] as usize])))
        || (b.solid && b.contains_point(rel.inv_mul_point(a.vertices[a.triangles[0][0] as usize])))
}

fn box_gap(alo: DVec3, ahi: DVec3, blo: DVec3, bhi: DVec3) -> f64 {
    let d = (blo - ahi).max(alo - bhi).max(DVec3::ZERO);
    d.length()
}

/// Mesh–convex distance: branch and bound over the tree, nearer boxes first, pruned by the
/// gap between boxes; GJK on candidate triangles. 0 when they touch (or, solid, contain).
pub(crate) fn mesh_convex_distance(m: &TriMesh, pm: &Pose, s: &Shape, ps: &Pose) -> f64 {
    if mesh_convex(m, pm, s, ps) {
        return 0.0;
    }
    nearest_to_convex(m, pm, s, ps).0
}

/// The least triangle–shape distance and the leaf position of that triangle (no solid
/// containment, no early exit on contact).
pub(crate) fn nearest_to_convex(m: &TriMesh, pm: &Pose, s: &Shape, ps: &Pose) -> (f64, usize) {
    let rel = pm.inv_mul(ps);
    let (lo, hi) = box_in(pm, s, ps);
    let support_s = |d: DVec3| rel.transform_point(s.local_support(rel.rotation.conjugate() * d));
    let (mut best, mut arg) = (f64::INFINITY, 0);
    let mut stack = vec![0usize];
    while let Some(i) = stack.pop() {
        let n = m.nodes[i];
        if box_gap(n.lo, n.hi, lo, hi) >= best {
            continue;
        }
        if n.count > 0 {
            let st = n.start as usize;
            for (k, v) in m.corners[st..st + n.count as usize].iter().enumerate() {
                let d = gjk_distance(|d| tri_support(v, d), support_s, v[0] - rel.translation);
                if d < best {
                    (best, arg) = (d, st + k);
                }
            }
        } else {
            let (l, r) = (m.nodes[n.start as usize], m.nodes[n.start as usize + 1]);
            let (gl, gr) = (box_gap(l.lo, l.hi, lo, hi), box_gap(r.lo, r.hi, lo, hi));
            // Nearer child last, so it is popped first.
            if gl <= gr {
                stack.push(n.start as usize + 1);
                stack.push(n.start as usize);
            } else {
                stack.push(n.start as usize);
                stack.push(n.start as usize + 1);
            }
        }
    }
    (best, arg)
}

/// Mesh–mesh distance: both trees descended, pairs pruned by their boxes' gap (b's boxes in
/// a's frame, so a lower bound); GJK on triangle pairs.
pub(crate) fn mesh_mesh_distance(a: &TriMesh, pa: &Pose, b: &TriMesh, pb: &Pose) -> f64 {
    if mesh_mesh(a, pa, b, pb) {
        return 0.0;
    }
    nearest_pair(a, b, &pa.inv_mul(pb)).0
}

/// The least triangle–triangle distance between `a` and `b` (at `rel` in a's frame) and the
/// leaf positions of that pair.
pub(crate) fn nearest_pair(a: &TriMesh, b: &TriMesh, rel: &Pose) -> (f64, usize, usize) {
    let r = glam::DMat3::from_quat(rel.rotation);
    let (to_a, to_b) = (Mover::new(rel, &r), Mover::new(&rel.inv_mul(&Pose::IDENTITY), &r.transpose()));
    let (oa, ob) = (a.obbs(), b.obbs());
    // Lower bounds: each AABB re-boxed in the other's frame, and the oriented boxes'
    // separating-axis gap (b's box moved into a's frame); the largest is kept.
    let gap = |i: usize, j: usize| {
        let (na, nb) = (&a.nodes[i], &b.nodes[j]);
        let (lo, hi) = to_a.boxed(nb.lo, nb.hi);
        let (lo2, hi2) = to_b.boxed(na.lo, na.hi);
        let g = box_gap(na.lo, na.hi, lo, hi).max(box_gap(nb.lo, nb.hi, lo2, hi2));
        let (x, y) = (&oa[i], &ob[j]);
        g.max(x.gap(to_a.point(y.c), &(r * y.axes), y.e))
    };
    let (mut best, mut arg) = (f64::INFINITY, (0, 0));
    // Depth first, the nearer child pair popped first, so a good bound comes early.
    let mut stack = vec![(0usize, 0usize, 0.0f64)];
    while let Some((i, j, g)) = stack.pop() {
        if g >= best {
            continue;
        }
        let (na, nb) = (a.nodes[i], b.nodes[j]);
        match (na.count > 0, nb.count > 0) {
            (true, true) => {
                let (sa, sb) = (na.start as usize, nb.start as usize);
                let ta = &a.corners[sa..sa + na.count as usize];
                for (jb, tb) in b.corners[sb..sb + nb.count as usize].iter().enumerate() {
                    let vb = tb.map(|p| to_a.point(p));
                    let (cb, rb) = b.balls[sb + jb];
                    let cb = to_a.point(cb);
                    for (ia, va) in ta.iter().enumerate() {
                        let (ca, ra) = a.balls[sa + ia];
                        let u = cb - ca;
                        let len = u.length();
                        if len - ra - rb >= best {
                            continue;
                        }
                        // The gap of the two triangles' shadows on the line of their centres
                        // is a lower bound too, and tighter than the balls' for flat pairs.
                        let hi_a = va[0].dot(u).max(va[1].dot(u)).max(va[2].dot(u));
                        let lo_b = vb[0].dot(u).min(vb[1].dot(u)).min(vb[2].dot(u));
                        if lo_b - hi_a > best * len {
                            continue;
                        }
                        if let Some(d2) = tri_tri_distance_sq(va, &vb, best) {
                            (best, arg) = (d2.sqrt(), (sa + ia, sb + jb));
                        }
                    }
                }
            }
            _ => {
                let split_a = nb.count > 0 || (na.count == 0 && area(na.lo, na.hi) >= area(nb.lo, nb.hi));
                let (c1, c2) = if split_a {
                    let c = na.start as usize;
                    ((c, j), (c + 1, j))
                } else {
                    let c = nb.start as usize;
                    ((i, c), (i, c + 1))
                };
                let (g1, g2) = (gap(c1.0, c1.1), gap(c2.0, c2.1));
                let (near, far) = if g1 <= g2 { ((c1, g1), (c2, g2)) } else { ((c2, g2), (c1, g1)) };
                if far.1 < best {
                    stack.push((far.0 .0, far.0 .1, far.1));
                }
                if near.1 < best {
                    stack.push((near.0 .0, near.0 .1, near.1));
                }
            }
        }
    }
    (best, arg.0, arg.1)
}

// ───────────────────────────── generated meshes ─────────────────────────────

/// A closed icosphere of `radius`, `subdivisions` times refined (20·4^s triangles).
pub fn icosphere(radius: f64, subdivisions: u32) -> Result<TriMesh> {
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

// ───────────────────────────── loading ─────────────────────────────

fn file_err(origin: &str, line: usize, why: impl std::fmt::Display) -> Error {
    Error::invalid(format!("mesh file {origin}"), format!("line {line}"), why.to_string())
}

/// Loads an STL (binary or ASCII) or OBJ file by its extension.
pub fn load_mesh(path: impl AsRef<std::path::Path>) -> Result<TriMesh> {
    let path = path.as_ref();
    let origin = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| Error::invalid("mesh file", &origin, e.to_string()))?;
    match path.extension().and_then(|e| e.to_str()).map(|e| e.to_ascii_lowercase()).as_deref() {
        Some("stl") => parse_stl(&bytes, &origin),
        Some("obj") => parse_obj(std::str::from_utf8(&bytes).map_err(|e| file_err(&origin, 1, e))?, &origin),
        _ => Err(Error::invalid("mesh file", &origin, "expected a .stl or .obj file")),
    }
}

/// Parses STL bytes: binary (80-byte header, count, 50 bytes a triangle) or ASCII
/// (`solid … facet … vertex x y z … endsolid`). Vertices are not merged.
pub fn parse_stl(bytes: &[u8], origin: &str) -> Result<TriMesh> {
    let ascii = bytes.starts_with(b"solid") && {
        let n = if bytes.len() >= 84 {
            u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize
        } else {
            0
        };
        bytes.len() != 84 + 50 * n
    };
    let mut v = vec![];
    if ascii {
        let text = std::str::from_utf8(bytes).map_err(|e| file_err(origin, 1, e))?;
        let mut in_facet = 0;
        for (i, line) in text.lines().enumerate() {
            let mut w = line.split_whitespace();
            match w.next() {
                Some("vertex") => {
                    let c: Vec<f64> = w
                        .map(|s| s.parse::<f64>())
                        .collect::<std::result::Result<_, _>>()
                        .map_err(|e| file_err(origin, i + 1, format!("bad vertex: {e}")))?;
                    if c.len() != 3 || c.iter().any(|x| !x.is_finite()) {
                        return Err(file_err(origin, i + 1, "a vertex needs 3 finite numbers"));
                    }
                    v.push([c[0], c[1], c[2]]);
                    in_facet += 1;
                }
                Some("endfacet") => {
                    if in_facet != 3 {
                        return Err(file_err(
                            origin,
                            i + 1,
                            format!("a facet needs 3 vertices (got {in_facet})"),
                        ));
                    }
                    in_facet = 0;
                }
                Some("solid" | "facet" | "outer" | "endloop" | "endsolid") | None => {}
                Some(other) => return Err(file_err(origin, i + 1, format!("unexpected '{other}'"))),
            }
        }
        if in_facet != 0 {
            return Err(file_err(origin, text.lines().count(), "the last facet is not closed"));
        }
    } else {
        if bytes.len() < 84 {
            return Err(file_err(
                origin,
                1,
                format!("a binary STL needs an 84-byte header (got {} bytes)", bytes.len()),
            ));
        }
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() < 84 + 50 * n {
            return Err(file_err(
                origin,
                1,
                format!("{n} triangles need {} bytes (got {})", 84 + 50 * n, bytes.len()),
            ));
        }
        for t in 0..n {
            let base = 84 + 50 * t + 12;
            for k in 0..3 {
                let f = |o: usize| {
                    let b = &bytes[base + 12 * k + 4 * o..base + 12 * k + 4 * o + 4];
                    f32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f64
                };
                let p = [f(0), f(1), f(2)];
                if p.iter().any(|x| !x.is_finite()) {
                    return Err(file_err(origin, 1, format!("triangle {t} has a non-finite vertex")));
                }
                v.push(p);
            }
        }
    }
    let tris = (0..v.len() as u32 / 3).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    TriMesh::new(v, tris).map_err(|e| file_err(origin, 1, e))
}

/// Parses OBJ text: `v x y z` and `f a b c …` (1-based or negative indices, `a/t/n` forms;
/// polygons are fanned into triangles); other statements are ignored.
pub fn parse_obj(text: &str, origin: &str) -> Result<TriMesh> {
    let (mut v, mut f) = (vec![], vec![]);
    for (i, line) in text.lines().enumerate() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("v") => {
                let c: Vec<f64> = w
                    .take(3)
                    .map(|s| s.parse::<f64>())
                    .collect::<std::result::Result<_, _>>()
                    .map_err(|e| file_err(origin, i + 1, format!("bad vertex: {e}")))?;
                if c.len() != 3 || c.iter().any(|x| !x.is_finite()) {
                    return Err(file_err(origin, i + 1, "a vertex needs 3 finite numbers"));
                }
                v.push([c[0], c[1], c[2]]);
            }
            Some("f") => {
                let mut idx = vec![];
                for s in w {
                    let k: i64 = s
                        .split('/')
                        .next()
                        .unwrap_or("")
                        .parse()
                        .map_err(|_| file_err(origin, i + 1, format!("bad face index '{s}'")))?;
                    let k = if k < 0 { v.len() as i64 + k } else { k - 1 };
                    if k < 0 || k >= v.len() as i64 {
                        return Err(file_err(
                            origin,
                            i + 1,
                            format!("face index {s} refers to no vertex (have {})", v.len()),
                        ));
                    }
                    idx.push(k as u32);
                }
                if idx.len() < 3 {
                    return Err(file_err(origin, i + 1, "a face needs at least 3 vertices"));
                }
                for k in 1..idx.len() - 1 {
                    f.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
            _ => {}
        }
    }
    TriMesh::new(v, f).map_err(|e| file_err(origin, text.lines().count(), e))
}
