//! Robot arms: `Robot.from_urdf` (kinematic tree, planning group, sphere model), batched
//! forward kinematics and validity, `Environment` (boxes, exact cylinders, spheres) and the
//! MotionBenchMaker loader behind `cfree.mbm.load`. Configurations are the planning group's
//! joints, one row (dim,) or an (n, dim) array; batches release the GIL. Validity runs on
//! the fused lane checker ([`LaneChecker`], 8 configurations per batch, exactly the f64
//! [`Checker`]'s answers): one checker built per call (O(links + spheres + obstacles)), then
//! one FK and the culled sphere tests per 8 rows.

use std::path::PathBuf;

use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use cfree::robot::{mbm, Checker, Environment, LaneChecker, Robot, POSE_LEN};

use crate::convert::{as_array, points, value_err, vector};

/// A robot arm loaded from a URDF: its planning group's joints and a sphere collision model.
#[pyclass(name = "Robot", module = "cfree")]
#[derive(Clone)]
pub(crate) struct PyRobot {
    pub(crate) robot: Robot,
}

/// Obstacles for a robot: boxes, exact cylinders and spheres (from `cfree.mbm.load`).
#[pyclass(name = "Environment", module = "cfree")]
#[derive(Clone)]
pub(crate) struct PyEnvironment {
    pub(crate) env: Environment,
}

#[pymethods]
impl PyEnvironment {
    /// Number of obstacles.
    fn __len__(&self) -> usize {
        self.env.obstacles.len()
    }

    /// The obstacles' names.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.env.obstacles.iter().map(|o| o.name.clone()).collect()
    }

    fn __repr__(&self) -> String {
        format!("Environment({} obstacles)", self.env.obstacles.len())
    }
}

#[pymethods]
impl PyRobot {
    /// Loads `path` (a URDF), with an optional SRDF (groups, disabled collision pairs), the
    /// planning group `group` (an SRDF group; default the SRDF's first group, or every joint
    /// without an SRDF) and `spheres`, a spherized URDF of the same robot.
    #[staticmethod]
    #[pyo3(signature = (path, srdf = None, group = None, spheres = None))]
    fn from_urdf(
        path: PathBuf,
        srdf: Option<PathBuf>,
        group: Option<String>,
        spheres: Option<PathBuf>,
    ) -> PyResult<Self> {
        let robot = Robot::from_urdf(&path, srdf.as_deref(), group.as_deref(), spheres.as_deref())
            .map_err(value_err)?;
        Ok(PyRobot { robot })
    }

    /// The robot's name (the URDF's `<robot name>`).
    #[getter]
    fn name(&self) -> String {
        self.robot.model.name.clone()
    }

    /// The planning group's joint names, in configuration order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.robot.group.joint_names.clone()
    }

    /// Link names, in the order of `fk`'s second axis.
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.robot.model.links.iter().map(|l| l.name.clone()).collect()
    }

    /// Number of planned joints.
    #[getter]
    fn dim(&self) -> usize {
        self.robot.group.dim()
    }

    /// Lower joint limits of the group.
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        vector(py, self.robot.group.lower.clone())
    }

    /// Upper joint limits of the group.
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        vector(py, self.robot.group.upper.clone())
    }

    /// Number of collision spheres.
    #[getter]
    fn n_spheres(&self) -> usize {
        self.robot.spheres.len()
    }

    /// Holds joint `name` (outside the group) at `value`.
    fn set_held(&mut self, name: &str, value: f64) -> PyResult<()> {
        let Robot { model, group, .. } = &mut self.robot;
        group.set_held(model, name, value).map_err(value_err)
    }

    /// Link poses as 4 × 4 matrices: shape (links, 4, 4) for one configuration, (n, links,
    /// 4, 4) for n.
    fn fk<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let arr = as_array(q, "q")?;
        let g = &self.robot.group;
        let pts = points(&arr, g.dim(), "q")?;
        let (rows, single) = (pts.rows, pts.single);
        let data = pts.data.into_owned();
        let m = &self.robot.model;
        let links = m.links.len();
        let out = py.allow_threads(|| -> cfree::Result<Vec<f64>> {
            // One configuration at a time through small scratch buffers, straight into the
            // (n, links, 4, 4) output.
            let mut full = vec![0.0; m.dof()];
            let mut poses = vec![0.0; links * POSE_LEN];
            let mut out = Vec::with_capacity(rows * links * 16);
            for qg in data.chunks_exact(g.dim()) {
                g.expand(qg, &mut full);
                m.fk(&full, &mut poses)?;
                for p in poses.chunks_exact(POSE_LEN) {
                    out.extend_from_slice(&cfree::robot::pose::to_matrix(p.try_into().expect("12 numbers")));
                }
            }
            Ok(out)
        });
        let out = out.map_err(value_err)?;
        let shape = if single { vec![links, 4, 4] } else { vec![rows, links, 4, 4] };
        Ok(numpy::IntoPyArray::into_pyarray(out, py).reshape(shape)?.to_dyn().clone())
    }

    /// Whether each configuration is free of collisions with `world` (an `Environment`,
    /// default none) and between the robot's links: a bool for one configuration, a bool
    /// array for n (a configuration with a NaN or infinite value is not valid). Checked 8
    /// rows at a time by the lane checker (the f64 checker's answers), with the GIL
    /// released from 64 rows (`RELEASE_GIL_ROWS`).
    #[pyo3(signature = (q, world = None))]
    fn is_valid<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        world: Option<PyRef<'py, PyEnvironment>>,
    ) -> PyResult<PyObject> {
        let arr = as_array(q, "q")?;
        let d = self.robot.group.dim();
        let pts = points(&arr, d, "q")?;
        let empty = Environment::default();
        let env = world.as_ref().map(|w| &w.env).unwrap_or(&empty);
        let (single, rows) = (pts.single, pts.rows);
        let robot = &self.robot;
        let out = if rows >= RELEASE_GIL_ROWS {
            let data = pts.data.into_owned();
            py.allow_threads(|| check_rows(robot, env, &data, rows))
        } else {
            check_rows(robot, env, &pts.data, rows)
        };
        if single {
            Ok(out[0].into_pyobject(py)?.to_owned().into_any().unbind())
        } else {
            Ok(vector(py, out).into_any().unbind())
        }
    }

    /// `is_valid` by the scalar f64 checker, one row at a time (the lane checker's oracle in
    /// the tests; not part of the API).
    #[pyo3(signature = (q, world = None))]
    fn _is_valid_f64<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        world: Option<PyRef<'py, PyEnvironment>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<bool>>> {
        let arr = as_array(q, "q")?;
        let d = self.robot.group.dim();
        let pts = points(&arr, d, "q")?;
        let empty = Environment::default();
        let env = world.as_ref().map(|w| &w.env).unwrap_or(&empty);
        let mut c = Checker::new(&self.robot, env);
        let out: Vec<bool> = (0..pts.rows).map(|i| c.is_valid(&pts.data[i * d..(i + 1) * d])).collect();
        Ok(vector(py, out))
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot('{}', group '{}', {} joints, {} spheres)",
            self.robot.model.name,
            self.robot.group.name,
            self.robot.group.dim(),
            self.robot.spheres.len()
        )
    }
}

