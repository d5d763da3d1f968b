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
//! # or several goal states, any reached ends the search:
//! # goals = [[0.9, 0.5, 0.0], [0.9, 0.1, 0.0]]   (or the same list under goal)
//!
//! [planner]                    # optional defaults, overridden by the command line
//! name = "rrtconnect"
//! resolution = 0.01
//! # valid_sampler = "obstacle"  # uniform | obstacle | gaussian | bridge (OMPL's valid-state samplers)
//! # samples = 1000              # fmt / bitstar: samples per batch
//! ```
//!
//! Conventions: planar scenes live in the z = 0 plane — a 2D robot pose `[x, y, θ]` is the
//! rotation θ about z and a translation in the plane; 2D shapes are prisms or balls cut by
//! that plane (a `circle` is a sphere, a 2D box is 1 unit tall), so the 3D kernels answer
//! exactly the planar question. Units are the scene's own; angles are radians.
//! Cost of a validity check: one pose, then the world's broad and narrow phase.
//!
//! | file | what |
//! |---|---|
//! | `schema.rs` | the TOML tables as serde reads them |
//! | `shapes.rs` | one robot part or obstacle entry → a shape and its pose |
//! | `build.rs` | [`Scene::parse`]: the tables → a checked [`Scene`] |
//! | `kino.rs` | `[system]`: the kinodynamic model and its planner defaults |
//! | `footprint.rs` | outlines from above, for drawing |
//! | `view.rs` | the interactive 3D viewer page (one HTML file: three.js, the scene, the path, the tree) |
//! | `omplapp.rs` | [`Scene::parse_omplapp`]: OMPL.app problem files (`.cfg`, COLLADA meshes) → a [`Scene`] |
//!
//! | `arm.rs` | [`Scene::parse_arm`], [`Scene::from_mbm`]: robot arms from URDF (a `[robot] urdf = ..` table, or a MotionBenchMaker scene / request pair) → a [`Scene`] in joint space |
//!
//! [`Scene::load`] picks the format by extension: `.cfg` is OMPL.app's, anything else TOML
//! (an arm scene when its `robot` is a table with `urdf`, see `arm.rs`).

mod arm;
mod build;
mod footprint;
mod kino;
mod omplapp;
mod schema;
mod shapes;
mod view;

pub use arm::{robot_data_dir, ArmScene, GroupSpec, RobotFiles, ARM_MAX_STEP, MBM_ROBOTS, ROBOT_DATA_ENV};
pub use footprint::footprint;
pub use kino::{KinoModel, KinoSetup, SYSTEM_NAMES};
pub use omplapp::{
    axis_angle, OmplApp, PlannerInstance, OMPL_PLANNERS, OMPL_SAMPLERS, ROTATION_WEIGHT_SCALE,
};
pub use view::{view_html, view_json, TreeLines, ViewPath, MAX_FRAMES, MAX_TREE_SEGMENTS};

use crate::collide::{planar, Pose, Robot, World};
use crate::kino::System;
use crate::local::Clearance;
use crate::plan::{plan_with_clearance, PlanOptions, PlanResult, Problem};
use crate::space::{AnySpace, Metric};
use crate::{Error, Result};
use std::path::Path;

/// How a configuration places the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Placement {
    /// R^2 / R^3: a translation (x, y) in the plane or (x, y, z).
    Point(usize),
    /// SE(2), Dubins, Reeds–Shepp: `[x, y, θ]`.
    Planar,
    /// SE(3): `[x, y, z, qx, qy, qz, qw]`.
    Spatial,
    /// An arm's joint values (this many), placing its links by forward kinematics
    /// ([`Scene::arm`]).
    Joints(usize),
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
    /// Goal configuration (the first of [`Scene::goal_states`] when there are several).
    pub goal: Vec<f64>,
    /// Every goal state when the file gives several (`goals = [[..], [..]]`: any reached
    /// ends the search, OMPL's `GoalStates`); empty for one goal.
    pub goal_states: Vec<Vec<f64>>,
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
    /// What an OMPL.app `.cfg` gave beyond the scene (its meshes, planners, benchmark
    /// settings); `None` for a TOML scene.
    pub omplapp: Option<OmplApp>,
    /// An arm scene's robot and obstacles ([`Scene::parse_arm`], [`Scene::from_mbm`]); then
    /// `world` and `robot` are empty and validity is the arm's.
    pub arm: Option<Box<ArmScene>>,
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

/// Whether TOML text is an arm scene: its `robot` is a table (`[robot] urdf = ..`), not the
/// rigid parts' array (`[[robot]]`). Text that is not TOML goes to [`Scene::parse`], which
/// names the error.
pub(super) fn is_arm_scene(text: &str) -> bool {
    toml::from_str::<toml::Table>(text).is_ok_and(|t| t.get("robot").is_some_and(toml::Value::is_table))
}

/// The largest scene file read (bytes): 16 MiB (the shipped scenes are a few kB).
pub const MAX_SCENE_BYTES: u64 = 16 << 20;

