//! COLLADA (`.dae`) meshes, read as Assimp reads them for OMPL.app: the scene graph from the
//! `<scene>`'s visual scene down (nodes with `matrix` / `translate` / `rotate` / `scale`,
//! nested `<node>`s, `<instance_node>` into `<library_nodes>`, `<instance_geometry>`; a
//! geometry instanced twice is placed twice, one never instanced is left out), the
//! `<asset>`'s `<unit meter>` and `<up_axis>` applied at the root (Assimp turns `Z_UP` and
//! `X_UP` files to Y up: `(x, y, z) → (x, z, −y)` and `(−y, x, z)`), every geometry merged
//! into one triangle soup, polygons (`polylist`, `polygons`, `trifans`, `tristrips`)
//! triangulated (ear clipping in the polygon's plane, a fan where that fails), `lines`
//! kept as vertices only.
//!
//! Besides the triangles, [`read`] gives what OMPL.app derives from the file: the mean of the
//! vertices Assimp keeps (one per distinct position + normal + other attributes in each
//! primitive element, after its `JoinIdenticalVertices`; face normals where the file has
//! none; line vertices included), which is where OMPL.app puts a robot's reference frame,
//! and their bounding box, which is OMPL.app's inferred workspace.
//!
//! Parsed with `roxmltree` (mesh-loader's COLLADA reader was evaluated: it ignores
//! `<instance_node>` and `<up_axis>`, places a geometry instanced twice once, and can
//! panic on bad indices). Cost: O(file size + instanced corners); a file whose instances
//! expand past [`MAX_CORNERS`] corners or [`MAX_NODES`] nodes, or nest deeper than
//! [`MAX_DEPTH`], is an error.

use crate::{Error, Result};
use roxmltree::{Document, Node};
use std::collections::HashMap;

/// The most triangle corners (and line vertices) one file may expand to: 60 million.
pub const MAX_CORNERS: usize = 60_000_000;
/// The deepest nesting of nodes (and `<instance_node>`s) followed.
pub const MAX_DEPTH: usize = 64;
/// The most nodes a scene may expand to (instanced nodes counted each time they are placed).
pub const MAX_NODES: usize = 1_000_000;

/// A COLLADA file's geometry, in the file's frame after unit scale and up axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Collada {
    /// Triangle corners (three a triangle, not merged).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles, indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
    /// The mean of Assimp's joined vertices (OMPL.app's `getRobotCenter`).
    pub center: [f64; 3],
    /// The bounding box of those vertices (OMPL.app's inferred environment bounds).
    pub lower: [f64; 3],
    /// Upper corner of that box.
    pub upper: [f64; 3],
}

type M4 = [[f64; 4]; 4];
const IDENTITY: M4 = [[1., 0., 0., 0.], [0., 1., 0., 0.], [0., 0., 1., 0.], [0., 0., 0., 1.]];

fn mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for (i, row) in c.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn apply(m: &M4, p: [f64; 3]) -> [f64; 3] {
    let r = |i: usize| m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
    [r(0), r(1), r(2)]
}

/// One geometry's primitives in its own frame, parsed once however often it is instanced.
#[derive(Default)]
struct Geom {
    corners: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    /// Assimp's joined vertices (positions), for the centre and the bounds.
    joined: Vec<[f64; 3]>,
}

struct Reader<'a, 'i> {
    origin: &'a str,
    doc: &'a Document<'i>,
    ids: HashMap<&'a str, Node<'a, 'i>>,
    geoms: HashMap<&'a str, Geom>,
    out: Collada,
    sum: [f64; 3],
    count: usize,
    visits: usize,
}

fn name<'a>(n: &Node<'a, '_>) -> &'a str {
    n.tag_name().name()
}

fn children<'a, 'i>(n: Node<'a, 'i>, tag: &'static str) -> impl Iterator<Item = Node<'a, 'i>> {
    n.children().filter(move |c| c.is_element() && name(c) == tag)
}

