//! The Python callables that check a plan defined in Python: `is_valid` per state or in
//! batches (one Python call per state, or per motion), and `clearance` for certified
//! validation. The GIL is held throughout; the first exception a callable raises stops the
//! planner and is raised after it.

use crate::convert::{strict_bool, strict_bools};
use crate::value_err;
use cfree::local::Clearance;
use cfree::plan::{plan as run_plan, plan_batched, plan_with_clearance, PlanOptions, PlanResult, Problem};
use cfree::space::{AnySpace, Metric, Space};
use numpy::PyArrayMethods;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

#[allow(clippy::too_many_arguments)]
pub(super) fn with_callable(
    py: Python<'_>,
    problem: &Problem<AnySpace>,
    f: PyObject,
    o: &PlanOptions,
    batch: Option<bool>,
    clearance: Option<UserClearance<'_, '_>>,
    interrupt: &crate::Interrupt,
    search: Option<&mut cfree::plan::Search<AnySpace>>,
) -> PyResult<PlanResult> {
    let f = f.bind(py);
    if !f.is_callable() {
        return Err(PyTypeError::new_err("is_valid: must be callable (q: numpy array) -> bool"));
    }
    // A callable declares batches with `batch=True` here or a true `batch` attribute.
    let batch = match batch {
        Some(b) => b,
        None => f.getattr("batch").ok().and_then(|v| v.is_truthy().ok()).unwrap_or(false),
    };
    let error: std::cell::RefCell<Option<PyErr>> = std::cell::RefCell::new(None);
    let fail = |e: PyErr| {
        error.borrow_mut().get_or_insert(e);
        interrupt.fail();
    };
    let d = problem.start.len();
    // Calls f on an (n, d) array and writes its n answers into `out`.
    let call_rows = |states: &[f64], out: &mut [bool]| {
        if error.borrow().is_some() {
            out.fill(false);
            return;
        }
        let n = out.len();
        let result = numpy::PyArray1::from_slice(py, states)
            .reshape([n, d])
            .and_then(|arr| f.call1((arr,)))
            .and_then(|v| strict_bools(&v, "is_valid"));
        match result {
            Ok(v) if v.len() == n => out.copy_from_slice(&v),
            Ok(v) => {
                out.fill(false);
                fail(PyValueError::new_err(format!(
                    "is_valid: a batch of {n} states gave {} answers (expected one per row)",
                    v.len()
                )));
            }
            Err(e) => {
                out.fill(false);
                fail(e);
            }
        }
    };
    let r = if let Some(mut c) = clearance {
        // Certified: motions are proven free by the clearance callable; is_valid checks the
        // sampled states only (one row at a time for a batch callable).
        c.error = Some(&error);
        c.interrupt = Some(interrupt);
        let arg = StateArg::new(py, d);
        let check = |q: &[f64]| -> bool {
            if error.borrow().is_some() {
                return false;
            }
            if batch {
                let mut out = [false];
                call_rows(q, &mut out);
                return out[0];
            }
            match arg.call(f, q) {
                Ok(b) => b,
                Err(e) => {
                    fail(e);
                    false
                }
            }
        };
        match search {
            Some(s) => s.plan_with_clearance(problem, check, c, o),
            None => plan_with_clearance(problem, check, c, o),
        }
    } else if batch {
        let single = |q: &[f64]| {
            let mut out = [false];
            call_rows(q, &mut out);
            out[0]
        };
        match search {
            Some(s) => s.plan_batched(problem, single, call_rows, o),
            None => plan_batched(problem, single, call_rows, o),
        }
    } else {
        let arg = StateArg::new(py, d);
        let check = |q: &[f64]| -> bool {
            if error.borrow().is_some() {
                return false;
            }
            match arg.call(f, q) {
                Ok(b) => b,
                Err(e) => {
                    fail(e);
                    false
                }
            }
        };
        match search {
            Some(s) => s.plan(problem, check, o),
            None => run_plan(problem, check, o),
        }
    };
    if let Some(e) = error.into_inner() {
        return Err(e);
    }
    interrupt.raise()?;
    r.map_err(value_err)
}

/// A Python `clearance(q) -> float` callable as a [`Clearance`]: the distance from the robot
/// at q to the nearest obstacle (≤ 0 in collision), with the rigid motion bound of the space
/// ([`cfree::local::rigid_motion_bound`]; SE(2) and SE(3) need `robot_radius`, the largest
/// distance of a robot point from its reference point). An exception, or an answer that is
/// not a finite or infinite float (NaN, a string), stops the plan and is raised.
pub(super) struct UserClearance<'py, 'e> {
    f: Bound<'py, PyAny>,
    arg: numpy::ndarray::Array1<f64>,
    space: AnySpace,
    radius: f64,
    error: Option<&'e std::cell::RefCell<Option<PyErr>>>,
    interrupt: Option<&'e crate::Interrupt>,
}

