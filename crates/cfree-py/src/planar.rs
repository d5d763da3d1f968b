//! Planar collision from Python: 2D shapes (`Circle`, `Rectangle`, `Polygon`, `Capsule2D`,
//! `Segment2D`) and planar poses ((x, y, θ) or a 3×3 homogeneous matrix). The pair queries
//! and `World` in `collide.rs` take these as well as 3D shapes.

use crate::convert::{as_array, flat, value_err};
use cfree::collide::planar::{Pose, Shape};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A solid planar shape: made by `Circle`, `Rectangle`, `Polygon`, `Capsule2D` or
/// `Segment2D`.
#[pyclass(subclass, name = "Shape2D", module = "cfree")]
#[derive(Clone)]
pub(crate) struct PyShape2D {
    pub(crate) inner: Shape,
}

#[pymethods]
impl PyShape2D {
    /// `cfree.<class>(<arguments>)`: the Python class and its dimensions, or the vertex count
    /// of a polygon.
    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let args = match &slf.borrow().inner {
            Shape::Point => String::new(),
            Shape::Segment { a, b } => format!("{:?}, {:?}", a.to_array(), b.to_array()),
            Shape::Circle { radius } => format!("{radius:?}"),
            Shape::Capsule { half_length, radius } => format!("{half_length:?}, {radius:?}"),
            Shape::Rectangle { half_extents } => format!("{half_extents:?}"),
            Shape::Triangle(_) => "<3 vertices>".to_string(),
            Shape::ConvexPolygon(v) => format!("<{} vertices>", v.len()),
            Shape::Polygon(p) => format!("<{} vertices>", p.vertices().len()),
        };
        Ok(format!("cfree.{}({args})", slf.get_type().name()?))
    }

    /// The shape's world-space bounding box at `pose`: ((xmin, ymin), (xmax, ymax)).
    fn aabb(&self, pose: &Bound<'_, PyAny>) -> PyResult<([f64; 2], [f64; 2])> {
        let b = self.inner.aabb(&pose2_of(pose, "pose")?);
        Ok((b.lo.to_array(), b.hi.to_array()))
    }

    /// The boundary at `pose` (default: the identity) as an (n, 2) array, counter-clockwise
    /// and not closed: polygon corners exactly, circles and capsule ends as `segments`-gons
    /// (≥ 3); a segment gives its two ends, a point itself. For drawing (`cfree.plot.shapes`).
    #[pyo3(signature = (pose = None, segments = 48))]
    fn outline<'py>(
        &self,
        py: Python<'py>,
        pose: Option<&Bound<'_, PyAny>>,
        segments: usize,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        use numpy::{IntoPyArray, PyArrayMethods};
        let pose = match pose {
            Some(p) => pose2_of(p, "pose")?,
            None => Pose::new(0.0, 0.0, 0.0),
        };
        if segments > MAX_OUTLINE_SEGMENTS {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "segments: {segments} is out of range (at most {MAX_OUTLINE_SEGMENTS})"
            )));
        }
        let pts = self.inner.outline(&pose, segments);
        let n = pts.len();
        let flat: Vec<f64> = pts.iter().flat_map(|p| [p.x, p.y]).collect();
        flat.into_pyarray(py).reshape([n, 2])
    }
}

/// A disc of the given radius about the origin.
#[pyclass(extends = PyShape2D, name = "Circle", module = "cfree")]
struct PyCircle;

#[pymethods]
impl PyCircle {
    #[new]
    fn new(radius: f64) -> PyResult<(Self, PyShape2D)> {
        Ok((PyCircle, PyShape2D { inner: Shape::circle(radius).map_err(value_err)? }))
    }
}

/// A rectangle centred on the origin with half side lengths `half_extents` = (hx, hy).
#[pyclass(extends = PyShape2D, name = "Rectangle", module = "cfree")]
struct PyRectangle;

#[pymethods]
impl PyRectangle {
    #[new]
    fn new(half_extents: [f64; 2]) -> PyResult<(Self, PyShape2D)> {
        Ok((PyRectangle, PyShape2D { inner: Shape::rectangle(half_extents).map_err(value_err)? }))
    }
}

/// Points within `radius` of the segment (±half_length, 0): a planar capsule along x.
#[pyclass(extends = PyShape2D, name = "Capsule2D", module = "cfree")]
struct PyCapsule2D;

