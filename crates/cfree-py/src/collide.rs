//! Collision from Python: shapes (primitives, hulls, prisms, triangles and meshes), poses
//! (4×4 matrices, 7-vectors or (position, quaternion)), detection, distance, contacts and
//! closest points, and the vectorised `World.is_free`.

use super::planar::{pose2_of, PyShape2D};
use crate::convert::{as_array, flat, value_err};
use cfree::collide::planar;
use cfree::collide::{Shape, TriMesh};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// A solid 3D primitive: made by `Sphere`, `Capsule` (axis z), `Cylinder` (axis z), `Box`,
/// `ConvexHull` or `Polygon` (a prism).
#[pyclass(subclass, name = "Shape", module = "cfree")]
#[derive(Clone)]
struct PyShape {
    inner: cfree::collide::Shape,
}

#[pymethods]
impl PyShape {
    /// `cfree.<class>(<arguments>)`: the Python class (`Box`, not the core's `Cuboid`) and
    /// its dimensions, or the vertex and triangle counts of a hull or mesh.
    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let args = match &slf.borrow().inner {
            Shape::Sphere { radius } => format!("{radius:?}"),
            Shape::Capsule { half_height, radius } | Shape::Cylinder { half_height, radius } => {
                format!("{half_height:?}, {radius:?}")
            }
            Shape::Cuboid { half_extents } => format!("{half_extents:?}"),
            Shape::ConvexHull(h) => format!("<{} vertices>", h.points().len()),
            Shape::Mesh(m) => format!(
                "<{} vertices, {} triangle{}{}>",
                m.vertices().len(),
                m.len(),
                if m.len() == 1 { "" } else { "s" },
                if m.is_solid() { ", solid" } else { "" }
            ),
        };
        Ok(format!("cfree.{}({args})", slf.get_type().name()?))
    }
}

/// A ball of the given radius.
#[pyclass(extends = PyShape, name = "Sphere", module = "cfree")]
struct PySphere;

#[pymethods]
impl PySphere {
    #[new]
    fn new(radius: f64) -> PyResult<(Self, PyShape)> {
        Ok((PySphere, PyShape { inner: cfree::collide::Shape::sphere(radius).map_err(value_err)? }))
    }
}

/// Points within `radius` of the segment (0, 0, ±half_height): a capsule along z.
#[pyclass(extends = PyShape, name = "Capsule", module = "cfree")]
struct PyCapsule;

#[pymethods]
impl PyCapsule {
    #[new]
    fn new(half_height: f64, radius: f64) -> PyResult<(Self, PyShape)> {
        Ok((
            PyCapsule,
            PyShape { inner: cfree::collide::Shape::capsule(half_height, radius).map_err(value_err)? },
        ))
    }
}

/// A solid cylinder of `radius` about the z axis, z ∈ [−half_height, half_height].
#[pyclass(extends = PyShape, name = "Cylinder", module = "cfree")]
struct PyCylinder;

#[pymethods]
impl PyCylinder {
    #[new]
    fn new(half_height: f64, radius: f64) -> PyResult<(Self, PyShape)> {
        Ok((
            PyCylinder,
            PyShape { inner: cfree::collide::Shape::cylinder(half_height, radius).map_err(value_err)? },
        ))
    }
}

/// The convex hull of an (n, 3) array of points (a convex polyhedron).
#[pyclass(extends = PyShape, name = "ConvexHull", module = "cfree")]
struct PyConvexHull;

#[pymethods]
impl PyConvexHull {
    #[new]
    fn new(points: &Bound<'_, PyAny>) -> PyResult<(Self, PyShape)> {
        let a = as_array(points, "points")?;
        let p = points_n(&a, 3, "points")?;
        let pts: Vec<[f64; 3]> = p.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        Ok((PyConvexHull, PyShape { inner: cfree::collide::Shape::convex_hull(&pts).map_err(value_err)? }))
    }
}

