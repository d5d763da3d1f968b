//! `cfree.Path`: a geometric path with OMPL's `PathGeometric` measures and `PathSimplifier`
//! operations (`cfree::plan::Path`), validated by a scene (certified by default, or
//! discrete) or by a Python `is_valid` callable (discrete). A scene's operations run with
//! the GIL released; a callable's exceptions are re-raised once the operation stops (it is
//! then undone). Cost: that of the core operation, plus one Python call per state checked.

use super::{array2, as_array, points, value_err, PySpace};
use crate::convert::strict_bool;
use crate::planning::PyScene;
use cfree::local::Known;
use cfree::plan::{
    motion_cost, CertifiedPathValidator, DiscretePathValidator, Objective, Path, PathValidator, StateCost,
    Validation, DEFAULT_ROPE_DELTA_FRACTION, DEFAULT_ROPE_EQUIVALENCE,
};
use cfree::sample::{AnyEngine, EngineKind};
use cfree::space::{AnySpace, Metric, Space};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use std::time::{Duration, Instant};

/// How the path's operations are validated.
enum Checker {
    /// A scene's own checker (certified or discrete).
    Scene { scene: Py<PyScene>, validation: Validation },
    /// A Python callable `is_valid(q) -> bool`, discrete.
    Callable(PyObject),
    /// None: measures and re-sampling only.
    None,
}

/// A path of states of a space (`states`: (n, d) array-like, any layout or real dtype;
/// NaN or ±inf is an error naming the state): `cfree.Path(result.path, scene)` for a
/// planned path, or `cfree.Path(states, space=..., is_valid=...)`. Measures: `length()`,
/// `smoothness()` (OMPL's), `clearance()`. Operations mutate the path in place and return
/// whether it changed; each is validated (a scene: certified unless
/// `validation="discrete"`; a callable: discrete at `resolution`, 0.01 of the space's
/// extent unless given) and never makes the path longer or invalid. Random choices come
/// from an engine seeded by `seed`.
#[pyclass(name = "Path", module = "cfree")]
pub struct PyPath {
    inner: Path<AnySpace>,
    checker: Checker,
    resolution: f64,
    max_step: f64,
    rng: AnyEngine,
}

/// Runs `op` with the path's validator; a callable's first exception is raised afterwards
/// (and the path restored as it was).
macro_rules! with_validator {
    ($self:ident, $py:ident, |$p:ident, $v:ident, $rng:ident| $body:expr) => {{
        let space = $self.inner.space().clone();
        let (res, max_step) = ($self.resolution, $self.max_step);
        let $rng = &mut $self.rng;
        let $p = &mut $self.inner;
        match &$self.checker {
            Checker::Scene { scene, validation } => {
                let scene = scene.borrow($py);
                let sc = &scene.inner;
                if *validation == Validation::Certified {
                    $py.allow_threads(|| {
                        let mut $v = CertifiedPathValidator::new(space, sc.clearance_query());
                        Ok($body)
                    })
                } else {
                    $py.allow_threads(|| {
                        let mut $v = DiscretePathValidator::new(space, res, |q: &[f64]| sc.is_valid(q))
                            .map_err(value_err)?;
                        $v.validator.cap_step(max_step);
                        Ok($body)
                    })
                }
            }
            Checker::Callable(f) => {
                let f = f.bind($py);
                let error: std::cell::RefCell<Option<PyErr>> = std::cell::RefCell::new(None);
                let check = |q: &[f64]| -> bool {
                    if error.borrow().is_some() {
                        return false;
                    }
                    let arr = numpy::PyArray1::from_slice($py, q);
                    match f.call1((arr,)).and_then(|v| strict_bool(&v, "is_valid")) {
                        Ok(b) => b,
                        Err(e) => {
                            *error.borrow_mut() = Some(e);
                            false
                        }
                    }
                };
                let before = $p.clone();
                let mut $v = DiscretePathValidator::new(space, res, check).map_err(value_err)?;
                $v.validator.cap_step(max_step);
                let out = $body;
                drop($v);
                match error.into_inner() {
                    Some(e) => {
                        *$p = before;
                        Err(e)
                    }
                    None => Ok(out),
                }
            }
            Checker::None => Err(PyValueError::new_err(
                "path: this operation needs a validity check (give a scene, or space= with is_valid=)",
            )),
        }
    }};
}

