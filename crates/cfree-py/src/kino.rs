//! Python bindings of `cfree::kino`: systems, integrators, the ODE and Rapier simulators,
//! any Python object that implements the simulator protocol (`save`, `restore`, `apply`,
//! `step`, `state`), control-based RRT / EST, SST (anytime, with the best cost over time) and
//! replay. Planning holds the GIL when a
//! Python simulator or validity callable is involved; their exceptions are re-raised after
//! the planner stops.

use super::{array2, value_err, PySpace};
use crate::convert::strict_bool;
use cfree::kino::{
    self, AnySystem, ControlSpace, DoubleIntegrator, Edge, Integrator, KinematicCar, KinoOptions,
    KinoProblem, KinoResult, OdeSimulator, Pendulum, Rapier3Saved, Rapier3Sim, RapierSaved, RapierSim,
    SecondOrderCar, Simulator, System, Unicycle,
};
use cfree::space::{AnySpace, Metric};
use cfree::Error;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::cell::RefCell;
use std::sync::Arc;

/// A controlled system ẋ = f(x, u) (made by `cfree.kino.Unicycle`, `Car`, `SecondOrderCar`,
/// `DoubleIntegrator`, `Pendulum`).
#[pyclass(name = "System", module = "cfree.kino")]
#[derive(Clone)]
pub(crate) struct PySystem {
    inner: AnySystem,
}

#[pymethods]
impl PySystem {
    #[getter]
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    /// The state space (distance, sampling, bounds).
    #[getter]
    fn state_space(&self) -> PySpace {
        PySpace { inner: self.inner.state_space().clone() }
    }
    #[getter]
    fn control_lower(&self) -> Vec<f64> {
        self.inner.control_space().lower().to_vec()
    }
    #[getter]
    fn control_upper(&self) -> Vec<f64> {
        self.inner.control_space().upper().to_vec()
    }
    /// f(x, u) for a control inside the bounds.
    fn derivative(&self, x: Vec<f64>, u: Vec<f64>) -> PyResult<Vec<f64>> {
        self.inner.state_space().check(&x).map_err(value_err)?;
        self.inner.control_space().check(&u).map_err(value_err)?;
        let mut p = vec![];
        self.inner.prepare_control(&u, &mut p);
        let mut dx = vec![0.0; x.len()];
        self.inner.derivative(&x, &p, &mut dx);
        Ok(dx)
    }
    /// Integrates from `x` under `u` for `duration` seconds with sub-steps of at most `h`;
    /// returns the (n + 1, dim) states at every sub-step, `x` first.
    #[pyo3(signature = (x, u, duration, h = 0.01, integrator = "rk4"))]
    fn integrate<'py>(
        &self,
        py: Python<'py>,
        x: Vec<f64>,
        u: Vec<f64>,
        duration: f64,
        h: f64,
        integrator: &str,
    ) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        let method = Integrator::from_name(integrator).map_err(value_err)?;
        if !(duration >= 0.0 && duration.is_finite()) {
            return Err(PyValueError::new_err(format!("duration: must be finite and ≥ 0 (got {duration})")));
        }
        let mut sim = OdeSimulator::new(self.inner.clone(), method, h, &x).map_err(value_err)?;
        sim.apply(&u).map_err(value_err)?;
        let n = (duration / h).ceil() as usize;
        if n > 10_000_000 {
            return Err(PyValueError::new_err(format!("duration / h: {n} steps is too many")));
        }
        let mut out = x.clone();
        let sub = if n > 0 { duration / n as f64 } else { 0.0 };
        for _ in 0..n {
            sim.step(sub).map_err(value_err)?;
            out.extend_from_slice(sim.state());
        }
        array2(py, out, n + 1, x.len())
    }
    fn __repr__(&self) -> String {
        format!("cfree.kino.System({})", self.inner.name())
    }
}

fn sys(inner: AnySystem) -> PySystem {
    PySystem { inner }
}

