//! Python bindings of scenes and planners (car paths are in `car_paths`).
//!
//! `plan(scene)` runs with the GIL released (the scene's checker is Rust); with a Python
//! `is_valid` callable the GIL is held and the callable is called once per state, its
//! exceptions re-raised after the planner stops.

use super::{array2, as_array, points, space_of, value_err, PySpace};
use crate::convert::{strict_bool, strict_bools};
use crate::goals::{goal_arg, sampler_arg, Hooks};
use crate::objective::objective_arg;
use cfree::local::Clearance;
use cfree::plan::{
    plan as run_plan, plan_batched, plan_with_clearance, PlanOptions, PlanResult, Problem, Validation,
};
use cfree::scene::Scene;
use cfree::space::{AnySpace, Metric, Space};
use numpy::PyArrayMethods;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A planning scene loaded from a TOML file (see scenes/README.md) or an OMPL.app problem
/// (`.cfg`, COLLADA/STL/OBJ meshes): `name`, `space`, `start`, `goal`, `goal_tolerance`,
/// `planner` (the file's defaults as a dict), `omplapp` (what a `.cfg` said beyond the scene,
/// else None), `is_valid(q)` for one configuration or an (n, d) array, `footprints()` for
/// drawing.
#[pyclass(name = "Scene", module = "cfree")]
pub struct PyScene {
    pub inner: Scene,
}

#[pymethods]
impl PyScene {
    #[staticmethod]
    fn load(path: std::path::PathBuf) -> PyResult<Self> {
        Ok(PyScene { inner: Scene::load(path).map_err(value_err)? })
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    #[getter]
    fn description(&self) -> String {
        self.inner.description.clone()
    }

    #[getter]
    fn space(&self) -> PySpace {
        space_of(self.inner.space.clone())
    }

    #[getter]
    fn start(&self) -> Vec<f64> {
        self.inner.start.clone()
    }

    #[getter]
    fn goal(&self) -> Vec<f64> {
        self.inner.goal.clone()
    }

    #[getter]
    fn goal_tolerance(&self) -> f64 {
        self.inner.goal_tolerance
    }

    /// The workspace's xy bounds ((xmin, ymin), (xmax, ymax)).
    #[getter]
    fn extent(&self) -> ([f64; 2], [f64; 2]) {
        self.inner.extent
    }

    #[getter]
    fn planner<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        options_dict(py, &self.inner.planner)
    }

    /// An OMPL.app problem's extras as a dict (robot, world, robot_center, planners,
    /// planner_params, unused, time_limit, mem_limit, run_count, sampler, objective,
    /// objective_threshold); None for a TOML scene.
    #[getter]
    fn omplapp<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(o) = &self.inner.omplapp else { return Ok(None) };
        let d = PyDict::new(py);
        d.set_item("robot", o.robot.display().to_string())?;
        d.set_item("world", o.world.display().to_string())?;
        d.set_item("robot_center", o.robot_center.to_vec())?;
        d.set_item("planners", o.planners.clone())?;
        d.set_item("planner_params", o.planner_params.clone())?;
        d.set_item("unused", o.unused.clone())?;
        d.set_item("time_limit", o.time_limit)?;
        d.set_item("mem_limit", o.mem_limit)?;
        d.set_item("run_count", o.run_count)?;
        d.set_item("sampler", o.sampler.clone())?;
        d.set_item("objective", o.objective.clone())?;
        d.set_item("objective_threshold", o.objective_threshold)?;
        Ok(Some(d))
    }

    /// Whether one configuration (→ bool) or each row of an (n, d) array (→ bool array) is
    /// collision-free. The GIL is released.
    fn is_valid(&self, py: Python<'_>, q: &Bound<'_, PyAny>) -> PyResult<PyObject> {
        use numpy::IntoPyArray;
        let d = self.inner.space.dim();
        let a = as_array(q, "q")?;
        let p = points(&a, d, "q")?;
        let scene = &self.inner;
        let data = &p.data;
        let v: Vec<bool> = py.allow_threads(|| data.chunks_exact(d).map(|c| scene.is_valid(c)).collect());
        if p.single {
            return Ok(v[0].into_pyobject(py)?.to_owned().into_any().unbind());
        }
        Ok(v.into_pyarray(py).into_any().unbind())
    }

    /// Obstacle outlines seen from above: a list of (k, 2) arrays.
    fn footprints<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, numpy::PyArrayDyn<f64>>>> {
        self.inner
            .world
            .footprints()
            .into_iter()
            .map(|f| {
                let n = f.len();
                array2(py, f.concat(), n, 2)
            })
            .collect()
    }

    /// The robot's outline from above at configuration `q`: a list of (k, 2) arrays.
    fn robot_footprints<'py>(
        &self,
        py: Python<'py>,
        q: Vec<f64>,
    ) -> PyResult<Vec<Bound<'py, numpy::PyArrayDyn<f64>>>> {
        let pose = self.inner.pose(&q).map_err(value_err)?;
        self.inner
            .robot
            .parts
            .iter()
            .map(|(s, local)| {
                let f = cfree::scene::footprint(s, &pose.mul(local));
                let n = f.len();
                array2(py, f.concat(), n, 2)
            })
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "cfree.Scene({}, {}, {} obstacles)",
            self.inner.name,
            self.inner.space.name(),
            self.inner.world.len()
        )
    }
}