#[pymethods]
impl PyPath {
    #[new]
    #[pyo3(signature = (states, scene = None, *, space = None, is_valid = None, validation = None,
        resolution = None, seed = 0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        states: &Bound<'_, PyAny>,
        scene: Option<Py<PyScene>>,
        space: Option<PyRef<'_, PySpace>>,
        is_valid: Option<PyObject>,
        validation: Option<String>,
        resolution: Option<f64>,
        seed: u64,
    ) -> PyResult<Self> {
        let (sp, checker, res, max_step) = match (&scene, space, is_valid) {
            (Some(_), Some(_), _) => {
                return Err(PyValueError::new_err("space: give a scene or a space, not both"))
            }
            (Some(s), None, f) => {
                let sc = s.borrow(py);
                let space = sc.inner.space.clone();
                let (res, step) = (sc.inner.planner.resolution, sc.inner.planner.max_step);
                drop(sc);
                let validation: Validation = match &validation {
                    Some(v) => v.parse().map_err(value_err)?,
                    None if f.is_some() => Validation::Discrete,
                    None => Validation::Certified,
                };
                match f {
                    Some(f) => {
                        if validation == Validation::Certified {
                            return Err(PyValueError::new_err(
                                "validation: 'certified' needs the scene's own checker (leave is_valid out)",
                            ));
                        }
                        (space, Checker::Callable(f), res, step)
                    }
                    None => (space, Checker::Scene { scene: s.clone_ref(py), validation }, res, step),
                }
            }
            (None, Some(sp), f) => {
                if validation.as_deref().is_some_and(|v| v.parse() == Ok(Validation::Certified)) {
                    return Err(PyValueError::new_err(
                        "validation: 'certified' needs a scene's clearance query; a callable is validated discretely",
                    ));
                }
                if let Some(v) = &validation {
                    v.parse::<Validation>().map_err(value_err)?;
                }
                let checker = match f {
                    Some(f) => Checker::Callable(f),
                    None => Checker::None,
                };
                (sp.inner.clone(), checker, 0.01, 0.0)
            }
            (None, None, _) => {
                return Err(PyTypeError::new_err(
                    "Path: needs a scene, or space= (with is_valid= to simplify)",
                ))
            }
        };
        if let Checker::Callable(f) = &checker {
            if !f.bind(py).is_callable() {
                return Err(PyTypeError::new_err("is_valid: must be callable (q: numpy array) -> bool"));
            }
        }
        let resolution = resolution.unwrap_or(res);
        // The resolution is checked now, not at the first operation.
        cfree::local::MotionValidator::new(sp.clone(), resolution).map_err(value_err)?;
        let arr = as_array(states, "states")?;
        let d = sp.dim();
        let pts = points(&arr, d, "states")?;
        let inner = Path::new(sp, pts.data.into_owned()).map_err(value_err)?;
        Ok(PyPath {
            inner,
            checker,
            resolution,
            max_step,
            rng: AnyEngine::from_kind(EngineKind::Pcg64, seed),
        })
    }

    /// The states, an (n, d) array (a copy).
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        array2(py, self.inner.flat().to_vec(), self.inner.len(), self.inner.dim())
    }

    /// The space.
    #[getter]
    fn space(&self) -> PySpace {
        super::space_of(self.inner.space().clone())
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// Sum of the distances between consecutive states, in the space's metric.
    fn length(&self) -> f64 {
        self.inner.length()
    }

    /// OMPL's smoothness: Σ (2·(π − angle) / (a + b))² over consecutive segment pairs (0 for
    /// a straight path; lower is smoother).
    fn smoothness(&self) -> f64 {
        self.inner.smoothness()
    }

    /// The smallest clearance of the states: `clearance(q) -> float` if given, else the
    /// scene's distance from the robot to the obstacles (0 in collision).
    #[pyo3(signature = (clearance = None))]
    fn clearance(&self, py: Python<'_>, clearance: Option<PyObject>) -> PyResult<f64> {
        match (clearance, &self.checker) {
            (Some(f), _) => {
                let f = f.bind(py);
                let mut err = None;
                let c = self.inner.clearance(|q| {
                    if err.is_some() {
                        return f64::NAN;
                    }
                    match f.call1((numpy::PyArray1::from_slice(py, q),)).and_then(|v| v.extract::<f64>()) {
                        Ok(d) => d,
                        Err(e) => {
                            err = Some(e);
                            f64::NAN
                        }
                    }
                });
                match err {
                    Some(e) => Err(e),
                    None => Ok(c),
                }
            }
            (None, Checker::Scene { scene, .. }) => {
                let s = scene.borrow(py);
                Ok(self.inner.clearance(|q| s.inner.clearance(q, f64::INFINITY)))
            }
            (None, _) => Err(PyValueError::new_err(
                "clearance: give a clearance(q) -> float callable (only a scene has its own)",
            )),
        }
    }

    /// Adds states: `interpolate(count)` spreads states along the path until it has
    /// `count` (OMPL's interpolate(count)); `interpolate(step=s)` puts consecutive states at
    /// most s apart; `interpolate()` uses the validation resolution's step.
    #[pyo3(signature = (count = None, *, step = None))]
    fn interpolate(&mut self, count: Option<usize>, step: Option<f64>) -> PyResult<()> {
        match (count, step) {
            (Some(_), Some(_)) => Err(PyValueError::new_err("interpolate: give count or step, not both")),
            (Some(c), None) => {
                self.inner.interpolate(c);
                Ok(())
            }
            (None, Some(s)) => self.inner.interpolate_step(s).map_err(value_err),
            (None, None) => {
                let mut step = self.resolution * self.inner.space().max_extent();
                if self.max_step > 0.0 {
                    step = step.min(self.max_step);
                }
                self.inner.interpolate_step(step).map_err(value_err)
            }
        }
    }

    /// Adds the midpoint of every segment.
    fn subdivide(&mut self) {
        self.inner.subdivide()
    }

    /// Reverses the path.
    fn reverse(&mut self) {
        self.inner.reverse()
    }

    /// A copy of the path (same validation; the copy's engine continues from this one's state).
    fn copy(&self, py: Python<'_>) -> Self {
        let checker = match &self.checker {
            Checker::Scene { scene, validation } => {
                Checker::Scene { scene: scene.clone_ref(py), validation: *validation }
            }
            Checker::Callable(f) => Checker::Callable(f.clone_ref(py)),
            Checker::None => Checker::None,
        };
        PyPath {
            inner: self.inner.clone(),
            checker,
            resolution: self.resolution,
            max_step: self.max_step,
            rng: self.rng.clone(),
        }
    }

    /// Whether every state and every motion between consecutive states is valid.
    fn check(&mut self, py: Python<'_>) -> PyResult<bool> {
        with_validator!(self, py, |p, v, _rng| p.check(&mut v))
    }

    /// OMPL's reduceVertices: joins random pairs of states directly when the motion is
    /// valid (0 = as many steps as states). Returns whether the path changed.
    #[pyo3(signature = (max_steps = 0, max_empty_steps = 0, range_ratio = 0.33))]
    fn reduce_vertices(
        &mut self,
        py: Python<'_>,
        max_steps: usize,
        max_empty_steps: usize,
        range_ratio: f64,
    ) -> PyResult<bool> {
        ratio("range_ratio", range_ratio)?;
        with_validator!(self, py, |p, v, rng| p.reduce_vertices(
            &mut v,
            rng,
            max_steps,
            max_empty_steps,
            range_ratio
        ))
    }

    /// OMPL's shortcutPath: partial shortcuts between random points along the path (inside
    /// segments too), within `range_ratio` of the length of each other, snapped to vertices
    /// closer than `snap_to_vertex` of the length. Returns whether the path changed.
    #[pyo3(signature = (max_steps = 0, max_empty_steps = 0, range_ratio = 0.33, snap_to_vertex = 0.005))]
    fn shortcut(
        &mut self,
        py: Python<'_>,
        max_steps: usize,
        max_empty_steps: usize,
        range_ratio: f64,
        snap_to_vertex: f64,
    ) -> PyResult<bool> {
        ratio("range_ratio", range_ratio)?;
        ratio("snap_to_vertex", snap_to_vertex)?;
        with_validator!(self, py, |p, v, rng| p.shortcut(
            &mut v,
            rng,
            max_steps,
            max_empty_steps,
            range_ratio,
            snap_to_vertex
        ))
    }

    /// OMPL's collapseCloseVertices: joins the closest non-consecutive pairs of states
    /// directly when the motion is valid. Returns whether the path changed.
    #[pyo3(signature = (max_steps = 0, max_empty_steps = 0))]
    fn collapse_close_vertices(
        &mut self,
        py: Python<'_>,
        max_steps: usize,
        max_empty_steps: usize,
    ) -> PyResult<bool> {
        with_validator!(self, py, |p, v, _rng| p.collapse_close_vertices(&mut v, max_steps, max_empty_steps))
    }

    /// OMPL's smoothBSpline: up to `max_steps` passes of subdivision and corner cutting
    /// (moves longer than `min_change` only). Returns whether the path changed.
    #[pyo3(signature = (max_steps = 5, min_change = 0.0))]
    fn smooth_bspline(&mut self, py: Python<'_>, max_steps: usize, min_change: f64) -> PyResult<bool> {
        if !(min_change >= 0.0 && min_change.is_finite()) {
            return Err(PyValueError::new_err(format!("min_change: {min_change} must be finite and ≥ 0")));
        }
        with_validator!(self, py, |p, v, _rng| p.smooth_bspline(&mut v, max_steps, min_change))
    }

    /// OMPL's simplify: reduce vertices, collapse close vertices, shortcuts, B-spline
    /// smoothing, repeated while it still shortens the path; the repeats stop after `time`
    /// seconds (None: no limit, as `simplify_max`). Returns whether the path got shorter.
    #[pyo3(signature = (time = None))]
    fn simplify(&mut self, py: Python<'_>, time: Option<f64>) -> PyResult<bool> {
        let deadline = match time {
            None => None,
            Some(t) if t >= 0.0 && t.is_finite() => {
                Some(Instant::now() + Duration::from_secs_f64(t.min(1e9)))
            }
            Some(t) => {
                return Err(PyValueError::new_err(format!("time: {t} must be finite and ≥ 0 seconds")))
            }
        };
        with_validator!(self, py, |p, v, rng| p.simplify(&mut v, rng, deadline))
    }

    /// OMPL's simplifyMax (what `cfree.plan(..., simplify=True)` does). Returns whether the
    /// path got shorter.
    fn simplify_max(&mut self, py: Python<'_>) -> PyResult<bool> {
        with_validator!(self, py, |p, v, rng| p.simplify_max(&mut v, rng))
    }

    /// OMPL's ropeShortcutPath (RRT-Rope): subdivides the path at `delta` (None: 0.01 of
    /// the space's extent) and joins each state to the farthest one a valid motion reaches,
    /// deterministically, until the path is straight within `equivalence_tolerance` × delta.
    /// Every new piece is validated as it stands. Returns whether the path got shorter.
    #[pyo3(signature = (delta = None, equivalence_tolerance = DEFAULT_ROPE_EQUIVALENCE))]
    fn rope_shortcut(
        &mut self,
        py: Python<'_>,
        delta: Option<f64>,
        equivalence_tolerance: f64,
    ) -> PyResult<bool> {
        let extent = self.inner.space().max_extent();
        let delta = delta.unwrap_or(DEFAULT_ROPE_DELTA_FRACTION * extent);
        if !(delta > 0.0 && delta.is_finite()) {
            return Err(PyValueError::new_err(format!("delta: {delta} must be finite and > 0")));
        }
        if delta < 1e-9 * extent {
            return Err(PyValueError::new_err(format!(
                "delta: {delta} is below 1e-9 of the space's extent {extent} (too many states)"
            )));
        }
        if !(equivalence_tolerance >= 0.0 && equivalence_tolerance.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "equivalence_tolerance: {equivalence_tolerance} must be finite and ≥ 0"
            )));
        }
        with_validator!(self, py, |p, v, _rng| p.rope_shortcut(&mut v, delta, equivalence_tolerance))
    }

    /// OMPL's perturbPath: moves random points of the path (mostly on its costliest
    /// segments) `step_size` (None: 0.05 of the space's extent) towards random states,
    /// keeping each move whose motions are valid and cheaper. The cost is the length, or
    /// with `state_cost(q) -> float` OMPL's state-cost integral (trapezoids at the path's
    /// resolution): the objective shortcutting cannot improve. Returns whether the path
    /// changed; its cost never rises (its length may, under a state cost).
    #[pyo3(signature = (step_size = None, *, state_cost = None, max_steps = 0, max_empty_steps = 0,
        snap_to_vertex = 0.005))]
    fn perturb(
        &mut self,
        py: Python<'_>,
        step_size: Option<f64>,
        state_cost: Option<PyObject>,
        max_steps: usize,
        max_empty_steps: usize,
        snap_to_vertex: f64,
    ) -> PyResult<bool> {
        let space = self.inner.space().clone();
        let step = step_size.unwrap_or(0.05 * space.max_extent());
        if !(step > 0.0 && step.is_finite()) {
            return Err(PyValueError::new_err(format!("step_size: {step} must be finite and > 0")));
        }
        ratio("snap_to_vertex", snap_to_vertex)?;
        let before = self.inner.clone();
        let resolution = self.resolution;
        let objective = match &state_cost {
            None => Objective::PathLength,
            Some(f) => {
                let f = f.clone_ref(py);
                let err = std::sync::Arc::new(std::sync::Mutex::new(None::<PyErr>));
                let sink = err.clone();
                let o = Objective::StateCost(StateCost::new(move |q: &[f64]| {
                    Python::with_gil(|py| {
                        if sink.lock().map(|e| e.is_some()).unwrap_or(true) {
                            return 0.0;
                        }
                        let arr = numpy::PyArray1::from_slice(py, q);
                        match f.bind(py).call1((arr,)).and_then(|v| v.extract::<f64>()) {
                            Ok(c) if c.is_finite() => c,
                            Ok(c) => {
                                let e = PyValueError::new_err(format!(
                                    "state_cost: returned {c}, not a finite number"
                                ));
                                if let Ok(mut slot) = sink.lock() {
                                    *slot = Some(e);
                                }
                                0.0
                            }
                            Err(e) => {
                                if let Ok(mut slot) = sink.lock() {
                                    *slot = Some(e);
                                }
                                0.0
                            }
                        }
                    })
                }));
                let out =
                    self.perturb_with(py, &o, step, max_steps, max_empty_steps, snap_to_vertex, resolution);
                let raised = err.lock().ok().and_then(|mut e| e.take());
                if let Some(e) = raised {
                    self.inner = before;
                    return Err(e);
                }
                return out;
            }
        };
        self.perturb_with(py, &objective, step, max_steps, max_empty_steps, snap_to_vertex, resolution)
    }

    /// OMPL's checkAndRepair: invalid interior states are replaced by valid ones sampled
    /// near them (up to `attempts` samples each). Returns (was valid, is valid now).
    #[pyo3(signature = (attempts = 100))]
    fn check_and_repair(&mut self, py: Python<'_>, attempts: usize) -> PyResult<(bool, bool)> {
        with_validator!(self, py, |p, v, rng| p.check_and_repair(&mut v, rng, attempts))
    }

    /// Whether the motion between states i and i + 1 is valid (for tests and debugging).
    fn segment_valid(&mut self, py: Python<'_>, i: usize) -> PyResult<bool> {
        if i + 1 >= self.inner.len() {
            return Err(PyValueError::new_err(format!(
                "i: {i} is not a segment of a path of {} states",
                self.inner.len()
            )));
        }
        let (a, b) = (self.inner.state(i).to_vec(), self.inner.state(i + 1).to_vec());
        with_validator!(self, py, |_p, v, _rng| v.motion(&a, &b, Known::Both))
    }

    fn __repr__(&self) -> String {
        format!(
            "cfree.Path({} states in {}, length={:.6})",
            self.inner.len(),
            self.inner.space().name(),
            self.inner.length()
        )
    }
}

impl PyPath {
    /// [`Path::perturb`] with `objective`'s motion cost (at `resolution`, as the path's
    /// discrete checks).
    #[allow(clippy::too_many_arguments)]
    fn perturb_with(
        &mut self,
        py: Python<'_>,
        objective: &Objective,
        step: f64,
        max_steps: usize,
        max_empty_steps: usize,
        snap: f64,
        resolution: f64,
    ) -> PyResult<bool> {
        let space = self.inner.space().clone();
        let mut cost = |a: &[f64], b: &[f64]| {
            motion_cost(objective, &space, resolution, None, a, b)
                .expect("length and state costs are additive")
        };
        with_validator!(self, py, |p, v, rng| p.perturb(
            &mut v,
            rng,
            &mut cost,
            step,
            max_steps,
            max_empty_steps,
            snap
        ))
    }
}

fn ratio(name: &str, x: f64) -> PyResult<()> {
    if (0.0..=1.0).contains(&x) {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!("{name}: {x} must be a fraction in [0, 1]")))
    }
}

/// Registers `Path`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPath>()
}
