//! `cfree.Scene` (a TOML scene or an OMPL.app problem from Python: its query, planner
//! defaults, validity checks and outlines for drawing) and the viewer page of a plan on it.
//! Validity queries on many rows release the GIL.

use super::PyPlanResult;
use crate::{array2, as_array, points, space_of, value_err, PySpace};
use cfree::plan::PlanOptions;
use cfree::scene::Scene;
use cfree::space::{Metric, Space};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A planning scene loaded from a TOML file (see scenes/README.md) or an OMPL.app problem
/// (`.cfg`, COLLADA/STL/OBJ meshes): `name`, `space`, `start`, `goal`, `goals` (every goal
/// state), `goal_tolerance`,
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

    /// Every goal state: the one goal, or the file's `goals = [[..], [..]]` (any reached
    /// ends the search).
    #[getter]
    fn goals(&self) -> Vec<Vec<f64>> {
        if self.inner.goal_states.is_empty() {
            vec![self.inner.goal.clone()]
        } else {
            self.inner.goal_states.clone()
        }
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
    d.set_item("valid_sampler", o.valid_sampler.map(|v| v.name()))?;
    d.set_item("samples", o.samples)?;
    Ok(d)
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