/// Kinematic unicycle (x, y, θ) with controls (v, ω).
#[pyfunction]
#[pyo3(signature = (lower, upper, speed = [-1.0, 1.0], turn_rate = 1.0))]
pub(crate) fn unicycle(
    lower: [f64; 2],
    upper: [f64; 2],
    speed: [f64; 2],
    turn_rate: f64,
) -> PyResult<PySystem> {
    Ok(sys(AnySystem::Unicycle(Unicycle::new(lower, upper, speed, turn_rate).map_err(value_err)?)))
}

/// Kinematic car (x, y, θ) with controls (v, φ): θ' = v tan φ / wheelbase.
#[pyfunction]
#[pyo3(signature = (lower, upper, speed = [0.0, 1.0], max_steer = 0.6, wheelbase = 0.5))]
pub(crate) fn car(
    lower: [f64; 2],
    upper: [f64; 2],
    speed: [f64; 2],
    max_steer: f64,
    wheelbase: f64,
) -> PyResult<PySystem> {
    Ok(sys(AnySystem::Car(KinematicCar::new(lower, upper, speed, max_steer, wheelbase).map_err(value_err)?)))
}

/// Second-order car (x, y, θ, v, φ) with controls (acceleration, steering rate).
#[pyfunction]
#[pyo3(signature = (lower, upper, speed = [-1.0, 2.0], max_steer = 0.6, wheelbase = 0.5, max_accel = 1.0, max_steer_rate = 1.0))]
pub(crate) fn second_order_car(
    lower: [f64; 2],
    upper: [f64; 2],
    speed: [f64; 2],
    max_steer: f64,
    wheelbase: f64,
    max_accel: f64,
    max_steer_rate: f64,
) -> PyResult<PySystem> {
    Ok(sys(AnySystem::Car2(
        SecondOrderCar::new(lower, upper, speed, max_steer, wheelbase, max_accel, max_steer_rate)
            .map_err(value_err)?,
    )))
}

/// Double-integrator point mass in 2D or 3D: state (p, v), control a.
#[pyfunction]
#[pyo3(signature = (lower, upper, max_speed = 2.0, max_accel = 1.0))]
pub(crate) fn double_integrator(
    lower: Vec<f64>,
    upper: Vec<f64>,
    max_speed: f64,
    max_accel: f64,
) -> PyResult<PySystem> {
    Ok(sys(AnySystem::DoubleIntegrator(
        DoubleIntegrator::new(&lower, &upper, max_speed, max_accel).map_err(value_err)?,
    )))
}

/// Damped pendulum (θ, ω), θ = 0 hanging down, control τ.
#[pyfunction]
#[pyo3(signature = (mass = 1.0, length = 1.0, damping = 0.1, max_speed = 8.0, max_torque = 3.0))]
pub(crate) fn pendulum(
    mass: f64,
    length: f64,
    damping: f64,
    max_speed: f64,
    max_torque: f64,
) -> PyResult<PySystem> {
    Ok(sys(AnySystem::Pendulum(
        Pendulum::new(mass, length, damping, max_speed, max_torque).map_err(value_err)?,
    )))
}

/// A system integrated at a fixed step: `save()` → state array, `restore(s)`, `apply(u)`,
/// `step(dt)`, `state()`.
#[pyclass(name = "OdeSimulator", module = "cfree.kino")]
pub(crate) struct PyOdeSim {
    inner: OdeSimulator<AnySystem>,
}

#[pymethods]
impl PyOdeSim {
    #[new]
    #[pyo3(signature = (system, start, integrator = "rk4", h = 0.02))]
    fn new(system: &PySystem, start: Vec<f64>, integrator: &str, h: f64) -> PyResult<Self> {
        let m = Integrator::from_name(integrator).map_err(value_err)?;
        Ok(PyOdeSim { inner: OdeSimulator::new(system.inner.clone(), m, h, &start).map_err(value_err)? })
    }
    #[getter]
    fn space(&self) -> PySpace {
        PySpace { inner: self.inner.system().state_space().clone() }
    }
    fn save(&self) -> Vec<f64> {
        self.inner.save()
    }
    fn restore(&mut self, saved: Vec<f64>) -> PyResult<()> {
        self.inner.restore(&saved).map_err(value_err)
    }
    fn apply(&mut self, u: Vec<f64>) -> PyResult<()> {
        self.inner.apply(&u).map_err(value_err)
    }
    fn step(&mut self, dt: f64) -> PyResult<()> {
        self.inner.step(dt).map_err(value_err)
    }
    fn state(&self) -> Vec<f64> {
        self.inner.state().to_vec()
    }
}

