//! `cfree.Planner`: a planner object as OMPL users script experiments with (`SimpleSetup`
//! and `Planner`): set up once, `solve()` again to continue the search, `clear()`,
//! `clear_query()` (a PRM-family roadmap kept for the next start and goal), the planner data,
//! progress (best cost over time), an intermediate-solution callback and the settings.
//!
//! Each `solve` runs `cfree.plan` with the options given at construction and the planner's
//! retained search ([`cfree::plan::Search`]): the same options, checks and result as
//! `cfree.plan`, the search continued. Cost: `cfree.plan`'s, plus one Python call into it
//! per solve; `on_solution` costs one Python call per improved solution.

use crate::goals::Hooks;
use crate::user_space::UserSpace;
use cfree::plan::{PlanOptions, PlannerKind, Search, SolutionHook};
use cfree::space::AnySpace;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

/// `Planner(space, is_valid, planner="rrtconnect", *, start=None, goal=None, scene=None,
/// **options)`: the options are `cfree.plan`'s (seed, time_limit, range, objective,
/// on_solution, ...). `solve(time_limit=None)` continues the search and returns
/// `cfree.plan`'s result; `clear(seed=None)` drops it (the next solve equals a fresh
/// planner's; a seed given replaces the seed);
/// `clear_query()` keeps a prm / lazyprm / prmstar roadmap for a new `set_start_goal`;
/// `planner_data()`, `progress`, `best_costs` (cumulative `(seconds, iterations, cost)`),
/// `stats`, `settings()`. Planners other than rrt, rrtconnect, est, rrtstar,
/// informedrrtstar, prm, lazyprm, prmstar cannot continue a search: a second `solve`
/// without `clear()` raises ValueError naming the planner.
#[pyclass(name = "Planner", module = "cfree")]
pub struct PyPlanner {
    /// What `cfree.plan` is called with (without `time_limit` and `_search`).
    kwargs: Py<PyDict>,
    pub(crate) search: Search<AnySpace>,
    /// The options the last solve ran with (defaults filled in).
    pub(crate) options: Option<PlanOptions>,
    /// The user space made from `space=` (a Python object, not a cfree.Space), kept so that
    /// the retained search and every solve share its error slot.
    user_space: Option<(PyObject, AnySpace, UserSpace)>,
}

/// Options only `cfree.plan`'s own problem description takes, not listed by `settings()`
/// as planner settings.
const PROBLEM_KEYS: [&str; 7] = ["space", "scene", "is_valid", "start", "goal", "robot", "world"];

/// The keyword names `cfree.plan` takes (from its signature), so that a misspelt option is
/// refused when the planner is made, not at its first solve; `None` if the signature cannot
/// be read (the solve then names the option).
fn plan_keywords(py: Python<'_>) -> Option<Vec<String>> {
    let plan = py.import("cfree._cfree").ok()?.getattr("plan").ok()?;
    let sig = py.import("inspect").ok()?.call_method1("signature", (plan,)).ok()?;
    let names = sig.getattr("parameters").ok()?.call_method0("keys").ok()?;
    names.try_iter().ok()?.map(|n| n.ok()?.extract::<String>().ok()).collect()
}

