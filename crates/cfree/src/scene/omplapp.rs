//! OMPL.app problem files (`.cfg`): the INI file OMPL.app's GUI and `ompl_benchmark` read,
//! naming a robot and an environment mesh (COLLADA, STL or OBJ, relative to the `.cfg`),
//! start and goal poses, the workspace, and benchmark settings, built into the same
//! [`Scene`] a TOML file gives, with OMPL.app's semantics (its `benchmark/` and
//! `geometry/` sources):
//!
//! - **2D or 3D**: SE(2) when start and goal give `x`, `y`, `theta` and no `z` or `axis.*`;
//!   SE(3) when they give `x`, `y`, `z`, `axis.x/y/z` and `theta` (axis–angle, radians; the
//!   axis normalised, a zero axis the identity, as OMPL's `setAxisAngle`); anything else is
//!   an error naming the keys missing.
//! - **The robot's frame**: OMPL.app moves the robot mesh so that the mean of its vertices
//!   (Assimp's joined vertices, [`crate::io::dae::Collada::center`]; z kept for 2D) is the
//!   origin: a pose places that centre.
//! - **Bounds**: `volume.min.*` / `volume.max.*` (x, y; and z in 3D) when given, else the
//!   bounding box of the environment's vertices; then grown to hold the start and goal.
//! - **Validity**: meshes are surfaces, as FCL's (a robot wholly inside a closed obstacle
//!   touches no triangle and is free, in OMPL.app too).
//! - `[benchmark] time_limit` is the planner's default time limit, `simplify` its default
//!   path simplification; `mem_limit` and `run_count` are kept in [`OmplApp`] (for
//!   `cfree bench`), `output` and `save_paths` (OMPL's log files) in [`OmplApp::unused`];
//!   `[planner]` lists the planners (kept in [`OmplApp::planners`]; `cfree plan` runs the
//!   scene's default, RRT-Connect, and takes `rrtconnect.range` / `goal_bias`; other
//!   planners' parameters are kept in [`OmplApp::planner_params`]); `problem.threshold` is the
//!   goal tolerance; `problem.statespace = dubins | reedsshepp` with `turningradius` a car
//!   space.
//! - `problem.objective` (`length`, `max_min_clearance`, `mechanical_work`) and
//!   `problem.objective.threshold` become the plan's objective and cost threshold.
//! - Refused, each an error naming the key: `control` (kinodynamic problems), objectives
//!   cfree does not know, sampler names neither OMPL nor cfree has, `[planner]
//!   x.problem.*` contexts, RRT-Connect parameters cfree lacks, `solution_length`, unknown
//!   keys. Planner names neither library knows are skipped (OMPL.app skips them too) and
//!   listed in [`OmplApp::unused`]; OMPL's valid-state samplers (`obstacle_based`, …) are
//!   kept in [`OmplApp::sampler`]: RRT-Connect does not use one in either library.
//!
//! The defaults a `.cfg` scene plans with (measured in `bench/results/omplapp-2026-12-18.md`):
//! RRT-Connect; range 20% and discrete validation resolution 1% of the space's extent
//! (OMPL's); **certified** motion validation, as every cfree scene that has a clearance query
//! (returned paths are proven free; it costs 5–15× OMPL.app's discrete checks on these mesh
//! scenes, which `--validation discrete` selects for a like-for-like comparison); and metric
//! weights c_t = 1,
//! c_r = [`ROTATION_WEIGHT_SCALE`] · r², r the robot's radius about its reference point, where
//! OMPL (and a TOML scene) take c_r = 0.25 (one radian as half a unit of length). A turn by
//! θ moves no robot point more than r·θ, so with c_r ∝ r² (here (r/2)²: a turn counts as the
//! motion of a point halfway out) the metric measures the robot's motion in the scene's own
//! units, whatever they are: range, resolution and nearest neighbours then mean the same in
//! a file in millimetres as in metres, and the step cap that keeps discrete validation from
//! stepping over thin obstacles (#22: half the smallest part's size over the most a metric
//! unit can move a robot point, 1 + r/√c_r = 3) stays near the 1% resolution instead of
//! 30–60× below it, as it falls with c_r = 0.25 in OMPL.app's scenes a few hundred units
//! wide. Measured (RRT-Connect, discrete): c_r = r² is fastest on Easy, BugTrap, Maze,
//! RandomPolygons and Home but solves Twistycool 1/8; (r/2)² solves it 7/8 and still beats
//! OMPL + FCL on every other problem; 0.25 is 2–6× slower than (r/2)² and solves Twistycool
//! 2/5. The same `.cfg` asks both libraries the same validity question (equal on 4,000
//! poses a problem against FCL); only the metric differs.
//!
//! INI as Boost's `parse_config_file` reads it: `[section]` headers, `key = value` (spaces
//! around both trimmed, an empty value allowed), `#` to the end of a line a comment (`;`
//! too at a line's start), a key given twice an error. Cost: the file, then mesh loading.

