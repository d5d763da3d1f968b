//! `cfree.plan(robot=..., world=...)`: planning in a robot arm's configuration space with the
//! fused lane checker.
//!
//! The space is the planning group's ([`cfree::robot::Group::space`]: R^n over the joint
//! limits, L2, radians; SO(2) for continuous joints). States and motions are checked by
//! [`LaneChecker`] (FK and sphere tests over [`LANES`] states of one motion at once, f32
//! lanes confirmed in f64: exactly the answers of the f64 [`cfree::robot::Checker`]), the
//! motions through [`cfree::plan::plan_chunked`] in chunks of [`LANES`] states, as
//! `examples/mbm.rs` plans from Rust. Every option keeps its `cfree.plan` meaning; besides
//! `resolution` (a fraction of the extent), motions are checked at most every
//! [`ROBOT_MAX_STEP`] rad apart (VAMP's 1/32), the finer of the two winning. The returned path
//! is re-checked by the planner's final check (the same lane checker, every motion).
//!
//! Cost: one [`LaneChecker`] built per plan (O(links + spheres + obstacles)); then the core
//! planner's, one batch of 8 states per chunk of a motion; the GIL is released throughout
//! (callables given as hooks — `on_solution`, goal or sampler callables — take it back).

use std::cell::RefCell;

use cfree::plan::{plan_chunked, PlanOptions, PlanResult, Problem, Search};
use cfree::robot::{Environment, LaneChecker, LANES};
use cfree::space::AnySpace;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::robot::{PyEnvironment, PyRobot};
use crate::value_err;

/// The largest gap, in radians (L2 over the group's joints), between the states a motion
/// is checked at: VAMP 0.6.4's resolution, so that the paths compare with its benchmark.
pub(super) const ROBOT_MAX_STEP: f64 = 1.0 / 32.0;

/// `robot=` and `world=` as given to `cfree.plan`.
pub(super) struct RobotArgs<'py> {
    robot: PyRef<'py, PyRobot>,
    world: Option<PyRef<'py, PyEnvironment>>,
    /// The group's configuration space.
    pub(super) space: AnySpace,
}

/// The other arguments of `cfree.plan` that decide whether `robot=` may be used with them.
pub(super) struct Others {
    pub scene: bool,
    pub space: bool,
    pub is_valid: bool,
    pub clearance: bool,
    pub robot_radius: bool,
    pub batch: bool,
}

/// Reads `robot=` and `world=`: `None` without a robot. Errors (each naming the argument): a
/// robot that is not a `cfree.Robot`, a world that is not a `cfree.Environment`, a world
/// without a robot, and arguments that describe another problem (`scene`, `space`,
/// `is_valid`, `clearance`, `robot_radius`, `batch`) given with a robot.
pub(super) fn robot_args<'py>(
    robot: Option<Bound<'py, PyAny>>,
    world: Option<Bound<'py, PyAny>>,
    others: Others,
) -> PyResult<Option<RobotArgs<'py>>> {
    let Some(robot) = robot else {
        if world.is_some() {
            return Err(PyValueError::new_err("world: give it with robot= (a cfree.Robot)"));
        }
        return Ok(None);
    };
    let robot = robot.downcast::<PyRobot>().map_err(|_| {
        PyTypeError::new_err(format!(
            "robot: must be a cfree.Robot (cfree.Robot.from_urdf), got {}",
            type_name(&robot)
        ))
    })?;
    let world = match world {
        None => None,
        Some(w) if w.is_none() => None,
        Some(w) => Some(
            w.downcast::<PyEnvironment>()
                .map_err(|_| {
                    PyTypeError::new_err(format!(
                        "world: must be a cfree.Environment (from cfree.mbm.load) or None, got {}",
                        type_name(&w)
                    ))
                })?
                .try_borrow()
                .map_err(|_| PyValueError::new_err("world: in use elsewhere"))?,
        ),
    };
    let given = [
        ("scene", others.scene),
        ("space", others.space),
        ("is_valid", others.is_valid),
        ("clearance", others.clearance),
        ("robot_radius", others.robot_radius),
        ("batch", others.batch),
    ];
    if let Some((name, _)) = given.iter().find(|(_, g)| *g) {
        return Err(PyValueError::new_err(format!(
            "{name}: not with robot= (the robot's configuration space and its own collision checker are used)"
        )));
    }
    let robot =
        robot.try_borrow().map_err(|_| PyValueError::new_err("robot: being changed (in use elsewhere)"))?;
    let space = robot.robot.group.space().map_err(value_err)?;
    Ok(Some(RobotArgs { robot, world, space }))
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into())
}

/// The robot's defaults over `cfree.plan`'s: the motion step cap ([`ROBOT_MAX_STEP`]).
pub(super) fn robot_options(o: &mut PlanOptions) {
    if o.max_step == 0.0 {
        o.max_step = ROBOT_MAX_STEP;
    }
}

/// Plans `problem` for the robot among its world with the lane checker, the GIL released;
/// continues `search` when a `cfree.Planner` solves.
pub(super) fn plan_robot(
    py: Python<'_>,
    args: &RobotArgs<'_>,
    problem: &Problem<AnySpace>,
    o: &PlanOptions,
    search: Option<&mut Search<AnySpace>>,
    interrupt: &crate::Interrupt,
) -> PyResult<PlanResult> {
    let empty = Environment::default();
    let env = args.world.as_ref().map(|w| &w.env).unwrap_or(&empty);
    let robot = &args.robot.robot;
    let r = py.allow_threads(|| {
        let c = RefCell::new(LaneChecker::new(robot, env));
        let state = |q: &[f64]| c.borrow_mut().is_valid(q);
        let motion = |s: &[f64], out: &mut [bool]| c.borrow_mut().motion_rows(s, out);
        match search {
            Some(s) => s.plan_chunked(problem, state, motion, LANES, o),
            None => plan_chunked(problem, state, motion, LANES, o),
        }
    });
    interrupt.raise()?;
    r.map_err(value_err)
}