fn options_dict<'py>(py: Python<'py>, o: &PlanOptions) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("planner", o.planner.name())?;
    d.set_item("sampler", o.sampler.name())?;
    d.set_item("rng", o.rng.name())?;
    d.set_item("nn", o.nn.name())?;
    d.set_item("seed", o.seed)?;
    d.set_item("deterministic", o.deterministic)?;
    d.set_item("time_limit", o.time_limit)?;
    d.set_item("max_iterations", o.max_iterations)?;
    d.set_item("range", o.range)?;
    d.set_item("goal_bias", o.goal_bias)?;
    d.set_item("resolution", o.resolution)?;
    d.set_item("simplify", o.simplify)?;
    d.set_item("validation", o.validation.name())?;
    d.set_item("objective", o.objective.name())?;
    d.set_item("cost_threshold", o.cost_threshold)?;
    Ok(d)
}

/// What `cfree.plan` returns: `solved`, `path` ((n, d) array), `length`, `raw_length`
/// (before simplification), `time`, `stats` (dict of counters), `planner_data`
/// (dict with `vertices` (m, d) and `edges` (k, 2) arrays).
#[pyclass(name = "PlanResult", module = "cfree")]
pub struct PyPlanResult {
    r: PlanResult,
    /// With `goal_distance=`: the least distance to the goal over the planner's vertices
    /// (OMPL's approximate-solution distance), in `stats["goal_distance"]`.
    goal_distance: Option<f64>,
}

#[pymethods]
impl PyPlanResult {
    #[getter]
    fn solved(&self) -> bool {
        self.r.solved
    }

    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArrayDyn<f64>>> {
        let d = self.r.dim;
        array2(py, self.r.path.clone(), self.r.path.len() / d.max(1), d)
    }

    #[getter]
    fn length(&self) -> f64 {
        self.r.length
    }

    #[getter]
    fn raw_length(&self) -> f64 {
        self.r.raw_length
    }

    #[getter]
    fn time(&self) -> f64 {
        self.r.time
    }

    /// How motions were validated: "certified" (every state proven free) or "discrete".
    #[getter]
    fn validation(&self) -> &'static str {
        self.r.validation.name()
    }

    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("solved", self.r.solved)?;
        d.set_item("time", self.r.time)?;
        d.set_item("iterations", self.r.iterations)?;
        d.set_item("vertices", self.r.vertices)?;
        d.set_item("edges", self.r.data.edges.len())?;
        d.set_item("checks", self.r.checks)?;
        d.set_item("nn_queries", self.r.nn_queries)?;
        d.set_item("length", self.r.length)?;
        d.set_item("raw_length", self.r.raw_length)?;
        d.set_item("planner", self.r.planner)?;
        d.set_item("nn", self.r.nn)?;
        d.set_item("validation", self.r.validation.name())?;
        if let Some(g) = self.goal_distance {
            d.set_item("goal_distance", g)?;
        }
        d.set_item("cost", self.r.cost)?;
        d.set_item("raw_cost", self.r.raw_cost)?;
        d.set_item("threshold_met", self.r.threshold_met)?;
        d.set_item("best_costs", self.r.best_costs.clone())?;
        Ok(d)
    }

    /// The path's cost under the plan's objective (OMPL's value: length, the clearance
    /// integral, the least clearance, …; inf when not solved).
    #[getter]
    fn cost(&self) -> f64 {
        self.r.cost
    }

    /// The best cost over time: a list of (seconds, iterations, cost), one entry each time
    /// the planner's best solution improved (OMPL's "best cost" progress property).
    #[getter]
    fn best_costs(&self) -> Vec<(f64, usize, f64)> {
        self.r.best_costs.clone()
    }

    #[getter]
    fn planner_data<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let dim = self.r.dim.max(1);
        let v = &self.r.data.vertices;
        d.set_item("vertices", array2(py, v.clone(), v.len() / dim, dim)?)?;
        let e: Vec<u64> = self.r.data.edges.iter().flat_map(|e| [e[0] as u64, e[1] as u64]).collect();
        let n = e.len() / 2;
        d.set_item("edges", array2(py, e, n, 2)?)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "cfree.PlanResult(solved={}, length={:.6}, time={:.6}, vertices={})",
            self.r.solved, self.r.length, self.r.time, self.r.vertices
        )
    }
}