fn child<'a, 'i>(n: Node<'a, 'i>, tag: &'static str) -> Option<Node<'a, 'i>> {
    children(n, tag).next()
}

impl<'a, 'i> Reader<'a, 'i> {
    fn err(&self, n: Node, why: impl std::fmt::Display) -> Error {
        let line = self.doc.text_pos_at(n.range().start).row;
        Error::invalid(
            format!("mesh file {}", self.origin),
            format!("line {line} <{}>", name(&n)),
            why.to_string(),
        )
    }

    fn numbers(&self, n: Node) -> Result<Vec<f64>> {
        let text = n.text().unwrap_or("");
        let mut v = Vec::with_capacity(text.len() / 4);
        for s in text.split_ascii_whitespace() {
            let x: f64 = s.parse().map_err(|_| self.err(n, format!("'{s}' is not a number")))?;
            if !x.is_finite() {
                return Err(self.err(n, format!("{s} is not finite")));
            }
            v.push(x);
        }
        Ok(v)
    }

    fn indices(&self, n: Node) -> Result<Vec<usize>> {
        n.text()
            .unwrap_or("")
            .split_ascii_whitespace()
            .map(|s| s.parse::<usize>().map_err(|_| self.err(n, format!("'{s}' is not an index"))))
            .collect()
    }

    fn target(&self, n: Node<'a, 'i>, attr: &str) -> Result<Node<'a, 'i>> {
        let url = n.attribute(attr).ok_or_else(|| self.err(n, format!("needs a {attr} attribute")))?;
        let id = url
            .strip_prefix('#')
            .ok_or_else(|| self.err(n, format!("{attr} '{url}' is not a reference into this file (#id)")))?;
        self.ids.get(id).copied().ok_or_else(|| self.err(n, format!("{attr} '{url}' names no element")))
    }

    /// A `<source>`'s values as tuples of `width` (from its accessor's stride and offset).
    fn source(&self, n: Node<'a, 'i>) -> Result<Vec<Vec<f64>>> {
        if name(&n) != "source" {
            return Err(self.err(n, "an input's source must be a <source>"));
        }
        let arr = child(n, "float_array").ok_or_else(|| self.err(n, "needs a <float_array>"))?;
        let values = self.numbers(arr)?;
        let acc = child(n, "technique_common")
            .and_then(|t| child(t, "accessor"))
            .ok_or_else(|| self.err(n, "needs a <technique_common><accessor>"))?;
        let attr = |k: &str, d: usize| -> Result<usize> {
            acc.attribute(k)
                .map(|s| s.parse::<usize>().map_err(|_| self.err(acc, format!("{k} '{s}' is not a count"))))
                .unwrap_or(Ok(d))
        };
        let (stride, offset) = (attr("stride", 1)?.max(1), attr("offset", 0)?);
        let params = match children(acc, "param").count() {
            0 => stride,
            n => n.min(stride),
        };
        let count = attr("count", values.len().saturating_sub(offset) / stride)?;
        if offset + count.saturating_mul(stride) > values.len() || count > values.len() {
            return Err(
                self.err(acc, format!("{count} × {stride} values do not fit the array of {}", values.len()))
            );
        }
        Ok((0..count).map(|i| values[offset + i * stride..][..params].to_vec()).collect())
    }

    /// The geometry `g`, parsed (cached by id).
    fn geometry(&mut self, g: Node<'a, 'i>) -> Result<&Geom> {
        let id = g.attribute("id").unwrap_or("");
        if !self.geoms.contains_key(id) {
            let geom = self.parse_geometry(g)?;
            self.geoms.insert(id, geom);
        }
        Ok(&self.geoms[id])
    }