use super::{bad, build::discrete_step_cap, Placement, Scene};
use crate::collide::{Pose, Robot, Shape, TriMesh, World};
use crate::plan::{PlanOptions, PlannerKind, Validation};
use crate::sample::SamplerKind;
use crate::space::{AnySpace, DubinsSpace, Metric, ReedsSheppSpace, Se2, Se3};
use crate::{Error, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a `.cfg` said that the [`Scene`] itself does not hold.
#[derive(Debug, Clone, PartialEq)]
pub struct OmplApp {
    /// The robot mesh, as resolved.
    pub robot: PathBuf,
    /// The environment mesh, as resolved.
    pub world: PathBuf,
    /// The robot mesh's centre in its file's frame: the pose's origin on the robot.
    pub robot_center: [f64; 3],
    /// `[planner]`: the planners listed, in order, lower case as written.
    pub planners: Vec<String>,
    /// `[planner] name.param = value` entries, as `(name, param, value)`: those of the
    /// planner the scene plans with (`range`, `goal_bias` of RRT-Connect) are applied to
    /// [`Scene::planner`], the others are kept here for a benchmark that runs that planner.
    pub planner_params: Vec<(String, String, String)>,
    /// `[planner]` as OMPL.app's benchmark instantiates it: one entry per instance, in the
    /// order listed, with its `name.param = value` entries. A planner listed twice is two
    /// instances; a parameter goes to the last instance of its planner listed before it
    /// (one is made if none is), as `BenchmarkOptions::readOptions` does. Names neither
    /// library knows are left out, as in [`OmplApp::planners`].
    pub planner_instances: Vec<PlannerInstance>,
    /// Keys read but not used: `[benchmark] output` and `save_paths` (where OMPL's
    /// benchmark writes its log and paths).
    pub unused: Vec<(String, String)>,
    /// `[benchmark] time_limit` (seconds).
    pub time_limit: Option<f64>,
    /// `[benchmark] mem_limit` (MB).
    pub mem_limit: Option<f64>,
    /// `[benchmark] run_count`.
    pub run_count: Option<usize>,
    /// `problem.sampler`: OMPL's valid-state sampler (`uniform`, `gaussian`,
    /// `obstacle_based`, `max_clearance`, `bridge_test`), which OMPL's PRM-style planners
    /// use and cfree does not have; a cfree sampler name is applied to [`Scene::planner`].
    pub sampler: Option<String>,
    /// `problem.objective` (also the plan's [`crate::plan::PlanOptions::objective`]).
    pub objective: Option<String>,
    /// `problem.objective.threshold`: the cost OMPL's optimizing planners stop at.
    pub objective_threshold: Option<f64>,
}

/// One planner instance of a `.cfg`'s `[planner]` section ([`OmplApp::planner_instances`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerInstance {
    /// The planner's name as listed, lower case (OMPL.app's `KNOWN_PLANNERS` spelling).
    pub planner: String,
    /// Its `param = value` entries, in order (`name` included: OMPL sets the instance's name).
    pub params: Vec<(String, String)>,
}

/// An INI file as `section.key → (value, line)`, and the `[planner]` entries in order (a
/// planner may be listed twice, as in OMPL.app's benchmark: two instances).
type Ini = (BTreeMap<String, (String, usize)>, Vec<(String, String)>);