impl<'py> UserClearance<'py, '_> {
    pub(super) fn new(
        py: Python<'py>,
        f: &PyObject,
        space: &AnySpace,
        radius: Option<f64>,
    ) -> PyResult<Self> {
        let f = f.bind(py).clone();
        if !f.is_callable() {
            return Err(PyTypeError::new_err("clearance: must be callable (q: numpy array) -> float"));
        }
        let rigid = matches!(space, AnySpace::Se2(_) | AnySpace::Se3(_));
        let radius = match radius {
            Some(r) if r.is_finite() && r >= 0.0 => r,
            Some(r) => {
                return Err(PyValueError::new_err(format!(
                    "robot_radius: {r} must be a finite distance ≥ 0"
                )))
            }
            None if rigid => {
                return Err(PyValueError::new_err(format!(
                    "robot_radius: required with clearance= on {} (the largest distance of a robot point from its reference point bounds how far the robot moves when it turns)",
                    space.name()
                )))
            }
            None => 0.0,
        };
        let probe = vec![0.0; space.dim()];
        if cfree::local::rigid_motion_bound(space, radius, &probe, &probe).is_none() {
            return Err(PyValueError::new_err(format!(
                "clearance: certified validation has no motion bound on {} (R^n, SE(2), SE(3), Dubins and Reeds–Shepp spaces have one)",
                space.name()
            )));
        }
        Ok(UserClearance {
            f,
            arg: numpy::ndarray::Array1::zeros(space.dim()),
            space: space.clone(),
            radius,
            error: None,
            interrupt: None,
        })
    }

    fn fail(&self, e: PyErr) {
        if let Some(err) = self.error {
            err.borrow_mut().get_or_insert(e);
        }
        if let Some(i) = self.interrupt {
            i.fail();
        }
    }
}

impl Clearance for UserClearance<'_, '_> {
    fn clearance(&mut self, q: &[f64], _enough: f64) -> f64 {
        if self.error.is_some_and(|e| e.borrow().is_some()) {
            return -1.0;
        }
        self.arg.as_slice_mut().expect("contiguous").copy_from_slice(q);
        let arr = numpy::PyArray1::from_array(self.f.py(), &self.arg);
        let answer = self.f.call1((arr,)).and_then(|v| {
            if v.is_instance_of::<pyo3::types::PyBool>() {
                return Err(PyTypeError::new_err("clearance: must return a float (a distance), not a bool"));
            }
            v.extract::<f64>().map_err(|_| {
                PyTypeError::new_err(format!(
                    "clearance: must return a float (a distance), got {}",
                    v.get_type().name().map(|n| n.to_string()).unwrap_or_default()
                ))
            })
        });
        match answer {
            Ok(d) if !d.is_nan() => d,
            Ok(_) => {
                self.fail(PyValueError::new_err(format!("clearance: returned nan at {q:?}")));
                -1.0
            }
            Err(e) => {
                self.fail(e);
                -1.0
            }
        }
    }

    fn motion_bound(&self, a: &[f64], b: &[f64]) -> f64 {
        cfree::local::rigid_motion_bound(&self.space, self.radius, a, b).unwrap_or(f64::INFINITY)
    }
}

/// An array we alone hold, with its data pointer.
type Reusable<'py> = (Bound<'py, numpy::PyArray1<f64>>, *mut f64);

/// The 1-D array handed to a per-state `is_valid`. Allocating a fresh numpy array per call
/// costs ~1.1k instructions (allocation, header, deallocation: 4% of a Python-checked plan
/// on the narrow passage, measured with cachegrind), so one array is
/// reused while the callable keeps no reference to it: after each call the array is taken
/// back only when its reference count is 1 (nobody else can see it: no name, no view, no
/// container holds it) and its dtype, shape, strides and data pointer are still the ones it
/// was made with. Otherwise the next call gets a new array, so a callable that stores its
/// argument (e.g. appends it to a list) sees each state unchanged.
struct StateArg<'py> {
    py: Python<'py>,
    d: usize,
    free: std::cell::RefCell<Option<Reusable<'py>>>,
}

impl<'py> StateArg<'py> {
    fn new(py: Python<'py>, d: usize) -> Self {
        StateArg { py, d, free: std::cell::RefCell::new(None) }
    }

    /// Calls `f(q)` and reads its answer, which must be a bool (`strict_bool`).
    fn call(&self, f: &Bound<'py, PyAny>, q: &[f64]) -> PyResult<bool> {
        let taken = self.free.borrow_mut().take();
        let (arr, data) = match taken {
            Some((arr, data)) => {
                // SAFETY: `arr` is referenced by nobody but us (checked when it came back),
                // is C-contiguous float64 of length d = q.len(), and `data` is its buffer.
                unsafe { std::ptr::copy_nonoverlapping(q.as_ptr(), data, q.len()) };
                (arr, data)
            }
            None => {
                let arr = numpy::PyArray1::from_slice(self.py, q);
                let data = arr.data();
                (arr, data)
            }
        };
        let answer = f.call1((&arr,)).and_then(|v| strict_bool(&v, "is_valid"));
        if arr.get_refcnt() == 1 && self.unchanged(&arr, data) {
            *self.free.borrow_mut() = Some((arr, data));
        }
        answer
    }

    fn unchanged(&self, arr: &Bound<'py, numpy::PyArray1<f64>>, data: *mut f64) -> bool {
        use numpy::{PyArrayDescrMethods, PyUntypedArrayMethods};
        arr.data() == data
            && arr.ndim() == 1
            && arr.shape() == [self.d]
            && arr.strides() == [std::mem::size_of::<f64>() as isize]
            && arr.dtype().is_equiv_to(&numpy::dtype::<f64>(self.py))
    }
}