#[pymethods]
impl PyPlanner {
    #[new]
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (space = None, is_valid = None, planner = None, *, scene = None, start = None,
        goal = None, **options))]
    fn new(
        py: Python<'_>,
        space: Option<PyObject>,
        is_valid: Option<PyObject>,
        planner: Option<String>,
        scene: Option<PyObject>,
        start: Option<PyObject>,
        goal: Option<PyObject>,
        options: Option<Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let kw = PyDict::new(py);
        if let Some(o) = options {
            let known = plan_keywords(py);
            for (k, v) in o.iter() {
                let key: String = k.extract()?;
                let unknown = known.as_ref().is_some_and(|names| !names.contains(&key));
                if key.starts_with('_') || unknown {
                    return Err(PyTypeError::new_err(format!(
                        "Planner() got an unexpected keyword argument '{key}' (the options are cfree.plan's)"
                    )));
                }
                kw.set_item(k, v)?;
            }
        }
        if let Some(p) = &planner {
            p.parse::<PlannerKind>().map_err(crate::value_err)?;
        }
        let planner = planner.unwrap_or_else(|| PlanOptions::default().planner.name().to_string());
        kw.set_item("planner", planner)?;
        for (k, v) in
            [("space", space), ("is_valid", is_valid), ("scene", scene), ("start", start), ("goal", goal)]
        {
            if let Some(v) = v {
                kw.set_item(k, v)?;
            }
        }
        if let Some(f) = kw.get_item("on_solution")? {
            if !f.is_callable() {
                return Err(PyTypeError::new_err("on_solution: must be callable (path, cost) -> None"));
            }
        }
        if let Some(t) = kw.get_item("time_limit")? {
            check_time(t.extract()?)?;
        }
        Ok(PyPlanner { kwargs: kw.unbind(), search: Search::new(), options: None, user_space: None })
    }

    /// A new query: start and goal (a state, states, or a callable region, as `cfree.plan`
    /// takes them), optionally a goal tolerance. A prm-family roadmap is kept; a tree
    /// search (rooted at the start) is dropped.
    #[pyo3(signature = (start, goal, goal_tolerance = None))]
    fn set_start_goal(
        &mut self,
        py: Python<'_>,
        start: PyObject,
        goal: PyObject,
        goal_tolerance: Option<f64>,
    ) -> PyResult<()> {
        let kw = self.kwargs.bind(py);
        kw.set_item("start", start)?;
        kw.set_item("goal", goal)?;
        if let Some(t) = goal_tolerance {
            kw.set_item("goal_tolerance", t)?;
        }
        self.search.clear_query();
        Ok(())
    }

    /// Runs the planner, continuing the search held, for at most `time_limit` seconds
    /// (default: the constructor's, else 10 s); returns what `cfree.plan` returns.
    #[pyo3(signature = (time_limit = None))]
    fn solve(slf: Bound<'_, Self>, time_limit: Option<f64>) -> PyResult<PyObject> {
        let py = slf.py();
        let kw = slf.borrow().kwargs.bind(py).copy()?;
        if let Some(t) = time_limit {
            check_time(t)?;
            kw.set_item("time_limit", t)?;
        }
        for k in ["start", "goal"] {
            if kw.get_item(k)?.is_none() && kw.get_item("scene")?.is_none() {
                return Err(PyValueError::new_err(format!(
                    "{k}: not set (give start= and goal= to Planner, or call set_start_goal)"
                )));
            }
        }
        kw.set_item("_search", &slf)?;
        let plan = pyo3::wrap_pyfunction!(crate::planning::plan, py)?;
        Ok(plan.call((), Some(&kw))?.unbind())
    }

    /// Drops the search: the next solve equals a fresh planner's first. `seed` replaces the
    /// seed for the solves after it (OMPL's clear-then-solve loop gives a new run each time
    /// because its generator goes on; here each run is reproducible from its seed).
    #[pyo3(signature = (seed = None))]
    fn clear(&mut self, py: Python<'_>, seed: Option<u64>) -> PyResult<()> {
        if let Some(seed) = seed {
            self.kwargs.bind(py).set_item("seed", seed)?;
            // settings() shows the last run's options until the next solve: not the old seed.
            self.options = None;
        }
        self.search.clear();
        Ok(())
    }

    /// Ends the query, keeping a prm / lazyprm / prmstar roadmap (OMPL's `clearQuery`).
    fn clear_query(&mut self) {
        self.search.clear_query();
    }

    /// The tree(s) or roadmap held: `vertices` (m, d) and `edges` (k, 2) arrays.
    fn planner_data<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let data = self.search.planner_data();
        let d = PyDict::new(py);
        let n = self.search.vertices();
        let dim = data.vertices.len().checked_div(n).unwrap_or(0);
        d.set_item("vertices", crate::array2(py, data.vertices.clone(), n, dim)?)?;
        let edges: Vec<f64> = data.edges.iter().flat_map(|e| [e[0] as f64, e[1] as f64]).collect();
        let e = crate::array2(py, edges, data.edges.len(), 2)?;
        d.set_item("edges", e.call_method1("astype", ("int64",))?)?;
        Ok(d)
    }

    /// OMPL's progress properties, over the solves since the last clear(): iterations,
    /// solves, time, vertices, best cost (None before a solution).
    #[getter]
    fn progress<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.search;
        let d = PyDict::new(py);
        d.set_item("iterations", s.iterations())?;
        d.set_item("solves", s.solves())?;
        d.set_item("time", s.time())?;
        d.set_item("vertices", s.vertices())?;
        d.set_item("best cost", s.best_costs().last().map(|b| b.2))?;
        Ok(d)
    }

    /// The best cost over time of the query: `(seconds, iterations, cost)`, counted over the
    /// solves since it began.
    #[getter]
    fn best_costs(&self) -> Vec<(f64, usize, f64)> {
        self.search.best_costs().to_vec()
    }

    /// Cumulative counters: solves, iterations, time, vertices, samples drawn, and whether
    /// a search is held.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self.progress(py)?;
        d.set_item("drawn", self.search.drawn())?;
        d.set_item("holds_search", self.search.holds_search())?;
        d.set_item("planner", self.search.planner().map(|p| p.name()))?;
        Ok(d)
    }

    /// Every setting with its value, defaults filled in (`cfree.plan`'s defaults; after a
    /// solve, the values it ran with), and the options given (callables as given).
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let kw = self.kwargs.bind(py);
        let base = match &self.options {
            Some(o) => o.clone(),
            None => {
                let mut o = PlanOptions { time_limit: 10.0, simplify: true, ..PlanOptions::default() };
                if let Some(p) = kw.get_item("planner")? {
                    o.planner = p.extract::<String>()?.parse().map_err(crate::value_err)?;
                }
                o
            }
        };
        let d = PyDict::new(py);
        d.set_item("planner", base.planner.name())?;
        d.set_item("sampler", base.sampler.name())?;
        d.set_item("rng", base.rng.name())?;
        d.set_item("nn", base.nn.name())?;
        d.set_item("seed", base.seed)?;
        d.set_item("deterministic", base.deterministic)?;
        d.set_item("time_limit", base.time_limit)?;
        d.set_item("max_iterations", base.max_iterations)?;
        d.set_item("range", base.range)?;
        d.set_item("goal_bias", base.goal_bias.unwrap_or(base.planner.default_goal_bias()))?;
        d.set_item("resolution", base.resolution)?;
        d.set_item("k", base.k)?;
        d.set_item("radius", base.radius)?;
        d.set_item("samples", base.samples)?;
        d.set_item("simplify", base.simplify)?;
        d.set_item("interpolate", base.interpolate)?;
        d.set_item("validation", base.validation.name())?;
        d.set_item("valid_sampler", base.valid_sampler.map(|v| v.name()))?;
        d.set_item("objective", base.objective.name())?;
        d.set_item("cost_threshold", base.cost_threshold)?;
        d.set_item("goal_tolerance", 0.0)?;
        d.set_item("on_solution", py.None())?;
        d.set_item("resumes", base.planner.resumes())?;
        for (k, v) in kw.iter() {
            let key: String = k.extract()?;
            // The planner is shown by cfree's name, whatever spelling was given.
            if PROBLEM_KEYS.contains(&key.as_str()) || key == "planner" {
                continue;
            }
            // A value given by name is shown as given unless the run resolved it.
            if self.options.is_none() || !d.contains(&key)? || v.is_callable() {
                d.set_item(k, v)?;
            }
        }
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let s = self.settings(py)?;
        let mut parts = vec![];
        for (k, v) in s.iter() {
            parts.push(format!("{}={}", k.str()?, v.repr()?));
        }
        Ok(format!(
            "Planner({}; solves={}, vertices={})",
            parts.join(", "),
            self.search.solves(),
            self.search.vertices()
        ))
    }
}