fn ini(text: &str, origin: &str) -> Result<Ini> {
    let mut out = BTreeMap::new();
    let mut planner = vec![];
    let mut section = String::new();
    for (i, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() || line.starts_with(';') {
            continue;
        }
        let at = || format!("line {}", i + 1);
        if let Some(rest) = line.strip_prefix('[') {
            let name = rest
                .strip_suffix(']')
                .ok_or_else(|| bad(origin, &at(), line, "a section header ends with ]"))?;
            section = name.trim().to_string();
            continue;
        }
        let (k, v) = line.split_once('=').ok_or_else(|| bad(origin, &at(), line, "expected key = value"))?;
        let key = if section.is_empty() { k.trim().to_string() } else { format!("{section}.{}", k.trim()) };
        if key.starts_with("planner.") {
            planner.push((key, v.trim().to_string()));
            continue;
        }
        if out.insert(key.clone(), (v.trim().to_string(), i + 1)).is_some() {
            return Err(bad(origin, &key, v.trim(), &format!("is given twice (again on {})", at())));
        }
    }
    Ok((out, planner))
}

struct Keys<'a> {
    origin: &'a str,
    map: BTreeMap<String, (String, usize)>,
}

impl Keys<'_> {
    fn has(&self, k: &str) -> bool {
        self.map.contains_key(k)
    }
    fn str(&self, k: &str) -> Option<&str> {
        self.map.get(k).map(|(v, _)| v.as_str())
    }
    fn num(&self, k: &str) -> Result<Option<f64>> {
        match self.str(k) {
            None => Ok(None),
            Some(v) => match v.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(Some(x)),
                _ => Err(bad(self.origin, k, v, "must be a finite number")),
            },
        }
    }
    fn need(&self, k: &str) -> Result<f64> {
        self.num(k)?.ok_or_else(|| bad(self.origin, k, "nothing", "is required"))
    }
}

const POSE_KEYS: [&str; 7] = ["x", "y", "z", "theta", "axis.x", "axis.y", "axis.z"];

/// The axis–angle rotation as a unit quaternion `[qx, qy, qz, qw]` (OMPL's `setAxisAngle`).
pub fn axis_angle(axis: [f64; 3], theta: f64) -> [f64; 4] {
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    if n < f64::EPSILON {
        return [0.0, 0.0, 0.0, 1.0];
    }
    let s = (theta / 2.0).sin() / n;
    [axis[0] * s, axis[1] * s, axis[2] * s, (theta / 2.0).cos()]
}

fn mesh_file(origin: &str, keys: &Keys, key: &str) -> Result<PathBuf> {
    let name =
        keys.str(key).filter(|s| !s.is_empty()).ok_or_else(|| bad(origin, key, "nothing", "is required"))?;
    let path = match Path::new(origin).parent() {
        Some(dir) if Path::new(name).is_relative() => dir.join(name),
        _ => PathBuf::from(name),
    };
    if !path.is_file() {
        return Err(bad(origin, key, name, &format!("no such file: tried {}", path.display())));
    }
    Ok(path)
}

/// A mesh file's triangles, centre and bounds (COLLADA as Assimp reads it; STL and OBJ:
/// the mean and box of their vertices).
fn load(origin: &str, key: &str, path: &Path) -> Result<crate::io::dae::Collada> {
    let e = |e: Error| bad(origin, key, path.display(), &e.to_string());
    let is_dae = path.extension().and_then(|x| x.to_str()).is_some_and(|x| x.eq_ignore_ascii_case("dae"));
    if is_dae {
        let bytes = crate::io::read_limited(path, crate::io::MAX_MESH_BYTES, "mesh file").map_err(e)?;
        let text = std::str::from_utf8(&bytes)
            .map_err(|u| bad(origin, key, path.display(), &format!("is not UTF-8 text: {u}")))?;
        return crate::io::dae::read(text, &path.display().to_string()).map_err(e);
    }
    crate::io::load_mesh(path, |v, t| {
        let n = v.len().max(1) as f64;
        let mut c = crate::io::dae::Collada {
            center: [0.0; 3],
            lower: [f64::INFINITY; 3],
            upper: [f64::NEG_INFINITY; 3],
            vertices: vec![],
            triangles: vec![],
        };
        for p in &v {
            for i in 0..3 {
                c.center[i] += p[i] / n;
                c.lower[i] = c.lower[i].min(p[i]);
                c.upper[i] = c.upper[i].max(p[i]);
            }
        }
        c.vertices = v;
        c.triangles = t;
        Ok(c)
    })
    .map_err(e)
}