    fn parse_geometry(&self, g: Node<'a, 'i>) -> Result<Geom> {
        if name(&g) != "geometry" {
            return Err(self.err(g, "instance_geometry must name a <geometry>"));
        }
        let Some(mesh) = child(g, "mesh") else {
            let kind = g.children().find(|c| c.is_element() && name(c) != "asset" && name(c) != "extra");
            return Err(self.err(
                g,
                format!("only <mesh> geometry is read (found {})", kind.map_or("nothing", |k| name(&k))),
            ));
        };
        let mut geom = Geom::default();
        for prim in mesh.children().filter(|c| c.is_element()) {
            let kind = name(&prim);
            if !matches!(
                kind,
                "triangles" | "polylist" | "polygons" | "trifans" | "tristrips" | "lines" | "linestrips"
            ) {
                continue;
            }
            self.primitive(prim, kind, &mut geom)?;
        }
        Ok(geom)
    }

    /// One primitive element: its corners, its triangles, its joined vertices.
    fn primitive(&self, prim: Node<'a, 'i>, kind: &str, geom: &mut Geom) -> Result<()> {
        // The inputs: (offset, values), VERTEX expanded to its <vertices>' inputs; position
        // is (offset, index into `inputs`) of POSITION.
        let mut inputs: Vec<(usize, Vec<Vec<f64>>)> = vec![];
        let mut position = None;
        let mut stride = 1;
        for inp in children(prim, "input") {
            let off: usize = inp
                .attribute("offset")
                .unwrap_or("0")
                .parse()
                .ok()
                .filter(|&o: &usize| o < 256)
                .ok_or_else(|| self.err(inp, "offset must be a count below 256"))?;
            stride = stride.max(off + 1);
            let src = self.target(inp, "source")?;
            if inp.attribute("semantic") == Some("VERTEX") {
                if name(&src) != "vertices" {
                    return Err(self.err(inp, "a VERTEX input must name a <vertices>"));
                }
                for vi in children(src, "input") {
                    let vs = self.source(self.target(vi, "source")?)?;
                    if vi.attribute("semantic") == Some("POSITION") {
                        if vs.iter().any(|t| t.len() < 3) {
                            return Err(self.err(vi, "positions need 3 values each"));
                        }
                        position = Some(inputs.len());
                    }
                    inputs.push((off, vs));
                }
            } else {
                inputs.push((off, self.source(src)?));
            }
        }
        let pos = position.ok_or_else(|| self.err(prim, "needs a VERTEX input with a POSITION"))?;
        let has_normal = children(prim, "input").any(|i| i.attribute("semantic") == Some("NORMAL"))
            || children(prim, "input").any(|i| {
                i.attribute("semantic") == Some("VERTEX")
                    && self.target(i, "source").is_ok_and(|v| {
                        children(v, "input").any(|vi| vi.attribute("semantic") == Some("NORMAL"))
                    })
            });
        // Groups of corners: one a polygon / strip / fan / line list.
        let ps: Vec<Node> = children(prim, "p").collect();
        let mut groups: Vec<Vec<usize>> = vec![];
        let tuples = |n: Node| -> Result<Vec<usize>> {
            let p = self.indices(n)?;
            if p.len() % stride != 0 {
                return Err(self.err(n, format!("{} indices are not whole tuples of {stride}", p.len())));
            }
            Ok(p)
        };
        let mut all = vec![];
        match kind {
            "polylist" => {
                let vc = match child(prim, "vcount") {
                    Some(v) => self.indices(v)?,
                    None => return Err(self.err(prim, "a <polylist> needs a <vcount>")),
                };
                let p = match ps.first() {
                    Some(&n) => tuples(n)?,
                    None => vec![],
                };
                let total: usize = vc.iter().try_fold(0usize, |a, &b| a.checked_add(b)).unwrap_or(usize::MAX);
                if total.checked_mul(stride) != Some(p.len()) {
                    return Err(self.err(
                        prim,
                        format!("vcount sums to {total} corners, <p> holds {}", p.len() / stride),
                    ));
                }
                let mut at = 0;
                for &n in &vc {
                    groups.push((at..at + n).collect());
                    at += n;
                }
                all = p;
            }
            "triangles" | "lines" => {
                let k = if kind == "triangles" { 3 } else { 2 };
                for &n in &ps {
                    let base = all.len() / stride;
                    let p = tuples(n)?;
                    let m = p.len() / stride;
                    if m % k != 0 {
                        return Err(self.err(n, format!("{m} corners are not whole {kind} of {k}")));
                    }
                    all.extend(p);
                    for g in 0..m / k {
                        groups.push((base + g * k..base + (g + 1) * k).collect());
                    }
                }
            }
            _ => {
                for &n in &ps {
                    let base = all.len() / stride;
                    let p = tuples(n)?;
                    groups.push((base..base + p.len() / stride).collect());
                    all.extend(p);
                }
            }
        }
        let corners = all.len() / stride;
        if geom.corners.len() + corners > MAX_CORNERS {
            return Err(self.err(prim, format!("more than {MAX_CORNERS} corners")));
        }
        // Each corner's values, checked.
        for c in 0..corners {
            for (off, vs) in &inputs {
                let i = all[c * stride + off];
                if i >= vs.len() {
                    return Err(
                        self.err(prim, format!("index {i} is past the {} values of its source", vs.len()))
                    );
                }
            }
        }
        let (poff, pvs) = &inputs[pos];
        let points: Vec<[f64; 3]> = (0..corners)
            .map(|c| {
                let v = &pvs[all[c * stride + poff]];
                [v[0], v[1], v[2]]
            })
            .collect();
        // Assimp's vertices: one a corner, faces triangulated, face normals where none are
        // given, then those equal in every attribute joined.
        let mut keyed: Vec<(usize, Option<[f32; 3]>)> = vec![];
        let lines = matches!(kind, "lines" | "linestrips");
        for g in &groups {
            if lines || g.len() < 3 {
                // Lines (and polygons of fewer than 3 corners, Assimp's lines and points)
                // place vertices, not triangles.
                keyed.extend(g.iter().map(|&c| (c, None)));
                continue;
            }
            let tris: Vec<[usize; 3]> = match kind {
                "tristrips" => (0..g.len() - 2)
                    .map(|k| if k % 2 == 0 { [g[k], g[k + 1], g[k + 2]] } else { [g[k + 1], g[k], g[k + 2]] })
                    .collect(),
                "trifans" => (1..g.len() - 1).map(|k| [g[0], g[k], g[k + 1]]).collect(),
                _ => triangulate(&g.iter().map(|&c| points[c]).collect::<Vec<_>>())
                    .into_iter()
                    .map(|[a, b, c]| [g[a], g[b], g[c]])
                    .collect(),
            };
            for t in tris {
                let n = (!has_normal).then(|| face_normal(&points, t));
                keyed.extend(t.iter().map(|&c| (c, n)));
                let k = geom.corners.len() as u32;
                geom.triangles.push([k, k + 1, k + 2]);
                geom.corners.extend(t.iter().map(|&c| points[c]));
            }
        }
        // JoinIdenticalVertices: positions within 1e-4 of the element's bounding box
        // diagonal, other attributes within 1e-5.
        let (lo, hi) = bbox(points.iter().copied());
        let eps = ((0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt() * 1e-4).max(1e-300);
        let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
        let mut kept: Vec<usize> = vec![];
        let same = |a: &(usize, Option<[f32; 3]>), b: &(usize, Option<[f32; 3]>)| -> bool {
            let (pa, pb) = (points[a.0], points[b.0]);
            if (0..3).map(|i| (pa[i] - pb[i]).powi(2)).sum::<f64>() > eps * eps {
                return false;
            }
            let close =
                |x: &[f64], y: &[f64]| x.iter().zip(y).map(|(p, q)| (p - q).powi(2)).sum::<f64>() <= 1e-10;
            let attrs = inputs.iter().enumerate().filter(|(i, _)| *i != pos).all(|(_, inp)| {
                let (x, y) = (&inp.1[all[a.0 * stride + inp.0]], &inp.1[all[b.0 * stride + inp.0]]);
                close(x, y)
            });
            attrs
                && match (a.1, b.1) {
                    (Some(x), Some(y)) => close(&x.map(f64::from), &y.map(f64::from)),
                    (None, None) => true,
                    _ => false,
                }
        };
        for (k, key) in keyed.iter().enumerate() {
            let p = points[key.0];
            let cell = p.map(|x| (x / eps).floor() as i64);
            let mut found = false;
            'search: for dx in -1..=1 {
                for dy in -1..=1 {
                    for dz in -1..=1 {
                        if let Some(list) = grid.get(&[cell[0] + dx, cell[1] + dy, cell[2] + dz]) {
                            if list.iter().any(|&j| same(&keyed[j], key)) {
                                found = true;
                                break 'search;
                            }
                        }
                    }
                }
            }
            if !found {
                grid.entry(cell).or_default().push(k);
                kept.push(key.0);
            }
        }
        geom.joined.extend(kept.iter().map(|&c| points[c]));
        Ok(())
    }

