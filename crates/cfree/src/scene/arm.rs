//! Arm scenes: a robot arm from URDF (its sphere model), obstacles as boxes, spheres and
//! exact cylinders, and a query in joint space — from a TOML scene with a `[robot]` table
//! ([`Scene::parse_arm`]) or from a MotionBenchMaker scene / request pair
//! ([`Scene::from_mbm`]). Both build the same [`Scene`]: its space is the group's joint space,
//! its [`Scene::arm`] holds the robot and the obstacles, and [`Scene::plan`] plans with the
//! fused lane checker ([`LaneChecker`]) and certifies its motions.
//!
//! ```toml
//! name = "panda_shelf"
//! [robot]
//! urdf = "robots/panda/panda_spherized.urdf"   # paths relative to the scene file
//! srdf = "robots/panda/panda.srdf"             # optional: groups, disabled collision pairs
//! group = "panda_arm"        # an SRDF group, "base_link->tip_link", or ["joint1", ...]
//! spheres = "..."            # optional spherized URDF (default: the URDF's own spheres)
//! held = { panda_finger_joint1 = 0.04 }       # joints outside the group
//! [world]
//! mbm_scene = "scene0001.yaml"                 # optional MotionBenchMaker obstacles
//! [[obstacles]]              # box (half_extents or min/max) | sphere | cylinder (radius, half_height)
//! shape = "box"
//! half_extents = [0.3, 0.4, 0.02]
//! position = [0.6, 0.0, 0.4]
//! quaternion = [0, 0, 0, 1]                    # optional [qx, qy, qz, qw]
//! [query]
//! start = [0.0, -0.78, 0.0, -2.36, 0.0, 1.57, 0.78]   # group order
//! goal = [...]               # or goals = [[...], [...]], or mbm_request = "request0001.yaml"
//! [planner]                  # as in other scenes; validation = "certified" (default) | "discrete"
//! ```
//!
//! Motions are certified by default ([`Validation::Certified`]): every state on a motion is
//! proven free by the sphere model's clearance queries ([`ArmClearance`]: exact sphere-to-box,
//! -cylinder and -sphere distances and a joint-space bound on how fast any sphere centre moves),
//! so a returned path never passes through an obstacle between its checked states. States
//! (samples, start, goal) are still checked by the fused [`LaneChecker`]. `validation =
//! "discrete"` checks states at most [`ARM_MAX_STEP`] apart instead (VAMP's resolution, L2 in
//! radians / metres), in chunks of [`LANES`] states: faster, but what lies between the states
//! is assumed free. Every error names the file, the field and the value: a missing URDF, a
//! held joint the robot lacks, a start or goal of the wrong length, with NaN, outside the
//! limits or in collision. Cost: loading the files, O(size); [`Scene::is_valid`] on an arm
//! scene builds a [`Checker`] per call (FK plus a reach filter over links × obstacles) —
//! planners go through [`Scene::plan`], which builds its checker (and clearance) once.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use super::build::planner_options;
use super::schema::{FileArmScene, FilePlanner};
use super::shapes::shape;
use super::{bad, Placement, Scene};
use crate::collide::{Robot as RigidRobot, Shape as RigidShape, World};
use crate::plan::{plan_chunked, plan_with_clearance, PlanOptions, PlanResult, Problem, Validation};
use crate::robot::{
    mbm, pose, ArmClearance, Checker, Environment, Group, LaneChecker, Obstacle, Robot, Shape, LANES,
};
use crate::space::{AnySpace, Metric, Space};
use crate::{Error, Result};

/// The largest gap between the states discrete validation checks on an arm (1/32, VAMP's
/// `resolution`; radians and metres, L2 over the group's joints).
pub const ARM_MAX_STEP: f64 = 1.0 / 32.0;

/// The robots MotionBenchMaker's problems are for, as `--robot` names them.
pub const MBM_ROBOTS: [&str; 3] = ["panda", "ur5", "fetch"];

/// The environment variable that names the robot data folder (`<dir>/<robot>/...`).
pub const ROBOT_DATA_ENV: &str = "CFREE_ROBOT_DATA";

/// The robot data folder: `$CFREE_ROBOT_DATA`, else `../shared/data/robots` (relative to the
/// working directory, as the repository's tests and examples run).
pub fn robot_data_dir() -> PathBuf {
    std::env::var_os(ROBOT_DATA_ENV)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("../shared/data/robots"))
}

