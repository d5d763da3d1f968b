//! `cfree plan SCENE`: loads a scene (TOML, or an OMPL.app `.cfg`), runs a planner, prints a
//! one-line summary and writes the result as JSON (statistics, path, tree or roadmap) and as a picture (the
//! scene from above, the tree or roadmap, the path and the robot along it).

use crate::render::{robot_outline, scene_background, write_pictures, Color, Drawing, Style};
use crate::CliError;
use cfree::plan::{interpolate_path, PlanOptions, PlanResult};
use cfree::scene::Scene;
use cfree::space::Space;
use clap::Args;

/// Options of `cfree plan` (each overrides the scene file's `[planner]` defaults).
#[derive(Args, Debug, Clone, Default)]
pub struct PlanArgs {
    /// The scene file: TOML (see scenes/README.md; an arm scene has a `[robot] urdf = ..`
    /// table), or an OMPL.app problem (.cfg). Or give --mbm-scene and --mbm-request.
    #[arg(required_unless_present = "mbm_scene", conflicts_with = "mbm_scene")]
    pub scene: Option<String>,
    /// A MotionBenchMaker scene YAML (the obstacles); with --mbm-request and --robot.
    #[arg(long, requires = "mbm_request")]
    pub mbm_scene: Option<String>,
    /// A MotionBenchMaker request YAML (start state, goal joint constraints).
    #[arg(long, requires = "mbm_scene")]
    pub mbm_request: Option<String>,
    /// The robot of a MotionBenchMaker pair: panda, ur5 or fetch (read from --data), or a
    /// URDF path (with --srdf, --spheres, --group).
    #[arg(long, default_value = "panda")]
    pub robot: String,
    /// The robot data folder, `<DIR>/<robot>/<robot>.urdf` (default: $CFREE_ROBOT_DATA, else
    /// ../shared/data/robots).
    #[arg(long, value_name = "DIR")]
    pub data: Option<String>,
    /// The SRDF of a --robot given as a URDF path.
    #[arg(long)]
    pub srdf: Option<String>,
    /// The spherized URDF of a --robot given as a URDF path.
    #[arg(long)]
    pub spheres: Option<String>,
    /// The planning group of a --robot given as a URDF path: an SRDF group or `base->tip`.
    #[arg(long)]
    pub group: Option<String>,
    /// rrt, rrtconnect, est, prm, lazyprm, rrtstar, prmstar, kpiece, bitrrt or lbkpiece (OMPL's
    /// names too: RRTConnect, RRTstar, KPIECE1, BiTRRT, LBKPIECE1).
    #[arg(long)]
    pub planner: Option<String>,
    /// random, halton, hammersley or sobol.
    #[arg(long)]
    pub sampler: Option<String>,
    /// lcg, minstd, mt19937, pcg64 or xoshiro256pp.
    #[arg(long)]
    pub rng: Option<String>,
    /// linear, kdtree or gnat.
    #[arg(long)]
    pub nn: Option<String>,
    /// Seed of every random choice (quasi-random samplers are scrambled by it).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Plain Halton / Hammersley / Sobol sequences, the same for every seed (default: randomised by the seed).
    #[arg(long)]
    pub deterministic: bool,
    /// Wall-clock limit in seconds (default: the scene's, else 10; RRT* and PRM* use it all).
    #[arg(long, allow_negative_numbers = true)]
    pub time_limit: Option<f64>,
    /// Iteration limit.
    #[arg(long)]
    pub max_iterations: Option<usize>,
    /// Extension step (0: 20% of the space's extent; BiTRRT 3.5%, OMPL's for cost planners).
    #[arg(long, allow_negative_numbers = true)]
    pub range: Option<f64>,
    /// Probability of steering towards the goal (default: the planner's, 0.05; EST 0.5; BiTRRT and LBKPIECE1 0).
    #[arg(long, allow_negative_numbers = true)]
    pub goal_bias: Option<f64>,
    /// Validation resolution, a fraction of the space's extent.
    #[arg(long, allow_negative_numbers = true)]
    pub resolution: Option<f64>,
    /// Motion validation: certified (every state proven free by clearance queries; the
    /// default for scenes with a clearance query) or discrete (OMPL's: states at the resolution).
    #[arg(long)]
    pub validation: Option<String>,
    /// What RRT*, Informed RRT* and PRM* minimise: length (default), clearance,
    /// maxminclearance or work (OMPL's objectives); the others report their first path's cost.
    #[arg(long)]
    pub objective: Option<String>,
    /// Stop an optimising planner at the first path whose cost is ≤ this (≥ for maxminclearance).
    #[arg(long, allow_negative_numbers = true)]
    pub cost_threshold: Option<f64>,
    /// OMPL's valid-state samplers for PRM's milestones and the RRT family's samples:
    /// uniform, obstacle, gaussian or bridge (narrow passages). Several goal states come
    /// from the scene: `goals = [[..], [..]]` under `[query]`.
    #[arg(long)]
    pub valid_sampler: Option<String>,
    /// Samples per batch of fmt (default 1000) and bitstar (default 100); other planners
    /// refuse it.
    #[arg(long)]
    pub samples: Option<usize>,
    /// Kinodynamic SST's selection radius δ_BN (default 0.2, OMPL's).
    #[arg(long, allow_negative_numbers = true)]
    pub selection_radius: Option<f64>,
    /// Kinodynamic SST's pruning radius δ_s (default 0.1, OMPL's).
    #[arg(long, allow_negative_numbers = true)]
    pub pruning_radius: Option<f64>,
    /// Keep the path as found (no shortcutting).
    #[arg(long)]
    pub no_simplify: bool,
    /// Re-interpolate the path at the validation resolution.
    #[arg(long)]
    pub interpolate: bool,
    /// Write the result as JSON.
    #[arg(long)]
    pub json: Option<String>,
    /// Draw the scene, tree and path as SVG.
    #[arg(long)]
    pub svg: Option<String>,
    /// Draw the scene, tree and path as PNG.
    #[arg(long)]
    pub png: Option<String>,
    /// Write an interactive 3D viewer: one self-contained HTML page (obstacles, the robot
    /// animated along the path, the tree or roadmap; works offline).
    #[arg(long)]
    pub html: Option<String>,
}

