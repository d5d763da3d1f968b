//! `cfree.plan(robot=..., world=...)`: planning in a robot arm's configuration space with the
//! fused lane checker, motions certified by the sphere model's clearance.
//!
//! The space is the planning group's ([`cfree::robot::Group::space`]: R^n over the joint
//! limits, L2, radians; SO(2) for continuous joints). States are checked by [`LaneChecker`]
//! (FK and sphere tests over [`LANES`] states at once, f32 lanes confirmed in f64: exactly the
//! answers of the f64 [`cfree::robot::Checker`]). Motions, by `validation`:
//!
//! - `"certified"`: every state on a motion proven free by
//!   [`ArmClearance`] (exact sphere-to-obstacle distances and a bound on how fast any sphere
//!   centre moves), through [`cfree::plan::plan_with_clearance`]; a returned path never passes
//!   through an obstacle. A clearance objective (`objective="clearance"`) works with it.
//! - `"discrete"` ([`ROBOT_VALIDATION`], the default: certified measured far more than 5× slower
//!   on MotionBenchMaker, `bench/results/arm-certified-2026-12-18e.md`): states at most
//!   [`ROBOT_MAX_STEP`] rad apart (VAMP's 1/32; `resolution`, a
//!   fraction of the extent, when finer), in chunks of [`LANES`] states through
//!   [`cfree::plan::plan_chunked`], as `examples/mbm.rs` plans from Rust: what lies between the
//!   states is assumed free.
//!
//! The returned path is re-checked by the planner's final check (every motion, the same way).
//!
//! Cost: one [`LaneChecker`] (and for certified, one [`ArmClearance`]) built per plan
//! (O(links + spheres × (joints + obstacles))); then the core planner's: a certified motion is
//! one clearance query far from obstacles, about (its sweep near an obstacle) / (the distance)
//! near one. The GIL is released throughout (callables given as hooks — `on_solution`, goal or
//! sampler callables — take it back).

use std::cell::RefCell;

use cfree::plan::{plan_chunked, plan_with_clearance, PlanOptions, PlanResult, Problem, Search, Validation};
use cfree::robot::{ArmClearance, Environment, LaneChecker, LANES};
use cfree::space::AnySpace;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::robot::{PyEnvironment, PyRobot};
use crate::value_err;

/// The largest gap, in radians (L2 over the group's joints), between the states a motion
/// is checked at: VAMP 0.6.4's resolution, so that the paths compare with its benchmark.
pub(super) const ROBOT_MAX_STEP: f64 = 1.0 / 32.0;

/// `validation` with `robot=` when none is given: discrete (VAMP's checks; certified is asked
/// for by name — measured far slower, see the module doc).
pub(super) const ROBOT_VALIDATION: Validation = Validation::Discrete;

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

/// Plans `problem` for the robot among its world with the lane checker (motions certified or
/// discrete as `o.validation` says), the GIL released; continues `search` when a
/// `cfree.Planner` solves.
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
        if o.validation == Validation::Certified || o.objective.needs_clearance() {
            let clearance = ArmClearance::new(robot, env);
            return match search {
                Some(s) => s.plan_with_clearance(problem, state, clearance, o),
                None => plan_with_clearance(problem, state, clearance, o),
            };
        }
        let motion = |s: &[f64], out: &mut [bool]| c.borrow_mut().motion_rows(s, out);
        match search {
            Some(s) => s.plan_chunked(problem, state, motion, LANES, o),
            None => plan_chunked(problem, state, motion, LANES, o),
        }
    });
    interrupt.raise()?;
    r.map_err(value_err)
}