/// Rapier 2D behind the simulator protocol: `RapierSim.push_box(robot, box)` or
/// `RapierSim.hill(x)`; `save()` returns an opaque saved world; `contacts(tol)` lists the
/// contact points with their relative normal velocity and class.
#[pyclass(name = "RapierSim", module = "cfree.kino", unsendable)]
pub(crate) struct PyRapier {
    inner: RapierSim,
}

/// A saved Rapier world.
#[pyclass(name = "RapierState", module = "cfree.kino", unsendable)]
#[derive(Clone)]
pub(crate) struct PyRapierState {
    inner: RapierSaved,
}

#[pymethods]
impl PyRapier {
    #[staticmethod]
    fn push_box(robot: [f64; 2], r#box: [f64; 2]) -> PyResult<Self> {
        Ok(PyRapier { inner: RapierSim::push_box(robot, r#box).map_err(value_err)? })
    }
    #[staticmethod]
    fn hill(x: f64) -> PyResult<Self> {
        Ok(PyRapier { inner: RapierSim::hill(x).map_err(value_err)? })
    }
    #[getter]
    fn space(&self) -> PySpace {
        PySpace { inner: self.inner.space().clone() }
    }
    fn save(&self) -> PyRapierState {
        PyRapierState { inner: self.inner.save() }
    }
    fn restore(&mut self, saved: &PyRapierState) -> PyResult<()> {
        self.inner.restore(&saved.inner).map_err(value_err)
    }
    fn apply(&mut self, u: Vec<f64>) -> PyResult<()> {
        self.inner.apply(&u).map_err(value_err)
    }
    fn step(&mut self, dt: f64) -> PyResult<()> {
        self.inner.step(dt).map_err(value_err)
    }
    fn state(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.inner.state_dim()];
        self.inner.read_state(&mut x);
        x
    }
    #[pyo3(signature = (tol = 0.01))]
    fn contacts<'py>(&mut self, py: Python<'py>, tol: f64) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .contacts(tol)
            .into_iter()
            .map(|c| {
                let d = PyDict::new(py);
                d.set_item("colliders", [c.feature_a, c.feature_b])?;
                d.set_item("point", c.point_a.to_array())?;
                d.set_item("normal", c.normal.to_array())?;
                d.set_item("depth", c.depth)?;
                d.set_item("v_rel", c.v_rel)?;
                d.set_item("kind", format!("{:?}", c.kind).to_lowercase())?;
                Ok(d)
            })
            .collect()
    }
}

/// Rapier 3D behind the simulator protocol: `RapierSim3D.push_box(robot, box)` (a ball robot
/// pushing a cube over a floor under gravity; state: robot (x, y, z), box (x, y, z)).
#[pyclass(name = "RapierSim3D", module = "cfree.kino", unsendable)]
pub(crate) struct PyRapier3 {
    inner: Rapier3Sim,
}

/// A saved Rapier 3D world.
#[pyclass(name = "RapierState3D", module = "cfree.kino", unsendable)]
pub(crate) struct PyRapier3State {
    inner: Rapier3Saved,
}