    fn node(&mut self, n: Node<'a, 'i>, parent: &M4, depth: usize) -> Result<()> {
        if depth > MAX_DEPTH {
            return Err(self.err(n, format!("nodes nest deeper than {MAX_DEPTH} levels")));
        }
        self.visits += 1;
        if self.visits > MAX_NODES {
            return Err(self.err(n, format!("the scene expands to more than {MAX_NODES} nodes")));
        }
        let mut m = *parent;
        for c in n.children().filter(|c| c.is_element()) {
            let t = match name(&c) {
                "matrix" => {
                    let v = self.numbers(c)?;
                    if v.len() != 16 {
                        return Err(self.err(c, format!("a matrix needs 16 numbers (got {})", v.len())));
                    }
                    std::array::from_fn(|i| std::array::from_fn(|j| v[4 * i + j]))
                }
                "translate" => {
                    let v = self.numbers(c)?;
                    let [x, y, z] = v[..] else {
                        return Err(self.err(c, format!("translate needs 3 numbers (got {})", v.len())));
                    };
                    [[1., 0., 0., x], [0., 1., 0., y], [0., 0., 1., z], [0., 0., 0., 1.]]
                }
                "scale" => {
                    let v = self.numbers(c)?;
                    let [x, y, z] = v[..] else {
                        return Err(self.err(c, format!("scale needs 3 numbers (got {})", v.len())));
                    };
                    [[x, 0., 0., 0.], [0., y, 0., 0.], [0., 0., z, 0.], [0., 0., 0., 1.]]
                }
                "rotate" => {
                    let v = self.numbers(c)?;
                    let [x, y, z, deg] = v[..] else {
                        return Err(self.err(c, format!("rotate needs 4 numbers (got {})", v.len())));
                    };
                    rotation([x, y, z], deg.to_radians())
                }
                "lookat" | "skew" => {
                    return Err(
                        self.err(c, "this transform is not supported (matrix, translate, rotate, scale are)")
                    )
                }
                _ => continue,
            };
            m = mul(&m, &t);
        }
        for c in n.children().filter(|c| c.is_element()) {
            match name(&c) {
                "node" => self.node(c, &m, depth + 1)?,
                "instance_node" => {
                    let t = self.target(c, "url")?;
                    if name(&t) != "node" {
                        return Err(self.err(c, "instance_node must name a <node>"));
                    }
                    self.node(t, &m, depth + 1)?
                }
                "instance_geometry" => {
                    let g = self.target(c, "url")?;
                    self.geometry(g)?;
                    let geom = &self.geoms[g.attribute("id").unwrap_or("")];
                    if self.out.vertices.len() + geom.corners.len() > MAX_CORNERS {
                        return Err(self.err(c, format!("the instances expand past {MAX_CORNERS} corners")));
                    }
                    let base = self.out.vertices.len() as u32;
                    self.out.vertices.extend(geom.corners.iter().map(|&p| apply(&m, p)));
                    self.out.triangles.extend(geom.triangles.iter().map(|t| t.map(|k| k + base)));
                    for &p in &geom.joined {
                        let q = apply(&m, p);
                        for i in 0..3 {
                            self.sum[i] += q[i];
                            self.out.lower[i] = self.out.lower[i].min(q[i]);
                            self.out.upper[i] = self.out.upper[i].max(q[i]);
                        }
                        self.count += 1;
                    }
                }
                "instance_controller" => {
                    return Err(self.err(c, "skinned geometry (instance_controller) is not supported"))
                }
                _ => {}
            }
        }
        Ok(())
    }
}

