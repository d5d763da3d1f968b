//! A Python class as a state space (`space=` of `cfree.plan` and `cfree.Planner`), as an
//! OMPL user subclasses `StateSpace`: the object is duck-typed, and becomes
//! [`AnySpace::Custom`] around a [`UserSpace`].
//!
//! **The rule.** Any object that is not a `cfree.Space` and has
//!
//! - `dim` (an int, or a method returning one),
//! - `distance(a, b) -> float` (a metric: ≥ 0, 0 on equal states, symmetric, triangle
//!   inequality; GNAT's pruning and informed sampling rely on it),
//! - `interpolate(a, b, t) -> state` (the constant-speed geodesic, t in [0, 1]),
//! - `sample(u) -> state`: maps `u`, a float64 array of `unit_dim` numbers uniform in
//!   [0, 1) drawn by cfree's seeded engine (or its quasi-random sequence), to a state,
//!   uniform for the space's measure (cfree's `Space.map_unit`: same seed, same samples, and
//!   `sampler="halton"` works on the user's space too),
//!
//! and optionally `bounds` ((lower, upper), dim floats each: the default
//! `satisfies_bounds` and `enforce_bounds`, a box test and a clamp), `max_extent` (the largest
//! distance; default `distance(lower, upper)`, right for boxes only: a space with angles gives
//! its own), `unit_dim` (default `dim`), `enforce_bounds(q) -> state` (or None after changing
//! `q` in place), `satisfies_bounds(q) -> bool`, `extent_fraction(a, b) -> float` (how long
//! the motion is as a fraction of the extent, which sets how many states a discrete check
//! takes; default `distance / max_extent`; OMPL's compound spaces take the largest over
//! their components), `symmetric` (default True; False plans with
//! the linear scan) and `name`. A subclass of `cfree.Space` is refused (`cfree.Space()` raises
//! a TypeError saying this; the built-in spaces are not subclassable): it would plan in no
//! space at all.
//!
//! **Checks.** Every answer is checked (a state of shape (dim,) with finite coordinates, a
//! finite distance ≥ 0, a bool); the first wrong answer or exception stops the planner (its
//! stop hook, polled between iterations) and is raised once it returns, never a panic. Until
//! then the space answers without calling Python: distance 0, interpolation `a`, samples left
//! as they were. The error slot belongs to the space (shared by its clones), so a
//! `cfree.Planner`'s retained search, which holds the space, reports into the same slot.
//!
//! **Cost.** One Python call per distance, interpolation, sample and bounds check (~1–3 µs
//! each, with a numpy array per argument), taking the GIL (already held when planning with a
//! Python `is_valid`). The kd-tree has no bound on an opaque metric and scans one leaf (the
//! linear scan's cost and answers); `nn="gnat"` needs far fewer distance calls on large trees.

use crate::convert::{as_array, flat, strict_bool};
use crate::{Interrupt, PySpace};
use cfree::space::{AnySpace, Metric, Space};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// A Python object as a [`Space`] (see the module doc); clones share the object and the
/// error slot.
#[derive(Clone)]
pub(crate) struct UserSpace(Arc<Shared>);

struct Shared {
    name: String,
    dim: usize,
    unit_dim: usize,
    bounds: Option<(Vec<f64>, Vec<f64>)>,
    max_extent: f64,
    symmetric: bool,
    distance: PyObject,
    interpolate: PyObject,
    sample: PyObject,
    enforce_bounds: Option<PyObject>,
    satisfies_bounds: Option<PyObject>,
    extent_fraction: Option<PyObject>,
    err: Mutex<Option<PyErr>>,
    failed: AtomicBool,
    /// The running plan's stop: failing stops it.
    stop: Mutex<Option<Interrupt>>,
}

impl std::fmt::Debug for UserSpace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "UserSpace({}, dim {})", self.0.name, self.0.dim)
    }
}