#[pymethods]
impl PyRapier3 {
    #[staticmethod]
    fn push_box(robot: [f64; 2], r#box: [f64; 2]) -> PyResult<Self> {
        Ok(PyRapier3 { inner: Rapier3Sim::push_box(robot, r#box).map_err(value_err)? })
    }
    #[getter]
    fn space(&self) -> PySpace {
        PySpace { inner: self.inner.space().clone() }
    }
    fn save(&self) -> PyRapier3State {
        PyRapier3State { inner: self.inner.save() }
    }
    fn restore(&mut self, saved: &PyRapier3State) -> PyResult<()> {
        self.inner.restore(&saved.inner).map_err(value_err)
    }
    fn apply(&mut self, u: Vec<f64>) -> PyResult<()> {
        self.inner.apply(&u).map_err(value_err)
    }
    fn step(&mut self, dt: f64) -> PyResult<()> {
        self.inner.step(dt).map_err(value_err)
    }
    fn state(&self) -> Vec<f64> {
        let mut x = vec![0.0; self.inner.state_dim()];
        self.inner.read_state(&mut x);
        x
    }
}

/// A Python object implementing the simulator protocol.
struct PySim<'py> {
    obj: Bound<'py, PyAny>,
    controls: ControlSpace,
    dim: usize,
    error: RefCell<Option<PyErr>>,
}

impl PySim<'_> {
    fn fail(&self, e: PyErr, what: &str) -> Error {
        let msg = e.to_string();
        self.error.borrow_mut().get_or_insert(e);
        Error::invalid(format!("simulator.{what}"), "Python", msg)
    }
    fn broken(&self) -> bool {
        self.error.borrow().is_some()
    }
}

impl Simulator for PySim<'_> {
    type Saved = Arc<PyObject>;
    fn state_dim(&self) -> usize {
        self.dim
    }
    fn control_space(&self) -> &ControlSpace {
        &self.controls
    }
    fn save(&self) -> Arc<PyObject> {
        match self.obj.call_method0("save") {
            Ok(v) => Arc::new(v.unbind()),
            Err(e) => {
                self.fail(e, "save");
                Arc::new(self.obj.py().None())
            }
        }
    }
    fn restore(&mut self, saved: &Arc<PyObject>) -> cfree::Result<()> {
        if self.broken() {
            return Err(Error::invalid("simulator", "Python", "an earlier call raised"));
        }
        self.obj
            .call_method1("restore", (saved.bind(self.obj.py()),))
            .map(|_| ())
            .map_err(|e| self.fail(e, "restore"))
    }
    fn apply(&mut self, u: &[f64]) -> cfree::Result<()> {
        self.controls.check(u)?;
        let arr = numpy::PyArray1::from_slice(self.obj.py(), u);
        self.obj.call_method1("apply", (arr,)).map(|_| ()).map_err(|e| self.fail(e, "apply"))
    }
    fn step(&mut self, dt: f64) -> cfree::Result<()> {
        if self.broken() {
            return Err(Error::invalid("simulator", "Python", "an earlier call raised"));
        }
        self.obj.call_method1("step", (dt,)).map(|_| ()).map_err(|e| self.fail(e, "step"))
    }
    fn read_state(&self, out: &mut [f64]) {
        let got = self.obj.call_method0("state").and_then(|v| v.extract::<Vec<f64>>());
        match got {
            Ok(v) if v.len() == out.len() => out.copy_from_slice(&v),
            Ok(v) => {
                let e = PyValueError::new_err(format!(
                    "simulator.state(): {} values, the space has {}",
                    v.len(),
                    out.len()
                ));
                self.error.borrow_mut().get_or_insert(e);
                out.fill(f64::NAN);
            }
            Err(e) => {
                self.fail(e, "state");
                out.fill(f64::NAN);
            }
        }
    }
}

enum Start {
    Vec(Vec<f64>),
    Rapier(Box<RapierSaved>),
    Rapier3(Box<Rapier3Saved>),
    Py(Arc<PyObject>),
}

/// What `cfree.kino.plan` returns: `solved`, `goal_distance`, `states` ((n + 1, d)),
/// `controls` ((n, m)), `durations` ((n,)), `trajectory` (every step, (k, d)), `duration`,
/// `time`, `stats` (dict) and `tree` (dict: `states`, `parents`).
#[pyclass(name = "KinoResult", module = "cfree.kino", unsendable)]
pub(crate) struct PyKinoResult {
    solved: bool,
    goal_distance: f64,
    dim: usize,
    states: Vec<Vec<f64>>,
    edges: Vec<Edge>,
    trajectory: Vec<Vec<f64>>,
    duration: f64,
    cost: f64,
    threshold_met: bool,
    best_costs: Vec<(f64, usize, f64)>,
    time: f64,
    step: f64,
    stats: Vec<(&'static str, f64)>,
    planner: &'static str,
    tree_states: Vec<f64>,
    tree_parents: Vec<i64>,
    start: Start,
}

fn rows<'py>(py: Python<'py>, v: &[Vec<f64>], cols: usize) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
    array2(py, v.concat(), v.len(), cols)
}