/// Plans on a `Scene`, or on a problem defined in Python (`space`, `start`, `goal`,
/// `is_valid` — a callable taking one configuration as a 1-D float64 array and returning a
/// bool, called once per state checked; or, with `batch=True` (or a callable whose `batch`
/// attribute is true), taking an (n, d) array and returning n bools, called once per
/// motion — the same path, far fewer Python calls). `validation`: "certified" (a scene's default when
/// the scene checks validity: every state on each motion proven free by clearance queries) or
/// "discrete" (OMPL's; a callable is_valid's default). With `is_valid`, a `clearance(q) -> float`
/// callable (the distance from the robot at q to the nearest obstacle, ≤ 0 in collision; a
/// lower bound is enough) makes certified validation possible and the default: on R^n the
/// robot is a point, on SE(2) and SE(3) `robot_radius` (the largest distance of a robot point
/// from its reference point) must be given; `result.validation` says which mode ran. Options left as None take the scene's
/// defaults (or cfree's). Returns a `PlanResult`. Same seed, same path; a quasi-random
/// `sampler` ('halton', 'hammersley', 'sobol') is scrambled by the seed unless
/// `deterministic=True` asks for the plain sequence. The GIL is released
/// while a scene's own checker plans; Ctrl-C stops planning (signals are polled between
/// iterations, at most every 20 ms)
/// and raises KeyboardInterrupt, as does an exception raised by `is_valid` (re-raised).
///
/// Planners: "rrt", "rrtconnect", "est", "prm", "lazyprm", "rrtstar", "prmstar", "kpiece"
/// (KPIECE1, OMPL's default), "bitrrt" (BiTRRT: goal_bias 0, range 0 = 3.5% of the extent) and
/// "lbkpiece" (LBKPIECE1, lazy: goal_bias 0), "informedrrtstar", "fmt" (FMT*: a batch of
/// 1000 samples, its first path), "bitstar" (BIT*: batches of 100, anytime) and "aorrtc"
/// (VAMP's asymptotically optimal RRT-Connect, anytime).
/// Defaults (a scene's `[planner]` table overrides them): planner "rrtconnect" (OMPL's names
/// work too: "RRTConnect", "RRTstar", "PRM*", "LazyPRM", "KPIECE1", "BiTRRT", "LBKPIECE1"); time_limit 10 s; max_iterations
/// 200000; range 0 = 0.2 × the space's extent (its largest distance); goal_bias 0.05 (0.5
/// for EST, as OMPL); resolution 0.01 = a fraction of each component's extent, as OMPL's
/// longest valid segment fraction (a motion gets the largest count over the components);
/// k 0 = 10 roadmap neighbours (PRM); simplify True. The SE(2)/SE(3) distance is
/// √(w_t·|Δp|² + w_r·θ²), weights (1, 0.25) unless the space says otherwise; OMPL's SE(2) is
/// `Compound([(RealVector(lo, hi), 1), (SO2(), 0.5)], p=1)` (a weighted sum). A start or goal outside the
/// bounds (angles outside [−π, π]) is an error, as OMPL's "invalid start". `goal_tolerance`
/// > 0 makes the goal a region (every planner stops inside it). `batch=True` pays off when
/// motions are long (many states each): on short ones its per-call array costs more than it
/// saves. `result.stats` keys: solved, time, iterations, vertices, edges, checks,
/// nn_queries, length, raw_length, planner, nn, validation, cost, raw_cost, threshold_met,
/// best_costs (and goal_distance with `goal_distance=`).
///
/// Goals and samplers of one's own (OMPL's Goal classes and valid-state samplers): `goal`
/// is a state, an (n, d) array or list of states (any reached ends the search; those in
/// collision are skipped), or a callable `goal(q) -> bool` (a goal region; with
/// `goal_distance(q) -> float`, reported as stats["goal_distance"], the least over the
/// planner's vertices; with `goal_sampler() -> state` the region can be sampled: goal bias,
/// and the roots of rrtconnect and prm's goal milestones — rrtconnect refuses a region
/// without one). `sampler` is a name or a callable `sampler() -> state` drawn instead of
/// the built-in source (checked: shape, finite, in the bounds). `valid_sampler`: "uniform",
/// "obstacle", "gaussian" or "bridge" (OMPL's valid-state samplers, std dev 0.1 of the
/// space's extent, 100 attempts) for PRM's milestones and the RRT family's samples. An
/// exception raised in any callable is re-raised; a wrong answer is a TypeError or
/// ValueError naming the argument.
///
/// Objectives (OMPL's definitions, so costs compare): `objective` is "length" (default),
/// "clearance" (the integral of 1/(clearance + ε), OMPL's PathClearanceOptimizationObjective
/// of the OptimalPlanning demo), "maxminclearance" (maximise the least clearance; larger is
/// better), "work" (OMPL's MechanicalWorkOptimizationObjective: rises of `state_cost` as a
/// potential plus 1e-5 × length), "statecost" (the integral of `state_cost(q) -> float`), a
/// callable (the same as "statecost" with it), or a list of (objective, weight) pairs: their
/// weighted sum (OMPL's MultiOptimizationObjective), e.g. [("length", 1.0), ("clearance",
/// 0.1)]. The clearance objectives need a clearance: a scene's, or `clearance=` (with
/// `validation="discrete"` it serves the objective only). `cost_threshold`: an optimising
/// planner (rrtstar, informedrrtstar, prmstar, bitstar, aorrtc; fmt adds batches until it)
/// stops at the first solution whose cost is ≤ it
/// (≥ for maxminclearance); without one it runs to the time or iteration limit. The other
/// planners return their first path whatever the objective (as OMPL's do) and report its
/// cost and `threshold_met`.
///
/// `on_solution(path, cost)`: called with the path ((n, d) array, before simplification) and
/// its cost each time an optimising planner improves its best solution, and once when a
/// first-solution planner finds its path (OMPL's intermediate-solution callback); an
/// exception raised in it stops the planner and is raised. `cfree.Planner` keeps a search
/// across solves.
#[pyfunction]
#[pyo3(signature = (scene = None, planner = None, sampler = None, rng = None, nn = None, seed = None,
    time_limit = None, simplify = None, *, space = None, start = None, goal = None, is_valid = None,
    goal_tolerance = None, max_iterations = None, range = None, goal_bias = None, resolution = None,
    k = None, radius = None, interpolate = false, batch = None, deterministic = None, validation = None,
    clearance = None, robot_radius = None, goal_distance = None, goal_sampler = None,
    valid_sampler = None, objective = None, cost_threshold = None, state_cost = None,
    on_solution = None, _search = None))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    scene: Option<PyRef<'_, PyScene>>,
    planner: Option<String>,
    sampler: Option<Bound<'_, PyAny>>,
    rng: Option<String>,
    nn: Option<String>,
    seed: Option<u64>,
    time_limit: Option<f64>,
    simplify: Option<bool>,
    space: Option<PyRef<'_, PySpace>>,
    start: Option<Vec<f64>>,
    goal: Option<Bound<'_, PyAny>>,
    is_valid: Option<PyObject>,
    goal_tolerance: Option<f64>,
    max_iterations: Option<usize>,
    range: Option<f64>,
    goal_bias: Option<f64>,
    resolution: Option<f64>,
    k: Option<usize>,
    radius: Option<f64>,
    interpolate: bool,
    batch: Option<bool>,
    deterministic: Option<bool>,
    validation: Option<String>,
    clearance: Option<PyObject>,
    robot_radius: Option<f64>,
    goal_distance: Option<PyObject>,
    goal_sampler: Option<PyObject>,
    valid_sampler: Option<String>,
    objective: Option<PyObject>,
    cost_threshold: Option<f64>,
    state_cost: Option<PyObject>,
    on_solution: Option<PyObject>,
    _search: Option<Bound<'_, crate::planner_obj::PyPlanner>>,
) -> PyResult<PyPlanResult> {
    let mut o = match &scene {
        Some(s) => s.inner.planner.clone(),
        None => PlanOptions::default(),
    };
    if !o.time_limit.is_finite() {
        o.time_limit = 10.0;
    }
    o.simplify = true;
    macro_rules! set {
        ($($f:ident),*) => { $( if let Some(v) = $f { o.$f = v; } )* };
    }
    macro_rules! parse {
        ($($f:ident),*) => { $( if let Some(v) = $f { o.$f = v.parse().map_err(value_err)?; } )* };
    }
    parse!(planner, rng, nn);
    let hooks = Hooks::default();
    let user_sampler = sampler_arg(&mut o, &sampler, valid_sampler)?;
    let the_space = plan_space(&scene, &space);
    if let (Some(f), Some(sp)) = (user_sampler, &the_space) {
        o.state_sampler = Some(hooks.state_sampler(f, sp.clone()));
    }
    let goal = match (goal, &the_space) {
        (Some(g), Some(sp)) => {
            Some(goal_arg(&g, sp, goal_distance.as_ref().map(|f| f.clone_ref(py)), goal_sampler, &hooks)?)
        }
        (None, _) if goal_sampler.is_some() || goal_distance.is_some() => {
            return Err(PyValueError::new_err(
                "goal_distance / goal_sampler: give them with a callable goal=",
            ))
        }
        _ => None,
    };
    // A boolean is_valid cannot be certified: discrete unless a clearance callable comes
    // with it, or certified was asked for (an error then, from cfree::plan, naming
    // `validation`).
    if is_valid.is_some() || scene.is_none() {
        o.validation = if clearance.is_some() { Validation::Certified } else { Validation::Discrete };
    }
    if clearance.is_some() && is_valid.is_none() {
        return Err(PyValueError::new_err(
            "clearance: give it with is_valid (a scene without is_valid uses its own clearance)",
        ));
    }
    let user_clearance = match &clearance {
        Some(c) => match plan_space(&scene, &space) {
            Some(sp) => Some(UserClearance::new(py, c, &sp, robot_radius)?),
            None => None,
        },
        None => None,
    };
    parse!(validation);
    set!(seed, time_limit, simplify, max_iterations, range, resolution, k, radius);
    set!(deterministic);
    if goal_bias.is_some() {
        o.goal_bias = goal_bias;
    }
    o.interpolate = interpolate;
    let interrupt = hooks.interrupt.clone();
    o.stop = Some(interrupt.hook());
    if let Some(f) = on_solution {
        o.on_solution = Some(crate::planner_obj::solution_hook(f, &hooks)?);
    }
    // A `cfree.Planner`'s solve: its retained search is continued.
    let mut held = match &_search {
        Some(p) => Some(p.try_borrow_mut().map_err(|_| {
            PyValueError::new_err("Planner: already solving (solve() called from its own callback)")
        })?),
        None => None,
    };
    if let Some(p) = held.as_mut() {
        p.options = Some(o.clone());
    }
    let mut search = held.as_mut().map(|p| &mut p.search);
    let problem_seen;
    let cost_error = objective_arg(py, &mut o, objective, state_cost, cost_threshold, &interrupt)?;
    let r = match (&scene, space) {
        (Some(s), None) => {
            let mut problem = s.inner.problem();
            if let Some(v) = start {
                problem.start = v;
            }
            if let Some((v, region)) = goal {
                problem.goal = v;
                problem.goal_region = region;
            }
            if let Some(t) = goal_tolerance {
                problem.goal_tolerance = t;
            }
            problem_seen = Some(problem.clone());
            match is_valid {
                None => {
                    let sc = &s.inner;
                    let r = py.allow_threads(|| match search.as_mut() {
                        Some(s) => {
                            s.plan_with_clearance(&problem, |q| sc.is_valid(q), sc.clearance_query(), &o)
                        }
                        None => plan_with_clearance(&problem, |q| sc.is_valid(q), sc.clearance_query(), &o),
                    });
                    interrupt.raise()?;
                    r.map_err(value_err)
                }
                Some(f) => with_callable(py, &problem, f, &o, batch, user_clearance, &interrupt, search),
            }
        }
        (None, Some(space)) => {
            let start = start.ok_or_else(|| PyValueError::new_err("start: required with space="))?;
            let (goal, goal_region) =
                goal.ok_or_else(|| PyValueError::new_err("goal: required with space="))?;
            let f = is_valid.ok_or_else(|| PyValueError::new_err("is_valid: required with space="))?;
            let problem = Problem {
                space: space.inner.clone(),
                start,
                goal,
                goal_tolerance: goal_tolerance.unwrap_or(0.0),
                goal_region,
            };
            problem_seen = Some(problem.clone());
            with_callable(py, &problem, f, &o, batch, user_clearance, &interrupt, search)
        }
        (Some(_), Some(_)) => return Err(PyValueError::new_err("space: give a scene or a space, not both")),
        (None, None) => {
            return Err(PyTypeError::new_err("plan: needs a Scene, or space=, start=, goal=, is_valid="))
        }
    };
    // An exception in a goal or sampler callable is what went wrong first.
    hooks.raise()?;
    if let Some(e) = cost_error.lock().unwrap_or_else(|p| p.into_inner()).take() {
        return Err(e);
    }
    let r = r?;
    let mut goal_dist = None;
    if let (Some(p), Some(_)) = (&problem_seen, &goal_distance) {
        let d = r.dim.max(1);
        goal_dist = r.data.vertices.chunks_exact(d).filter_map(|q| p.goal_distance(q)).reduce(f64::min);
        hooks.raise()?;
    }
    Ok(PyPlanResult { r, goal_distance: goal_dist })
}