/// `space=` as a space: a `cfree.Space` as it is, any other object as a [`UserSpace`]
/// (returned too, to attach the plan's stop and raise its error).
pub(crate) fn space_arg(obj: &Bound<'_, PyAny>) -> PyResult<(AnySpace, Option<UserSpace>)> {
    if let Ok(s) = obj.downcast::<PySpace>() {
        return Ok((s.borrow().inner.clone(), None));
    }
    let u = UserSpace::new(obj)?;
    Ok((AnySpace::Custom(Box::new(u.clone())), Some(u)))
}

/// An optional attribute: its value, or the value of calling it when it is a method.
fn attr<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
    if !obj.hasattr(name)? {
        return Ok(None);
    }
    let v = obj.getattr(name)?;
    let v = if v.is_callable() { v.call0()? } else { v };
    Ok((!v.is_none()).then_some(v))
}

fn method(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Option<PyObject>> {
    if !obj.hasattr(name)? {
        return Ok(None);
    }
    let m = obj.getattr(name)?;
    if !m.is_callable() {
        return Err(PyTypeError::new_err(format!("space.{name}: must be a method")));
    }
    Ok(Some(m.unbind()))
}

impl UserSpace {
    fn new(obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        let ty = obj.get_type().name().map(|n| n.to_string()).unwrap_or_default();
        let missing: Vec<&str> = ["dim", "distance", "interpolate", "sample"]
            .into_iter()
            .filter(|m| !obj.hasattr(*m).unwrap_or(false))
            .collect();
        if !missing.is_empty() {
            return Err(PyTypeError::new_err(format!(
                "space: a cfree.Space, or an object with dim, distance(a, b), interpolate(a, b, t) and sample(u); {ty} has no {}",
                missing.join(", ")
            )));
        }
        let count = |name: &str, v: Bound<'_, PyAny>| -> PyResult<usize> {
            let n: usize = v.extract().map_err(|_| {
                PyTypeError::new_err(format!("space.{name}: must be an int ≥ 1, got {}", repr(&v)))
            })?;
            if n == 0 {
                return Err(PyValueError::new_err(format!("space.{name}: must be ≥ 1, got 0")));
            }
            Ok(n)
        };
        let dim = count("dim", attr(obj, "dim")?.ok_or_else(|| PyTypeError::new_err("space.dim: is None"))?)?;
        let unit_dim = match attr(obj, "unit_dim")? {
            Some(v) => count("unit_dim", v)?,
            None => dim,
        };
        let bounds = match attr(obj, "bounds")? {
            None => None,
            Some(v) => {
                let (lo, hi): (Vec<f64>, Vec<f64>) = v.extract().map_err(|_| {
                    PyTypeError::new_err(format!("space.bounds: must be (lower, upper), got {}", repr(&v)))
                })?;
                let ok = lo.len() == dim
                    && hi.len() == dim
                    && lo.iter().zip(&hi).all(|(l, h)| l.is_finite() && h.is_finite() && l <= h);
                if !ok {
                    return Err(PyValueError::new_err(format!(
                        "space.bounds: ({lo:?}, {hi:?}) must be {dim} finite floats each with lower ≤ upper"
                    )));
                }
                Some((lo, hi))
            }
        };
        let symmetric = match attr(obj, "symmetric")? {
            Some(v) => strict_bool(&v, "space.symmetric")?,
            None => true,
        };
        let name = match attr(obj, "name")? {
            Some(v) => v.str()?.to_string(),
            None => ty.clone(),
        };
        let need = |m: &str| -> PyResult<PyObject> { Ok(method(obj, m)?.expect("checked above")) };
        let mut shared = Shared {
            name,
            dim,
            unit_dim,
            bounds,
            max_extent: f64::NAN,
            symmetric,
            distance: need("distance")?,
            interpolate: need("interpolate")?,
            sample: need("sample")?,
            enforce_bounds: method(obj, "enforce_bounds")?,
            satisfies_bounds: method(obj, "satisfies_bounds")?,
            extent_fraction: method(obj, "extent_fraction")?,
            err: Mutex::new(None),
            failed: AtomicBool::new(false),
            stop: Mutex::new(None),
        };
        let py = obj.py();
        let extent = match attr(obj, "max_extent")? {
            Some(v) => v.extract::<f64>().map_err(|_| {
                PyTypeError::new_err(format!("space.max_extent: must be a float, got {}", repr(&v)))
            })?,
            None => match &shared.bounds {
                Some((lo, hi)) => shared.call_distance(py, lo, hi)?,
                None => {
                    return Err(PyValueError::new_err(
                        "space.max_extent: required without bounds (the largest distance between two states: the default range and resolution are fractions of it)",
                    ))
                }
            },
        };
        if !(extent.is_finite() && extent > 0.0) {
            return Err(PyValueError::new_err(format!("space.max_extent: {extent} must be finite and > 0")));
        }
        shared.max_extent = extent;
        Ok(UserSpace(Arc::new(shared)))
    }

    /// A new plan begins: errors go to it and stop it.
    pub(crate) fn attach(&self, interrupt: &Interrupt) {
        *self.0.stop.lock().unwrap_or_else(|p| p.into_inner()) = Some(interrupt.clone());
        *self.0.err.lock().unwrap_or_else(|p| p.into_inner()) = None;
        self.0.failed.store(false, Ordering::Relaxed);
    }

    /// The first wrong answer or exception of the plan, if any.
    pub(crate) fn raise(&self) -> PyResult<()> {
        match self.0.err.lock().unwrap_or_else(|p| p.into_inner()).take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Runs `f` with the GIL unless a call failed before; a failure is kept and stops the plan.
    fn call<T>(&self, f: impl FnOnce(Python<'_>, &Shared) -> PyResult<T>) -> Option<T> {
        if self.0.failed.load(Ordering::Relaxed) {
            return None;
        }
        Python::with_gil(|py| match f(py, &self.0) {
            Ok(v) => Some(v),
            Err(e) => {
                self.0.err.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
                self.0.failed.store(true, Ordering::Relaxed);
                if let Some(i) = self.0.stop.lock().unwrap_or_else(|p| p.into_inner()).as_ref() {
                    i.fail();
                }
                None
            }
        })
    }
}

fn repr(v: &Bound<'_, PyAny>) -> String {
    v.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into())
}

impl Shared {
    fn call_distance(&self, py: Python<'_>, a: &[f64], b: &[f64]) -> PyResult<f64> {
        let (pa, pb) = (numpy::PyArray1::from_slice(py, a), numpy::PyArray1::from_slice(py, b));
        let v = self.distance.bind(py).call1((pa, pb))?;
        if v.is_instance_of::<pyo3::types::PyBool>() || v.is_none() {
            return Err(PyTypeError::new_err(format!(
                "space.distance: must return a float, got {}",
                repr(&v)
            )));
        }
        let d: f64 = v.extract().map_err(|_| {
            PyTypeError::new_err(format!("space.distance: must return a float, got {}", repr(&v)))
        })?;
        if !(d.is_finite() && d >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "space.distance: returned {d} for a={a:?}, b={b:?} (a distance is a finite float ≥ 0)"
            )));
        }
        Ok(d)
    }

    /// A method's answer as a state: shape (dim,), finite coordinates.
    fn state(&self, v: &Bound<'_, PyAny>, what: &str, out: &mut [f64]) -> PyResult<()> {
        if v.is_none() {
            return Err(PyTypeError::new_err(format!(
                "space.{what}: must return a state ({} floats), got None",
                self.dim
            )));
        }
        let a = as_array(v, &format!("space.{what}"))?;
        let (data, shape) = flat(&a);
        if shape != [self.dim] {
            let shape: Vec<String> = shape.iter().map(|n| n.to_string()).collect();
            let shape =
                if shape.len() == 1 { format!("({},)", shape[0]) } else { format!("({})", shape.join(", ")) };
            return Err(PyValueError::new_err(format!(
                "space.{what}: returned shape {shape}, expected ({},)",
                self.dim
            )));
        }
        if data.iter().any(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "space.{what}: returned {data:?}, which is not finite"
            )));
        }
        out.copy_from_slice(&data);
        Ok(())
    }

    fn in_box(&self, q: &[f64]) -> bool {
        match &self.bounds {
            Some((lo, hi)) => q.iter().zip(lo.iter().zip(hi)).all(|(x, (l, h))| x >= l && x <= h),
            None => true,
        }
    }
}