/// A prism: a planar polygon — an (n, 2) array of vertices, taken as their convex hull —
/// extruded over z ∈ [−half_height, half_height] (default 0.5, as planar scenes use).
#[pyclass(extends = PyShape, name = "Prism", module = "cfree")]
struct PyPrism;

#[pymethods]
impl PyPrism {
    #[new]
    #[pyo3(signature = (vertices, half_height = 0.5))]
    fn new(vertices: &Bound<'_, PyAny>, half_height: f64) -> PyResult<(Self, PyShape)> {
        let a = as_array(vertices, "vertices")?;
        let p = points_n(&a, 2, "vertices")?;
        let pts: Vec<[f64; 2]> = p.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
        Ok((PyPrism, PyShape { inner: cfree::collide::Shape::prism(&pts, half_height).map_err(value_err)? }))
    }
}

/// The values of an (n, d) array, row-major.
fn points_n(a: &PyReadonlyArrayDyn<'_, f64>, d: usize, name: &str) -> PyResult<Vec<f64>> {
    let (data, shape) = flat(a);
    match *shape {
        [_, k] if k == d => Ok(data.into_owned()),
        _ => Err(PyValueError::new_err(format!("{name}: shape {shape:?} is not (n, {d})"))),
    }
}

/// A box centred on its frame with the given half extents (x, y, z): any sequence of three
/// numbers or a numpy array.
#[pyclass(extends = PyShape, name = "Box", module = "cfree")]
struct PyBox;

#[pymethods]
impl PyBox {
    #[new]
    fn new(half_extents: [f64; 3]) -> PyResult<(Self, PyShape)> {
        Ok((PyBox, PyShape { inner: cfree::collide::Shape::cuboid(half_extents).map_err(value_err)? }))
    }
}