/// The planning group of an arm: an SRDF group, a base → tip chain, or joint names.
#[derive(Debug, Clone, PartialEq)]
pub enum GroupSpec {
    /// An SRDF group by name.
    Named(String),
    /// Every planned joint from link `base` to link `tip`.
    Chain(String, String),
    /// These joints, in this order.
    Joints(Vec<String>),
}

impl GroupSpec {
    /// `"base->tip"` is a chain, anything else an SRDF group name.
    pub fn parse(s: &str) -> GroupSpec {
        match s.split_once("->") {
            Some((b, t)) => GroupSpec::Chain(b.trim().to_string(), t.trim().to_string()),
            None => GroupSpec::Named(s.to_string()),
        }
    }
}

/// The files that make a robot, and its planning defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotFiles {
    /// The URDF (joints, limits; collision spheres when `spheres` is `None`).
    pub urdf: PathBuf,
    /// The SRDF (groups, disabled collision pairs).
    pub srdf: Option<PathBuf>,
    /// A spherized URDF of the same robot.
    pub spheres: Option<PathBuf>,
    /// The planning group (`None`: the SRDF's first group, or every joint).
    pub group: Option<GroupSpec>,
    /// RRT-Connect's range VAMP uses for this robot (0: the planner's default).
    pub range: f64,
}

impl RobotFiles {
    /// One of [`MBM_ROBOTS`] in the data folder `data` (`<data>/<name>/<name>.urdf`,
    /// `<name>_spherized.urdf`, `<name>.srdf`), with MotionBenchMaker's group and VAMP's range
    /// (1.0; 1.5 for the UR5); any other `name` is taken as a URDF path.
    pub fn named(name: &str, data: &Path) -> RobotFiles {
        let (group, range) = match name {
            "panda" => ("panda_arm", 1.0),
            "ur5" => ("manipulator", 1.5),
            "fetch" => ("arm_with_torso", 1.0),
            _ => return RobotFiles { urdf: name.into(), srdf: None, spheres: None, group: None, range: 0.0 },
        };
        let dir = data.join(name);
        RobotFiles {
            urdf: dir.join(format!("{name}.urdf")),
            srdf: Some(dir.join(format!("{name}.srdf"))),
            spheres: Some(dir.join(format!("{name}_spherized.urdf"))),
            group: Some(GroupSpec::Named(group.into())),
            range,
        }
    }

    /// Loads the robot. Errors name the missing file (and for a named robot, the folder and
    /// [`ROBOT_DATA_ENV`]), the group, the joint.
    pub fn load(&self) -> Result<Robot> {
        for (what, p) in
            [("URDF", Some(&self.urdf)), ("SRDF", self.srdf.as_ref()), ("spheres", self.spheres.as_ref())]
        {
            if let Some(p) = p.filter(|p| !p.is_file()) {
                return Err(Error::invalid(
                    format!("robot {what}"),
                    p.display(),
                    format!("no such file (robot data is read from --data or ${ROBOT_DATA_ENV})"),
                ));
            }
        }
        let named = match &self.group {
            Some(GroupSpec::Named(g)) => Some(g.as_str()),
            _ => None,
        };
        let mut robot = Robot::from_urdf(&self.urdf, self.srdf.as_deref(), named, self.spheres.as_deref())?;
        match &self.group {
            Some(GroupSpec::Chain(b, t)) => robot.group = Group::chain(&robot.model, b, t)?,
            Some(GroupSpec::Joints(js)) => {
                let refs: Vec<&str> = js.iter().map(String::as_str).collect();
                robot.group = Group::from_joints(&robot.model, "joints", &refs)?;
            }
            _ => {}
        }
        Ok(robot)
    }
}

/// What an arm scene holds beyond [`Scene`]'s fields: the robot and its obstacles.
#[derive(Debug, Clone)]
pub struct ArmScene {
    /// The robot (model, group with held values, sphere model).
    pub robot: Robot,
    /// The obstacles.
    pub env: Environment,
    /// The MotionBenchMaker scene the obstacles came from, if any.
    pub mbm_scene: Option<PathBuf>,
    /// The MotionBenchMaker request the query came from, if any.
    pub mbm_request: Option<PathBuf>,
}

impl ArmScene {
    /// Whether the group configuration `q` is free (a fresh [`Checker`]: O(links × obstacles)
    /// to build; for many states use [`LaneChecker`] or [`ArmScene::bad_motions`]).
    pub fn is_valid(&self, q: &[f64]) -> bool {
        Checker::new(&self.robot, &self.env).is_valid(q)
    }

