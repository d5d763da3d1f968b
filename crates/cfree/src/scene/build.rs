//! [`Scene::parse`]: a scene file's tables to a [`Scene`] — the space, the robot and the
//! obstacles ([`super::shapes`]), the query, the planner defaults (names parsed into their
//! kinds here, once), the kinodynamic model ([`super::kino`]) and the planar sections the
//! checker uses when the scene moves in the plane. Every value is checked; every error names
//! the file, the field and the problem. Cost: linear in the file, plus mesh loading.

use super::kino::kino_model;
#[cfg(feature = "physics")]
use super::kino::sim_state;
use super::schema::{FilePlanner, FileScene};
use super::shapes::shape;
use super::{bad, fixed, KinoModel, KinoSetup, Placement, Scene};
use crate::collide::{Pose, Robot, Shape, World};
use crate::kino::KinoOptions;
#[cfg(feature = "physics")]
use crate::kino::{Rapier3Sim, RapierSim};
use crate::plan::{PlanOptions, Validation};
use crate::space::{AnySpace, DubinsSpace, Metric, RealVector, ReedsSheppSpace, Se2, Se3, Space};
use crate::{Error, Result};

impl Scene {
    /// Parses scene text; `origin` names it in errors, `default_name` is used when the file
    /// has no `name`.
    /// An arm scene (`[robot] urdf = ..`) goes to [`Scene::parse_arm`].
    pub fn parse(text: &str, origin: &str, default_name: &str) -> Result<Scene> {
        if super::is_arm_scene(text) {
            return Scene::parse_arm(text, origin, default_name);
        }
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
                        positive_weights(origin, &w)?;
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
                positive_weights(origin, &w)?;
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
            #[cfg(feature = "physics")]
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
            #[cfg(feature = "physics")]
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
        let goals = q.goal_states(origin)?;
        let several = goals.len() > 1;
        let goal_field = |i: usize| {
            let f = if q.goals.is_some() { "query.goals" } else { "query.goal" };
            if several || q.goals.is_some() {
                format!("{f}[{i}]")
            } else {
                f.to_string()
            }
        };
        let fields: Vec<String> =
            std::iter::once("query.start".to_string()).chain((0..goals.len()).map(goal_field)).collect();
        for (what, v) in fields.iter().zip(std::iter::once(&start).chain(&goals)) {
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
            if several {
                return Err(bad(
                    origin,
                    "query.goals",
                    goals.len(),
                    "a kinodynamic scene takes one goal state",
                ));
            }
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
                take!(seed => seed, time_limit => time_limit, max_iterations => max_iterations, range => range);
                o.goal_bias = fp.goal_bias;
                if let Some(name) = &fp.name {
                    o.planner = name.parse().map_err(|_| {
                        bad(origin, "planner.name", name, "a kinodynamic scene takes rrt, est or sst")
                    })?;
                }
                if let Some(v) = &fp.objective {
                    o.objective =
                        v.parse().map_err(|e: Error| bad(origin, "planner.objective", v, &e.to_string()))?;
                }
                o.cost_threshold = fp.cost_threshold;
                o.selection_radius = fp.selection_radius;
                o.pruning_radius = fp.pruning_radius;
                let names = fp.names(origin)?;
                o.sampler = names.sampler.unwrap_or(o.sampler);
                o.rng = names.rng.unwrap_or(o.rng);
                o.nn = names.nn.unwrap_or(o.nn);
            }
        } else if q.goal_coords.is_some() {
            return Err(bad(
                origin,
                "query.goal_coords",
                "given",
                "only kinodynamic scenes take goal coordinates",
            ));
        }
        let fp = file.planner.unwrap_or_default();
        let mut planner = planner_options(&fp, origin, kino.is_some())?;
        let robot = Robot { parts };
        // Certified validation is possible wherever the scene has a clearance query (every
        // rigid or point scene); `[planner] validation` picks.
        use crate::space::AnySpace as A;
        let certifiable = kino.is_none()
            && matches!(space, A::Real(_) | A::Se2(_) | A::Se3(_) | A::Dubins(_) | A::ReedsShepp(_));
        // Certified is the default wherever it is possible (tests/certified.rs re-checks every
        // planner's paths against an exact oracle); `[planner] validation = "discrete"` (or the
        // command line) asks for OMPL's discrete checks instead.
        planner.validation = if certifiable { Validation::Certified } else { Validation::Discrete };
        if let Some(v) = &fp.validation {
            let v: Validation =
                v.parse().map_err(|e: Error| bad(origin, "planner.validation", v, &e.to_string()))?;
            if v == Validation::Certified && !certifiable {
                return Err(bad(origin, "planner.validation", v, "this scene has no clearance query"));
            }
            planner.validation = v;
        }
        planner.max_step = discrete_step_cap(&space, &world, &robot, placement);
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
            goal: goals[0].clone(),
            goal_states: if several { goals.clone() } else { vec![] },
            goal_tolerance,
            planner,
            extent,
            kino,
            planar,
            omplapp: None,
            arm: None,
        };
        for (what, v) in fields.iter().zip(std::iter::once(&scene.start).chain(&goals)) {
            let region = what.starts_with("query.goal") && goal_tolerance > 0.0;
            if !region && !scene.is_valid(v) {
                return Err(bad(origin, what, format!("{v:?}"), "is in collision"));
            }
        }
        Ok(scene)
    }
}