#[pymethods]
impl PyKinoResult {
    #[getter]
    fn solved(&self) -> bool {
        self.solved
    }
    #[getter]
    fn goal_distance(&self) -> f64 {
        self.goal_distance
    }
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        rows(py, &self.states, self.dim)
    }
    #[getter]
    fn controls<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        let c: Vec<Vec<f64>> = self.edges.iter().map(|e| e.control.clone()).collect();
        let m = c.first().map_or(0, |u| u.len());
        rows(py, &c, m)
    }
    #[getter]
    fn durations(&self) -> Vec<f64> {
        self.edges.iter().map(|e| e.duration(self.step)).collect()
    }
    #[getter]
    fn trajectory<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        rows(py, &self.trajectory, self.dim)
    }
    #[getter]
    fn duration(&self) -> f64 {
        self.duration
    }
    /// The trajectory's cost under the objective (inf when not solved).
    #[getter]
    fn cost(&self) -> f64 {
        self.cost
    }
    /// Whether the cost meets `cost_threshold` (False when none was given).
    #[getter]
    fn threshold_met(&self) -> bool {
        self.threshold_met
    }
    /// `(seconds, iterations, cost)` each time the best solution improved.
    #[getter]
    fn best_costs(&self) -> Vec<(f64, usize, f64)> {
        self.best_costs.clone()
    }
    #[getter]
    fn time(&self) -> f64 {
        self.time
    }
    #[getter]
    fn planner(&self) -> &'static str {
        self.planner
    }
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.stats {
            d.set_item(*k, *v as u64)?;
        }
        Ok(d)
    }
    #[getter]
    fn tree<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("states", array2(py, self.tree_states.clone(), self.tree_parents.len(), self.dim)?)?;
        d.set_item("parents", numpy::PyArray1::from_slice(py, &self.tree_parents))?;
        Ok(d)
    }
    fn __repr__(&self) -> String {
        format!(
            "cfree.kino.KinoResult(solved={}, edges={}, duration={:.3}, time={:.6})",
            self.solved,
            self.edges.len(),
            self.duration,
            self.time
        )
    }
}

fn convert<T>(r: KinoResult<T>, step: f64, start: impl FnOnce(T) -> Start) -> PyKinoResult {
    PyKinoResult {
        solved: r.solved,
        goal_distance: r.goal_distance,
        dim: r.tree.dim,
        stats: vec![
            ("iterations", r.iterations as f64),
            ("vertices", r.vertices as f64),
            ("propagations", r.propagations as f64),
            ("steps", r.sim_steps as f64),
            ("checks", r.checks as f64),
        ],
        planner: r.planner,
        tree_parents: r.tree.parents.iter().map(|&p| if p == usize::MAX { -1 } else { p as i64 }).collect(),
        tree_states: r.tree.states,
        states: r.states,
        edges: r.edges,
        trajectory: r.trajectory,
        duration: r.duration,
        cost: r.cost,
        threshold_met: r.threshold_met,
        best_costs: r.best_costs,
        time: r.time,
        step,
        start: start(r.start_saved),
    }
}