impl PlanArgs {
    /// Checks every output file (`--json`, `--svg`, `--png`, `--html`) before planning, so a
    /// path that cannot be written fails at once, not after the run.
    pub fn check_outputs(&self) -> Result<(), CliError> {
        crate::render::check_outputs(&[
            ("--json", self.json.as_deref()),
            ("--svg", self.svg.as_deref()),
            ("--png", self.png.as_deref()),
            ("--html", self.html.as_deref()),
        ])
    }
}

/// The options after the scene's defaults and the flags (names parsed here).
pub fn options(scene: &Scene, a: &PlanArgs) -> Result<PlanOptions, CliError> {
    let mut o = scene.planner.clone();
    if !o.time_limit.is_finite() {
        o.time_limit = 10.0;
    }
    macro_rules! set {
        ($($f:ident),*) => { $( if let Some(v) = a.$f.clone() { o.$f = v; } )* };
    }
    macro_rules! parse {
        ($($f:ident),*) => { $( if let Some(v) = &a.$f { o.$f = v.parse()?; } )* };
    }
    parse!(planner, sampler, rng, nn, validation, objective);
    set!(seed, time_limit, max_iterations, range, resolution, samples);
    if let Some(v) = &a.valid_sampler {
        o.valid_sampler = Some(v.parse()?);
    }
    if a.cost_threshold.is_some() {
        o.cost_threshold = a.cost_threshold;
    }
    if a.goal_bias.is_some() {
        o.goal_bias = a.goal_bias;
    }
    if a.selection_radius.is_some() || a.pruning_radius.is_some() {
        return Err(CliError(
            "--selection-radius and --pruning-radius are options of the kinodynamic sst (a scene with a [system] table)".into(),
        ));
    }
    o.deterministic |= a.deterministic;
    o.simplify = !a.no_simplify;
    o.interpolate = a.interpolate;
    Ok(o)
}