    /// Plans `problem` on the sphere model: states by [`LaneChecker::is_valid`]; motions
    /// certified by [`ArmClearance`] ([`Validation::Certified`]) or checked discretely in
    /// chunks of [`LANES`] states ([`Validation::Discrete`]), as `opts` says.
    pub fn plan(&self, problem: &Problem<AnySpace>, opts: &PlanOptions) -> Result<PlanResult> {
        self.plan_counted(problem, opts).map(|(r, _)| r)
    }

    /// [`ArmScene::plan`], also handing back how many clearance queries it made (certified
    /// motions, or an objective that needs clearance; 0 otherwise).
    pub fn plan_counted(&self, problem: &Problem<AnySpace>, opts: &PlanOptions) -> Result<(PlanResult, u64)> {
        let c = RefCell::new(LaneChecker::new(&self.robot, &self.env));
        if opts.validation == Validation::Certified || opts.objective.needs_clearance() {
            // Discrete with a clearance objective: the states one at a time (no batch), the
            // clearance serving the objective only.
            let mut cl = ArmClearance::new(&self.robot, &self.env);
            let r = plan_with_clearance(problem, |q: &[f64]| c.borrow_mut().is_valid(q), &mut cl, opts)?;
            return Ok((r, cl.queries()));
        }
        let r = plan_chunked(
            problem,
            |q: &[f64]| c.borrow_mut().is_valid(q),
            |s: &[f64], o: &mut [bool]| c.borrow_mut().motion_rows(s, o),
            LANES,
            opts,
        )?;
        Ok((r, 0))
    }

    /// How many motions of `path` (states row after row) have a state in collision when
    /// checked every `step` (in the space's metric): an independent re-check of a plan.
    pub fn bad_motions(&self, space: &AnySpace, path: &[f64], step: f64) -> usize {
        let d = space.dim();
        let mut checker = LaneChecker::new(&self.robot, &self.env);
        let rows: Vec<&[f64]> = path.chunks_exact(d).collect();
        let (mut bad, mut states, mut q) = (0, Vec::new(), vec![0.0; d]);
        for w in rows.windows(2) {
            let n = (space.distance(w[0], w[1]) / step).ceil().clamp(1.0, 1e7) as usize;
            states.clear();
            for i in 0..=n {
                space.interpolate(w[0], w[1], i as f64 / n as f64, &mut q);
                states.extend_from_slice(&q);
            }
            bad += usize::from(!checker.all_valid(&states));
        }
        if rows.len() == 1 && !checker.is_valid(rows[0]) {
            bad += 1;
        }
        bad
    }
}

/// A path relative to the scene file's folder.
fn relative(origin: &str, p: &str) -> PathBuf {
    let p = Path::new(p);
    if p.is_absolute() {
        return p.to_path_buf();
    }
    Path::new(origin).parent().map(|d| d.join(p)).unwrap_or_else(|| p.to_path_buf())
}

/// A scene obstacle entry as an arm obstacle (box, sphere, cylinder).
fn obstacle(origin: &str, field: &str, s: &super::schema::FileShape) -> Result<Obstacle> {
    let (sh, p) = shape(origin, field, s, false)?;
    let shape = match sh {
        RigidShape::Cuboid { half_extents } => Shape::Box { half: half_extents },
        RigidShape::Sphere { radius } => Shape::Sphere { radius },
        RigidShape::Cylinder { half_height, radius } => Shape::Cylinder { radius, half_length: half_height },
        _ => {
            return Err(bad(
                origin,
                &format!("{field}.shape"),
                &s.shape,
                "an arm scene's obstacles are box, sphere or cylinder",
            ))
        }
    };
    let r = p.rotation;
    let iso = pose::from_quat_translation([r.x, r.y, r.z, r.w], p.translation.to_array());
    Obstacle::new(field, iso, shape).map_err(|e| bad(origin, field, &s.shape, &e.to_string()))
}