impl Scene {
    /// Parses an OMPL.app problem (`.cfg` text); `origin` is its path (meshes are found
    /// relative to it, and errors name it), `default_name` the name when it gives none.
    pub fn parse_omplapp(text: &str, origin: &str, default_name: &str) -> Result<Scene> {
        let (map, planner_entries) = ini(text, origin)?;
        let keys = Keys { origin, map };
        // Every key is known, or refused by name.
        let (mut planners, mut params, mut unused) = (vec![], vec![], vec![]);
        let mut instances: Vec<PlannerInstance> = vec![];
        let entries =
            keys.map.iter().map(|(k, (v, _))| (k, v)).chain(planner_entries.iter().map(|(k, v)| (k, v)));
        for (k, v) in entries {
            let known = match k.split_once('.') {
                Some(("problem", rest)) => {
                    let pose = ["start.", "goal."]
                        .iter()
                        .any(|p| rest.strip_prefix(p).is_some_and(|r| POSE_KEYS.contains(&r)));
                    let volume = ["volume.min.", "volume.max."]
                        .iter()
                        .any(|p| rest.strip_prefix(p).is_some_and(|r| ["x", "y", "z"].contains(&r)));
                    match rest {
                        "control" => {
                            return Err(bad(origin, k, v, "control (kinodynamic) problems are not supported; cfree's kinodynamic scenes are TOML ([system])"))
                        }
                        "solution_length" | "objective.threshold" | "name" | "robot" | "world" | "objective"
                        | "sampler" | "threshold" | "statespace" | "turningradius" => rest != "solution_length",
                        _ => pose || volume,
                    }
                }
                Some(("benchmark", rest)) => {
                    if matches!(rest, "output" | "save_paths") {
                        // Where OMPL's benchmark writes its log and paths: kept, not used.
                        unused.push((k.clone(), v.clone()));
                    }
                    matches!(
                        rest,
                        "time_limit" | "mem_limit" | "run_count" | "simplify" | "output" | "save_paths"
                    )
                }
                Some(("planner", rest)) => {
                    let rest = rest.to_ascii_lowercase();
                    match rest.split_once('.') {
                        Some(("problem", _)) => {
                            return Err(bad(
                                origin,
                                k,
                                v,
                                "per-planner problem contexts are not supported (one problem a file)",
                            ))
                        }
                        Some((p, param)) => {
                            let at = instances.iter().rposition(|i: &PlannerInstance| i.planner == p);
                            let at = at.unwrap_or_else(|| {
                                instances.push(PlannerInstance { planner: p.to_string(), params: vec![] });
                                instances.len() - 1
                            });
                            instances[at].params.push((param.to_string(), v.clone()));
                            params.push((p.to_string(), param.to_string(), v.clone()))
                        }
                        None => {
                            instances.push(PlannerInstance { planner: rest.clone(), params: vec![] });
                            planners.push(rest)
                        }
                    }
                    true
                }
                _ => false,
            };
            if !known {
                return Err(bad(origin, k, v, "is not supported (cfree reads [problem]: name, robot, world, start.*, goal.*, volume.*, objective, objective.threshold, sampler, threshold, statespace, turningradius; [benchmark]: time_limit, mem_limit, run_count, simplify; [planner]: planner names)"));
            }
        }
        let pose_keys = |which: &str| -> Vec<&'static str> {
            POSE_KEYS.iter().copied().filter(|k| keys.has(&format!("problem.{which}.{k}"))).collect()
        };
        let (s, g) = (pose_keys("start"), pose_keys("goal"));
        let planar = ["x", "y", "theta"];
        let three = planar.len() == s.len() && s.iter().all(|k| planar.contains(k)) && s == g;
        let six = s.len() == 7 && g.len() == 7;
        if !three && !six {
            let missing: Vec<String> = ["start", "goal"]
                .iter()
                .flat_map(|w| POSE_KEYS.iter().map(move |k| format!("problem.{w}.{k}")))
                .filter(|k| !keys.has(k))
                .collect();
            return Err(bad(
                origin,
                "problem.start / problem.goal",
                format!("missing {}", missing.join(", ")),
                "a 2D problem gives x, y, theta (and no z or axis) for start and goal; a 3D one x, y, z, axis.x/y/z and theta",
            ));
        }
        let is3 = six;
        let pose = |w: &str| -> Result<Vec<f64>> {
            let n = |k: &str| keys.need(&format!("problem.{w}.{k}"));
            if is3 {
                let q = axis_angle([n("axis.x")?, n("axis.y")?, n("axis.z")?], n("theta")?);
                Ok(vec![n("x")?, n("y")?, n("z")?, q[0], q[1], q[2], q[3]])
            } else {
                let t = n("theta")?;
                let t = (t + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
                Ok(vec![n("x")?, n("y")?, t])
            }
        };
        let (start, goal) = (pose("start")?, pose("goal")?);
        // The meshes.
        let robot_path = mesh_file(origin, &keys, "problem.robot")?;
        let world_path = mesh_file(origin, &keys, "problem.world")?;
        let rm = load(origin, "problem.robot", &robot_path)?;
        let wm = load(origin, "problem.world", &world_path)?;
        let mut center = rm.center;
        if !is3 {
            center[2] = 0.0;
        }
        let shifted =
            rm.vertices.iter().map(|p| [p[0] - center[0], p[1] - center[1], p[2] - center[2]]).collect();
        let mesh = |key: &str, v, t| TriMesh::new(v, t).map_err(|e| bad(origin, key, "mesh", &e.to_string()));
        let robot = Robot {
            parts: vec![(Shape::mesh(mesh("problem.robot", shifted, rm.triangles)?), Pose::IDENTITY)],
        };
        let world = World::new(vec![(
            Shape::mesh(mesh("problem.world", wm.vertices, wm.triangles)?),
            Pose::IDENTITY,
        )])
        .map_err(|e| bad(origin, "problem.world", world_path.display(), &e.to_string()))?;
        // Bounds: the volume, else the environment's box; grown to hold start and goal.
        let axes: &[&str] = if is3 { &["x", "y", "z"] } else { &["x", "y"] };
        let vol: Vec<String> = ["min", "max"]
            .iter()
            .flat_map(|m| axes.iter().map(move |a| format!("problem.volume.{m}.{a}")))
            .collect();
        let given = vol.iter().filter(|k| keys.has(k)).count();
        let (mut lo, mut hi): (Vec<f64>, Vec<f64>) = if given == vol.len() {
            let v = vol.iter().map(|k| keys.need(k)).collect::<Result<Vec<_>>>()?;
            (v[..axes.len()].to_vec(), v[axes.len()..].to_vec())
        } else if given == 0 {
            (wm.lower[..axes.len()].to_vec(), wm.upper[..axes.len()].to_vec())
        } else {
            let missing: Vec<&str> = vol.iter().filter(|k| !keys.has(k)).map(String::as_str).collect();
            return Err(bad(
                origin,
                &missing.join(", "),
                "nothing",
                "give every volume bound or none (then the environment's box is used)",
            ));
        };
        let ex_v = keys.has("problem.volume.min.z") && !is3;
        if ex_v {
            return Err(bad(
                origin,
                "problem.volume.min.z",
                "given",
                "a 2D problem's volume has x and y only",
            ));
        }
        if lo.iter().zip(&hi).map(|(a, b)| b - a).product::<f64>() < f64::EPSILON {
            // OMPL.app takes a volume of no size as not given.
            lo = wm.lower[..axes.len()].to_vec();
            hi = wm.upper[..axes.len()].to_vec();
        }
        for q in [&start, &goal] {
            for i in 0..axes.len() {
                lo[i] = lo[i].min(q[i]);
                hi[i] = hi[i].max(q[i]);
            }
        }
        let sp = |e: Error| bad(origin, "problem.volume", format!("{lo:?} .. {hi:?}"), &e.to_string());
        // The metric in the scene's own units: a turn by θ moves no robot point more than
        // r·θ, so c_r = ROTATION_WEIGHT_SCALE · r² makes the metric a bound on how far the
        // robot moves (module docs).
        let r = robot.radius();
        let wt = 1.0;
        let wr = if r > 0.0 && r.is_finite() {
            ROTATION_WEIGHT_SCALE * r * r
        } else {
            crate::space::DEFAULT_ROTATION_WEIGHT
        };
        let space = if is3 {
            if keys.has("problem.statespace") {
                return Err(bad(
                    origin,
                    "problem.statespace",
                    keys.str("problem.statespace").unwrap_or(""),
                    "3D problems are SE(3)",
                ));
            }
            AnySpace::Se3(Se3::with_weights(&lo, &hi, wt, wr).map_err(sp)?)
        } else {
            let r = keys.num("problem.turningradius")?;
            match keys.str("problem.statespace") {
                None | Some("" | "se2") => {
                    if let Some(r) = r {
                        return Err(bad(
                            origin,
                            "problem.turningradius",
                            r,
                            "only car spaces (statespace = dubins, reedsshepp) turn",
                        ));
                    }
                    AnySpace::Se2(Se2::with_weights(&lo, &hi, wt, wr).map_err(sp)?)
                }
                Some(k @ ("dubins" | "reedsshepp")) => {
                    let r = r.unwrap_or(1.0);
                    let e = |e: Error| bad(origin, "problem.turningradius", r, &e.to_string());
                    if k == "dubins" {
                        AnySpace::Dubins(DubinsSpace::new(r, &lo, &hi).map_err(e)?)
                    } else {
                        AnySpace::ReedsShepp(ReedsSheppSpace::new(r, &lo, &hi).map_err(e)?)
                    }
                }
                Some(other) => {
                    return Err(bad(
                        origin,
                        "problem.statespace",
                        other,
                        "expected se2, dubins or reedsshepp",
                    ))
                }
            }
        };
        for (what, v) in [("problem.start", &start), ("problem.goal", &goal)] {
            space.check(v).map_err(|e| bad(origin, what, format!("{v:?}"), &e.to_string()))?;
        }
        // Planner defaults.
        // Certified, as every scene with a clearance query: a returned path never passes
        // through an obstacle (OMPL.app's discrete checks: `validation = discrete`).
        let mut planner = PlanOptions { validation: Validation::Certified, ..PlanOptions::default() };
        let time_limit = keys.num("benchmark.time_limit")?;
        if let Some(t) = time_limit {
            if t <= 0.0 {
                return Err(bad(origin, "benchmark.time_limit", t, "must be > 0 seconds"));
            }
            planner.time_limit = t;
        }
        let mem_limit = keys.num("benchmark.mem_limit")?;
        let run_count = match keys.str("benchmark.run_count") {
            None => None,
            Some(v) => Some(
                v.parse::<usize>()
                    .map_err(|_| bad(origin, "benchmark.run_count", v, "must be a whole number"))?,
            ),
        };
        if let Some(v) = keys.str("benchmark.simplify") {
            planner.simplify = match v.to_ascii_lowercase().as_str() {
                "1" | "true" => true,
                "0" | "false" => false,
                _ => return Err(bad(origin, "benchmark.simplify", v, "must be 0, 1, true or false")),
            };
        }
        // OMPL's valid-state sampler: RRT-Connect (and every tree planner) samples states
        // uniformly in either library; PRM-style planners would use it. cfree's own sampler
        // names (halton, sobol, …) choose its sample source.
        let sampler = keys.str("problem.sampler").map(str::to_string);
        if let Some(v) = &sampler {
            match v.parse::<SamplerKind>() {
                Ok(k) => planner.sampler = k,
                Err(_) if OMPL_SAMPLERS.contains(&v.as_str()) => {}
                Err(e) => {
                    return Err(bad(
                        origin,
                        "problem.sampler",
                        v,
                        &format!("{e}, or one of OMPL's {OMPL_SAMPLERS:?}"),
                    ))
                }
            }
        }
        let objective = keys.str("problem.objective").map(str::to_string);
        if let Some(o) = &objective {
            // OMPL.app's names: length, max_min_clearance, mechanical_work (read without case
            // or `_`, as every cfree name).
            planner.objective =
                o.parse().map_err(|e: crate::Error| bad(origin, "problem.objective", o, &e.to_string()))?;
        }
        let objective_threshold = keys.num("problem.objective.threshold")?;
        planner.cost_threshold = objective_threshold;
        let goal_tolerance = keys.num("problem.threshold")?.unwrap_or(0.0);
        if goal_tolerance < 0.0 {
            return Err(bad(origin, "problem.threshold", goal_tolerance, "must be ≥ 0"));
        }
        // OMPL's default threshold, 1e-6, is an exact goal: cfree's 0.
        let goal_tolerance = if goal_tolerance <= 1e-6 { 0.0 } else { goal_tolerance };
        // Names neither library knows are skipped, as OMPL.app's benchmark skips them.
        let known = |p: &String| p.parse::<PlannerKind>().is_ok() || OMPL_PLANNERS.contains(&p.as_str());
        unused.extend(planners.iter().filter(|p| !known(p)).map(|p| (format!("planner.{p}"), String::new())));
        planners.retain(known);
        params.retain(|(p, _, _)| known(p));
        instances.retain(|i| known(&i.planner));
        // The parameters of the planner a scene plans with (RRT-Connect) that cfree shares
        // with OMPL; the others stay in `OmplApp::planner_params`.
        for (p, param, v) in &params {
            if p.parse::<PlannerKind>().ok() != Some(planner.planner) {
                continue;
            }
            let key = format!("planner.{p}.{param}");
            let x = v.parse::<f64>().ok().filter(|x| x.is_finite() && *x >= 0.0);
            match (param.as_str(), x) {
                ("range", Some(x)) => planner.range = x,
                ("goal_bias", Some(x)) if x <= 1.0 => planner.goal_bias = Some(x),
                ("range" | "goal_bias", _) => {
                    return Err(bad(origin, &key, v, "must be a number ≥ 0 (goal_bias ≤ 1)"))
                }
                _ => {
                    return Err(bad(
                        origin,
                        &key,
                        v,
                        "is not a parameter cfree's planner has (range and goal_bias are)",
                    ))
                }
            }
        }
        for p in &params {
            if !planners.contains(&p.0) {
                planners.push(p.0.clone());
            }
        }
        let placement = if is3 { Placement::Spatial } else { Placement::Planar };
        planner.max_step = discrete_step_cap(&space, &world, &robot, placement);
        let planar = if is3 { None } else { Scene::planar_world(&world, &robot) };
        let extent = ([lo[0], lo[1]], [hi[0], hi[1]]);
        let scene = Scene {
            name: keys.str("problem.name").filter(|s| !s.is_empty()).unwrap_or(default_name).to_string(),
            description: format!("OMPL.app problem {origin} ({})", if is3 { "SE(3)" } else { "SE(2)" }),
            space,
            placement,
            world,
            robot,
            start,
            goal,
            goal_states: vec![],
            goal_tolerance,
            planner,
            extent,
            kino: None,
            planar,
            omplapp: Some(OmplApp {
                robot: robot_path,
                world: world_path,
                robot_center: center,
                planners,
                planner_params: params,
                planner_instances: instances,
                unused,
                time_limit,
                mem_limit,
                run_count,
                objective,
                objective_threshold,
                sampler,
            }),
            arm: None,
        };
        for (what, v) in [("problem.start", &scene.start), ("problem.goal", &scene.goal)] {
            let region = what == "problem.goal" && goal_tolerance > 0.0;
            if !region && !scene.is_valid(v) {
                return Err(bad(origin, what, format!("{v:?}"), "is in collision (the robot mesh, centred as OMPL.app centres it, touches the environment)"));
            }
        }
        Ok(scene)
    }
}

