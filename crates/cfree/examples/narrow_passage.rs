//! A planner on the lecture's narrow-passage scene, 20 seeds: prints the median time,
//! vertices, checks and path length, and how many runs solved it.
//! `cargo run --release -p cfree --example narrow_passage [PLANNER] [TIME_LIMIT_S] [REPS]`
//! (REPS > 1 runs each seed that many times and keeps its fastest, for A/B timing on a noisy machine;
//! SEEDS, SEED0, TIMES and VALIDATION are read from the environment, see below.)
//! (RRT* and PRM* run for the whole time limit, as OMPL's do.)
//! The scene is the shipped `scenes/narrow_passage.toml`; the planners run over its SE(2)
//! space itself (monomorphised, as a program that knows its space would).
use cfree::plan::{plan, plan_with_clearance, PlanOptions, PlannerKind, Problem, Validation};
use cfree::scene::Scene;
use cfree::space::AnySpace;

fn main() {
    // SCENE=FILE: another SE(2) scene (default the shipped narrow passage).
    let scene = Scene::load(std::env::var("SCENE").unwrap_or_else(|_| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/narrow_passage.toml").to_string()
    }))
    .unwrap();
    let AnySpace::Se2(space) = scene.space.clone() else { panic!("the narrow passage is an SE(2) scene") };
    let problem = Problem::new(space, &scene.start, &scene.goal);
    let planner = std::env::args().nth(1).unwrap_or_else(|| "rrtconnect".into());
    let kind: PlannerKind = planner.parse().unwrap();
    let limit: f64 = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(10.0);
    let (mut ms, mut verts, mut checks, mut lens) = (vec![], vec![], vec![], vec![]);
    let (mut iters, mut queries) = (vec![], vec![]);
    let reps: usize = std::env::args().nth(3).and_then(|s| s.parse().ok()).unwrap_or(1).max(1);
    let mut solved = 0;
    // SEEDS (default 20) widens the sample when comparing two builds' iteration counts.
    let seeds: u64 = std::env::var("SEEDS").ok().and_then(|s| s.parse().ok()).unwrap_or(20);
    // SEED0 (0): the first seed; TIMES=FILE appends each seed's time in ms, a line each (for
    // bench/plan/run.sh's interleaved runs).
    let seed0: u64 = std::env::var("SEED0").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    let mut times = std::env::var("TIMES").ok().map(|f| {
        std::fs::OpenOptions::new().create(true).append(true).open(&f).expect("TIMES names a writable file")
    });
    // PATHS=FILE appends each solved seed's path, a line each ("x,y,θ x,y,θ ..."), for
    // bench/plan/penetrations.py.
    let mut paths = std::env::var("PATHS").ok().map(|f| {
        std::fs::OpenOptions::new().create(true).append(true).open(&f).expect("PATHS names a writable file")
    });
    // VALIDATION=certified|discrete (default discrete, OMPL's, as this example always ran).
    let validation: Validation =
        std::env::var("VALIDATION").ok().map(|s| s.parse().unwrap()).unwrap_or(Validation::Discrete);
    for seed in seed0..seed0 + seeds {
        let opts = PlanOptions {
            validation,
            planner: kind,
            seed,
            time_limit: limit,
            // SIMPLIFY=1: shortcut the path (the timed plan includes it).
            simplify: std::env::var("SIMPLIFY").is_ok_and(|v| v == "1"),
            max_iterations: usize::MAX,
            // RANGE=x: the planners' range (default 0: 0.2 of the space's extent).
            range: std::env::var("RANGE").ok().and_then(|s| s.parse().ok()).unwrap_or(0.0),
            ..Default::default()
        };
        let mut best = f64::INFINITY;
        let mut sol = None;
        for _ in 0..reps {
            let t = std::time::Instant::now();
            sol = Some(match validation {
                Validation::Discrete => plan(&problem, |q| scene.is_valid(q), &opts).unwrap(),
                Validation::Certified => {
                    plan_with_clearance(&problem, |q| scene.is_valid(q), scene.clearance_query(), &opts)
                        .unwrap()
                }
            });
            best = best.min(t.elapsed().as_secs_f64() * 1e3);
        }
        let sol = sol.unwrap();
        if let Some(f) = times.as_mut() {
            use std::io::Write;
            writeln!(f, "{best}").expect("TIMES is writable");
        }
        if let (Some(f), true) = (paths.as_mut(), sol.solved) {
            use std::io::Write;
            let line: Vec<String> =
                sol.states().iter().map(|q| format!("{:?},{:?},{:?}", q[0], q[1], q[2])).collect();
            writeln!(f, "{}", line.join(" ")).expect("PATHS is writable");
        }
        ms.push(best);
        verts.push(sol.vertices as f64);
        checks.push(sol.checks as f64);
        iters.push(sol.iterations as f64);
        queries.push(sol.nn_queries as f64);
        if sol.solved {
            solved += 1;
            lens.push(sol.length);
        }
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    println!(
        "cfree {planner}, {}, {seeds} seeds: median {:.2} ms, {:.0} vertices, {:.0} checks, {:.0} iterations, {:.0} nearest queries, length {:.3} ({solved}/{seeds} solved)",
        scene.name,
        med(&mut ms),
        med(&mut verts),
        med(&mut checks),
        med(&mut iters),
        med(&mut queries),
        med(&mut lens)
    );
}