/// The scene `cfree plan` names: a file, or a MotionBenchMaker pair for `--robot`.
pub fn load(a: &PlanArgs) -> Result<Scene, CliError> {
    match (&a.scene, &a.mbm_scene, &a.mbm_request) {
        (Some(s), _, _) => Ok(Scene::load(s)?),
        (None, Some(s), Some(r)) => {
            let data =
                a.data.as_ref().map(std::path::PathBuf::from).unwrap_or_else(cfree::scene::robot_data_dir);
            let mut files = cfree::scene::RobotFiles::named(&a.robot, &data);
            let named = cfree::scene::MBM_ROBOTS.contains(&a.robot.as_str());
            for (flag, given) in [("--srdf", &a.srdf), ("--spheres", &a.spheres), ("--group", &a.group)] {
                if named && given.is_some() {
                    return Err(CliError(format!(
                        "{flag}: --robot {} brings its own files; {flag} is for a --robot given as a URDF path",
                        a.robot
                    )));
                }
            }
            if !named {
                files.srdf = a.srdf.as_ref().map(Into::into);
                files.spheres = a.spheres.as_ref().map(Into::into);
                files.group = a.group.as_deref().map(cfree::scene::GroupSpec::parse);
            }
            Ok(Scene::from_mbm(s.as_ref(), r.as_ref(), &files)?)
        }
        _ => Err(CliError("cfree plan: give a SCENE file, or --mbm-scene and --mbm-request".into())),
    }
}

/// The fine step of the independent re-check of an arm's path (radians, L2).
pub const ARM_RECHECK_STEP: f64 = 1.0 / 1024.0;

/// Plans on a geometric scene (main.rs sends a kinodynamic one to `kino_cmd::run`).
/// Returns whether the plan solved the scene (main.rs turns `false` into exit status 1).
/// An arm's path is re-checked every [`ARM_RECHECK_STEP`] after planning: a motion in
/// collision there is an error.
pub fn run(scene: &Scene, a: &PlanArgs) -> Result<bool, CliError> {
    a.check_outputs()?;
    if scene.arm.is_some() && (a.svg.is_some() || a.png.is_some()) {
        return Err(CliError(
            "--svg / --png draw scenes from above; an arm scene draws with --html (its links' spheres along the path)".into(),
        ));
    }
    let o = options(scene, a)?;
    let mut r = scene.plan(&o)?;
    println!("{}", summary(scene, &o, &r));
    if let (Some(arm), true) = (&scene.arm, r.solved) {
        let step = format!("1/{:.0} rad", 1.0 / ARM_RECHECK_STEP);
        let mut bad = arm.bad_motions(&scene.space, &r.path, ARM_RECHECK_STEP);
        if bad > 0 && o.simplify {
            // Smoothing moved a motion between the states checked at the planner's step into
            // an obstacle: the same search (same seed) without simplification.
            println!("the simplified path has {bad} motions in collision at a re-check every {step}: planning again without simplification");
            r = scene.plan(&PlanOptions { simplify: false, ..o.clone() })?;
            println!("{}", summary(scene, &o, &r));
            bad = if r.solved { arm.bad_motions(&scene.space, &r.path, ARM_RECHECK_STEP) } else { 0 };
        }
        let motions = r.states().len().saturating_sub(1);
        println!("re-checked every {step}: {bad} of {motions} motions in collision");
        if bad > 0 {
            return Err(CliError(format!(
                "{}: the returned path has {bad} motions in collision at a re-check every {step}",
                scene.name
            )));
        }
    }
    if let Some(path) = &a.json {
        let text =
            serde_json::to_string_pretty(&to_json(scene, &o, &r)).map_err(|e| CliError(e.to_string()))?;
        std::fs::write(path, text + "\n")
            .map_err(|e| CliError(format!("--json: cannot write '{path}': {e}")))?;
    }
    if a.svg.is_some() || a.png.is_some() {
        let d = draw(scene, &r, &format!("{} — {}", scene.name, summary_short(&o, &r)));
        write_pictures(&d, a.svg.as_deref(), a.png.as_deref())?;
    }
    if let Some(path) = &a.html {
        let view = cfree::scene::ViewPath::of_plan(scene, &r, &summary(scene, &o, &r))?;
        crate::render::write_html(scene, &view, path)?;
    }
    Ok(r.solved)
}

fn summary_short(o: &PlanOptions, r: &PlanResult) -> String {
    let plain = if o.deterministic { ", deterministic" } else { "" };
    format!("{} ({} / {} / {}), seed {}{plain}", o.planner, o.sampler, o.rng, r.nn, o.seed)
}

pub fn summary(scene: &Scene, o: &PlanOptions, r: &PlanResult) -> String {
    let head = format!("{}: {}", scene.name, summary_short(o, r));
    let cost = if o.objective.is_length() && o.cost_threshold.is_none() {
        String::new()
    } else {
        let met = if r.threshold_met { ", threshold met" } else { "" };
        format!(", {} cost {:.4}{met}", o.objective.name(), r.cost)
    };
    if r.solved {
        format!(
            "{head}: solved in {:.2} ms — length {:.4} (raw {:.4}){cost}, {} states, {} iterations, {} vertices, {} checks, {} nn queries",
            r.time * 1e3,
            r.length,
            r.raw_length,
            r.states().len(),
            r.iterations,
            r.vertices,
            r.checks,
            r.nn_queries
        )
    } else {
        format!(
            "{head}: NOT solved in {:.2} ms — {} iterations, {} vertices, {} checks, {} nn queries",
            r.time * 1e3,
            r.iterations,
            r.vertices,
            r.checks,
            r.nn_queries
        )
    }
}

