//! `cfree.PlanResult`: what `cfree.plan` returns (the path, its length and cost, the
//! statistics, the planner data), read from the core's [`PlanResult`] (arrays copied out on
//! each access).

use crate::array2;
use cfree::plan::PlanResult;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// What `cfree.plan` returns: `solved`, `path` ((n, d) array), `length`, `raw_length`
/// (before simplification), `time`, `stats` (dict of counters), `planner_data`
/// (dict with `vertices` (m, d) and `edges` (k, 2) arrays).
#[pyclass(name = "PlanResult", module = "cfree")]
pub struct PyPlanResult {
    pub(super) r: PlanResult,
    /// With `goal_distance=`: the least distance to the goal over the planner's vertices
    /// (OMPL's approximate-solution distance), in `stats["goal_distance"]`.
    pub(super) goal_distance: Option<f64>,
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