fn rotation(axis: [f64; 3], a: f64) -> M4 {
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    if n == 0.0 {
        return IDENTITY;
    }
    let [x, y, z] = axis.map(|v| v / n);
    let (s, c) = a.sin_cos();
    let t = 1.0 - c;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0.],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0.],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0.],
        [0., 0., 0., 1.],
    ]
}

fn bbox(points: impl Iterator<Item = [f64; 3]>) -> ([f64; 3], [f64; 3]) {
    points.fold(([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]), |(lo, hi), p| {
        (std::array::from_fn(|i| lo[i].min(p[i])), std::array::from_fn(|i| hi[i].max(p[i])))
    })
}

/// Assimp's face normal (single precision, as it computes it): (b − a) × (c − a), normalised.
fn face_normal(p: &[[f64; 3]], t: [usize; 3]) -> [f32; 3] {
    let f = |i: usize| p[t[i]].map(|x| x as f32);
    let (a, b, c) = (f(0), f(1), f(2));
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if l > 0.0 {
        n.map(|x| x / l)
    } else {
        n
    }
}

/// Triangles of a polygon (corner indices): ear clipping in the plane of its Newell normal,
/// a fan where the polygon is not simple enough for that.
pub(crate) fn triangulate(p: &[[f64; 3]]) -> Vec<[usize; 3]> {
    let n = p.len();
    let fan = || (1..n.saturating_sub(1)).map(|k| [0, k, k + 1]).collect::<Vec<_>>();
    if n <= 3 {
        return fan();
    }
    let mut nn = [0.0; 3];
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        nn[0] += (a[1] - b[1]) * (a[2] + b[2]);
        nn[1] += (a[2] - b[2]) * (a[0] + b[0]);
        nn[2] += (a[0] - b[0]) * (a[1] + b[1]);
    }
    // Project onto the plane of the two other axes than the normal's largest.
    let ax = (0..3).max_by(|&i, &j| nn[i].abs().total_cmp(&nn[j].abs())).unwrap_or(2);
    let (u, v) = ((ax + 1) % 3, (ax + 2) % 3);
    let sign = if nn[ax] >= 0.0 { 1.0 } else { -1.0 };
    let q: Vec<[f64; 2]> = p.iter().map(|x| [x[u], x[v]]).collect();
    let cross =
        |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    let mut idx: Vec<usize> = (0..n).collect();
    let mut out = Vec::with_capacity(n - 2);
    let mut guard = 0;
    while idx.len() > 3 {
        let m = idx.len();
        let mut clipped = false;
        for k in 0..m {
            let (a, b, c) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            if sign * cross(q[a], q[b], q[c]) <= 0.0 {
                continue;
            }
            let inside = idx.iter().any(|&o| {
                o != a && o != b && o != c && {
                    let (d1, d2, d3) =
                        (cross(q[a], q[b], q[o]), cross(q[b], q[c], q[o]), cross(q[c], q[a], q[o]));
                    sign * d1 >= 0.0 && sign * d2 >= 0.0 && sign * d3 >= 0.0
                }
            });
            if !inside {
                out.push([a, b, c]);
                idx.remove(k);
                clipped = true;
                break;
            }
        }
        guard += 1;
        if !clipped || guard > n {
            return fan();
        }
    }
    out.push([idx[0], idx[1], idx[2]]);
    out
}