/// Zero weights make the metric blind to a component: discrete validation would take whole
/// rotations (or translations) in one step (issue #22).
fn positive_weights(origin: &str, w: &[f64; 2]) -> Result<()> {
    match w.iter().find(|&&x| x.is_nan() || x <= 0.0) {
        Some(x) => Err(bad(
            origin,
            "space.weights",
            x,
            "must be > 0: a zero weight hides that component's motion from the metric, and validation would skip it",
        )),
        None => Ok(()),
    }
}

/// The largest metric step of discrete validation such that no robot point moves more than
/// half the smallest robot part or obstacle (box sides in the plane of motion; parts of size
/// 0, a point robot, are left out): the resolution, a fraction of the extent, cannot then
/// grow coarser than the obstacles however large the bounds or the turning radius (#22).
/// With weights c_t, c_r a metric step d moves a point at most d/√c_t + r·d/√c_r (SE(2),
/// SE(3)); R^n under any of its norms at most √n·d; a car path of length d at most
/// d·(1 + r/ρ). 0 (no cap) where there is nothing to bound by.
pub(super) fn discrete_step_cap(space: &AnySpace, world: &World, robot: &Robot, placement: Placement) -> f64 {
    let planar = !matches!(placement, Placement::Spatial | Placement::Point(3));
    let size = |b: crate::collide::Aabb| {
        let e = b.hi - b.lo;
        if planar {
            e.x.min(e.y)
        } else {
            e.min_element()
        }
    };
    let s = world
        .obstacles()
        .map(|(sh, p)| size(crate::collide::aabb(sh, p)))
        .chain(robot.parts.iter().map(|(sh, p)| size(crate::collide::aabb(sh, p))))
        .filter(|&x| x > 0.0 && x.is_finite())
        .fold(f64::INFINITY, f64::min);
    if !s.is_finite() {
        return 0.0;
    }
    let r = robot.radius();
    let per_step = match space {
        AnySpace::Real(rv) => (crate::space::Metric::dim(rv) as f64).sqrt(),
        AnySpace::Se2(se) => {
            let (wt, wr) = se.weights();
            1.0 / wt.sqrt() + r / wr.sqrt()
        }
        AnySpace::Se3(se) => {
            let (wt, wr) = se.weights();
            1.0 / wt.sqrt() + r / wr.sqrt()
        }
        AnySpace::Dubins(c) => 1.0 + r / c.radius(),
        AnySpace::ReedsShepp(c) => 1.0 + r / c.radius(),
        _ => return 0.0,
    };
    0.5 * s / per_step
}

/// The `[planner]` table's defaults (names parsed into their kinds; each error names the
/// file and the field); `kino`: the scene has a `[system]` table. Validation and the
/// discrete step are the caller's.
pub(super) fn planner_options(fp: &FilePlanner, origin: &str, kino: bool) -> Result<PlanOptions> {
    let mut planner = PlanOptions::default();
    if !kino {
        for (field, v) in
            [("planner.selection_radius", fp.selection_radius), ("planner.pruning_radius", fp.pruning_radius)]
        {
            if let Some(v) = v {
                return Err(bad(
                    origin,
                    field,
                    v,
                    "is an option of the kinodynamic SST (a scene with a [system] table)",
                ));
            }
        }
    }
    macro_rules! take {
        ($($f:ident => $g:ident),*) => { $( if let Some(v) = fp.$f { planner.$g = v.into(); } )* };
    }
    take!(seed => seed, time_limit => time_limit, max_iterations => max_iterations, range => range,
          resolution => resolution, k => k, radius => radius, simplify => simplify,
          deterministic => deterministic);
    if let Some(name) = fp.name.as_ref().filter(|_| !kino) {
        planner.planner =
            name.parse().map_err(|e: Error| bad(origin, "planner.name", name, &e.to_string()))?;
    }
    let names = fp.names(origin)?;
    planner.sampler = names.sampler.unwrap_or(planner.sampler);
    planner.rng = names.rng.unwrap_or(planner.rng);
    planner.nn = names.nn.unwrap_or(planner.nn);
    if fp.goal_bias.is_some() {
        planner.goal_bias = fp.goal_bias;
    }
    if let Some(v) = fp.objective.as_ref().filter(|_| !kino) {
        planner.objective =
            v.parse().map_err(|e: Error| bad(origin, "planner.objective", v, &e.to_string()))?;
    }
    planner.cost_threshold = fp.cost_threshold;
    if kino {
        for (field, given) in
            [("planner.valid_sampler", fp.valid_sampler.is_some()), ("planner.samples", fp.samples.is_some())]
        {
            if given {
                return Err(bad(
                    origin,
                    field,
                    "given",
                    "a kinodynamic scene's planners sample controls, not states",
                ));
            }
        }
    }
    if let Some(v) = &fp.valid_sampler {
        planner.valid_sampler =
            Some(v.parse().map_err(|e: Error| bad(origin, "planner.valid_sampler", v, &e.to_string()))?);
        if !planner.planner.takes_valid_sampler() {
            let why = format!(
                "{} draws its own states (use rrt, rrtconnect, rrtstar or the prm family)",
                planner.planner.name()
            );
            return Err(bad(origin, "planner.valid_sampler", v, &why));
        }
    }
    if let Some(n) = fp.samples {
        if !planner.planner.takes_samples() {
            let why = format!("{} does not sample in batches (use fmt or bitstar)", planner.planner.name());
            return Err(bad(origin, "planner.samples", n, &why));
        }
        planner.samples = n;
    }
    Ok(planner)
}