impl Scene {
    /// Parses an arm scene (a TOML scene whose `robot` is a table with `urdf`; see the module
    /// docs); `origin` is the file's path (relative paths start from its folder).
    pub fn parse_arm(text: &str, origin: &str, default_name: &str) -> Result<Scene> {
        let file: FileArmScene = toml::from_str(text).map_err(|e| {
            let msg = e.to_string().replace('\n', " ").split_whitespace().collect::<Vec<_>>().join(" ");
            Error::invalid(format!("scene file {origin}"), "TOML", msg)
        })?;
        let fr = &file.robot;
        let group = match &fr.group {
            None => None,
            Some(toml::Value::String(s)) => Some(GroupSpec::parse(s)),
            Some(toml::Value::Array(a)) => Some(GroupSpec::Joints(
                a.iter()
                    .map(|v| v.as_str().map(str::to_string))
                    .collect::<Option<Vec<_>>>()
                    .ok_or_else(|| bad(origin, "robot.group", format!("{a:?}"), "joint names are strings"))?,
            )),
            Some(v) => {
                return Err(bad(
                    origin,
                    "robot.group",
                    v,
                    "an SRDF group, \"base->tip\" or a list of joint names",
                ))
            }
        };
        let files = RobotFiles {
            urdf: relative(origin, &fr.urdf),
            srdf: fr.srdf.as_deref().map(|p| relative(origin, p)),
            spheres: fr.spheres.as_deref().map(|p| relative(origin, p)),
            group,
            range: 0.0,
        };
        let mut robot = files.load().map_err(|e| bad(origin, "robot", &fr.urdf, &e.to_string()))?;
        for (j, &v) in &fr.held {
            let field = format!("robot.held.{j}");
            if robot.group.joint_names.iter().any(|n| n == j) {
                return Err(bad(
                    origin,
                    &field,
                    v,
                    "is a planned joint of the group (hold joints outside it)",
                ));
            }
            robot.group.set_held(&robot.model, j, v).map_err(|e| bad(origin, &field, v, &e.to_string()))?;
            let m = &robot.model;
            if m.joint_index(j).is_some_and(|k| m.joints[k].variable.is_none()) {
                return Err(bad(
                    origin,
                    &field,
                    v,
                    "is a fixed or mimic joint of this URDF: it has no value to hold",
                ));
            }
        }
        let mut env = Environment::default();
        let mbm_scene = file.world.as_ref().and_then(|w| w.mbm_scene.as_deref()).map(|p| relative(origin, p));
        if let Some(p) = &mbm_scene {
            env = mbm::load_scene(p)
                .map_err(|e| bad(origin, "world.mbm_scene", p.display(), &e.to_string()))?;
        }
        for (i, s) in file.obstacles.iter().enumerate() {
            env.obstacles.push(obstacle(origin, &format!("obstacles[{i}]"), s)?);
        }
        let q = &file.query;
        let mbm_request = q.mbm_request.as_deref().map(|p| relative(origin, p));
        let (start, goals, fields) = match (&mbm_request, &q.start) {
            (Some(p), None) if q.goal.is_none() && q.goals.is_none() => {
                let r = mbm::load_request(p, &mut robot)
                    .map_err(|e| bad(origin, "query.mbm_request", p.display(), &e.to_string()))?;
                let f = format!("query.mbm_request ({})", p.display());
                (r.start, vec![r.goal], vec![format!("{f} start"), format!("{f} goal")])
            }
            (Some(p), _) => {
                return Err(bad(
                    origin,
                    "query.mbm_request",
                    p.display(),
                    "give mbm_request or start and goal(s), not both",
                ))
            }
            (None, Some(s)) => {
                let goals = q.goal_states(origin)?;
                let several = goals.len() > 1 || q.goals.is_some();
                let gf = if q.goals.is_some() { "query.goals" } else { "query.goal" };
                let fields = std::iter::once("query.start".to_string())
                    .chain(
                        (0..goals.len()).map(|i| if several { format!("{gf}[{i}]") } else { gf.to_string() }),
                    )
                    .collect();
                (s.clone(), goals, fields)
            }
            (None, None) => {
                return Err(bad(
                    origin,
                    "query.start",
                    "missing",
                    "give start = [..] and goal, or mbm_request",
                ))
            }
        };
        let fp = file.planner.unwrap_or_default();
        let planner = arm_planner(&fp, origin)?;
        let arm = ArmScene { robot, env, mbm_scene, mbm_request };
        let name = file.name.unwrap_or_else(|| default_name.to_string());
        Scene::arm_from_parts(
            name,
            file.description.unwrap_or_default(),
            arm,
            start,
            goals,
            planner,
            origin,
            &fields,
        )
    }