impl Metric for UserSpace {
    fn dim(&self) -> usize {
        self.0.dim
    }

    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.call(|py, s| s.call_distance(py, a, b)).unwrap_or(0.0)
    }

    fn is_symmetric(&self) -> bool {
        self.0.symmetric
    }
}

impl Space for UserSpace {
    fn unit_dim(&self) -> usize {
        self.0.unit_dim
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        let done = self.call(|py, s| {
            let (pa, pb) = (numpy::PyArray1::from_slice(py, a), numpy::PyArray1::from_slice(py, b));
            let v = s.interpolate.bind(py).call1((pa, pb, t))?;
            s.state(&v, "interpolate", out)
        });
        if done.is_none() {
            out.copy_from_slice(a);
        }
    }

    fn map_unit(&self, u: &[f64], out: &mut [f64]) {
        self.call(|py, s| {
            let v = s.sample.bind(py).call1((numpy::PyArray1::from_slice(py, u),))?;
            let mut q = vec![0.0; s.dim];
            s.state(&v, "sample", &mut q)?;
            if !s.in_box(&q) {
                return Err(PyValueError::new_err(format!(
                    "space.sample: returned {q:?}, outside space.bounds"
                )));
            }
            out.copy_from_slice(&q);
            Ok(())
        });
    }

