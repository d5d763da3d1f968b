//! Planning scenes from TOML files: the space, the robot's shapes, the obstacles, the query
//! and planner defaults. The format (documented in `scenes/README.md`, checked field by
//! field, every error naming the file, the field and the problem):
//!
//! ```toml
//! name = "narrow_passage"
//! description = "..."
//!
//! [space]
//! type = "se2"                 # rn | se2 | se3 | dubins | reedsshepp
//! lower = [0.0, 0.0]           # position bounds (n values for rn)
//! upper = [1.0, 1.0]
//! weights = [1.0, 0.25]        # se2 / se3: translation and rotation weights (optional)
//! radius = 0.2                 # dubins / reedsshepp: turning radius
//!
//! [[robot]]                    # parts on the body frame (rn: a point robot if omitted)
//! shape = "box"
//! half_extents = [0.05, 0.05, 0.05]
//!
//! [[obstacles]]
//! shape = "box"                # box | sphere | circle | capsule | cylinder | polygon | convex_hull
//! min = [0.45, 0.0]            # a box by corners (2 values: z from -0.5 to 0.5) …
//! max = [0.55, 0.745]
//! # … or half_extents = [hx, hy, hz] with position = [x, y(, z)], angle = θ (about z)
//! # or quaternion = [qx, qy, qz, qw]; sphere / circle: radius; capsule: radius, half_height
//!
//! [query]
//! start = [0.1, 0.5, 0.0]
//! goal = [0.9, 0.5, 0.0]
//! goal_tolerance = 0.0         # optional
//!
//! [planner]                    # optional defaults, overridden by the command line
//! name = "rrtconnect"
//! resolution = 0.01
//! ```
//!
//! Conventions: planar scenes live in the z = 0 plane — a 2D robot pose `[x, y, θ]` is the
//! rotation θ about z and a translation in the plane; 2D shapes are prisms or balls cut by
//! that plane (a `circle` is a sphere, a 2D box is 1 unit tall), so the 3D kernels answer
//! exactly the planar question. Units are the scene's own; angles are radians.
//! Cost of a validity check: one pose, then the world's broad and narrow phase.