impl PyPlanner {
    /// The user space made before from `obj`, if it is the same object.
    pub(crate) fn user_space_for(&self, obj: &Bound<'_, PyAny>) -> Option<(AnySpace, UserSpace)> {
        let (o, s, u) = self.user_space.as_ref()?;
        o.bind(obj.py()).is(obj).then(|| (s.clone(), u.clone()))
    }

    /// Keeps the user space made from `obj`.
    pub(crate) fn keep_user_space(&mut self, obj: &Bound<'_, PyAny>, s: &AnySpace, u: &UserSpace) {
        self.user_space = Some((obj.clone().unbind(), s.clone(), u.clone()));
    }
}

fn check_time(t: f64) -> PyResult<()> {
    if t.is_nan() || t <= 0.0 {
        return Err(PyValueError::new_err(format!("time_limit: {t} must be > 0 seconds")));
    }
    Ok(())
}

/// `on_solution(path, cost)` as the planner's intermediate-solution callback: called with
/// the GIL (taken again when planning released it) with the path as an (n, d) array and its
/// cost; an exception stops the planner and is raised after it.
pub(crate) fn solution_hook(f: PyObject, hooks: &Hooks) -> PyResult<SolutionHook> {
    Python::with_gil(|py| {
        if !f.bind(py).is_callable() {
            return Err(PyTypeError::new_err("on_solution: must be callable (path, cost) -> None"));
        }
        Ok(())
    })?;
    let me = hooks.clone();
    Ok(SolutionHook::new(move |path, cost| {
        if me.failed() {
            return false;
        }
        Python::with_gil(|py| {
            let d = path.first().map_or(0, |q| q.len());
            let flat: Vec<f64> = path.iter().flatten().copied().collect();
            let answer = crate::array2(py, flat, path.len(), d).and_then(|arr| {
                f.bind(py).call1(PyTuple::new(py, [arr.into_any(), cost.into_pyobject(py)?.into_any()])?)
            });
            match answer {
                Ok(_) => true,
                Err(e) => {
                    me.fail(e);
                    false
                }
            }
        })
    }))
}

/// Registers `Planner`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPlanner>()
}