    fn enforce_bounds(&self, q: &mut [f64]) {
        match &self.0.enforce_bounds {
            Some(f) => {
                self.call(|py, s| {
                    let arr = numpy::PyArray1::from_slice(py, q);
                    let v = f.bind(py).call1((&arr,))?;
                    // None: the method changed its argument in place.
                    let v = if v.is_none() { arr.into_any() } else { v };
                    s.state(&v, "enforce_bounds", q)
                });
            }
            None => {
                if let Some((lo, hi)) = &self.0.bounds {
                    for ((x, l), h) in q.iter_mut().zip(lo).zip(hi) {
                        *x = x.clamp(*l, *h);
                    }
                }
            }
        }
    }

    fn satisfies_bounds(&self, q: &[f64]) -> bool {
        match &self.0.satisfies_bounds {
            Some(f) => self
                .call(|py, _| {
                    strict_bool(
                        &f.bind(py).call1((numpy::PyArray1::from_slice(py, q),))?,
                        "space.satisfies_bounds",
                    )
                })
                .unwrap_or(true),
            None => self.0.in_box(q),
        }
    }

    fn max_extent(&self) -> f64 {
        self.0.max_extent
    }

    fn extent_fraction(&self, a: &[f64], b: &[f64]) -> f64 {
        let Some(f) = &self.0.extent_fraction else {
            return self.distance(a, b) / self.0.max_extent;
        };
        self.call(|py, _| {
            let (pa, pb) = (numpy::PyArray1::from_slice(py, a), numpy::PyArray1::from_slice(py, b));
            let v = f.bind(py).call1((pa, pb))?;
            let x: f64 = if v.is_instance_of::<pyo3::types::PyBool>() {
                f64::NAN
            } else {
                v.extract().unwrap_or(f64::NAN)
            };
            if !(x.is_finite() && x >= 0.0) {
                return Err(PyValueError::new_err(format!(
                    "space.extent_fraction: returned {} for a={a:?}, b={b:?} (a finite float ≥ 0)",
                    repr(&v)
                )));
            }
            Ok(x)
        })
        .unwrap_or(0.0)
    }

    fn name(&self) -> String {
        format!("{} (Python)", self.0.name)
    }

    fn boxed_clone(&self) -> Box<dyn Space> {
        Box::new(self.clone())
    }
}
