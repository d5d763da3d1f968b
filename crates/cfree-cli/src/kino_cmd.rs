//! `cfree plan` on a kinodynamic scene (one with a `[system]` table): control-based RRT,
//! EST or SST through the scene's integrator or Rapier world, a one-line summary, the result as
//! JSON (statistics, states, controls and durations, the dense trajectory) and a picture
//! with the tree's trajectories (not straight edges) and the solution.

use crate::plan_cmd::PlanArgs;
use crate::render::{robot_outline, scene_background, write_pictures, Color, Drawing, Style};
use crate::CliError;
use cfree::kino::{plan, KinoObjective, KinoOptions, KinoPlannerKind, KinoResult, OdeSimulator, System};
use cfree::scene::{KinoModel, Scene};

/// The kinodynamic options after the scene's defaults and the flags.
fn options(scene: &Scene, a: &PlanArgs) -> Result<KinoOptions, CliError> {
    let k = scene.kino.as_ref().expect("a kinodynamic scene");
    let mut o = k.options.clone();
    macro_rules! set {
        ($($f:ident),*) => { $( if let Some(v) = a.$f.clone() { o.$f = v; } )* };
    }
    macro_rules! parse {
        ($($f:ident),*) => { $( if let Some(v) = &a.$f { o.$f = v.parse()?; } )* };
    }
    parse!(planner, sampler, rng, nn);
    set!(seed, time_limit, max_iterations, range);
    if a.goal_bias.is_some() {
        o.goal_bias = a.goal_bias;
    }
    if a.resolution.is_some() || a.no_simplify || a.interpolate {
        return Err(CliError(
            "--resolution, --no-simplify and --interpolate apply to geometric scenes; a kinodynamic plan is validated at every step and kept as simulated".into(),
        ));
    }
    if a.valid_sampler.is_some() || a.samples.is_some() {
        return Err(CliError(
            "--valid-sampler and --samples apply to geometric scenes; the kinodynamic planners sample controls".into(),
        ));
    }
    parse!(objective);
    if a.cost_threshold.is_some() {
        o.cost_threshold = a.cost_threshold;
    }
    if a.selection_radius.is_some() {
        o.selection_radius = a.selection_radius;
    }
    if a.pruning_radius.is_some() {
        o.pruning_radius = a.pruning_radius;
    }
    o.record = a.svg.is_some() || a.png.is_some() || a.json.is_some() || a.html.is_some();
    Ok(o)
}

/// Returns whether the plan solved the scene (main.rs turns `false` into exit status 1).
pub fn run(scene: &Scene, a: &PlanArgs) -> Result<bool, CliError> {
    a.check_outputs()?;
    let o = options(scene, a)?;
    let problem = scene.kino_problem().expect("a kinodynamic scene");
    let k = scene.kino.as_ref().expect("a kinodynamic scene");
    match &k.model {
        KinoModel::Ode { system, integrator, h } => {
            let mut sim = OdeSimulator::new(system.clone(), *integrator, *h, &scene.start)?;
            let r = plan(&problem, &mut sim, |x| scene.is_valid(x), &o)?;
            let label = format!("{} / {} h={}", system.name(), integrator.name(), h);
            report(scene, &o, &r, &label, a)
        }
        KinoModel::Rapier3PushBox => {
            let mut sim = scene.rapier3d().expect("a Rapier 3D scene")?;
            let r = plan(&problem, &mut sim, |x| scene.is_valid(x), &o)?;
            report(scene, &o, &r, "rapier3d", a)
        }
        _ => {
            let mut sim = scene.rapier().expect("a Rapier scene")?;
            let r = plan(&problem, &mut sim, |x| scene.is_valid(x), &o)?;
            report(scene, &o, &r, "rapier2d", a)
        }
    }
}

fn summary<T>(scene: &Scene, o: &KinoOptions, r: &KinoResult<T>, label: &str) -> String {
    let head = format!("{}: control {} ({label}, k={}), seed {}", scene.name, r.planner, o.controls, o.seed);
    let stats = format!(
        "{} iterations, {} vertices, {} propagations, {} steps",
        r.iterations, r.vertices, r.propagations, r.sim_steps
    );
    if r.solved {
        let cost = if o.objective == KinoObjective::Duration {
            String::new()
        } else {
            format!(", {} cost {:.4}", o.objective, r.cost)
        };
        let met = if r.threshold_met { ", threshold met" } else { "" };
        let anytime = if o.planner == KinoPlannerKind::Sst {
            format!(", {} improvements", r.best_costs.len())
        } else {
            String::new()
        };
        format!(
            "{head}: solved in {:.2} ms — {} edges, duration {:.2} s{cost}{met}{anytime}, {stats}",
            r.time * 1e3,
            r.edges.len(),
            r.duration
        )
    } else {
        format!(
            "{head}: NOT solved in {:.2} ms — closest {:.4} from the goal, {stats}",
            r.time * 1e3,
            r.goal_distance
        )
    }
}