    /// A scene from a MotionBenchMaker scene and request for `robot` (its group's held joints
    /// set from the request's start state).
    pub fn from_mbm(scene_yaml: &Path, request_yaml: &Path, robot: &RobotFiles) -> Result<Scene> {
        Scene::from_mbm_robot(scene_yaml, request_yaml, robot.load()?, robot.range)
    }

    /// [`Scene::from_mbm`] for a robot already loaded (many problems of one robot), RRT's
    /// `range` set (0: the planner's default).
    pub fn from_mbm_robot(scene_yaml: &Path, request_yaml: &Path, mut r: Robot, range: f64) -> Result<Scene> {
        let env = mbm::load_scene(scene_yaml)?;
        let req = mbm::load_request(request_yaml, &mut r)?;
        let mut planner = arm_planner(&FilePlanner::default(), "")?;
        planner.range = range;
        let origin = request_yaml.display().to_string();
        let name = scene_yaml.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let arm = ArmScene {
            robot: r,
            env,
            mbm_scene: Some(scene_yaml.to_path_buf()),
            mbm_request: Some(request_yaml.to_path_buf()),
        };
        let description = format!("MotionBenchMaker {} / {}", scene_yaml.display(), request_yaml.display());
        let fields = ["start_state".to_string(), "goal_constraints".to_string()];
        Scene::arm_from_parts(name, description, arm, req.start, vec![req.goal], planner, &origin, &fields)
    }

    /// The scene of an arm: checks every query state (length, finite, within the limits,
    /// free), each error naming `fields[i]` of `origin`.
    #[allow(clippy::too_many_arguments)]
    fn arm_from_parts(
        name: String,
        description: String,
        arm: ArmScene,
        start: Vec<f64>,
        goals: Vec<Vec<f64>>,
        planner: PlanOptions,
        origin: &str,
        fields: &[String],
    ) -> Result<Scene> {
        let space = arm.robot.group.space()?;
        let g = &arm.robot.group;
        let mut checker = Checker::new(&arm.robot, &arm.env);
        for (what, v) in fields.iter().zip(std::iter::once(&start).chain(&goals)) {
            if v.len() != g.dim() {
                let why = format!("the group '{}' has {} joints: {:?}", g.name, g.dim(), g.joint_names);
                return Err(bad(origin, what, format!("{v:?}"), &why));
            }
            space.check(v).map_err(|e| bad(origin, what, format!("{v:?}"), &e.to_string()))?;
            if let Some(i) =
                (0..g.dim()).find(|&i| !g.continuous[i] && !(g.lower[i]..=g.upper[i]).contains(&v[i]))
            {
                let why = format!(
                    "joint '{}' = {} lies outside its limits [{}, {}]",
                    g.joint_names[i], v[i], g.lower[i], g.upper[i]
                );
                return Err(bad(origin, what, format!("{v:?}"), &why));
            }
            if !checker.is_valid(v) {
                return Err(bad(origin, what, format!("{v:?}"), "is in collision"));
            }
        }
        // The xy extent for drawing: the obstacles and the robot's reach round its base.
        let (mut lo, mut hi) = ([-1.0f64, -1.0], [1.0f64, 1.0]);
        for o in &arm.env.obstacles {
            for k in 0..2 {
                lo[k] = lo[k].min(o.pose[9 + k] - o.bound);
                hi[k] = hi[k].max(o.pose[9 + k] + o.bound);
            }
        }
        let several = goals.len() > 1;
        Ok(Scene {
            name,
            description,
            placement: Placement::Joints(space.dim()),
            space,
            world: World::new(vec![])?,
            robot: RigidRobot { parts: vec![] },
            start,
            goal: goals[0].clone(),
            goal_states: if several { goals } else { vec![] },
            goal_tolerance: 0.0,
            planner,
            extent: (lo, hi),
            kino: None,
            planar: None,
            omplapp: None,
            arm: Some(Box::new(arm)),
        })
    }
}

/// The `[planner]` defaults of an arm scene: certified validation (`validation = "discrete"`
/// asks for states at most [`ARM_MAX_STEP`] apart, the step kept for it either way).
fn arm_planner(fp: &FilePlanner, origin: &str) -> Result<PlanOptions> {
    let mut o = planner_options(fp, origin, false)?;
    o.validation = Validation::Certified;
    if let Some(v) = &fp.validation {
        o.validation = v.parse().map_err(|e: Error| bad(origin, "planner.validation", v, &e.to_string()))?;
    }
    o.max_step = ARM_MAX_STEP;
    Ok(o)
}