impl Scene {
    /// Loads a scene file (at most [`MAX_SCENE_BYTES`]): an OMPL.app problem when its
    /// extension is `.cfg` ([`Scene::parse_omplapp`]), else a TOML scene ([`Scene::parse`]).
    pub fn load(path: impl AsRef<Path>) -> Result<Scene> {
        let path = path.as_ref();
        let origin = path.display().to_string();
        let bytes = crate::io::read_limited(path, MAX_SCENE_BYTES, "scene file")?;
        let text = String::from_utf8(bytes)
            .map_err(|e| Error::invalid("scene file", &origin, format!("is not UTF-8 text: {e}")))?;
        let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let cfg = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("cfg"));
        if cfg {
            Scene::parse_omplapp(&text, &origin, &stem)
        } else {
            Scene::parse(&text, &origin, &stem)
        }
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
            Placement::Joints(_) => Err(Error::invalid(
                "scene placement",
                "joints",
                "an arm's state places each link (forward kinematics), not one pose",
            )),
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
    #[inline]
    pub fn is_valid(&self, q: &[f64]) -> bool {
        // The common case first, small enough to inline into a planner's loop: a rigid robot
        // in the plane, checked by the planar kernels on its SE(2) pose.
        if let (Some((w, r)), Placement::Planar, None) = (&self.planar, self.placement, &self.kino) {
            return planar::Pose::from_se2(q).is_ok_and(|p| w.is_free_finite(r, &p));
        }
        self.is_valid_any(q)
    }

    /// [`Scene::is_valid`] for every kind of scene.
    fn is_valid_any(&self, q: &[f64]) -> bool {
        if let Some(arm) = &self.arm {
            return arm.is_valid(q);
        }
        if self.kino.as_ref().is_some_and(|k| !matches!(k.model, KinoModel::Ode { .. })) {
            return self.space.check(q).is_ok();
        }
        if let Some((w, r)) = &self.planar {
            // `planar_pose` checked the state finite.
            return self.planar_pose(q).is_ok_and(|p| w.is_free_finite(r, &p));
        }
        self.pose(q).and_then(|p| self.world.is_free(&self.robot, &p)).unwrap_or(false)
    }

    /// The clearance of the robot at `q`: its distance to the nearest obstacle, exact below
    /// `enough` (see [`World::clearance`]); 0 when `q` is in collision or malformed. The
    /// validity check gates the distance (a robot inside a polygon has a positive distance
    /// to its outline), so a positive clearance means a free state. A 3D world's distance is
    /// 0 in collision already (crossing surfaces and solid containment included), so there
    /// the check runs only on a distance found below 1e-6 · (1 + robot radius), where
    /// detection's touching tolerance could disagree with it: a query answered `enough`
    /// (nothing nearer) or a clear distance costs no detection pass.
    pub fn clearance(&self, q: &[f64], enough: f64) -> f64 {
        if self.kino.is_some() || self.arm.is_some() {
            return 0.0;
        }
        if self.planar.is_some() || self.placement != Placement::Spatial {
            if !self.is_valid(q) {
                return 0.0;
            }
            let d = match &self.planar {
                Some((w, r)) => self.planar_pose(q).and_then(|p| w.clearance(r, &p, enough)),
                None => self.pose(q).and_then(|p| self.world.clearance(&self.robot, &p, enough)),
            };
            return d.unwrap_or(0.0);
        }
        let Ok(d) = self.pose(q).and_then(|p| self.world.clearance(&self.robot, &p, enough)) else {
            return 0.0;
        };
        if d <= 0.0 || (d < enough && d <= 1e-6 * (1.0 + self.robot.radius()) && !self.is_valid(q)) {
            return 0.0;
        }
        d
    }

    /// An upper bound on the distance from the robot's reference point to any of its points
    /// (0 for a point robot): the `r` of [`crate::local::rigid_motion_bound`].
    pub fn robot_radius(&self) -> f64 {
        match &self.planar {
            Some((_, r)) => r.radius(),
            None => self.robot.radius(),
        }
    }

    /// The scene's [`Clearance`] for certified validation: [`Scene::clearance`] and the
    /// rigid motion bound of the scene's space with [`Scene::robot_radius`].
    pub fn clearance_query(&self) -> SceneClearance<'_> {
        SceneClearance { scene: self, radius: self.robot_radius() }
    }

    /// Plans the scene's query with `opts`: certified or discrete as
    /// [`PlanOptions::validation`] says (the scene's default: certified where the scene has
    /// a clearance query).
    pub fn plan(&self, opts: &PlanOptions) -> Result<PlanResult> {
        if let Some(arm) = &self.arm {
            return arm.plan(&self.problem(), opts);
        }
        plan_with_clearance(&self.problem(), |q| self.is_valid(q), self.clearance_query(), opts)
    }

    /// The scene's query as a [`Problem`].
    pub fn problem(&self) -> Problem<AnySpace> {
        Problem {
            space: self.space.clone(),
            start: self.start.clone(),
            goal: self.goal.clone(),
            goal_tolerance: self.goal_tolerance,
            goal_region: if self.goal_states.is_empty() {
                Default::default()
            } else {
                crate::plan::GoalRegion::States(self.goal_states.clone())
            },
        }
    }
}

/// A scene's [`Clearance`] ([`Scene::clearance_query`]).
#[derive(Debug, Clone, Copy)]
pub struct SceneClearance<'s> {
    scene: &'s Scene,
    radius: f64,
}

impl Clearance for SceneClearance<'_> {
    fn clearance(&mut self, q: &[f64], enough: f64) -> f64 {
        self.scene.clearance(q, enough)
    }

    fn motion_bound(&self, a: &[f64], b: &[f64]) -> f64 {
        crate::local::rigid_motion_bound(&self.scene.space, self.radius, a, b).unwrap_or(f64::INFINITY)
    }
}

#[cfg(test)]
mod arm_tests;
#[cfg(test)]
mod tests;