fn report<T>(
    scene: &Scene,
    o: &KinoOptions,
    r: &KinoResult<T>,
    label: &str,
    a: &PlanArgs,
) -> Result<bool, CliError> {
    let line = summary(scene, o, r, label);
    println!("{line}");
    if let Some(path) = &a.json {
        let json = serde_json::json!({
            "scene": scene.name,
            "system": label,
            "planner": r.planner,
            "controls_per_expansion": o.controls,
            "seed": o.seed,
            "solved": r.solved,
            "goal_distance": r.goal_distance,
            "time_s": r.time,
            "iterations": r.iterations,
            "vertices": r.vertices,
            "propagations": r.propagations,
            "steps": r.sim_steps,
            "checks": r.checks,
            "step_s": o.step,
            "duration_s": r.duration,
            "objective": o.objective.name(),
            "cost": if r.cost.is_finite() { serde_json::json!(r.cost) } else { serde_json::Value::Null },
            "threshold_met": r.threshold_met,
            "best_costs": r.best_costs.iter().map(|c| serde_json::json!({"time_s": c.0, "iterations": c.1, "cost": c.2})).collect::<Vec<_>>(),
            "states": r.states,
            "controls": r.edges.iter().map(|e| e.control.clone()).collect::<Vec<_>>(),
            "durations_s": r.edges.iter().map(|e| e.duration(o.step)).collect::<Vec<_>>(),
            "trajectory": r.trajectory,
        });
        let text = serde_json::to_string_pretty(&json).map_err(|e| CliError(e.to_string()))?;
        std::fs::write(path, text + "\n")
            .map_err(|e| CliError(format!("--json: cannot write '{path}': {e}")))?;
    }
    if a.svg.is_some() || a.png.is_some() {
        let caption = line.split(':').take(2).collect::<Vec<_>>().join(":");
        let d = draw(scene, r, &caption);
        write_pictures(&d, a.svg.as_deref(), a.png.as_deref())?;
    }
    if let Some(path) = &a.html {
        let view = cfree::scene::ViewPath::of_kino(scene, r, o.step, &line)?;
        crate::render::write_html(scene, &view, path)?;
    }
    Ok(r.solved)
}

/// The scene, every tree edge as the trajectory it simulated, the solution and the robot.
fn draw<T>(scene: &Scene, r: &KinoResult<T>, caption: &str) -> Drawing {
    let model = &scene.kino.as_ref().expect("a kinodynamic scene").model;
    let (lo, hi) = match model {
        KinoModel::RapierHill => ([0.0, -0.5], [10.0, 4.0]),
        _ => scene.extent,
    };
    let mut d = scene_background(scene, lo, hi);
    if let KinoModel::RapierHill = model {
        let ground: Vec<[f64; 2]> = (0..=100)
            .map(|i| {
                let x = i as f64 * 0.1;
                [x, 1.0 + (x * std::f64::consts::PI / 5.0).cos()]
            })
            .collect();
        for w in ground.windows(2) {
            d.line(w[0], w[1], Style::stroke(Color(90, 90, 100, 255), 2.0));
        }
    }
    let t = &r.tree;
    let tree = Style::stroke(Color(120, 160, 220, 150), 0.7);
    // xy of the robot, and of the pushed box in the push-box scene.
    let bodies: &[usize] =
        if matches!(model, KinoModel::RapierPushBox | KinoModel::Rapier3PushBox) { &[0, 3] } else { &[0] };
    let mut drawn = 0;
    for i in 1..t.len() {
        if drawn > 60_000 {
            break;
        }
        let mut pts = vec![t.state(t.parents[i])];
        pts.extend(t.trajectories[i].chunks(t.dim));
        for &c in bodies.iter().take(1) {
            for w in pts.windows(2) {
                d.line([w[0][c], w[0][c + 1]], [w[1][c], w[1][c + 1]], tree);
                drawn += 1;
            }
        }
    }
    if r.solved {
        let every = (r.trajectory.len() / 24).max(1);
        if matches!(model, KinoModel::Ode { .. }) {
            for (i, q) in r.trajectory.iter().enumerate() {
                if i % every == 0 {
                    robot_outline(&mut d, scene, q, Style::stroke(Color(230, 140, 40, 200), 1.0));
                }
            }
        }
        for (j, &c) in bodies.iter().enumerate() {
            let color = if j == 0 { Color::RED } else { Color(150, 60, 200, 255) };
            for w in r.trajectory.windows(2) {
                d.line([w[0][c], w[0][c + 1]], [w[1][c], w[1][c + 1]], Style::stroke(color, 2.5));
            }
        }
    }
    let start = Style { fill: Some(Color(40, 170, 80, 200)), stroke: Some(Color::BLACK), width: 1.0 };
    let goal = Style { fill: Some(Color(200, 40, 40, 120)), stroke: Some(Color::BLACK), width: 1.0 };
    match model {
        KinoModel::Ode { .. } => {
            robot_outline(&mut d, scene, &scene.start, start);
            let c = [scene.goal[0], scene.goal[1]];
            d.circle(c, scene.goal_tolerance, goal);
        }
        KinoModel::RapierPushBox | KinoModel::Rapier3PushBox => {
            let s = &scene.start;
            d.circle([s[0], s[1]], 0.3, start);
            d.rect([s[3] - 0.4, s[4] - 0.4], [s[3] + 0.4, s[4] + 0.4], start);
            d.circle([scene.goal[3], scene.goal[4]], scene.goal_tolerance, goal);
        }
        KinoModel::RapierHill => {
            d.circle([scene.start[0], scene.start[1]], 0.3, start);
            let x = scene.goal[0];
            d.rect([x - scene.goal_tolerance, -0.5], [x + scene.goal_tolerance, 4.0], goal);
        }
    }
    d.text([lo[0], hi[1]], caption);
    d
}