#[allow(clippy::too_many_arguments)]
fn with_callable(
    py: Python<'_>,
    problem: &Problem<AnySpace>,
    f: PyObject,
    o: &PlanOptions,
    batch: Option<bool>,
    clearance: Option<UserClearance<'_, '_>>,
    interrupt: &super::Interrupt,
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

/// The space a plan runs in: the scene's, or the one given.
fn plan_space(scene: &Option<PyRef<'_, PyScene>>, space: &Option<PyRef<'_, PySpace>>) -> Option<AnySpace> {
    match (scene, space) {
        (_, Some(sp)) => Some(sp.inner.clone()),
        (Some(sc), None) => Some(sc.inner.space.clone()),
        (None, None) => None,
    }
}

/// A Python `clearance(q) -> float` callable as a [`Clearance`]: the distance from the robot
/// at q to the nearest obstacle (≤ 0 in collision), with the rigid motion bound of the space
/// ([`cfree::local::rigid_motion_bound`]; SE(2) and SE(3) need `robot_radius`, the largest
/// distance of a robot point from its reference point). An exception, or an answer that is
/// not a finite or infinite float (NaN, a string), stops the plan and is raised.
struct UserClearance<'py, 'e> {
    f: Bound<'py, PyAny>,
    arg: numpy::ndarray::Array1<f64>,
    space: AnySpace,
    radius: f64,
    error: Option<&'e std::cell::RefCell<Option<PyErr>>>,
    interrupt: Option<&'e super::Interrupt>,
}

impl<'py> UserClearance<'py, '_> {
    fn new(py: Python<'py>, f: &PyObject, space: &AnySpace, radius: Option<f64>) -> PyResult<Self> {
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

/// The viewer page of `result` planned on `scene` (one self-contained HTML document, see
/// `cfree::scene::view_html`): what `cfree.plot.view` wraps. `caption` defaults to the
/// planner and the result.
#[pyfunction]
#[pyo3(name = "_view_html", signature = (scene, result, caption = None))]
pub fn view_html(
    scene: PyRef<'_, PyScene>,
    result: PyRef<'_, PyPlanResult>,
    caption: Option<String>,
) -> PyResult<String> {
    let r = &result.r;
    let caption = caption.unwrap_or_else(|| {
        if r.solved {
            format!(
                "{} ({}, {}): solved in {:.2} ms, length {:.4}, {} states, {} vertices",
                r.planner,
                r.nn,
                r.validation.name(),
                r.time * 1e3,
                r.length,
                r.states().len(),
                r.vertices
            )
        } else {
            format!("{} ({}): not solved in {:.2} ms, {} vertices", r.planner, r.nn, r.time * 1e3, r.vertices)
        }
    });
    let view = cfree::scene::ViewPath::of_plan(&scene.inner, r, &caption).map_err(value_err)?;
    cfree::scene::view_html(&scene.inner, &view).map_err(value_err)
}