/// The rotation weight of a `.cfg` scene's metric is this times the squared robot radius
/// (see the module docs).
pub const ROTATION_WEIGHT_SCALE: f64 = 0.25;

/// OMPL's valid-state samplers, as a `.cfg` names them (`problem.sampler`).
pub const OMPL_SAMPLERS: [&str; 5] =
    ["uniform", "gaussian", "obstacle_based", "max_clearance", "bridge_test"];

/// OMPL.app's benchmark planners (`BenchmarkOptions::KNOWN_PLANNERS`): listed in a `.cfg`,
/// kept in [`OmplApp::planners`] even where cfree lacks them.
pub const OMPL_PLANNERS: [&str; 33] = [
    "rrtconnect",
    "lazyrrt",
    "lazyprm",
    "kpiece",
    "bkpiece",
    "lbkpiece",
    "est",
    "biest",
    "projest",
    "sbl",
    "prm",
    "rrt",
    "rrtxstatic",
    "bitstar",
    "abitstar",
    "aitstar",
    "stride",
    "pdst",
    "rrtstar",
    "prmstar",
    "lazyprmstar",
    "spars",
    "spars2",
    "sst",
    "lbtrrt",
    "lazylbtrrt",
    "trrt",
    "fmt",
    "bfmt",
    "syclopest",
    "sycloprrt",
    "anytimepathshortening",
    "cforest",
];
