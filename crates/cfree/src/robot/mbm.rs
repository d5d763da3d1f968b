//! MotionBenchMaker problems: a MoveIt PlanningScene YAML (the obstacles) and a
//! MotionPlanRequest YAML (start joint state, goal joint constraints), read with
//! `serde_norway`.
//!
//! Scene: `world.collision_objects[]` with `id`, `primitives[{type: box|cylinder|sphere,
//! dimensions}]`, `primitive_poses[{position, orientation: [x, y, z, w]}]` and an optional
//! object `pose`, to which the primitive poses are relative (MoveIt's convention). Box
//! dimensions are full side lengths; a cylinder is `[height, radius]` about local z; a sphere
//! is `[radius]`. The scene's allowed collision matrix is not used: self-collision follows the
//! SRDF, as VAMP's does. Request: `start_state.joint_state.{name, position}` and
//! `goal_constraints[0].joint_constraints[{joint_name, position}]`. Cost: O(file size).

use std::path::Path;

use serde::Deserialize;

use super::check::Robot;
use super::env::{Environment, Obstacle, Shape};
use super::pose::{self, Iso};
use crate::{Error, Result};

#[derive(Deserialize, Default)]
struct PoseYaml {
    #[serde(default)]
    position: Option<[f64; 3]>,
    #[serde(default)]
    orientation: Option<[f64; 4]>,
}

impl PoseYaml {
    fn iso(&self) -> Iso {
        pose::from_quat_translation(
            self.orientation.unwrap_or([0.0, 0.0, 0.0, 1.0]),
            self.position.unwrap_or([0.0; 3]),
        )
    }
}

#[derive(Deserialize)]
struct Primitive {
    #[serde(rename = "type")]
    kind: String,
    dimensions: Vec<f64>,
}

#[derive(Deserialize)]
struct Object {
    #[serde(default)]
    id: String,
    #[serde(default)]
    pose: Option<PoseYaml>,
    #[serde(default)]
    primitives: Vec<Primitive>,
    #[serde(default)]
    primitive_poses: Vec<PoseYaml>,
}

#[derive(Deserialize, Default)]
struct World {
    #[serde(default)]
    collision_objects: Vec<Object>,
}

#[derive(Deserialize)]
struct SceneYaml {
    #[serde(default)]
    world: World,
}

#[derive(Deserialize)]
struct JointState {
    name: Vec<String>,
    position: Vec<f64>,
}

#[derive(Deserialize)]
struct RobotState {
    joint_state: JointState,
}

#[derive(Deserialize)]
struct JointConstraint {
    joint_name: String,
    position: f64,
}

#[derive(Deserialize)]
struct Constraints {
    #[serde(default)]
    joint_constraints: Vec<JointConstraint>,
}

#[derive(Deserialize)]
struct RequestYaml {
    start_state: RobotState,
    goal_constraints: Vec<Constraints>,
    #[serde(default)]
    group_name: Option<String>,
}

fn yaml_error(path: &Path, why: impl Into<String>) -> Error {
    Error::invalid("MotionBenchMaker file", path.display(), why)
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| yaml_error(path, format!("cannot be read: {e}")))
}

/// The obstacles of a PlanningScene YAML file.
pub fn load_scene(path: impl AsRef<Path>) -> Result<Environment> {
    let path = path.as_ref();
    scene_from_str(&read(path)?, path)
}

/// The obstacles of PlanningScene YAML text; `source` names it in errors.
pub fn scene_from_str(text: &str, source: &Path) -> Result<Environment> {
    let scene: SceneYaml =
        serde_norway::from_str(text).map_err(|e| yaml_error(source, format!("not a PlanningScene: {e}")))?;
    let mut env = Environment::default();
    for (k, o) in scene.world.collision_objects.iter().enumerate() {
        let id = if o.id.is_empty() { format!("object{k}") } else { o.id.clone() };
        if o.primitive_poses.len() != o.primitives.len() {
            return Err(yaml_error(
                source,
                format!(
                    "object '{id}' has {} primitives but {} primitive_poses",
                    o.primitives.len(),
                    o.primitive_poses.len()
                ),
            ));
        }
        let base = o.pose.as_ref().map(PoseYaml::iso).unwrap_or(pose::IDENTITY);
        for (i, (p, pp)) in o.primitives.iter().zip(&o.primitive_poses).enumerate() {
            let name = if o.primitives.len() == 1 { id.clone() } else { format!("{id}[{i}]") };
            let dims = |n: usize| -> Result<&[f64]> {
                if p.dimensions.len() < n {
                    return Err(yaml_error(
                        source,
                        format!("{} '{name}' has dimensions {:?}: need {n} numbers", p.kind, p.dimensions),
                    ));
                }
                Ok(&p.dimensions[..n])
            };
            let shape = match p.kind.as_str() {
                "box" => {
                    let d = dims(3)?;
                    Shape::Box { half: [d[0] / 2.0, d[1] / 2.0, d[2] / 2.0] }
                }
                "cylinder" => {
                    let d = dims(2)?;
                    Shape::Cylinder { radius: d[1], half_length: d[0] / 2.0 }
                }
                "sphere" => Shape::Sphere { radius: dims(1)?[0] },
                other => {
                    return Err(yaml_error(
                        source,
                        format!(
                            "object '{name}' has primitive type '{other}' (expected box, cylinder or sphere)"
                        ),
                    ))
                }
            };
            let placed = pose::mul(&base, &pp.iso());
            env.obstacles
                .push(Obstacle::new(name, placed, shape).map_err(|e| yaml_error(source, e.to_string()))?);
        }
    }
    Ok(env)
}