/// From this many rows `Robot.is_valid` releases the GIL (after copying its input): below
/// it the checks take less than the release costs.
const RELEASE_GIL_ROWS: usize = 64;

/// Validity of `rows` configurations (`data`, row after row) by the lane checker; a group
/// without joints by the f64 checker (the lanes need at least one coordinate).
fn check_rows(robot: &Robot, env: &Environment, data: &[f64], rows: usize) -> Vec<bool> {
    let mut out = vec![false; rows];
    if robot.group.dim() == 0 {
        let mut c = Checker::new(robot, env);
        out.iter_mut().for_each(|o| *o = c.is_valid(&[]));
    } else {
        LaneChecker::new(robot, env).check_rows(data, &mut out);
    }
    out
}

/// What [`mbm_load`] returns: the environment, the start and the goal.
type MbmProblem<'py> = (PyEnvironment, Bound<'py, PyArrayDyn<f64>>, Bound<'py, PyArrayDyn<f64>>);

/// Reads a MotionBenchMaker problem for `robot`: the obstacles of `scene` (PlanningScene
/// YAML), and the start and goal of `request` (MotionPlanRequest YAML) in the group's joint
/// order. The request's start state sets the robot's joints outside the group (fingers).
#[pyfunction]
pub(crate) fn mbm_load<'py>(
    py: Python<'py>,
    scene: PathBuf,
    request: PathBuf,
    mut robot: PyRefMut<'py, PyRobot>,
) -> PyResult<MbmProblem<'py>> {
    let env = mbm::load_scene(&scene).map_err(value_err)?;
    let req = mbm::load_request(&request, &mut robot.robot).map_err(value_err)?;
    problem(py, env, req)
}

/// The Python triple of a loaded problem.
fn problem(py: Python<'_>, env: Environment, req: mbm::Request) -> PyResult<MbmProblem<'_>> {
    if req.start.is_empty() {
        return Err(PyValueError::new_err("request: the group has no joints"));
    }
    Ok((PyEnvironment { env }, vector(py, req.start), vector(py, req.goal)))
}

/// `mbm_load` from the files' text (`cfree.mbm.problems` reads them out of the archive);
/// the names say where the text came from in errors.
#[pyfunction]
#[pyo3(signature = (scene_text, request_text, robot, scene_name, request_name))]
pub(crate) fn mbm_load_text<'py>(
    py: Python<'py>,
    scene_text: &str,
    request_text: &str,
    mut robot: PyRefMut<'py, PyRobot>,
    scene_name: PathBuf,
    request_name: PathBuf,
) -> PyResult<MbmProblem<'py>> {
    let env = mbm::scene_from_str(scene_text, &scene_name).map_err(value_err)?;
    let req = mbm::request_from_str(request_text, &request_name, &mut robot.robot).map_err(value_err)?;
    problem(py, env, req)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRobot>()?;
    m.add_class::<PyEnvironment>()?;
    m.add_function(wrap_pyfunction!(mbm_load, m)?)?;
    m.add_function(wrap_pyfunction!(mbm_load_text, m)?)?;
    Ok(())
}