use crate::collide::{planar, Pose, Robot, Shape, World};
use crate::kino::{
    AnySystem, DoubleIntegrator, Integrator, KinematicCar, KinoOptions, KinoProblem, Rapier3Sim, RapierSim,
    SecondOrderCar, Simulator, System, Unicycle,
};
use crate::local::{DubinsSpace, ReedsSheppSpace};
use crate::plan::{PlanOptions, Problem};
use crate::space::{AnySpace, Metric, RealVector, Se2, Se3, Space};
use crate::{Error, Result};
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct FileScene {
    name: Option<String>,
    description: Option<String>,
    space: FileSpace,
    #[serde(default)]
    robot: Vec<FileShape>,
    #[serde(default)]
    obstacles: Vec<FileShape>,
    query: FileQuery,
    planner: Option<FilePlanner>,
    system: Option<FileSystem>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct FileSystem {
    #[serde(rename = "type")]
    kind: String,
    speed: Option<Vec<f64>>,
    turn_rate: Option<f64>,
    max_steer: Option<f64>,
    wheelbase: Option<f64>,
    max_speed: Option<f64>,
    max_accel: Option<f64>,
    max_steer_rate: Option<f64>,
    integrator: Option<String>,
    h: Option<f64>,
    step: Option<f64>,
    min_steps: Option<usize>,
    max_steps: Option<usize>,
    controls: Option<usize>,
    contact_tolerance: Option<f64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct FileSpace {
    #[serde(rename = "type")]
    kind: String,
    lower: Vec<f64>,
    upper: Vec<f64>,
    weights: Option<Vec<f64>>,
    radius: Option<f64>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct FileShape {
    shape: String,
    half_extents: Option<Vec<f64>>,
    min: Option<Vec<f64>>,
    max: Option<Vec<f64>>,
    radius: Option<f64>,
    half_height: Option<f64>,
    vertices: Option<Vec<Vec<f64>>>,
    position: Option<Vec<f64>>,
    angle: Option<f64>,
    quaternion: Option<Vec<f64>>,
    file: Option<String>,
    scale: Option<f64>,
    solid: Option<bool>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct FileQuery {
    start: Vec<f64>,
    goal: Vec<f64>,
    goal_tolerance: Option<f64>,
    goal_coords: Option<Vec<usize>>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
struct FilePlanner {
    name: Option<String>,
    sampler: Option<String>,
    rng: Option<String>,
    nn: Option<String>,
    seed: Option<u64>,
    deterministic: Option<bool>,
    time_limit: Option<f64>,
    max_iterations: Option<usize>,
    range: Option<f64>,
    goal_bias: Option<f64>,
    resolution: Option<f64>,
    k: Option<usize>,
    radius: Option<f64>,
    simplify: Option<bool>,
}

/// How a configuration places the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Placement {
    /// R^2 / R^3: a translation (x, y) in the plane or (x, y, z).
    Point(usize),
    /// SE(2), Dubins, Reeds–Shepp: `[x, y, θ]`.
    Planar,
    /// SE(3): `[x, y, z, qx, qy, qz, qw]`.
    Spatial,
}

/// A loaded scene.
#[derive(Debug)]
pub struct Scene {
    /// Name (the file stem unless given).
    pub name: String,
    /// Free text.
    pub description: String,
    /// The configuration space.
    pub space: AnySpace,
    /// How configurations place the robot.
    pub placement: Placement,
    /// The obstacles.
    pub world: World,
    /// The robot's parts.
    pub robot: Robot,
    /// Start configuration.
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
    /// Goal region radius.
    pub goal_tolerance: f64,
    /// Planner defaults from the file (the command line overrides them).
    pub planner: PlanOptions,
    /// The workspace's xy bounds, for drawing.
    pub extent: ([f64; 2], [f64; 2]),
    /// A kinodynamic scene's system, simulator and planner defaults (`[system]`).
    pub kino: Option<KinoSetup>,
    /// The same world and robot as planar shapes, when the robot moves in the plane and
    /// every shape is symmetric about z = 0 ([`planar::section`]): validity checks then run
    /// on the planar kernels, with the same answers.
    pub planar: Option<(planar::World, planar::Robot)>,
}

/// The names accepted by a scene's `system.type`.
pub const SYSTEM_NAMES: [&str; 7] =
    ["unicycle", "car", "car2", "double_integrator", "rapier_push_box", "rapier_hill", "rapier3d_push_box"];

/// What propagates a kinodynamic scene's states.
#[derive(Debug, Clone)]
pub enum KinoModel {
    /// A shipped system integrated at a fixed step.
    Ode {
        /// The system.
        system: AnySystem,
        /// The integrator.
        integrator: Integrator,
        /// The integration step.
        h: f64,
    },
    /// [`crate::kino::RapierSim::push_box`]; the start state places the robot and the box.
    RapierPushBox,
    /// [`crate::kino::RapierSim::hill`]; the start state's x places the wheel.
    RapierHill,
    /// [`crate::kino::Rapier3Sim::push_box`]; the start state places the robot and the box.
    Rapier3PushBox,
}

/// A kinodynamic scene: the model, the planner defaults and the goal region's coordinates.
#[derive(Debug, Clone)]
pub struct KinoSetup {
    /// What propagates states.
    pub model: KinoModel,
    /// Planner defaults (`[planner]` and `[system]`).
    pub options: KinoOptions,
    /// Coordinates the goal region constrains (empty: the whole state).
    pub goal_coords: Vec<usize>,
}

fn bad(origin: &str, field: &str, value: impl std::fmt::Display, why: &str) -> Error {
    Error::invalid(format!("{origin}: {field}"), value, why)
}

fn fixed<const N: usize>(origin: &str, field: &str, v: &[f64]) -> Result<[f64; N]> {
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(bad(origin, field, x, "values must be finite"));
    }
    v.try_into().map_err(|_| bad(origin, field, format!("{v:?}"), &format!("need exactly {N} values")))
}

fn shape(origin: &str, field: &str, s: &FileShape, planar_default: bool) -> Result<(Shape, Pose)> {
    let named = |e: Error| bad(origin, field, s.shape.as_str(), &e.to_string());
    let f = |name: &str| format!("{field}.{name}");
    let num = |name: &str, v: Option<f64>| -> Result<f64> {
        let v = v.ok_or_else(|| bad(origin, &f(name), "nothing", &format!("a {} needs {name}", s.shape)))?;
        if !v.is_finite() || v < 0.0 {
            return Err(bad(origin, &f(name), v, "must be finite and ≥ 0"));
        }
        Ok(v)
    };
    let mut position = [0.0; 3];
    let shape = match s.shape.as_str() {
        "box" | "rectangle" => match (&s.min, &s.max, &s.half_extents) {
            (Some(lo), Some(hi), None) => {
                if lo.len() != hi.len() || !(2..=3).contains(&lo.len()) {
                    return Err(bad(
                        origin,
                        &f("min"),
                        format!("{lo:?} / {hi:?}"),
                        "min and max need 2 or 3 values each",
                    ));
                }
                let mut h = [0.5; 3];
                for i in 0..lo.len() {
                    if !(lo[i].is_finite() && hi[i].is_finite() && lo[i] <= hi[i]) {
                        return Err(bad(
                            origin,
                            &f("max"),
                            format!("{lo:?} / {hi:?}"),
                            "need finite min ≤ max",
                        ));
                    }
                    position[i] = 0.5 * (lo[i] + hi[i]);
                    h[i] = 0.5 * (hi[i] - lo[i]);
                }
                Shape::cuboid(h).map_err(named)?
            }
            (None, None, Some(h)) => {
                let h = match h.len() {
                    2 if planar_default => [h[0], h[1], 0.5],
                    _ => fixed::<3>(origin, &f("half_extents"), h)?,
                };
                if h.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
                    return Err(bad(origin, &f("half_extents"), format!("{h:?}"), "must be finite and ≥ 0"));
                }
                Shape::cuboid(h).map_err(named)?
            }
            _ => {
                return Err(bad(origin, field, "box", "a box needs either min and max, or half_extents"));
            }
        },
        "sphere" | "circle" => Shape::sphere(num("radius", s.radius)?).map_err(named)?,
        "capsule" => {
            Shape::capsule(num("half_height", s.half_height)?, num("radius", s.radius)?).map_err(named)?
        }
        "cylinder" => {
            Shape::cylinder(num("half_height", s.half_height)?, num("radius", s.radius)?).map_err(named)?
        }
        "mesh" => {
            let file = s
                .file
                .as_ref()
                .ok_or_else(|| bad(origin, &f("file"), "nothing", "a mesh needs a file (.stl or .obj)"))?;
            // Relative to the scene file's folder.
            let path = match Path::new(origin).parent() {
                Some(dir) if Path::new(file).is_relative() => dir.join(file),
                _ => Path::new(file).to_path_buf(),
            };
            let mut mesh = crate::collide::load_mesh(&path)
                .map_err(|e| bad(origin, &f("file"), file, &e.to_string()))?;
            if let Some(k) = s.scale {
                if !(k > 0.0 && k.is_finite()) {
                    return Err(bad(origin, &f("scale"), k, "must be finite and > 0"));
                }
                let v: Vec<[f64; 3]> = mesh.vertices().iter().map(|p| (*p * k).to_array()).collect();
                mesh = crate::collide::TriMesh::new(v, mesh.triangles().to_vec()).map_err(named)?;
            }
            if s.solid.unwrap_or(false) {
                mesh = mesh.solid();
            }
            Shape::mesh(mesh)
        }
        "polygon" | "convex_hull" => {
            let vs = s.vertices.as_ref().ok_or_else(|| {
                bad(origin, &f("vertices"), "nothing", &format!("a {} needs vertices", s.shape))
            })?;
            let want = if s.shape == "polygon" { 2 } else { 3 };
            for (i, v) in vs.iter().enumerate() {
                if v.len() != want || v.iter().any(|x| !x.is_finite()) {
                    return Err(bad(
                        origin,
                        &format!("{field}.vertices[{i}]"),
                        format!("{v:?}"),
                        &format!("need {want} finite values"),
                    ));
                }
            }
            if s.shape == "polygon" {
                let h = s.half_height.unwrap_or(0.5);
                let pts: Vec<[f64; 2]> = vs.iter().map(|v| [v[0], v[1]]).collect();
                Shape::prism(&pts, h).map_err(|e| bad(origin, &f("vertices"), vs.len(), &e.to_string()))?
            } else {
                let pts: Vec<[f64; 3]> = vs.iter().map(|v| [v[0], v[1], v[2]]).collect();
                Shape::convex_hull(&pts).map_err(|e| bad(origin, &f("vertices"), vs.len(), &e.to_string()))?
            }
        }
        other => return Err(bad(
            origin,
            &f("shape"),
            other,
            "expected one of: box, rectangle, sphere, circle, capsule, cylinder, polygon, convex_hull, mesh",
        )),
    };
    if let Some(p) = &s.position {
        if s.min.is_some() {
            return Err(bad(
                origin,
                &f("position"),
                format!("{p:?}"),
                "a box given by min and max has no position",
            ));
        }
        match p.len() {
            2 => position[..2].copy_from_slice(&fixed::<2>(origin, &f("position"), p)?),
            _ => position = fixed::<3>(origin, &f("position"), p)?,
        }
    }
    let rotation = match (s.angle, &s.quaternion) {
        (Some(_), Some(_)) => {
            return Err(bad(origin, &f("angle"), "angle and quaternion", "give one rotation"))
        }
        (Some(a), None) => {
            if !a.is_finite() {
                return Err(bad(origin, &f("angle"), a, "must be finite"));
            }
            glam::DQuat::from_rotation_z(a)
        }
        (None, Some(q)) => {
            let q = fixed::<4>(origin, &f("quaternion"), q)?;
            let r = glam::DQuat::from_xyzw(q[0], q[1], q[2], q[3]);
            if (r.length() - 1.0).abs() > 1e-6 {
                return Err(bad(origin, &f("quaternion"), format!("{q:?}"), "must have unit norm"));
            }
            r.normalize()
        }
        (None, None) => glam::DQuat::IDENTITY,
    };
    Ok((shape, Pose { rotation, translation: glam::DVec3::from_array(position) }))
}

impl Scene {
    /// Loads a scene file.
    pub fn load(path: impl AsRef<Path>) -> Result<Scene> {
        let path = path.as_ref();
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::invalid("scene file", &origin, e.to_string()))?;
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        Scene::parse(&text, &origin, &stem)
    }

    /// Parses scene text; `origin` names it in errors, `default_name` is used when the file
    /// has no `name`.
    pub fn parse(text: &str, origin: &str, default_name: &str) -> Result<Scene> {
        let file: FileScene = toml::from_str(text).map_err(|e| {
            let msg = e.to_string().replace('\n', " ").split_whitespace().collect::<Vec<_>>().join(" ");
            Error::invalid(format!("scene file {origin}"), "TOML", msg)
        })?;
        let sp = &file.space;
        let (space, placement, extent) = match sp.kind.as_str() {
            "rn" => {
                let n = sp.lower.len();
                let space = RealVector::new(&sp.lower, &sp.upper, 2.0)
                    .map_err(|e| bad(origin, "space", "rn", &e.to_string()))?;
                if !(2..=3).contains(&n) && !file.obstacles.is_empty() {
                    return Err(bad(origin, "space.lower", n, "a scene with obstacles needs R^2 or R^3"));
                }
                let ext = (
                    [sp.lower[0], sp.lower.get(1).copied().unwrap_or(0.0)],
                    [sp.upper[0], sp.upper.get(1).copied().unwrap_or(1.0)],
                );
                (AnySpace::Real(space), Placement::Point(n), ext)
            }
            "se2" | "dubins" | "reedsshepp" => {
                let lo = fixed::<2>(origin, "space.lower", &sp.lower)?;
                let hi = fixed::<2>(origin, "space.upper", &sp.upper)?;
                let space = match sp.kind.as_str() {
                    "se2" => {
                        let w = sp.weights.clone().unwrap_or(vec![1.0, 0.25]);
                        let w = fixed::<2>(origin, "space.weights", &w)?;
                        AnySpace::Se2(
                            Se2::with_weights(&lo, &hi, w[0], w[1])
                                .map_err(|e| bad(origin, "space", "se2", &e.to_string()))?,
                        )
                    }
                    kind => {
                        let r = sp.radius.ok_or_else(|| {
                            bad(origin, "space.radius", "nothing", "a car space needs its turning radius")
                        })?;
                        let e = |e: Error| bad(origin, "space.radius", r, &e.to_string());
                        if kind == "dubins" {
                            AnySpace::Dubins(DubinsSpace::new(r, &lo, &hi).map_err(e)?)
                        } else {
                            AnySpace::ReedsShepp(ReedsSheppSpace::new(r, &lo, &hi).map_err(e)?)
                        }
                    }
                };
                (space, Placement::Planar, (lo, hi))
            }
            "se3" => {
                let lo = fixed::<3>(origin, "space.lower", &sp.lower)?;
                let hi = fixed::<3>(origin, "space.upper", &sp.upper)?;
                let w = sp.weights.clone().unwrap_or(vec![1.0, 0.25]);
                let w = fixed::<2>(origin, "space.weights", &w)?;
                let space = Se3::with_weights(&lo, &hi, w[0], w[1])
                    .map_err(|e| bad(origin, "space", "se3", &e.to_string()))?;
                (AnySpace::Se3(space), Placement::Spatial, ([lo[0], lo[1]], [hi[0], hi[1]]))
            }
            other => {
                return Err(bad(
                    origin,
                    "space.type",
                    other,
                    "expected one of: rn, se2, se3, dubins, reedsshepp",
                ))
            }
        };
        if sp.radius.is_some() && !matches!(sp.kind.as_str(), "dubins" | "reedsshepp") {
            return Err(bad(
                origin,
                "space.radius",
                sp.kind.as_str(),
                "only car spaces (dubins, reedsshepp) have a turning radius",
            ));
        }
        let (space, kino) = match &file.system {
            None => (space, None),
            Some(fs) => {
                if file.planner.as_ref().and_then(|p| p.resolution.or(p.radius).map(|_| ())).is_some() {
                    return Err(bad(
                        origin,
                        "planner",
                        "resolution/radius",
                        "kinodynamic planners validate every step",
                    ));
                }
                let (model, space) = kino_model(origin, fs, &sp.kind, &sp.lower, &sp.upper)?;
                if !matches!(model, KinoModel::Ode { .. }) && !file.obstacles.is_empty() {
                    return Err(bad(
                        origin,
                        "obstacles",
                        file.obstacles.len(),
                        "a Rapier scene builds its own world",
                    ));
                }
                let mut options = KinoOptions::default();
                macro_rules! take {
                    ($($f:ident),*) => { $( if let Some(v) = fs.$f { options.$f = v; } )* };
                }
                take!(step, min_steps, max_steps, controls);
                options.contact_tolerance = fs.contact_tolerance;
                (space, Some(KinoSetup { model, options, goal_coords: vec![] }))
            }
        };
        let planar = placement != Placement::Spatial && placement != Placement::Point(3);
        let mut parts = vec![];
        for (i, s) in file.robot.iter().enumerate() {
            parts.push(shape(origin, &format!("robot[{i}]"), s, planar)?);
        }
        if parts.is_empty() {
            if !matches!(placement, Placement::Point(_))
                && !kino.as_ref().is_some_and(|k| !matches!(k.model, KinoModel::Ode { .. }))
            {
                return Err(bad(
                    origin,
                    "robot",
                    "nothing",
                    "a rigid-body scene needs at least one robot part",
                ));
            }
            parts.push((Shape::sphere(0.0).expect("valid"), Pose::IDENTITY));
        }
        let mut obstacles = vec![];
        for (i, s) in file.obstacles.iter().enumerate() {
            obstacles.push(shape(origin, &format!("obstacles[{i}]"), s, planar)?);
        }
        let world = World::new(obstacles).map_err(|e| bad(origin, "obstacles", "pose", &e.to_string()))?;
        let q = &file.query;
        // A Rapier scene's start gives placements; the state is what the simulator then reads.
        let start = match kino.as_ref().map(|k| &k.model) {
            Some(KinoModel::Rapier3PushBox) => {
                let s = &q.start;
                if s.len() != 4 || s.iter().any(|v| !v.is_finite()) {
                    let why = "a Rapier scene's start is [robot x, robot y, box x, box y]";
                    return Err(bad(origin, "query.start", format!("{s:?}"), why));
                }
                let sim = Rapier3Sim::push_box([s[0], s[1]], [s[2], s[3]])
                    .map_err(|e| bad(origin, "query.start", format!("{s:?}"), &e.to_string()))?;
                sim_state(&sim)
            }
            Some(KinoModel::RapierPushBox | KinoModel::RapierHill) => {
                let push = matches!(kino.as_ref().map(|k| &k.model), Some(KinoModel::RapierPushBox));
                let (n, what) = if push { (4, "[robot x, robot y, box x, box y]") } else { (1, "[wheel x]") };
                if q.start.len() != n || q.start.iter().any(|v| !v.is_finite()) {
                    return Err(bad(
                        origin,
                        "query.start",
                        format!("{:?}", q.start),
                        &format!("a Rapier scene's start is {what}"),
                    ));
                }
                let s = &q.start;
                let sim = if push {
                    RapierSim::push_box([s[0], s[1]], [s[2], s[3]])
                } else {
                    RapierSim::hill(s[0])
                };
                sim_state(&sim.map_err(|e| bad(origin, "query.start", format!("{s:?}"), &e.to_string()))?)
            }
            _ => q.start.clone(),
        };
        for (what, v) in [("query.start", &start), ("query.goal", &q.goal)] {
            space.check(v).map_err(|e| bad(origin, what, format!("{v:?}"), &e.to_string()))?;
            if !space.satisfies_bounds(v) {
                return Err(bad(origin, what, format!("{v:?}"), "lies outside the space's bounds"));
            }
        }
        let goal_tolerance = q.goal_tolerance.unwrap_or(0.0);
        if !(goal_tolerance.is_finite() && goal_tolerance >= 0.0) {
            return Err(bad(origin, "query.goal_tolerance", goal_tolerance, "must be finite and ≥ 0"));
        }
        let mut kino = kino;
        if let Some(k) = kino.as_mut() {
            let dim = space.dim();
            if let Some(c) = &q.goal_coords {
                if let Some(&i) = c.iter().find(|&&i| i >= dim) {
                    return Err(bad(
                        origin,
                        "query.goal_coords",
                        i,
                        &format!("the state has {dim} coordinates"),
                    ));
                }
                k.goal_coords = c.clone();
            }
            if goal_tolerance <= 0.0 {
                return Err(bad(
                    origin,
                    "query.goal_tolerance",
                    goal_tolerance,
                    "a kinodynamic goal needs a region (> 0)",
                ));
            }
            let fp = file.planner.as_ref();
            let o = &mut k.options;
            if let Some(fp) = fp {
                macro_rules! take {
                    ($($f:ident => $g:ident),*) => { $( if let Some(v) = fp.$f.clone() { o.$g = v; } )* };
                }
                take!(name => planner, sampler => sampler, rng => rng, nn => nn, seed => seed,
                      time_limit => time_limit, max_iterations => max_iterations, range => range);
                o.goal_bias = fp.goal_bias;
            }
            if !crate::kino::KINO_PLANNER_NAMES.contains(&o.planner.as_str()) {
                return Err(bad(origin, "planner.name", &o.planner, "a kinodynamic scene takes rrt or est"));
            }
        } else if q.goal_coords.is_some() {
            return Err(bad(
                origin,
                "query.goal_coords",
                "given",
                "only kinodynamic scenes take goal coordinates",
            ));
        }
        let mut planner = PlanOptions::default();
        let fp = file.planner.unwrap_or_default();
        macro_rules! take {
            ($($f:ident => $g:ident),*) => { $( if let Some(v) = fp.$f { planner.$g = v.into(); } )* };
        }
        take!(name => planner, sampler => sampler, rng => rng, nn => nn, seed => seed, time_limit => time_limit,
              max_iterations => max_iterations, range => range, resolution => resolution,
              k => k, radius => radius, simplify => simplify, deterministic => deterministic);
        if fp.goal_bias.is_some() {
            planner.goal_bias = fp.goal_bias;
        }
        let robot = Robot { parts };
        let moves_in_plane = matches!(placement, Placement::Planar | Placement::Point(2))
            && kino.as_ref().is_none_or(|k| matches!(k.model, KinoModel::Ode { .. }));
        let planar = if moves_in_plane { Scene::planar_world(&world, &robot) } else { None };
        let scene = Scene {
            name: file.name.unwrap_or_else(|| default_name.to_string()),
            description: file.description.unwrap_or_default(),
            space,
            placement,
            world,
            robot,
            start,
            goal: q.goal.clone(),
            goal_tolerance,
            planner,
            extent,
            kino,
            planar,
        };
        for (what, v) in [("query.start", &scene.start), ("query.goal", &scene.goal)] {
            let region = what == "query.goal" && goal_tolerance > 0.0;
            if !region && !scene.is_valid(v) {
                return Err(bad(origin, what, format!("{v:?}"), "is in collision"));
            }
        }
        Ok(scene)
    }

    /// The robot's pose for configuration `q`.
    pub fn pose(&self, q: &[f64]) -> Result<Pose> {
        if let Some(KinoSetup { model: KinoModel::Ode { system, .. }, .. }) = &self.kino {
            self.space.check(q)?;
            let p = system
                .planar_pose(q)
                .ok_or_else(|| Error::invalid("system", system.name(), "has no planar pose"))?;
            return Pose::from_se2(&p);
        }
        match self.placement {
            Placement::Point(n) => {
                crate::space::check_finite(n, q)?;
                Ok(Pose::from_translation([q[0], q[1], if n == 3 { q[2] } else { 0.0 }]))
            }
            Placement::Planar => Pose::from_se2(q),
            Placement::Spatial => Pose::from_se3(q),
        }
    }

    /// The robot's planar pose for configuration `q` (for a scene that moves in the plane).
    pub fn planar_pose(&self, q: &[f64]) -> Result<planar::Pose> {
        if let Some(KinoSetup { model: KinoModel::Ode { system, .. }, .. }) = &self.kino {
            self.space.check(q)?;
            let p = system
                .planar_pose(q)
                .ok_or_else(|| Error::invalid("system", system.name(), "has no planar pose"))?;
            return planar::Pose::from_se2(&p);
        }
        match self.placement {
            Placement::Point(2) => {
                crate::space::check_finite(2, q)?;
                Ok(planar::Pose::new(q[0], q[1], 0.0))
            }
            Placement::Planar => planar::Pose::from_se2(q),
            _ => Err(Error::invalid("scene placement", format!("{:?}", self.placement), "is not planar")),
        }
    }

    /// The planar world and robot, when every shape is a symmetric section (see
    /// [`Scene::planar`]).
    fn planar_world(world: &World, robot: &Robot) -> Option<(planar::World, planar::Robot)> {
        let obstacles = world.obstacles().map(|(s, p)| planar::section(s, p)).collect::<Option<Vec<_>>>()?;
        let parts = robot.parts.iter().map(|(s, p)| planar::section(s, p)).collect::<Option<Vec<_>>>()?;
        Some((planar::World::new(obstacles).ok()?, planar::Robot { parts }))
    }

    /// Whether configuration `q` is collision-free (false for malformed `q`; true for any
    /// well-formed state of a Rapier scene, whose physics keeps bodies apart).
    pub fn is_valid(&self, q: &[f64]) -> bool {
        if self.kino.as_ref().is_some_and(|k| !matches!(k.model, KinoModel::Ode { .. })) {
            return self.space.check(q).is_ok();
        }
        if let Some((w, r)) = &self.planar {
            // `planar_pose` checked the state finite.
            return self.planar_pose(q).is_ok_and(|p| w.is_free_finite(r, &p));
        }
        self.pose(q).and_then(|p| self.world.is_free(&self.robot, &p)).unwrap_or(false)
    }

    /// The scene's query as a [`Problem`].
    pub fn problem(&self) -> Problem<AnySpace> {
        Problem {
            space: self.space.clone(),
            start: self.start.clone(),
            goal: self.goal.clone(),
            goal_tolerance: self.goal_tolerance,
        }
    }
}

impl Scene {
    /// A kinodynamic scene's query (`None` for a geometric scene).
    pub fn kino_problem(&self) -> Option<KinoProblem<AnySpace>> {
        let k = self.kino.as_ref()?;
        Some(
            KinoProblem::new(self.space.clone(), &self.start, &self.goal, self.goal_tolerance)
                .with_goal_coords(&k.goal_coords),
        )
    }

    /// A Rapier scene's simulator, set to the start state (`None` for other scenes).
    pub fn rapier(&self) -> Option<Result<RapierSim>> {
        let s = &self.start;
        match self.kino.as_ref()?.model {
            KinoModel::RapierPushBox => Some(RapierSim::push_box([s[0], s[1]], [s[3], s[4]])),
            KinoModel::RapierHill => Some(RapierSim::hill(s[0])), // the wheel rests at its x
            _ => None,
        }
    }

    /// A Rapier 3D scene's simulator, set to the start state (`None` for other scenes).
    pub fn rapier3d(&self) -> Option<Result<Rapier3Sim>> {
        let s = &self.start;
        match self.kino.as_ref()?.model {
            KinoModel::Rapier3PushBox => Some(Rapier3Sim::push_box([s[0], s[1]], [s[3], s[4]])),
            _ => None,
        }
    }
}

fn num(origin: &str, field: &str, v: Option<f64>) -> Result<f64> {
    v.ok_or_else(|| bad(origin, &format!("system.{field}"), "nothing", "this system needs it"))
}

/// The model and state space of a `[system]` table over the `[space]` table's bounds.
fn kino_model(
    origin: &str,
    fs: &FileSystem,
    space_kind: &str,
    lo: &[f64],
    hi: &[f64],
) -> Result<(KinoModel, AnySpace)> {
    let sys_err = |e: Error| bad(origin, "system", &fs.kind, &e.to_string());
    let planar = || -> Result<([f64; 2], [f64; 2])> {
        if space_kind != "se2" {
            return Err(bad(origin, "space.type", space_kind, &format!("a {} moves in se2", fs.kind)));
        }
        Ok((fixed::<2>(origin, "space.lower", lo)?, fixed::<2>(origin, "space.upper", hi)?))
    };
    let speed = || -> Result<[f64; 2]> {
        fixed::<2>(
            origin,
            "system.speed",
            fs.speed
                .as_deref()
                .ok_or_else(|| bad(origin, "system.speed", "nothing", "this system needs [min, max]"))?,
        )
    };
    let system = match fs.kind.as_str() {
        "unicycle" => {
            let (l, u) = planar()?;
            AnySystem::Unicycle(
                Unicycle::new(l, u, speed()?, num(origin, "turn_rate", fs.turn_rate)?).map_err(sys_err)?,
            )
        }
        "car" => {
            let (l, u) = planar()?;
            let (st, wb) = (num(origin, "max_steer", fs.max_steer)?, num(origin, "wheelbase", fs.wheelbase)?);
            AnySystem::Car(KinematicCar::new(l, u, speed()?, st, wb).map_err(sys_err)?)
        }
        "car2" => {
            let (l, u) = planar()?;
            AnySystem::Car2(
                SecondOrderCar::new(
                    l,
                    u,
                    speed()?,
                    num(origin, "max_steer", fs.max_steer)?,
                    num(origin, "wheelbase", fs.wheelbase)?,
                    num(origin, "max_accel", fs.max_accel)?,
                    num(origin, "max_steer_rate", fs.max_steer_rate)?,
                )
                .map_err(sys_err)?,
            )
        }
        "double_integrator" => {
            if space_kind != "rn" || lo.len() != 2 {
                return Err(bad(
                    origin,
                    "space",
                    space_kind,
                    "a double integrator in a scene moves in rn with 2 bounds",
                ));
            }
            AnySystem::DoubleIntegrator(
                DoubleIntegrator::new(
                    lo,
                    hi,
                    num(origin, "max_speed", fs.max_speed)?,
                    num(origin, "max_accel", fs.max_accel)?,
                )
                .map_err(sys_err)?,
            )
        }
        "rapier_push_box" | "rapier_hill" | "rapier3d_push_box" => {
            let (model, space) = match fs.kind.as_str() {
                "rapier_push_box" => {
                    let sim = RapierSim::push_box([1.0, 1.0], [5.0, 5.0]).map_err(sys_err)?;
                    (KinoModel::RapierPushBox, sim.space().clone())
                }
                "rapier_hill" => {
                    (KinoModel::RapierHill, RapierSim::hill(5.0).map_err(sys_err)?.space().clone())
                }
                _ => {
                    let sim = Rapier3Sim::push_box([1.0, 1.0], [5.0, 5.0]).map_err(sys_err)?;
                    (KinoModel::Rapier3PushBox, sim.space().clone())
                }
            };
            if fs.integrator.is_some() || fs.h.is_some() {
                return Err(bad(
                    origin,
                    "system.integrator",
                    &fs.kind,
                    "a Rapier scene steps its own physics",
                ));
            }
            return Ok((model, space));
        }
        other => {
            return Err(bad(
                origin,
                "system.type",
                other,
                &format!("expected one of: {}", SYSTEM_NAMES.join(", ")),
            ))
        }
    };
    let integrator = Integrator::from_name(fs.integrator.as_deref().unwrap_or("rk4")).map_err(|e| {
        bad(origin, "system.integrator", fs.integrator.as_deref().unwrap_or(""), &e.to_string())
    })?;
    let h = fs.h.unwrap_or(0.02);
    if !(h > 0.0 && h.is_finite()) {
        return Err(bad(origin, "system.h", h, "must be finite and > 0"));
    }
    let space = system.state_space().clone();
    Ok((KinoModel::Ode { system, integrator, h }, space))
}

/// The state a simulator is in.
fn sim_state<S: Simulator>(sim: &S) -> Vec<f64> {
    let mut x = vec![0.0; sim.state_dim()];
    sim.read_state(&mut x);
    x
}

/// The outline of a shape seen from above (+z), as a convex polygon in the xy plane:
/// boxes and capsules by the convex hull of their projected corners / end circles, spheres
/// by a 32-gon. For drawing.
pub fn footprint(shape: &Shape, pose: &Pose) -> Vec<[f64; 2]> {
    let mut pts = vec![];
    let circle = |c: glam::DVec3, r: f64, pts: &mut Vec<[f64; 2]>| {
        for i in 0..32 {
            let a = i as f64 * std::f64::consts::TAU / 32.0;
            pts.push([c.x + r * a.cos(), c.y + r * a.sin()]);
        }
    };
    match *shape {
        Shape::Sphere { radius } => circle(pose.translation, radius, &mut pts),
        Shape::Capsule { half_height, radius } | Shape::Cylinder { half_height, radius } => {
            // (A tilted cylinder's end discs project to ellipses; their hull is drawn as
            // circles', which covers them.)
            for z in [-half_height, half_height] {
                circle(pose.transform_point(glam::DVec3::new(0.0, 0.0, z)), radius, &mut pts);
            }
        }
        Shape::Mesh(ref m) => {
            for &p in m.vertices() {
                let w = pose.transform_point(p);
                pts.push([w.x, w.y]);
            }
        }
        Shape::ConvexHull(ref hull) => {
            for &p in hull.points() {
                let w = pose.transform_point(p);
                pts.push([w.x, w.y]);
            }
        }
        Shape::Cuboid { half_extents: h } => {
            for i in 0..8 {
                let c = glam::DVec3::new(
                    if i & 1 == 0 { -h[0] } else { h[0] },
                    if i & 2 == 0 { -h[1] } else { h[1] },
                    if i & 4 == 0 { -h[2] } else { h[2] },
                );
                let p = pose.transform_point(c);
                pts.push([p.x, p.y]);
            }
        }
    }
    hull(pts)
}

/// Andrew's monotone chain: the convex hull, counter-clockwise.
fn hull(mut p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross =
        |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut h: Vec<[f64; 2]> = vec![];
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in iter {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}

impl World {
    /// Obstacles' footprints from above, for drawing.
    pub fn footprints(&self) -> Vec<Vec<[f64; 2]>> {
        self.obstacles().map(|(s, p)| footprint(s, p)).collect()
    }
}

#[cfg(test)]
mod tests;