/// A pose from a 4×4 homogeneous matrix, a 7-vector [x, y, z, qx, qy, qz, qw], or a
/// (position, quaternion) pair.
fn pose_of(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<cfree::collide::Pose> {
    if let Ok((p, q)) = obj.extract::<(Vec<f64>, Vec<f64>)>() {
        if p.len() != 3 || q.len() != 4 {
            return Err(PyValueError::new_err(format!(
                "{name}: (position, quaternion) needs 3 and 4 numbers, got {} and {}",
                p.len(),
                q.len()
            )));
        }
        let v = [p[0], p[1], p[2], q[0], q[1], q[2], q[3]];
        return cfree::collide::Pose::from_se3(&v).map_err(|e| PyValueError::new_err(format!("{name}: {e}")));
    }
    let a = as_array(obj, name)?;
    let (data, shape) = flat(&a);
    match *shape {
        [7] => {
            cfree::collide::Pose::from_se3(&data).map_err(|e| PyValueError::new_err(format!("{name}: {e}")))
        }
        [4, 4] => {
            if let Some(v) = data.iter().find(|v| !v.is_finite()) {
                return Err(PyValueError::new_err(format!("{name}: matrix entry {v} is not finite")));
            }
            let m = |i: usize, j: usize| data[i * 4 + j];
            if [m(3, 0), m(3, 1), m(3, 2), m(3, 3)] != [0.0, 0.0, 0.0, 1.0] {
                return Err(PyValueError::new_err(format!(
                    "{name}: the last row of a 4×4 pose must be [0, 0, 0, 1], got {:?}",
                    &data[12..16]
                )));
            }
            let r = glam::DMat3::from_cols(
                glam::DVec3::new(m(0, 0), m(1, 0), m(2, 0)),
                glam::DVec3::new(m(0, 1), m(1, 1), m(2, 1)),
                glam::DVec3::new(m(0, 2), m(1, 2), m(2, 2)),
            );
            let err = (r.transpose() * r - glam::DMat3::IDENTITY)
                .to_cols_array()
                .iter()
                .fold(0.0f64, |a, v| a.max(v.abs()));
            if err > 1e-6 || r.determinant() < 0.0 {
                return Err(PyValueError::new_err(format!(
                    "{name}: the upper-left 3×3 block is not a rotation (orthonormality error {err:.2e})"
                )));
            }
            Ok(cfree::collide::Pose {
                rotation: glam::DQuat::from_mat3(&r).normalize(),
                translation: glam::DVec3::new(m(0, 3), m(1, 3), m(2, 3)),
            })
        }
        _ => Err(PyValueError::new_err(format!(
            "{name}: shape {shape:?} is not a pose (expected (4, 4), (7,) or (position, quaternion))"
        ))),
    }
}

/// Whether shape `a` at `pose_a` and `b` at `pose_b` intersect (touching counts).
/// Two placed shapes, both 3D or both planar.
enum Pair {
    Three(Shape, cfree::collide::Pose, Shape, cfree::collide::Pose),
    Two(planar::Shape, planar::Pose, planar::Shape, planar::Pose),
}

fn kind(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<u8> {
    if obj.downcast::<PyShape>().is_ok() {
        Ok(3)
    } else if obj.downcast::<PyShape2D>().is_ok() {
        Ok(2)
    } else {
        let t = obj.get_type().name().map(|n| n.to_string()).unwrap_or_default();
        Err(PyTypeError::new_err(format!("{name}: expected a cfree shape (3D or 2D), got {t}")))
    }
}

fn pair(
    a: &Bound<'_, PyAny>,
    pose_a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    pose_b: &Bound<'_, PyAny>,
) -> PyResult<Pair> {
    match (kind(a, "a")?, kind(b, "b")?) {
        (3, 3) => Ok(Pair::Three(
            a.downcast::<PyShape>()?.borrow().inner.clone(),
            pose_of(pose_a, "pose_a")?,
            b.downcast::<PyShape>()?.borrow().inner.clone(),
            pose_of(pose_b, "pose_b")?,
        )),
        (2, 2) => Ok(Pair::Two(
            a.downcast::<PyShape2D>()?.borrow().inner.clone(),
            pose2_of(pose_a, "pose_a")?,
            b.downcast::<PyShape2D>()?.borrow().inner.clone(),
            pose2_of(pose_b, "pose_b")?,
        )),
        (x, y) => Err(PyTypeError::new_err(format!(
            "a is a {x}D shape and b a {y}D shape: both must be 3D or both 2D"
        ))),
    }
}

/// Whether `a` at `pose_a` and `b` at `pose_b` intersect (touching counts).
#[pyfunction]
fn intersects(
    a: &Bound<'_, PyAny>,
    pose_a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    pose_b: &Bound<'_, PyAny>,
) -> PyResult<bool> {
    match pair(a, pose_a, b, pose_b)? {
        Pair::Three(a, pa, b, pb) => cfree::collide::intersects(&a, &pa, &b, &pb),
        Pair::Two(a, pa, b, pb) => planar::intersects(&a, &pa, &b, &pb),
    }
    .map_err(value_err)
}

/// The distance between `a` at `pose_a` and `b` at `pose_b` (0 when they touch or overlap).
#[pyfunction]
fn distance(
    a: &Bound<'_, PyAny>,
    pose_a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    pose_b: &Bound<'_, PyAny>,
) -> PyResult<f64> {
    match pair(a, pose_a, b, pose_b)? {
        Pair::Three(a, pa, b, pb) => cfree::collide::distance(&a, &pa, &b, &pb),
        Pair::Two(a, pa, b, pb) => planar::distance(&a, &pa, &b, &pb),
    }
    .map_err(value_err)
}

fn parts_of(
    parts: &Bound<'_, PyAny>,
    what: &str,
) -> PyResult<Vec<(cfree::collide::Shape, cfree::collide::Pose)>> {
    let list: Vec<(PyRef<'_, PyShape>, Bound<'_, PyAny>)> = parts
        .extract()
        .map_err(|_| PyTypeError::new_err(format!("{what}: expected a list of (3D shape, pose) pairs")))?;
    list.iter()
        .enumerate()
        .map(|(i, (s, p))| Ok((s.inner.clone(), pose_of(p, &format!("{what}[{i}] pose"))?)))
        .collect()
}

fn parts2_of(parts: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<(planar::Shape, planar::Pose)>> {
    let list: Vec<(PyRef<'_, PyShape2D>, Bound<'_, PyAny>)> = parts
        .extract()
        .map_err(|_| PyTypeError::new_err(format!("{what}: expected a list of (2D shape, pose) pairs")))?;
    list.iter()
        .enumerate()
        .map(|(i, (s, p))| Ok((s.inner.clone(), pose2_of(p, &format!("{what}[{i}] pose"))?)))
        .collect()
}

enum AnyWorld {
    Three(cfree::collide::World),
    Two(planar::World),
}

/// Static obstacles — a list of (shape, pose), all 3D or all 2D — with a broad phase;
/// `is_free(robot, poses)` checks a robot (a list of (shape, body pose)) at one pose or at
/// each row of an array of poses: (n, 7) / (n, 3) SE(3) / SE(2) rows for a 3D world,
/// (n, 3) = (x, y, θ) rows for a 2D one.
#[pyclass(name = "World", module = "cfree")]
struct PyWorld {
    inner: AnyWorld,
}

/// Whether the first element of a list of (shape, pose) pairs is a 2D shape.
fn first_is_2d(parts: &Bound<'_, PyAny>) -> bool {
    parts
        .try_iter()
        .ok()
        .and_then(|mut it| it.next())
        .and_then(|x| x.ok())
        .and_then(|pair| pair.get_item(0).ok())
        .is_some_and(|s| s.downcast::<PyShape2D>().is_ok())
}

#[pymethods]
impl PyWorld {
    #[new]
    fn new(obstacles: &Bound<'_, PyAny>) -> PyResult<Self> {
        let inner = if first_is_2d(obstacles) {
            AnyWorld::Two(planar::World::new(parts2_of(obstacles, "obstacles")?).map_err(value_err)?)
        } else {
            AnyWorld::Three(cfree::collide::World::new(parts_of(obstacles, "obstacles")?).map_err(value_err)?)
        };
        Ok(PyWorld { inner })
    }

    /// Whether the world is planar (built from 2D shapes).
    #[getter]
    fn planar(&self) -> bool {
        matches!(self.inner, AnyWorld::Two(_))
    }

    fn is_free(
        &self,
        py: Python<'_>,
        robot: &Bound<'_, PyAny>,
        poses: &Bound<'_, PyAny>,
    ) -> PyResult<PyObject> {
        let a = as_array(poses, "poses")?;
        let (data, shape) = flat(&a);
        let two = matches!(self.inner, AnyWorld::Two(_));
        let (rows, d, single) = match *shape {
            [7] if !two => (1, 7, true),
            [3] => (1, 3, true),
            [n, 7] if !two => (n, 7, false),
            [n, 3] => (n, 3, false),
            _ => {
                let want =
                    if two { "(3,) or (n, 3) rows of (x, y, θ)" } else { "(7,), (3,), (n, 7) or (n, 3)" };
                return Err(PyValueError::new_err(format!("poses: shape {shape:?} is not {want}")));
            }
        };
        let free: cfree::Result<Vec<bool>> = match &self.inner {
            AnyWorld::Three(world) => {
                let robot = cfree::collide::Robot { parts: parts_of(robot, "robot")? };
                let mut ps = Vec::with_capacity(rows);
                for (i, q) in data.chunks_exact(d).enumerate() {
                    let p = if d == 7 {
                        cfree::collide::Pose::from_se3(q)
                    } else {
                        cfree::collide::Pose::from_se2(q)
                    };
                    ps.push(p.map_err(|e| PyValueError::new_err(format!("poses[{i}]: {e}")))?);
                }
                py.allow_threads(|| ps.iter().map(|p| world.is_free(&robot, p)).collect())
            }
            AnyWorld::Two(world) => {
                let robot = planar::Robot { parts: parts2_of(robot, "robot")? };
                let mut ps = Vec::with_capacity(rows);
                for (i, q) in data.chunks_exact(3).enumerate() {
                    ps.push(
                        planar::Pose::from_se2(q)
                            .map_err(|e| PyValueError::new_err(format!("poses[{i}]: {e}")))?,
                    );
                }
                py.allow_threads(|| ps.iter().map(|p| world.is_free(&robot, p)).collect())
            }
        };
        let free = free.map_err(value_err)?;
        if single {
            return Ok(free[0].into_pyobject(py)?.to_owned().into_any().unbind());
        }
        Ok(free.into_pyarray(py).into_any().unbind())
    }

    #[getter]
    fn counters(&self) -> (u64, u64) {
        match &self.inner {
            AnyWorld::Three(w) => w.counters(),
            AnyWorld::Two(w) => w.counters(),
        }
    }

    fn __len__(&self) -> usize {
        match &self.inner {
            AnyWorld::Three(w) => w.len(),
            AnyWorld::Two(w) => w.len(),
        }
    }
}

/// A triangle mesh (a surface, or a closed solid when `solid=True`: then a shape fully inside
/// it collides too). From an (n, 3) float array of vertices and an (m, 3) integer array of
/// triangles (indices into the vertices), or `Mesh.load(path)` for STL (binary or ASCII) and
/// OBJ. Queries walk an AABB tree built once (binned SAH).
#[pyclass(extends = PyShape, name = "Mesh", module = "cfree")]
struct PyMesh;

fn mesh_shape(m: TriMesh, solid: bool) -> PyShape {
    PyShape { inner: Shape::mesh(if solid { m.solid() } else { m }) }
}

#[pymethods]
impl PyMesh {
    #[new]
    #[pyo3(signature = (vertices, triangles, solid = false))]
    fn new(
        vertices: &Bound<'_, PyAny>,
        triangles: &Bound<'_, PyAny>,
        solid: bool,
    ) -> PyResult<(Self, PyShape)> {
        let a = as_array(vertices, "vertices")?;
        let v = points_n(&a, 3, "vertices")?;
        let verts: Vec<[f64; 3]> = v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let t: PyReadonlyArrayDyn<'_, i64> = triangles
            .py()
            .import("numpy")?
            .call_method1("asarray", (triangles, "int64"))
            .and_then(|x| x.extract())
            .map_err(|e| PyTypeError::new_err(format!("triangles: cannot be read as integers ({e})")))?;
        let shape = t.shape().to_vec();
        if shape.len() != 2 || shape[1] != 3 {
            return Err(PyValueError::new_err(format!("triangles: shape {shape:?} is not (m, 3)")));
        }
        let data: Vec<i64> = t.as_array().iter().copied().collect();
        let mut tris = Vec::with_capacity(data.len() / 3);
        for (i, c) in data.chunks_exact(3).enumerate() {
            if let Some(k) = c.iter().find(|&&k| k < 0 || k >= verts.len() as i64) {
                return Err(PyValueError::new_err(format!(
                    "triangles[{i}]: index {k} is outside 0..{} vertices",
                    verts.len()
                )));
            }
            tris.push([c[0] as u32, c[1] as u32, c[2] as u32]);
        }
        let m = TriMesh::new(verts, tris).map_err(value_err)?;
        Ok((PyMesh, mesh_shape(m, solid)))
    }

    /// Loads an STL or OBJ file (errors name the file and line), scaled by `scale`.
    #[staticmethod]
    #[pyo3(signature = (path, scale = 1.0, solid = false))]
    fn load(py: Python<'_>, path: std::path::PathBuf, scale: f64, solid: bool) -> PyResult<Py<PyMesh>> {
        if !(scale > 0.0 && scale.is_finite()) {
            return Err(PyValueError::new_err(format!("scale: {scale} must be finite and > 0")));
        }
        let mut m = cfree::collide::load_mesh(&path).map_err(value_err)?;
        if scale != 1.0 {
            let v: Vec<[f64; 3]> = m.vertices().iter().map(|p| (*p * scale).to_array()).collect();
            m = TriMesh::new(v, m.triangles().to_vec()).map_err(value_err)?;
        }
        Py::new(py, (PyMesh, mesh_shape(m, solid)))
    }

    /// A closed icosphere of `radius`, refined `subdivisions` times (20·4^s triangles).
    #[staticmethod]
    #[pyo3(signature = (radius, subdivisions, solid = false))]
    fn icosphere(py: Python<'_>, radius: f64, subdivisions: u32, solid: bool) -> PyResult<Py<PyMesh>> {
        let m = cfree::collide::icosphere(radius, subdivisions).map_err(value_err)?;
        Py::new(py, (PyMesh, mesh_shape(m, solid)))
    }

    /// A closed torus about z (ring radius `big_r`, tube `r`, `n` × `m` quads split in two,
    /// tube radius modulated by 1 + bump·sin(5u)·cos(3v): the "bumpy torus" benchmarks use).
    #[staticmethod]
    #[pyo3(signature = (big_r, r, n, m, bump = 0.0, solid = false))]
    fn torus(
        py: Python<'_>,
        big_r: f64,
        r: f64,
        n: u32,
        m: u32,
        bump: f64,
        solid: bool,
    ) -> PyResult<Py<PyMesh>> {
        let t = cfree::collide::torus(big_r, r, n, m, bump).map_err(value_err)?;
        Py::new(py, (PyMesh, mesh_shape(t, solid)))
    }

    /// The (n, 3) vertices.
    #[getter]
    fn vertices<'py>(self_: PyRef<'py, Self>, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let Shape::Mesh(m) = &self_.as_super().inner else { unreachable!("a Mesh holds a mesh") };
        let v: Vec<f64> = m.vertices().iter().flat_map(|p| p.to_array()).collect();
        v.into_pyarray(py).reshape(vec![m.vertices().len(), 3])
    }

    /// The (m, 3) triangles, as vertex indices.
    #[getter]
    fn triangles<'py>(self_: PyRef<'py, Self>, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<i64>>> {
        let Shape::Mesh(m) = &self_.as_super().inner else { unreachable!("a Mesh holds a mesh") };
        let t: Vec<i64> = m.triangles().iter().flat_map(|t| t.map(|k| k as i64)).collect();
        t.into_pyarray(py).reshape(vec![m.len(), 3])
    }

    /// Whether it is declared solid.
    #[getter]
    fn solid(self_: PyRef<'_, Self>) -> bool {
        matches!(&self_.as_super().inner, Shape::Mesh(m) if m.is_solid())
    }

    fn __len__(self_: PyRef<'_, Self>) -> usize {
        match &self_.as_super().inner {
            Shape::Mesh(m) => m.len(),
            _ => 0,
        }
    }
}

/// One triangle with corners a, b, c (3-vectors): a mesh of one face.
#[pyclass(extends = PyShape, name = "Triangle", module = "cfree")]
struct PyTriangle;

#[pymethods]
impl PyTriangle {
    #[new]
    fn new(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> PyResult<(Self, PyShape)> {
        Ok((PyTriangle, PyShape { inner: Shape::triangle(a, b, c).map_err(value_err)? }))
    }
}

fn vector(py: Python<'_>, v: Vec<f64>) -> PyObject {
    v.into_pyarray(py).into_any().unbind()
}

/// A 3D or a planar contact.
#[derive(Clone, Copy)]
enum AnyContact {
    Three(cfree::collide::Contact),
    Two(planar::Contact),
}

/// (point_a, point_b, normal, depth, features), vectors of 3 or 2 numbers.
type ContactParts = (Vec<f64>, Vec<f64>, Vec<f64>, f64, (u32, u32));

impl AnyContact {
    fn parts(&self) -> ContactParts {
        match self {
            AnyContact::Three(c) => (
                c.point_a.to_array().to_vec(),
                c.point_b.to_array().to_vec(),
                c.normal.to_array().to_vec(),
                c.depth,
                (c.feature_a, c.feature_b),
            ),
            AnyContact::Two(c) => (
                c.point_a.to_array().to_vec(),
                c.point_b.to_array().to_vec(),
                c.normal.to_array().to_vec(),
                c.depth,
                (c.feature_a, c.feature_b),
            ),
        }
    }
}

/// How two shapes collide: `point_a` (the point of A deepest inside B), `point_b`, their
/// midpoint `point`, the unit `normal` from A towards B (moving B by depth · normal
/// separates them), `depth` ≥ 0 and `features` (triangle ids of meshes or non-convex
/// polygons, else 0). Vectors have 3 numbers for 3D shapes and 2 for planar ones.
#[pyclass(name = "Contact", module = "cfree", frozen)]
struct PyContact {
    inner: AnyContact,
}

#[pymethods]
impl PyContact {
    #[getter]
    fn point(&self, py: Python<'_>) -> PyObject {
        let (a, b, ..) = self.inner.parts();
        vector(py, a.iter().zip(&b).map(|(x, y)| 0.5 * (x + y)).collect())
    }
    #[getter]
    fn point_a(&self, py: Python<'_>) -> PyObject {
        vector(py, self.inner.parts().0)
    }
    #[getter]
    fn point_b(&self, py: Python<'_>) -> PyObject {
        vector(py, self.inner.parts().1)
    }
    #[getter]
    fn normal(&self, py: Python<'_>) -> PyObject {
        vector(py, self.inner.parts().2)
    }
    #[getter]
    fn depth(&self) -> f64 {
        self.inner.parts().3
    }
    #[getter]
    fn features(&self) -> (u32, u32) {
        self.inner.parts().4
    }
    fn __repr__(&self) -> String {
        let (a, b, n, d, f) = self.inner.parts();
        let p: Vec<f64> = a.iter().zip(&b).map(|(x, y)| 0.5 * (x + y)).collect();
        format!("cfree.Contact(depth={d:.6}, normal={n:?}, point={p:?}, features=({}, {}))", f.0, f.1)
    }
}

/// Closest points of a 3D or planar pair.
struct Closest {
    distance: f64,
    a: Vec<f64>,
    b: Vec<f64>,
    features: (u32, u32),
}

/// The nearest points of two shapes: `distance` (0 when they touch or overlap), `point_a`
/// on A, `point_b` on B (both the contact point on overlap) and `features`.
#[pyclass(name = "ClosestPoints", module = "cfree", frozen)]
struct PyClosestPoints {
    inner: Closest,
}

#[pymethods]
impl PyClosestPoints {
    #[getter]
    fn distance(&self) -> f64 {
        self.inner.distance
    }
    #[getter]
    fn point_a(&self, py: Python<'_>) -> PyObject {
        vector(py, self.inner.a.clone())
    }
    #[getter]
    fn point_b(&self, py: Python<'_>) -> PyObject {
        vector(py, self.inner.b.clone())
    }
    #[getter]
    fn features(&self) -> (u32, u32) {
        self.inner.features
    }
    fn __repr__(&self) -> String {
        let c = &self.inner;
        format!(
            "cfree.ClosestPoints(distance={:.6}, point_a={:?}, point_b={:?}, features=({}, {}))",
            c.distance, c.a, c.b, c.features.0, c.features.1
        )
    }
}

/// The deepest contact of `a` and `b`, or None when they are apart.
#[pyfunction]
fn contact(
    a: &Bound<'_, PyAny>,
    pose_a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    pose_b: &Bound<'_, PyAny>,
) -> PyResult<Option<PyContact>> {
    Ok(match pair(a, pose_a, b, pose_b)? {
        Pair::Three(a, pa, b, pb) => {
            cfree::collide::contact(&a, &pa, &b, &pb).map_err(value_err)?.map(AnyContact::Three)
        }
        Pair::Two(a, pa, b, pb) => planar::contact(&a, &pa, &b, &pb).map_err(value_err)?.map(AnyContact::Two),
    }
    .map(|inner| PyContact { inner }))
}

/// Every contact of `a` and `b`: one for convex shapes, one per touching triangle (pair) for
/// meshes and non-convex polygons; at most `max` (0: all).
#[pyfunction]
#[pyo3(signature = (a, pose_a, b, pose_b, max = 0))]
fn contacts(
    py: Python<'_>,
    a: &Bound<'_, PyAny>,
    pose_a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    pose_b: &Bound<'_, PyAny>,
    max: usize,
) -> PyResult<Vec<PyContact>> {
    let cs: Vec<AnyContact> = match pair(a, pose_a, b, pose_b)? {
        Pair::Three(a, pa, b, pb) => py
            .allow_threads(|| cfree::collide::contacts(&a, &pa, &b, &pb, max))
            .map_err(value_err)?
            .into_iter()
            .map(AnyContact::Three)
            .collect(),
        Pair::Two(a, pa, b, pb) => py
            .allow_threads(|| planar::contacts(&a, &pa, &b, &pb, max))
            .map_err(value_err)?
            .into_iter()
            .map(AnyContact::Two)
            .collect(),
    };
    Ok(cs.into_iter().map(|inner| PyContact { inner }).collect())
}

/// The closest points of `a` at `pose_a` and `b` at `pose_b`.
#[pyfunction]
fn closest_points(
    a: &Bound<'_, PyAny>,
    pose_a: &Bound<'_, PyAny>,
    b: &Bound<'_, PyAny>,
    pose_b: &Bound<'_, PyAny>,
) -> PyResult<PyClosestPoints> {
    let c = match pair(a, pose_a, b, pose_b)? {
        Pair::Three(a, pa, b, pb) => {
            let c = cfree::collide::closest_points(&a, &pa, &b, &pb).map_err(value_err)?;
            Closest {
                distance: c.distance,
                a: c.point_a.to_array().to_vec(),
                b: c.point_b.to_array().to_vec(),
                features: (c.feature_a, c.feature_b),
            }
        }
        Pair::Two(a, pa, b, pb) => {
            let c = planar::closest_points(&a, &pa, &b, &pb).map_err(value_err)?;
            Closest {
                distance: c.distance,
                a: c.point_a.to_array().to_vec(),
                b: c.point_b.to_array().to_vec(),
                features: (c.feature_a, c.feature_b),
            }
        }
    };
    Ok(PyClosestPoints { inner: c })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWorld>()?;
    m.add_class::<PyShape>()?;
    m.add_class::<PySphere>()?;
    m.add_class::<PyCapsule>()?;
    m.add_class::<PyBox>()?;
    m.add_class::<PyCylinder>()?;
    m.add_class::<PyConvexHull>()?;
    m.add_class::<PyPrism>()?;
    m.add_function(wrap_pyfunction!(intersects, m)?)?;
    m.add_function(wrap_pyfunction!(distance, m)?)?;
    m.add_class::<PyMesh>()?;
    m.add_class::<PyTriangle>()?;
    m.add_class::<PyContact>()?;
    m.add_class::<PyClosestPoints>()?;
    m.add_function(wrap_pyfunction!(contact, m)?)?;
    m.add_function(wrap_pyfunction!(contacts, m)?)?;
    m.add_function(wrap_pyfunction!(closest_points, m)?)?;
    Ok(())
}