/// How far past a joint limit (radians or metres) a request's value is taken as the limit
/// itself: the rounding of limits written with 5 or 6 digits.
pub const LIMIT_SLACK: f64 = 1e-5;

/// A planning query read from a MotionPlanRequest: start and goal as group configurations.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// The start, in the group's joint order.
    pub start: Vec<f64>,
    /// The goal, in the group's joint order.
    pub goal: Vec<f64>,
    /// The request's `group_name`.
    pub group_name: Option<String>,
    /// Start-state joints the robot lacks, left out (MotionBenchMaker's Fetch requests carry
    /// the mobile base's wheel joints, which the arm's URDF does not have).
    pub unknown_joints: Vec<String>,
}

/// Reads a MotionPlanRequest for `robot`: the start state's joints outside the group become
/// the group's held values (fingers); start and goal come out in group order.
///
/// Errors (naming the file and joint): a goal constraint on a joint the robot lacks, a group
/// joint missing from the start or the goal, a non-finite value, names and positions of
/// different lengths. Start-state joints the robot lacks are listed in
/// [`Request::unknown_joints`], not an error. Group values past a limit by at most
/// [`LIMIT_SLACK`] are set to the limit.
pub fn load_request(path: impl AsRef<Path>, robot: &mut Robot) -> Result<Request> {
    let path = path.as_ref();
    request_from_str(&read(path)?, path, robot)
}

/// [`load_request`] from text; `source` names it in errors.
pub fn request_from_str(text: &str, source: &Path, robot: &mut Robot) -> Result<Request> {
    let req: RequestYaml = serde_norway::from_str(text)
        .map_err(|e| yaml_error(source, format!("not a MotionPlanRequest: {e}")))?;
    let js = &req.start_state.joint_state;
    if js.name.len() != js.position.len() {
        return Err(yaml_error(
            source,
            format!("start_state has {} joint names but {} positions", js.name.len(), js.position.len()),
        ));
    }
    let mut start = vec![f64::NAN; robot.group.dim()];
    let mut unknown_joints = Vec::new();
    for (n, &v) in js.name.iter().zip(&js.position) {
        let Some(j) = robot.model.joint_index(n) else {
            unknown_joints.push(n.clone());
            continue;
        };
        if !v.is_finite() {
            return Err(yaml_error(source, format!("start_state: joint '{n}' has position {v}")));
        }
        match robot.group.joint_names.iter().position(|x| x == n) {
            Some(i) => start[i] = v,
            None => {
                if let Some(var) = robot.model.joints[j].variable {
                    robot.group.held[var] = v;
                }
            }
        }
    }
    let g = &robot.group;
    if let Some(i) = start.iter().position(|v| v.is_nan()) {
        return Err(yaml_error(source, format!("start_state lacks group joint '{}'", g.joint_names[i])));
    }
    let c = req.goal_constraints.first().ok_or_else(|| yaml_error(source, "goal_constraints is empty"))?;
    let mut goal = vec![f64::NAN; g.dim()];
    for jc in &c.joint_constraints {
        robot
            .model
            .joint_named(&jc.joint_name)
            .map_err(|e| yaml_error(source, format!("goal_constraints: {e}")))?;
        if !jc.position.is_finite() {
            return Err(yaml_error(
                source,
                format!("goal_constraints: joint '{}' has position {}", jc.joint_name, jc.position),
            ));
        }
        if let Some(i) = g.joint_names.iter().position(|x| *x == jc.joint_name) {
            goal[i] = jc.position;
        }
    }
    if let Some(i) = goal.iter().position(|v| v.is_nan()) {
        return Err(yaml_error(source, format!("goal_constraints lack group joint '{}'", g.joint_names[i])));
    }
    // Values past a limit by rounding only (MotionBenchMaker's Fetch goals put roll joints at
    // π = 3.14159265… where the URDF's limit is 3.14159) come back within the limits; any
    // other value outside them is left for the planner to refuse, naming it.
    for q in [&mut start, &mut goal] {
        for (i, x) in q.iter_mut().enumerate() {
            let (lo, hi) = (g.lower[i], g.upper[i]);
            if *x > hi && *x <= hi + LIMIT_SLACK {
                *x = hi;
            } else if *x < lo && *x >= lo - LIMIT_SLACK {
                *x = lo;
            }
        }
    }
    Ok(Request { start, goal, group_name: req.group_name, unknown_joints })
}