/// Plans for `simulator` (an `OdeSimulator`, a `RapierSim`, or any object with `save()`,
/// `restore(saved)`, `apply(u)`, `step(dt)` and `state()` — then `space=` and
/// `control_bounds=(lower, upper)` are required) from its current state `start` to the
/// states within `goal_tolerance` of `goal` (over `goal_coords` only when given).
/// `is_valid(x) -> bool` judges every stepped state (the space's bounds are checked too).
/// `planner="sst"` improves the trajectory's `objective` ("duration" or "length") until the
/// limit or `cost_threshold`, with `selection_radius` (0.2) and `pruning_radius` (0.1).
/// Ctrl-C stops planning (signals polled between iterations, at most every 20 ms) and raises
/// KeyboardInterrupt.
#[pyfunction(name = "kino_plan")]
#[pyo3(signature = (simulator, start, goal, goal_tolerance, *, space = None, control_bounds = None,
    is_valid = None, goal_coords = None, planner = "rrt", sampler = "random", rng = "pcg64",
    control_sampler = "random", nn = "kdtree", seed = 1, time_limit = 10.0, max_iterations = 100_000,
    goal_bias = None, controls = 4, step = 0.1, min_steps = 1, max_steps = 10, contact_tolerance = None,
    restore = true, record = true, range = 0.0, objective = "duration", cost_threshold = None,
    selection_radius = None, pruning_radius = None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn plan(
    py: Python<'_>,
    simulator: &Bound<'_, PyAny>,
    start: Vec<f64>,
    goal: Vec<f64>,
    goal_tolerance: f64,
    space: Option<PyRef<'_, PySpace>>,
    control_bounds: Option<(Vec<f64>, Vec<f64>)>,
    is_valid: Option<PyObject>,
    goal_coords: Option<Vec<usize>>,
    planner: &str,
    sampler: &str,
    rng: &str,
    control_sampler: &str,
    nn: &str,
    seed: u64,
    time_limit: f64,
    max_iterations: usize,
    goal_bias: Option<f64>,
    controls: usize,
    step: f64,
    min_steps: usize,
    max_steps: usize,
    contact_tolerance: Option<f64>,
    restore: bool,
    record: bool,
    range: f64,
    objective: &str,
    cost_threshold: Option<f64>,
    selection_radius: Option<f64>,
    pruning_radius: Option<f64>,
) -> PyResult<PyKinoResult> {
    if let Some(eps) = contact_tolerance {
        if !(eps > 0.0 && eps.is_finite()) {
            return Err(PyValueError::new_err(format!(
                "contact_tolerance: {eps} must be finite and > 0 (or None for no contact bisection)"
            )));
        }
    }
    let interrupt = super::Interrupt::default();
    let o = KinoOptions {
        stop: Some(interrupt.hook()),
        planner: planner.parse().map_err(value_err)?,
        sampler: sampler.parse().map_err(value_err)?,
        rng: rng.parse().map_err(value_err)?,
        control_sampler: control_sampler.parse().map_err(value_err)?,
        nn: nn.parse().map_err(value_err)?,
        seed,
        time_limit,
        max_iterations,
        goal_bias,
        controls,
        step,
        min_steps,
        max_steps,
        contact_tolerance,
        restore,
        record,
        range,
        objective: objective.parse().map_err(value_err)?,
        cost_threshold,
        selection_radius,
        pruning_radius,
        ..Default::default()
    };
    let problem_in = |s: AnySpace| {
        KinoProblem::new(s, &start, &goal, goal_tolerance)
            .with_goal_coords(goal_coords.as_deref().unwrap_or(&[]))
    };
    let mut error: Option<PyErr> = None;
    let callable = match &is_valid {
        Some(f) if !f.bind(py).is_callable() => {
            return Err(PyTypeError::new_err("is_valid: must be callable (x: numpy array) -> bool"))
        }
        Some(f) => Some(f.bind(py)),
        None => None,
    };
    let mut check = |x: &[f64]| -> bool {
        let Some(f) = callable else { return true };
        if error.is_some() {
            return false;
        }
        match f.call1((numpy::PyArray1::from_slice(py, x),)).and_then(|v| strict_bool(&v, "is_valid")) {
            Ok(b) => b,
            Err(e) => {
                error = Some(e);
                interrupt.fail();
                false
            }
        }
    };
    let out = if let Ok(mut s) = simulator.downcast::<PyOdeSim>().map(|s| s.borrow_mut()) {
        let space = space.map(|s| s.inner.clone()).unwrap_or_else(|| s.inner.system().state_space().clone());
        let r = kino::plan(&problem_in(space), &mut s.inner, &mut check, &o).map_err(value_err);
        r.map(|r| convert(r, step, Start::Vec))
    } else if let Ok(mut s) = simulator.downcast::<PyRapier>().map(|s| s.borrow_mut()) {
        let space = space.map(|s| s.inner.clone()).unwrap_or_else(|| s.inner.space().clone());
        let r = kino::plan(&problem_in(space), &mut s.inner, &mut check, &o).map_err(value_err);
        r.map(|r| convert(r, step, |s| Start::Rapier(Box::new(s))))
    } else if let Ok(mut s) = simulator.downcast::<PyRapier3>().map(|s| s.borrow_mut()) {
        let space = space.map(|s| s.inner.clone()).unwrap_or_else(|| s.inner.space().clone());
        let r = kino::plan(&problem_in(space), &mut s.inner, &mut check, &o).map_err(value_err);
        r.map(|r| convert(r, step, |s| Start::Rapier3(Box::new(s))))
    } else {
        let space = space.ok_or_else(|| PyValueError::new_err("space: required for a Python simulator"))?;
        let (lo, hi) = control_bounds
            .ok_or_else(|| PyValueError::new_err("control_bounds: required for a Python simulator"))?;
        for m in ["save", "restore", "apply", "step", "state"] {
            if !simulator.hasattr(m)? {
                return Err(PyTypeError::new_err(format!(
                    "simulator: has no method {m}() of the simulator protocol"
                )));
            }
        }
        let controls = ControlSpace::new(&lo, &hi).map_err(value_err)?;
        let mut sim =
            PySim { obj: simulator.clone(), controls, dim: space.inner.dim(), error: RefCell::new(None) };
        let r = kino::plan(&problem_in(space.inner.clone()), &mut sim, &mut check, &o);
        if let Some(e) = sim.error.into_inner() {
            return Err(e);
        }
        r.map_err(value_err).map(|r| convert(r, step, Start::Py))
    };
    if let Some(e) = error {
        return Err(e);
    }
    interrupt.raise()?;
    out
}

