//! Python bindings of car paths: the Dubins and Reeds–Shepp spaces and their shortest
//! paths (length, word, segments, sampling). Each call is one closed-form path computation
//! (a few dozen candidate words): microseconds.

use super::{array2, as_array, points, space_of, value_err, PySpace};
use cfree::local::{dubins as dubins_path, reeds_shepp as rs_path, DubinsSpace, ReedsSheppSpace};
use cfree::space::AnySpace;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Poses [x, y, θ] of a forward-only car with turning radius `radius`; distance = Dubins
/// path length (not symmetric), interpolation along the path.
#[pyclass(extends = PySpace, name = "Dubins", module = "cfree")]
pub(crate) struct PyDubins;

#[pymethods]
impl PyDubins {
    #[new]
    fn new(radius: f64, lower: Vec<f64>, upper: Vec<f64>) -> PyResult<(Self, PySpace)> {
        let s = DubinsSpace::new(radius, &lower, &upper).map_err(value_err)?;
        Ok((PyDubins, space_of(AnySpace::Dubins(s))))
    }
}

/// Poses [x, y, θ] of a car that may reverse, turning radius `radius`; distance =
/// Reeds–Shepp path length (a metric).
#[pyclass(extends = PySpace, name = "ReedsShepp", module = "cfree")]
pub(crate) struct PyReedsShepp;

#[pymethods]
impl PyReedsShepp {
    #[new]
    fn new(radius: f64, lower: Vec<f64>, upper: Vec<f64>) -> PyResult<(Self, PySpace)> {
        let s = ReedsSheppSpace::new(radius, &lower, &upper).map_err(value_err)?;
        Ok((PyReedsShepp, space_of(AnySpace::ReedsShepp(s))))
    }
}

enum Car {
    D(cfree::local::DubinsPath),
    R(cfree::local::ReedsSheppPath),
}

/// A shortest car path: `length`, `word` (e.g. "LSL" or "L+R-L+"), `segments` (signed
/// lengths; negative = reversing), `cusps`, `sample(step)` → (n, 3) poses at most `step` apart.
#[pyclass(name = "CarPath", module = "cfree")]
pub struct PyCarPath {
    path: Car,
    start: [f64; 3],
}

#[pymethods]
impl PyCarPath {
    #[getter]
    fn length(&self) -> f64 {
        match &self.path {
            Car::D(p) => p.length(),
            Car::R(p) => p.length(),
        }
    }

    #[getter]
    fn word(&self) -> String {
        match &self.path {
            Car::D(p) => p.word_str(),
            Car::R(p) => p.word_str(),
        }
    }

    #[getter]
    fn segments(&self) -> Vec<f64> {
        match &self.path {
            Car::D(p) => p.segment_lengths().to_vec(),
            Car::R(p) => p.segment_lengths(),
        }
    }

    #[getter]
    fn cusps(&self) -> usize {
        match &self.path {
            Car::D(_) => 0,
            Car::R(p) => p.cusps(),
        }
    }

    fn sample<'py>(&self, py: Python<'py>, step: f64) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        if !(step.is_finite() && step > 0.0) {
            return Err(PyValueError::new_err(format!("step: must be finite and > 0 (got {step})")));
        }
        if self.length() / step > 1e7 {
            return Err(PyValueError::new_err(format!("step: {step} gives more than 10^7 states")));
        }
        let pts = match &self.path {
            Car::D(p) => p.sample(&self.start, step),
            Car::R(p) => p.sample(&self.start, step),
        };
        let n = pts.len();
        array2(py, pts.concat(), n, 3)
    }

    fn __repr__(&self) -> String {
        format!("cfree.CarPath({}, length={})", self.word(), self.length())
    }
}

fn pose3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 3]> {
    let a = as_array(obj, name)?;
    let p = points(&a, 3, name)?;
    if !p.single {
        return Err(PyValueError::new_err(format!("{name}: one pose [x, y, θ] expected")));
    }
    let q: [f64; 3] = p.data[..3].try_into().expect("3 values");
    if let Some(v) = q.iter().find(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!("{name}: coordinates must be finite (got {v})")));
    }
    Ok(q)
}

fn radius_ok(radius: f64) -> PyResult<()> {
    if radius.is_finite() && radius > 0.0 {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!("radius: must be finite and > 0 (got {radius})")))
    }
}

/// The shortest Dubins path from pose `a` to pose `b` ([x, y, θ]) with turning `radius`.
#[pyfunction]
pub fn dubins(a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>, radius: f64) -> PyResult<PyCarPath> {
    radius_ok(radius)?;
    let (a, b) = (pose3(a, "a")?, pose3(b, "b")?);
    cfree::space::car::check_radius_for(&a, &b, radius).map_err(value_err)?;
    Ok(PyCarPath { path: Car::D(dubins_path(&a, &b, radius)), start: a })
}

/// The shortest Reeds–Shepp path from pose `a` to pose `b` with turning `radius`.
#[pyfunction]
pub fn reeds_shepp(a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>, radius: f64) -> PyResult<PyCarPath> {
    radius_ok(radius)?;
    let (a, b) = (pose3(a, "a")?, pose3(b, "b")?);
    cfree::space::car::check_radius_for(&a, &b, radius).map_err(value_err)?;
    Ok(PyCarPath { path: Car::R(rs_path(&a, &b, radius)), start: a })
}