#[pymethods]
impl PyCapsule2D {
    #[new]
    fn new(half_length: f64, radius: f64) -> PyResult<(Self, PyShape2D)> {
        Ok((PyCapsule2D, PyShape2D { inner: Shape::capsule(half_length, radius).map_err(value_err)? }))
    }
}

/// The segment from `a` to `b`.
#[pyclass(extends = PyShape2D, name = "Segment2D", module = "cfree")]
struct PySegment2D;

#[pymethods]
impl PySegment2D {
    #[new]
    fn new(a: [f64; 2], b: [f64; 2]) -> PyResult<(Self, PyShape2D)> {
        Ok((PySegment2D, PyShape2D { inner: Shape::segment(a, b).map_err(value_err)? }))
    }
}

/// A simple polygon from an (n, 2) array of vertices in order (either orientation),
/// convex or not; a solid region. Non-convex polygons are cut into triangles (ear
/// clipping); crossing edges raise ValueError naming them.
#[pyclass(extends = PyShape2D, name = "Polygon", module = "cfree")]
struct PyPolygon2D;

#[pymethods]
impl PyPolygon2D {
    #[new]
    fn new(vertices: &Bound<'_, PyAny>) -> PyResult<(Self, PyShape2D)> {
        let a = as_array(vertices, "vertices")?;
        let (data, shape) = flat(&a);
        if !matches!(*shape, [_, 2]) {
            return Err(PyValueError::new_err(format!("vertices: shape {shape:?} is not (n, 2)")));
        }
        let pts: Vec<[f64; 2]> = data.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
        let poly = cfree::collide::planar::Polygon::new(&pts).map_err(value_err)?;
        let inner = if poly.is_convex() {
            let v: Vec<[f64; 2]> = poly.vertices().iter().map(|p| p.to_array()).collect();
            Shape::convex_polygon(&v).map_err(value_err)?
        } else {
            Shape::Polygon(std::sync::Arc::new(poly))
        };
        Ok((PyPolygon2D, PyShape2D { inner }))
    }

    /// The vertices, counter-clockwise, as an (n, 2) array.
    #[getter]
    fn vertices(self_: PyRef<'_, Self>) -> Vec<[f64; 2]> {
        match &self_.as_super().inner {
            Shape::ConvexPolygon(v) => v.iter().map(|p| p.to_array()).collect(),
            Shape::Polygon(p) => p.vertices().iter().map(|p| p.to_array()).collect(),
            _ => unreachable!("a Polygon holds a polygon"),
        }
    }

    /// Whether the polygon is convex.
    #[getter]
    fn convex(self_: PyRef<'_, Self>) -> bool {
        matches!(&self_.as_super().inner, Shape::ConvexPolygon(_))
    }
}

/// A planar pose from (x, y, θ) or a 3×3 homogeneous matrix.
pub(crate) fn pose2_of(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Pose> {
    let a = as_array(obj, name)?;
    let (data, shape) = flat(&a);
    let err = |e: cfree::Error| PyValueError::new_err(format!("{name}: {e}"));
    match *shape {
        [3] => Pose::from_se2(&data).map_err(err),
        [3, 3] => {
            if let Some(v) = data.iter().find(|v| !v.is_finite()) {
                return Err(PyValueError::new_err(format!("{name}: matrix entry {v} is not finite")));
            }
            let (c, s) = (data[0], data[3]);
            let orth = (c * c + s * s - 1.0).abs().max((data[1] + s).abs()).max((data[4] - c).abs());
            if orth > 1e-6 || data[6] != 0.0 || data[7] != 0.0 || data[8] != 1.0 {
                return Err(PyValueError::new_err(format!(
                    "{name}: not a rigid planar transform (rotation error {orth:.2e}, last row {:?})",
                    &data[6..9]
                )));
            }
            Ok(Pose::new(data[2], data[5], s.atan2(c)))
        }
        _ => Err(PyValueError::new_err(format!(
            "{name}: shape {shape:?} is not a planar pose (expected (3,) = (x, y, θ) or (3, 3))"
        ))),
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyShape2D>()?;
    m.add_class::<PyCircle>()?;
    m.add_class::<PyRectangle>()?;
    m.add_class::<PyCapsule2D>()?;
    m.add_class::<PySegment2D>()?;
    m.add_class::<PyPolygon2D>()?;
    Ok(())
}

/// The most segments an outline is drawn with (a drawing needs hundreds; a size beyond this
/// would allocate gigabytes).
const MAX_OUTLINE_SEGMENTS: usize = 1 << 20;
