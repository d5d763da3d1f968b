//! `cfree.plan`: its arguments (the options, the scene or the problem given in Python, the
//! goal, sampler, objective and space hooks) turned into one core plan, and its errors.
//!
//! `plan(scene)` runs with the GIL released (the scene's checker is Rust); with a Python
//! `is_valid` callable the GIL is held and the callable is called once per state, its
//! exceptions re-raised after the planner stops.
//!
//! | file | what |
//! |---|---|
//! | `scene.rs` | `Scene`, and the viewer page of a plan on it |
//! | `result.rs` | `PlanResult` |
//! | `checkers.rs` | Python `is_valid` (per state, batched) and `clearance` callables as the planner's checks |
//! | `robot.rs` | `robot=`, `world=`: an arm's configuration space, checked by the lane checker |

use crate::goals::{goal_arg, sampler_arg, Hooks};
use crate::objective::objective_arg;
use crate::value_err;
use cfree::plan::{plan_with_clearance, PlanOptions, Problem, Validation};
use cfree::space::AnySpace;
use checkers::{with_callable, UserClearance};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

mod checkers;
mod result;
mod robot;
mod scene;

pub use result::PyPlanResult;
pub use scene::{view_html, PyScene};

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
/// A space of one's own (OMPL's user-defined StateSpace): `space` may be any object (no
/// cfree base class; `cfree.Space()` raises TypeError) with `dim`, `distance(a, b) -> float`
/// (a metric), `interpolate(a, b, t) -> state` and `sample(u) -> state`, which maps `u`, a
/// float64 array of `unit_dim` (default `dim`) numbers uniform in [0, 1) drawn by cfree's
/// seeded engine (or quasi-random sequence), to a uniform state: same seed, same path, and a
/// Python re-implementation of a built-in space gives the built-in path. Optional: `bounds`
/// ((lower, upper): the default bounds test and clamp), `max_extent` (default
/// distance(lower, upper), right for boxes; a space with angles gives its own), `unit_dim`,
/// `enforce_bounds(q)`, `satisfies_bounds(q)`, `extent_fraction(a, b)` (how long a motion is
/// as a fraction of the extent, which sets the states a discrete check takes; default
/// distance / max_extent), `symmetric` (False: the linear scan) and `name`. Every answer is
/// checked (shape (dim,), finite, distance ≥ 0); a wrong answer or an exception stops the plan
/// and is raised. Every planner runs on it (the kd-tree scans one leaf: the linear scan;
/// `nn="gnat"` calls the distance far less on large trees; informed planners reject samples
/// by the metric; KPIECE projects on the first two coordinates); one Python call per
/// distance, interpolation and sample. `cfree.Planner` takes it too.
///
/// Robot arms: `plan(robot=, world=, start=, goal=)` plans in the configuration space of a
/// `cfree.Robot`'s planning group (joint limits; continuous joints wrap as SO(2); L2 in
/// radians) among the obstacles of `world` (a `cfree.Environment` from `cfree.mbm.load`;
/// None: self-collision only), every state and motion checked by the robot's sphere model
/// (the fused 8-lane checker, the same answers as `Robot.is_valid`), the GIL released.
/// `start` is a joint configuration, `goal` one or an (n, dof) array of several (any reached
/// ends the search). The options keep their meaning; `validation="discrete"` (the default
/// with robot=) checks motions at most every 1/32 rad (VAMP's resolution) apart,
/// `validation="certified"` proves every state of every motion free with the sphere model's
/// clearance (slower; `result.validation` says which ran). A start or goal of the wrong length, not finite,
/// outside the joint limits or in collision is a ValueError naming `start` or `goal`;
/// `scene`, `space`, `is_valid` and `clearance` do not go with `robot`. `cfree.Planner(robot=,
/// world=, start=, goal=)` keeps the search across solves.
///
/// `rrtc`: RRT-Connect's optional mechanisms, a dict of bools by name — "straight_first"
/// (the straight motion start → goal before any tree grows), "dynamic_domain" (a node
/// whose extension failed drops the samples beyond its radius), "balance" (the smaller
/// tree goes on while the other has twice its nodes), "equal_steps" (connect in equal
/// steps); those not given keep the default, all on (cfree.plan's Rust docs:
/// `RrtConnectOptions`). Other planners ignore them.
///
/// `samples`: the batch size of the batch planners (fmt: its batch, 1000; bitstar: per
/// batch, 100); the other planners refuse it by name.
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
    on_solution = None, samples = None, robot = None, world = None, rrtc = None, _search = None))]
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
    space: Option<Bound<'_, PyAny>>,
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
    samples: Option<usize>,
    robot: Option<Bound<'_, PyAny>>,
    world: Option<Bound<'_, PyAny>>,
    rrtc: Option<std::collections::HashMap<String, bool>>,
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
    let others = robot::Others {
        scene: scene.is_some(),
        space: space.is_some(),
        is_valid: is_valid.is_some(),
        clearance: clearance.is_some(),
        robot_radius: robot_radius.is_some(),
        batch: batch.is_some(),
    };
    let arm = robot::robot_args(robot, world, others)?;
    if arm.is_some() {
        robot::robot_options(&mut o);
    }
    parse!(planner, rng, nn);
    let hooks = Hooks::default();
    let user_sampler = sampler_arg(&mut o, &sampler, valid_sampler)?;
    // `space=`: a cfree.Space, or a Python object (a user space; a Planner keeps the one it
    // made, whose error slot its retained search reports into).
    let (given_space, user_space) = match &space {
        Some(obj) => {
            let kept = _search.as_ref().and_then(|p| p.try_borrow().ok()?.user_space_for(obj));
            match kept {
                Some(k) => (Some(k.0), Some(k.1)),
                None => {
                    let (s, u) = crate::user_space::space_arg(obj)?;
                    if let (Some(u), Some(p)) = (&u, &_search) {
                        if let Ok(mut p) = p.try_borrow_mut() {
                            p.keep_user_space(obj, &s, u);
                        }
                    }
                    (Some(s), u)
                }
            }
        }
        None => (None, None),
    };
    if let Some(u) = &user_space {
        u.attach(&hooks.interrupt);
    }
    let the_space = match &arm {
        Some(a) => Some(a.space.clone()),
        None => plan_space(&scene, &given_space),
    };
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
    if arm.is_some() {
        o.validation = robot::ROBOT_VALIDATION;
    } else if is_valid.is_some() || scene.is_none() {
        o.validation = if clearance.is_some() { Validation::Certified } else { Validation::Discrete };
    }
    if clearance.is_some() && is_valid.is_none() {
        return Err(PyValueError::new_err(
            "clearance: give it with is_valid (a scene without is_valid uses its own clearance)",
        ));
    }
    let user_clearance = match &clearance {
        Some(c) => match plan_space(&scene, &given_space) {
            Some(sp) => Some(UserClearance::new(py, c, &sp, robot_radius)?),
            None => None,
        },
        None => None,
    };
    parse!(validation);
    set!(seed, time_limit, simplify, max_iterations, range, resolution, k, radius, samples);
    set!(deterministic);
    if goal_bias.is_some() {
        o.goal_bias = goal_bias;
    }
    o.interpolate = interpolate;
    if let Some(m) = rrtc {
        rrtc_arg(&mut o.rrtc, m)?;
    }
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
    let r = match (&scene, given_space) {
        _ if arm.is_some() => {
            let a = arm.as_ref().expect("a robot");
            let start = start.ok_or_else(|| PyValueError::new_err("start: required with robot="))?;
            let (goal, goal_region) =
                goal.ok_or_else(|| PyValueError::new_err("goal: required with robot="))?;
            let problem = Problem {
                space: a.space.clone(),
                start,
                goal,
                goal_tolerance: goal_tolerance.unwrap_or(0.0),
                goal_region,
            };
            problem_seen = Some(problem.clone());
            robot::plan_robot(py, a, &problem, &o, search, &interrupt)
        }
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
            let problem =
                Problem { space, start, goal, goal_tolerance: goal_tolerance.unwrap_or(0.0), goal_region };
            problem_seen = Some(problem.clone());
            with_callable(py, &problem, f, &o, batch, user_clearance, &interrupt, search)
        }
        (Some(_), Some(_)) => return Err(PyValueError::new_err("space: give a scene or a space, not both")),
        (None, None) => {
            return Err(PyTypeError::new_err("plan: needs a Scene, or space=, start=, goal=, is_valid="))
        }
    };
    // An exception in a space, goal or sampler callable is what went wrong first.
    if let Some(u) = &user_space {
        u.raise()?;
    }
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

/// The space a plan runs in: the scene's, or the one given.
fn plan_space(scene: &Option<PyRef<'_, PyScene>>, space: &Option<AnySpace>) -> Option<AnySpace> {
    match (scene, space) {
        (_, Some(sp)) => Some(sp.clone()),
        (Some(sc), None) => Some(sc.inner.space.clone()),
        (None, None) => None,
    }
}

/// `rrtc=`: the named mechanisms of [`cfree::plan::RrtConnectOptions`] set on or off.
fn rrtc_arg(
    o: &mut cfree::plan::RrtConnectOptions,
    m: std::collections::HashMap<String, bool>,
) -> PyResult<()> {
    for (k, v) in m {
        let slot = match k.as_str() {
            "straight_first" => &mut o.straight_first,
            "dynamic_domain" => &mut o.dynamic_domain,
            "balance" => &mut o.balance,
            "equal_steps" => &mut o.equal_steps,
            _ => {
                return Err(PyValueError::new_err(format!(
                    "rrtc: unknown mechanism {k:?} (straight_first, dynamic_domain, balance, equal_steps)"
                )))
            }
        };
        *slot = Some(v);
    }
    Ok(())
}