/// Reads COLLADA text (`origin` names it in errors).
pub fn read(text: &str, origin: &str) -> Result<Collada> {
    let opts = roxmltree::ParsingOptions { allow_dtd: false, ..Default::default() };
    let doc = Document::parse_with_options(text, opts).map_err(|e| {
        Error::invalid(
            format!("mesh file {origin}"),
            format!("line {}", e.pos().row),
            format!("not XML: {e}"),
        )
    })?;
    let root = doc.root_element();
    let mut r = Reader {
        origin,
        doc: &doc,
        ids: HashMap::new(),
        geoms: HashMap::new(),
        out: Collada {
            vertices: vec![],
            triangles: vec![],
            center: [0.0; 3],
            lower: [f64::INFINITY; 3],
            upper: [f64::NEG_INFINITY; 3],
        },
        sum: [0.0; 3],
        count: 0,
        visits: 0,
    };
    if name(&root) != "COLLADA" {
        return Err(r.err(root, "is not a COLLADA document (the root element is not <COLLADA>)"));
    }
    for n in doc.descendants().filter(|n| n.is_element()) {
        if let Some(id) = n.attribute("id") {
            r.ids.entry(id).or_insert(n);
        }
    }
    // The root transform: unit scale, then the up axis turned to Y (Assimp's ColladaLoader).
    let asset = child(root, "asset");
    let unit = match asset.and_then(|a| child(a, "unit")).and_then(|u| u.attribute("meter").map(|m| (u, m))) {
        Some((u, m)) => match m.trim().parse::<f64>() {
            Ok(k) if k > 0.0 && k.is_finite() => k,
            _ => return Err(r.err(u, format!("meter '{m}' must be a finite number > 0"))),
        },
        None => 1.0,
    };
    let up = asset.and_then(|a| child(a, "up_axis"));
    let turn: M4 = match up.and_then(|u| u.text()).map(str::trim) {
        None | Some("Y_UP") => IDENTITY,
        Some("Z_UP") => [[1., 0., 0., 0.], [0., 0., 1., 0.], [0., -1., 0., 0.], [0., 0., 0., 1.]],
        Some("X_UP") => [[0., -1., 0., 0.], [1., 0., 0., 0.], [0., 0., 1., 0.], [0., 0., 0., 1.]],
        Some(other) => {
            return Err(r.err(up.unwrap_or(root), format!("up_axis '{other}' is not X_UP, Y_UP or Z_UP")))
        }
    };
    let scale = [[unit, 0., 0., 0.], [0., unit, 0., 0.], [0., 0., unit, 0.], [0., 0., 0., 1.]];
    let top = mul(&scale, &turn);
    let scene = match child(root, "scene").and_then(|s| child(s, "instance_visual_scene")) {
        Some(ivs) => r.target(ivs, "url")?,
        None => child(root, "library_visual_scenes")
            .and_then(|l| child(l, "visual_scene"))
            .ok_or_else(|| r.err(root, "has no visual scene: no geometry is placed"))?,
    };
    for n in children(scene, "node") {
        r.node(n, &top, 1)?;
    }
    if r.out.triangles.is_empty() {
        return Err(r.err(scene, "places no triangles"));
    }
    let k = r.count.max(1) as f64;
    r.out.center = r.sum.map(|s| s / k);
    Ok(r.out)
}

/// Parses COLLADA text into what `build` makes of its triangle corners and triangles.
pub fn parse<T>(
    text: &str,
    origin: &str,
    build: impl FnOnce(Vec<[f64; 3]>, Vec<[u32; 3]>) -> Result<T>,
) -> Result<T> {
    let c = read(text, origin)?;
    build(c.vertices, c.triangles)
        .map_err(|e| Error::invalid(format!("mesh file {origin}"), "triangles", e.to_string()))
}