pub fn to_json(scene: &Scene, o: &PlanOptions, r: &PlanResult) -> serde_json::Value {
    let d = r.dim.max(1);
    let verts: Vec<&[f64]> = r.data.vertices.chunks_exact(d).collect();
    serde_json::json!({
        "scene": scene.name,
        "space": scene.space.name(),
        "planner": o.planner,
        "sampler": o.sampler,
        "rng": o.rng,
        "nn": r.nn,
        "validation": r.validation.name(),
        "seed": o.seed,
        "deterministic": o.deterministic,
        "solved": r.solved,
        "time_s": r.time,
        "iterations": r.iterations,
        "vertices": r.vertices,
        "edges": r.data.edges.len(),
        "checks": r.checks,
        "nn_queries": r.nn_queries,
        "length": if r.solved { serde_json::json!(r.length) } else { serde_json::Value::Null },
        "raw_length": if r.solved { serde_json::json!(r.raw_length) } else { serde_json::Value::Null },
        "objective": o.objective.name(),
        "cost": if r.solved { serde_json::json!(r.cost) } else { serde_json::Value::Null },
        "cost_threshold": o.cost_threshold,
        "threshold_met": r.threshold_met,
        "valid_sampler": o.valid_sampler.map(|v| v.name()),
        "samples": o.samples,
        "goals": if scene.goal_states.is_empty() { vec![scene.goal.clone()] } else { scene.goal_states.clone() },
        "best_costs": r.best_costs,
        "path": r.states(),
        "planner_data": { "vertices": verts, "edges": r.data.edges },
    })
}

/// The scene from above with the tree or roadmap, the path and the robot along it.
pub fn draw(scene: &Scene, r: &PlanResult, caption: &str) -> Drawing {
    let (lo, hi) = scene.extent;
    let mut d = scene_background(scene, lo, hi);
    let dim = r.dim.max(1);
    let curved =
        matches!(scene.space, cfree::space::AnySpace::Dubins(_) | cfree::space::AnySpace::ReedsShepp(_));
    let xy = |q: &[f64]| [q[0], q[1]];
    let tree = Style::stroke(Color(120, 160, 220, 160), 0.7);
    let verts: Vec<&[f64]> = r.data.vertices.chunks_exact(dim).collect();
    let max_edges = 60_000;
    for e in r.data.edges.iter().take(max_edges) {
        let (a, b) = (verts[e[0]], verts[e[1]]);
        if curved {
            let pts =
                interpolate_path(&scene.space, &[a.to_vec(), b.to_vec()], 0.05 * scene.space.max_extent());
            for w in pts.windows(2) {
                d.line(xy(&w[0]), xy(&w[1]), tree);
            }
        } else {
            d.line(xy(a), xy(b), tree);
        }
    }
    if r.solved {
        let states: Vec<Vec<f64>> = r.states().iter().map(|s| s.to_vec()).collect();
        let step = 0.004 * scene.space.max_extent();
        let dense = interpolate_path(&scene.space, &states, step);
        // The robot's outline every so often along the path.
        let every = (dense.len() / 24).max(1);
        for (i, q) in dense.iter().enumerate() {
            if i % every == 0 {
                robot_outline(&mut d, scene, q, Style::stroke(Color(230, 140, 40, 200), 1.0));
            }
        }
        for w in dense.windows(2) {
            d.line(xy(&w[0]), xy(&w[1]), Style::stroke(Color::RED, 2.5));
        }
    }
    robot_outline(
        &mut d,
        scene,
        &scene.start,
        Style { fill: Some(Color(40, 170, 80, 200)), stroke: Some(Color::BLACK), width: 1.0 },
    );
    robot_outline(
        &mut d,
        scene,
        &scene.goal,
        Style { fill: Some(Color(200, 40, 40, 120)), stroke: Some(Color::BLACK), width: 1.0 },
    );
    d.text([lo[0], hi[1]], caption);
    d
}