/// Replays a result's controls on `simulator` from the saved start; returns the state after
/// each edge ((n, d)), equal to `result.states[1:]` when the planner restored its nodes.
#[pyfunction(name = "kino_replay")]
pub(crate) fn replay<'py>(
    py: Python<'py>,
    simulator: &Bound<'py, PyAny>,
    result: &PyKinoResult,
) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
    let d = result.dim;
    let got = match &result.start {
        Start::Vec(s) => {
            let mut sim = simulator
                .downcast::<PyOdeSim>()
                .map_err(|_| PyTypeError::new_err("simulator: the result came from an OdeSimulator"))?
                .borrow_mut();
            kino::replay(&mut sim.inner, s, &result.edges, result.step).map_err(value_err)?
        }
        Start::Rapier(s) => {
            let mut sim = simulator
                .downcast::<PyRapier>()
                .map_err(|_| PyTypeError::new_err("simulator: the result came from a RapierSim"))?
                .borrow_mut();
            kino::replay(&mut sim.inner, s, &result.edges, result.step).map_err(value_err)?
        }
        Start::Rapier3(s) => {
            let mut sim = simulator
                .downcast::<PyRapier3>()
                .map_err(|_| PyTypeError::new_err("simulator: the result came from a RapierSim3D"))?
                .borrow_mut();
            kino::replay(&mut sim.inner, s, &result.edges, result.step).map_err(value_err)?
        }
        Start::Py(s) => {
            let lo = vec![f64::MIN; result.edges.first().map_or(1, |e| e.control.len())];
            let hi = vec![f64::MAX; lo.len()];
            let controls = ControlSpace::new(&lo, &hi).map_err(value_err)?;
            let mut sim = PySim { obj: simulator.clone(), controls, dim: d, error: RefCell::new(None) };
            let r = kino::replay(&mut sim, s, &result.edges, result.step);
            if let Some(e) = sim.error.into_inner() {
                return Err(e);
            }
            r.map_err(value_err)?
        }
    };
    rows(py, &got, d)
}
