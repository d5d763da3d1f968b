//! Every planner on the lecture's narrow-passage scene and on small R² problems with known
//! optima: solved, every returned segment valid under an independent re-check, start and
//! goal kept, same seed → same path, unsolvable problems reported as such, roadmap reuse,
//! goal regions, Dubins, asymptotic optimality of RRT* / PRM*, and bad input named.

use super::*;
use crate::local::{DubinsSpace, Known, MotionValidator, ReedsSheppSpace};
use crate::space::{Metric, RealVector, Space};

/// The lecture's narrow passage, as shipped (the one definition of the scene).
fn narrow_passage() -> crate::scene::Scene {
    crate::scene::Scene::load(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/narrow_passage.toml"))
        .unwrap()
}

/// Whether the planner runs to its limit (an optimising planner: fewer iterations in tests).
fn optimizing(planner: &str) -> bool {
    planner.parse::<PlannerKind>().is_ok_and(|k| k.optimizes())
}

fn opts(planner: &str, seed: u64) -> PlanOptions {
    PlanOptions { planner: planner.parse().unwrap(), seed, ..Default::default() }
}

/// Independent re-check of a path at the planner's resolution; ends as asked.
fn assert_valid_path<S: Space + Clone>(
    space: &S,
    r: &PlanResult,
    start: &[f64],
    goal: &[f64],
    tol: f64,
    ok: impl Fn(&[f64]) -> bool,
) {
    assert!(r.solved, "{} not solved", r.planner);
    let path = r.states();
    assert_eq!(path[0], start);
    assert!(space.distance(path[path.len() - 1], goal) <= tol, "{}: ends at {:?}", r.planner, path.last());
    let v = MotionValidator::new(space.clone(), 0.01).unwrap();
    let mut f = |q: &[f64]| ok(q);
    for w in path.windows(2) {
        assert!(v.check(w[0], w[1], &mut f), "{}: segment {:?} → {:?} collides", r.planner, w[0], w[1]);
    }
    let len: f64 = path.windows(2).map(|w| space.distance(w[0], w[1])).sum();
    assert!((len - r.length).abs() <= 1e-9 * (1.0 + len));
    assert!(r.checks > 0 && r.vertices >= 2);
}

/// The path crosses x = 0.5 inside the gap (y ∈ [0.745, 0.855]).
fn crosses_in_gap(r: &PlanResult) -> bool {
    let path = r.states();
    let ys: Vec<f64> = path
        .windows(2)
        .filter(|w| (w[0][0] - 0.5) * (w[1][0] - 0.5) <= 0.0 && w[0][0] != w[1][0])
        .map(|w| w[0][1] + (w[1][1] - w[0][1]) * (0.5 - w[0][0]) / (w[1][0] - w[0][0]))
        .collect();
    !ys.is_empty() && ys.iter().all(|y| (0.745..=0.855).contains(y))
}

#[test]
fn every_first_solution_planner_solves_the_narrow_passage() {
    let scene = narrow_passage();
    let problem = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
    for (planner, nn) in [
        ("est", "kdtree"),
        ("rrtconnect", "kdtree"),
        ("rrt", "gnat"),
        ("prm", "kdtree"),
        ("lazyprm", "gnat"),
        ("rrtconnect", "linear"),
    ] {
        for seed in 0..2 {
            let mut o = PlanOptions { nn: nn.parse().unwrap(), simplify: seed == 1, ..opts(planner, seed) };
            if planner == "est" {
                // ~1.6·10⁵ iterations in the median, more than the default limit.
                (o.max_iterations, o.time_limit) = (5_000_000, 60.0);
            }
            let r = plan(&problem, |q| scene.is_valid(q), &o).unwrap();
            assert_valid_path(&scene.space, &r, &scene.start, &scene.goal, 0.0, |q| scene.is_valid(q));
            assert!(crosses_in_gap(&r), "{planner} seed {seed}");
            assert!(r.length <= r.raw_length + 1e-12);
            assert_eq!(r.nn, nn);
        }
    }
}

/// Every vertex a planner keeps (tree node, milestone) is valid, and the checker is never
/// asked about a state twice in a row for the same motion's known end: in particular the
/// goal tree of RRT-Connect validates its new states (its motions run new state → node).
/// Lazy PRM is included: its milestones are checked when sampled, only its edges are lazy.
#[test]
fn every_kept_vertex_is_valid() {
    let scene = narrow_passage();
    let problem = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
    for planner in ["rrtconnect", "rrt", "est", "prm", "lazyprm", "rrtstar", "prmstar", "kpiece", "bitrrt"] {
        let mut o = PlanOptions { max_iterations: 3_000, ..opts(planner, 3) };
        o.time_limit = 60.0;
        let r = plan(&problem, |q| scene.is_valid(q), &o).unwrap();
        let d = scene.space.dim();
        assert!(r.data.vertices.len() / d > 10, "{planner}");
        for q in r.data.vertices.chunks(d) {
            assert!(scene.is_valid(q), "{planner}: vertex {q:?} is in collision");
        }
    }
}

/// OMPL's density rejection keeps EST's tree sparse: a drawn state with n nodes within
/// range/3 survives with probability 1/n, so in open space most draws are rejected and the
/// tree is a small fraction of the iterations (without it every valid draw was a node).
#[test]
fn est_rejects_draws_in_dense_regions() {
    let space = RealVector::new(&[0.0, 0.0], &[1.0, 1.0], 2.0).unwrap();
    let problem = Problem::new(space.clone(), &[0.05, 0.05], &[0.95, 0.95]);
    let o = PlanOptions { max_iterations: 20_000, goal_bias: Some(0.0), ..opts("est", 3) };
    let r = plan(&problem, |_| true, &o).unwrap();
    assert!(!r.solved && r.iterations == 20_000, "EST with no goal bias cannot hit a point goal");
    // Nodes pack to ~1 per (range/3)-ball: a few hundred in the unit square, not 20,000.
    assert!(r.vertices > 30 && r.vertices < 2_000, "{} vertices for 20,000 draws", r.vertices);
    // Each edge is at most √2 · range long (each coordinate within ±range; range = 0.2 · √2).
    let d = r.data.vertices.chunks_exact(2).collect::<Vec<_>>();
    for &[a, b] in &r.data.edges {
        assert!(space.distance(d[a], d[b]) <= 0.2 * 2f64.sqrt() * (1.0 + 1e-9) * 2f64.sqrt());
    }
}

#[test]
fn same_seed_same_path_bit_for_bit_for_every_planner() {
    let scene = narrow_passage();
    let problem = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
    for planner in PLANNER_NAMES {
        let mut o = PlanOptions { simplify: true, ..opts(planner, 7) };
        if planner.ends_with("star") || planner == "est" || o.planner.optimizes() {
            o.max_iterations = 3000;
        }
        let run = |o: &PlanOptions| {
            let mut r = plan(&problem, |q| scene.is_valid(q), o).unwrap();
            r.time = 0.0;
            r.best_costs.iter_mut().for_each(|c| c.0 = 0.0);
            r
        };
        let a = run(&o);
        assert_eq!(a, run(&o), "{planner}");
        // The structure does not change the answer: all three are exact.
        let b = run(&PlanOptions { nn: NnKind::Gnat, ..o.clone() });
        assert_eq!((a.solved, &a.path), (b.solved, &b.path), "{planner} kdtree vs gnat");
        let c = run(&PlanOptions { seed: 8, ..o.clone() });
        assert!(!a.solved || a.path != c.path, "{planner}: seed 8 gave seed 7's path");
    }
}

fn square_obstacle(q: &[f64]) -> bool {
    !(0.4..=0.6).contains(&q[0]) || !(0.3..=0.7).contains(&q[1])
}

#[test]
fn optimal_planners_approach_the_shortest_path() {
    // Around a square [0.4, 0.6] × [0.3, 0.7] from (0.1, 0.5) to (0.9, 0.5): the optimum goes
    // over two corners, length 2·√(0.3² + 0.2²) + 0.2.
    let space = RealVector::unit_cube(2).unwrap();
    let problem = Problem::new(space.clone(), &[0.1, 0.5], &[0.9, 0.5]);
    let optimum = 2.0 * (0.3f64 * 0.3 + 0.2 * 0.2).sqrt() + 0.2;
    for planner in ["rrtstar", "prmstar"] {
        let short = plan(&problem, square_obstacle, &PlanOptions { max_iterations: 200, ..opts(planner, 3) })
            .unwrap();
        let long = plan(&problem, square_obstacle, &PlanOptions { max_iterations: 4000, ..opts(planner, 3) })
            .unwrap();
        assert_valid_path(&space, &long, &[0.1, 0.5], &[0.9, 0.5], 0.0, square_obstacle);
        assert!(long.length >= optimum - 0.01, "{planner}: {} below the optimum {optimum}", long.length);
        assert!(long.length < 1.03 * optimum, "{planner}: {} vs optimum {optimum}", long.length);
        assert!(
            !short.solved || long.length <= short.length + 1e-12,
            "{planner}: more iterations, longer path"
        );
    }
    // RRT's first solution is typically far from optimal; shortcutting brings it close.
    let rrt = plan(&problem, square_obstacle, &PlanOptions { range: 0.05, ..opts("rrt", 3) }).unwrap();
    let simp =
        plan(&problem, square_obstacle, &PlanOptions { range: 0.05, simplify: true, ..opts("rrt", 3) })
            .unwrap();
    assert!(rrt.length > 1.1 * optimum && simp.length < 1.1 * optimum, "{} → {}", rrt.length, simp.length);
    assert_eq!(rrt.raw_length, simp.raw_length);
}

#[test]
fn every_sampler_and_engine_drives_every_planner() {
    let space = RealVector::unit_cube(2).unwrap();
    let problem = Problem::new(space.clone(), &[0.1, 0.5], &[0.9, 0.5]);
    // The plain sequences solve every pairing. Scrambled ones are randomised per seed, and
    // a few pairings fail for some seeds (Hammersley's x sweep from a random start for RRT*
    // in 1,500 iterations): they must plan, give valid paths, and solve nearly all pairings.
    // (RRT-Connect's trees draw from streams of their own, so Halton's base-2 parity no
    // longer sends each tree's samples to one half: tests/scenes.rs.)
    let (mut scrambled, mut scrambled_solved) = (0, 0);
    for deterministic in [true, false] {
        for sampler in crate::sample::SAMPLER_NAMES {
            for rng in crate::sample::ENGINE_NAMES {
                for planner in PLANNER_NAMES {
                    let o = PlanOptions {
                        sampler: sampler.parse().unwrap(),
                        rng: rng.parse().unwrap(),
                        deterministic,
                        max_iterations: if optimizing(planner) { 1500 } else { 20_000 },
                        ..opts(planner, 1)
                    };
                    let r = plan(&problem, square_obstacle, &o).unwrap();
                    if deterministic {
                        assert!(r.solved, "{planner} with {sampler}/{rng}");
                    } else if sampler != "random" {
                        scrambled += 1;
                        scrambled_solved += r.solved as usize;
                    }
                    if r.solved {
                        assert_valid_path(&space, &r, &[0.1, 0.5], &[0.9, 0.5], 0.0, square_obstacle);
                    }
                }
            }
        }
    }
    assert!(scrambled_solved * 10 >= scrambled * 9, "scrambled: {scrambled_solved}/{scrambled} solved");
}

#[test]
fn unsolvable_problems_are_not_solved() {
    let space = RealVector::unit_cube(2).unwrap();
    let problem = Problem::new(space, &[0.1, 0.5], &[0.9, 0.5]);
    let wall = |q: &[f64]| (q[0] - 0.5).abs() > 0.02;
    for planner in PLANNER_NAMES {
        let r = plan(&problem, wall, &PlanOptions { max_iterations: 1500, ..opts(planner, 2) }).unwrap();
        assert!(!r.solved && r.path.is_empty() && r.length.is_infinite(), "{planner}");
        assert!(r.iterations == 1500 && r.vertices > 1, "{planner}: {} iterations", r.iterations);
    }
    // A time limit stops a run that would otherwise go on.
    let t = std::time::Instant::now();
    let r = plan(
        &Problem::new(RealVector::unit_cube(2).unwrap(), &[0.1, 0.5], &[0.9, 0.5]),
        wall,
        &PlanOptions { time_limit: 0.05, max_iterations: usize::MAX, ..opts("rrt", 2) },
    )
    .unwrap();
    assert!(!r.solved && r.iterations < usize::MAX && t.elapsed().as_secs_f64() < 5.0);
}

/// A stop hook ends every planner at the poll that asks, whatever the limits: the
/// iteration count is that of the poll (polls come every STOP_POLL_ITERATIONS).
#[test]
fn a_stop_hook_ends_planning_at_its_poll() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Arc;
    let space = RealVector::unit_cube(2).unwrap();
    let problem = Problem::new(space, &[0.1, 0.5], &[0.9, 0.5]);
    let wall = |q: &[f64]| (q[0] - 0.5).abs() > 0.02;
    for planner in PLANNER_NAMES {
        let polls = Arc::new(AtomicUsize::new(0));
        let p = polls.clone();
        let stop = StopHook::new(move || p.fetch_add(1, Ordering::Relaxed) + 1 >= 3);
        let o = PlanOptions {
            max_iterations: usize::MAX,
            time_limit: f64::INFINITY,
            stop: Some(stop),
            ..opts(planner, 2)
        };
        let r = plan(&problem, wall, &o).unwrap();
        assert!(!r.solved, "{planner}");
        assert_eq!(polls.load(Ordering::Relaxed), 3, "{planner}");
        assert_eq!(r.iterations, 2 * STOP_POLL_ITERATIONS, "{planner}");
    }
}

#[test]
fn goal_regions_are_reached() {
    let space = RealVector::unit_cube(2).unwrap();
    let mut problem = Problem::new(space.clone(), &[0.1, 0.5], &[0.9, 0.5]);
    problem.goal_tolerance = 0.05;
    for planner in ["rrt", "est", "prm", "rrtstar"] {
        let o = PlanOptions {
            goal_bias: Some(0.0),
            max_iterations: if planner == "rrtstar" { 1000 } else { 50_000 },
            ..opts(planner, 4)
        };
        let r = plan(&problem, square_obstacle, &o).unwrap();
        assert_valid_path(&space, &r, &[0.1, 0.5], &[0.9, 0.5], 0.05, square_obstacle);
    }
}

#[test]
fn roadmaps_are_reused_across_queries() {
    let scene = narrow_passage();
    for planner in ["prm", "lazyprm"] {
        let o = opts(planner, 5);
        let mut rm = Roadmap::new(scene.space.clone(), &o).unwrap();
        let p1 = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
        let r1 = rm.solve(&p1, |q| scene.is_valid(q), &o).unwrap();
        let after_first = rm.len();
        let p2 = Problem::new(scene.space.clone(), &[0.2, 0.2, 1.0], &[0.8, 0.9, -2.0]);
        let r2 = rm.solve(&p2, |q| scene.is_valid(q), &o).unwrap();
        assert_valid_path(&scene.space, &r1, &scene.start, &scene.goal, 0.0, |q| scene.is_valid(q));
        assert_valid_path(&scene.space, &r2, &[0.2, 0.2, 1.0], &[0.8, 0.9, -2.0], 0.0, |q| scene.is_valid(q));
        // The second query across the wall needs far fewer new samples than the first.
        assert!(r2.iterations * 4 < r1.iterations, "{planner}: {} then {}", r1.iterations, r2.iterations);
        assert!(rm.len() >= after_first + 2 && rm.data().vertices.len() == 3 * rm.len());
    }
}

#[test]
fn roadmaps_certify_with_a_clearance_and_refuse_certified_without_one() {
    let scene = narrow_passage();
    let o = PlanOptions { validation: Validation::Certified, ..opts("prm", 5) };
    let mut rm = Roadmap::new(scene.space.clone(), &o).unwrap();
    let p = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
    let e = rm.solve(&p, |q| scene.is_valid(q), &o).unwrap_err().to_string();
    assert!(e.contains("validation"), "{e}");
    let r = rm.solve_with_clearance(&p, |q| scene.is_valid(q), scene.clearance_query(), &o).unwrap();
    assert!(r.solved && r.validation == Validation::Certified);
    // Every returned motion passes a certified re-check made here.
    let v = crate::local::CertifiedValidator::new(scene.space.clone());
    let mut c = scene.clearance_query();
    for w in r.states().windows(2) {
        assert!(v.check_known(w[0], w[1], Known::Both, &mut c));
    }
    let d =
        rm.solve(&p, |q| scene.is_valid(q), &PlanOptions { validation: Validation::Discrete, ..o.clone() });
    assert_eq!(d.unwrap().validation, Validation::Discrete);
}

#[test]
fn car_spaces_plan_with_their_own_paths() {
    // A forward-only car around a block, then one that may reverse.
    let block = |q: &[f64]| !((1.5..=2.5).contains(&q[0]) && (0.0..=2.5).contains(&q[1]));
    let d = DubinsSpace::new(0.3, &[0.0, 0.0], &[4.0, 4.0]).unwrap();
    let rs = ReedsSheppSpace::new(0.3, &[0.0, 0.0], &[4.0, 4.0]).unwrap();
    let (a, b) = ([0.5, 0.5, 0.0], [3.5, 0.5, std::f64::consts::PI]);
    for planner in ["rrt", "rrtconnect", "prm"] {
        let o = PlanOptions { nn: NnKind::Gnat, ..opts(planner, 6) };
        let r = plan(&Problem::new(d.clone(), &a, &b), block, &o).unwrap();
        assert_valid_path(&d, &r, &a, &b, 0.0, block);
        assert_eq!(r.nn, "linear", "Dubins is not symmetric: the scan replaces GNAT");
        let r = plan(&Problem::new(rs.clone(), &a, &b), block, &o).unwrap();
        assert_valid_path(&rs, &r, &a, &b, 0.0, block);
        assert_eq!(r.nn, "gnat");
    }
}

#[test]
fn bad_input_is_named() {
    let space = RealVector::unit_cube(2).unwrap();
    let p = Problem::new(space.clone(), &[0.1, 0.1], &[0.9, 0.9]);
    let err = |p: &Problem<RealVector>, o: PlanOptions| {
        plan(p, |q: &[f64]| q[0] < 0.95, &o).unwrap_err().to_string()
    };
    // Unknown names are refused where they are parsed, naming the name.
    assert!("rrg".parse::<PlannerKind>().unwrap_err().to_string().contains("rrg"));
    assert!("octree".parse::<NnKind>().unwrap_err().to_string().contains("octree"));
    assert!("grid".parse::<SamplerKind>().unwrap_err().to_string().contains("grid"));
    assert!("rand48".parse::<EngineKind>().unwrap_err().to_string().contains("rand48"));
    assert!(err(&p, PlanOptions { range: f64::NAN, ..opts("rrt", 0) }).contains("range"));
    assert!(err(&p, PlanOptions { goal_bias: Some(1.5), ..opts("rrt", 0) }).contains("goal bias"));
    assert!(err(&p, PlanOptions { time_limit: 0.0, ..opts("rrt", 0) }).contains("time limit"));
    assert!(err(&p, PlanOptions { resolution: 0.0, ..opts("rrt", 0) }).contains("resolution"));
    assert!(err(&p, PlanOptions { max_iterations: 0, ..opts("rrt", 0) }).contains("iterations"));
    // Parameters no plan can use (issue #22): a motion of > 1e7 states, a step that cannot move.
    assert!(err(&p, PlanOptions { resolution: 1e-9, ..opts("rrt", 0) }).contains("resolution"));
    assert!(err(&p, PlanOptions { range: 1e-300, ..opts("rrtconnect", 0) }).contains("range"));
    assert!(plan(
        &p,
        |q: &[f64]| q[0] < 0.95,
        &PlanOptions { resolution: 1e-7, max_iterations: 1, ..opts("rrt", 0) }
    )
    .is_ok());
    let nan = Problem::new(space.clone(), &[0.1, f64::NAN], &[0.9, 0.9]);
    let e = err(&nan, opts("rrt", 0));
    assert!(e.contains("start") && e.contains("NaN"), "{e}");
    let short = Problem::new(space.clone(), &[0.1], &[0.9, 0.9]);
    assert!(err(&short, opts("rrt", 0)).contains("start"));
    let blocked_goal = Problem::new(space.clone(), &[0.1, 0.1], &[0.99, 0.9]);
    let e = err(&blocked_goal, opts("prm", 0));
    assert!(e.contains("goal") && e.contains("collision"), "{e}");
    let mut tol = Problem::new(space, &[0.1, 0.1], &[0.9, 0.9]);
    tol.goal_tolerance = -1.0;
    assert!(err(&tol, opts("rrt", 0)).contains("goal tolerance"));
    assert!(Roadmap::new(RealVector::unit_cube(2).unwrap(), &opts("rrt", 0)).is_err());
}

#[test]
fn free_space_and_trivial_queries() {
    let space = RealVector::unit_cube(2).unwrap();
    let p = Problem::new(space.clone(), &[0.1, 0.1], &[0.9, 0.9]);
    for planner in PLANNER_NAMES {
        let o = PlanOptions { simplify: true, max_iterations: 500, ..opts(planner, 9) };
        let r = plan(&p, |_| true, &o).unwrap();
        assert!(r.solved, "{planner}");
        // Simplified in free space: the straight line.
        assert_eq!(r.states().len(), 2, "{planner}: {:?}", r.states());
        assert!((r.length - space.distance(&[0.1, 0.1], &[0.9, 0.9])).abs() < 1e-12);
    }
    let same = Problem::new(space.clone(), &[0.3, 0.3], &[0.3, 0.3]);
    for planner in PLANNER_NAMES {
        let r = plan(&same, |_| true, &PlanOptions { max_iterations: 50, ..opts(planner, 9) }).unwrap();
        assert!(r.solved && r.length == 0.0, "{planner}");
    }
}

#[test]
fn a_batch_checker_takes_the_same_decisions() {
    // Same validity answers per motion, so the same path bit for bit; a batch counts every
    // state of a motion (no early exit), and is called once per motion.
    let scene = narrow_passage();
    let problem = Problem::new(scene.space.clone(), &scene.start, &scene.goal);
    for planner in ["rrtconnect", "rrt", "prm", "lazyprm", "rrtstar", "kpiece", "bitrrt"] {
        // KPIECE1 walks its motions state by state (OMPL's `checkMotion` with a last valid
        // state) and keeps a walked prefix unchecked, so only the final re-check of a path
        // batches: it runs until it solves.
        let cap = if planner == "kpiece" { 200_000 } else { 4000 };
        let o = PlanOptions { simplify: true, max_iterations: cap, ..opts(planner, 3) };
        let one = plan(&problem, |q| scene.is_valid(q), &o).unwrap();
        let mut calls = 0u64;
        let batched = plan_batched(
            &problem,
            |q| scene.is_valid(q),
            |states: &[f64], out: &mut [bool]| {
                calls += 1;
                assert_eq!(states.len(), out.len() * 3);
                for (v, q) in out.iter_mut().zip(states.chunks_exact(3)) {
                    *v = scene.is_valid(q);
                }
            },
            &o,
        )
        .unwrap();
        assert_eq!(one.path, batched.path, "{planner}");
        assert_eq!((one.solved, one.vertices), (batched.solved, batched.vertices), "{planner}");
        assert!(batched.checks >= one.checks, "{planner}");
        assert!(calls > 0, "{planner}");
    }
}

/// `simplify` runs inside the time limit (issue #28): with a checker slow enough that
/// simplifying the path would take seconds, an optimising planner (which leaves
/// `SIMPLIFY_TIME_SHARE` of the limit to the simplifier) and a first-solution one both
/// return within the limit plus a loaded machine's allowance, with a valid path no longer
/// than the raw one.
#[test]
fn simplification_holds_the_time_limit() {
    const LOADED_ALLOWANCE: f64 = 1.0;
    let space = RealVector::unit_cube(2).unwrap();
    let problem = Problem::new(space, &[0.05, 0.05], &[0.95, 0.95]);
    let slow_free = |q: &[f64]| {
        // ~2 µs a check: a 1e-4 resolution makes each long motion ~10^4 checks.
        let mut x = q[0];
        for _ in 0..400 {
            x = std::hint::black_box(x.mul_add(1.000_000_1, 1e-12));
        }
        x.is_finite() && !(q[0] > 0.45 && q[0] < 0.55 && q[1] > 0.3 && q[1] < 0.7)
    };
    for planner in ["rrtstar", "rrtconnect"] {
        // Long enough that a machine loaded 4× still solves this easy problem (0.5 s did not).
        let limit = 1.5;
        let o = PlanOptions {
            planner: planner.parse().unwrap(),
            time_limit: limit,
            max_iterations: usize::MAX,
            resolution: 1e-4,
            simplify: true,
            seed: 3,
            ..Default::default()
        };
        let t = std::time::Instant::now();
        let r = plan(&problem, slow_free, &o).unwrap();
        let elapsed = t.elapsed().as_secs_f64();
        assert!(elapsed <= limit + LOADED_ALLOWANCE, "{planner}: {elapsed} s for a {limit} s limit");
        assert!(r.solved, "{planner}: an easy problem in {limit} s");
        assert!(r.length <= r.raw_length + 1e-12, "{planner}: {} > {}", r.length, r.raw_length);
    }
}

/// Time limits are honoured inside long inner loops (issue #22): every planner, under
/// parameters that make one motion check or one connect take far longer than the limit,
/// returns within the limit plus 0.1 s (plus an allowance for a loaded machine), measured
/// around `plan`.
#[test]
fn every_planner_returns_within_its_time_limit_under_adversarial_parameters() {
    const MARGIN: f64 = 0.1;
    // A loaded CI machine may deschedule the thread; the bound a healthy run meets is MARGIN.
    const LOADED_ALLOWANCE: f64 = 0.9;
    let space = RealVector::unit_cube(2).unwrap();
    let problem = Problem::new(space, &[0.05, 0.5], &[0.95, 0.5]);
    // A wall with a slit too thin for any sample to find: unsolvable in practice.
    let wall = |q: &[f64]| !(q[0] > 0.49 && q[0] < 0.51 && (q[1] - 0.5).abs() > 1e-9);
    let adversarial = [
        // A 1e7-state motion check (the finest resolution allowed).
        PlanOptions { resolution: 1e-7, ..Default::default() },
        // A connect loop of ~1e11 steps.
        PlanOptions { range: 1e-11, ..Default::default() },
    ];
    for limit in [0.01, 0.1] {
        for planner in PLANNER_NAMES {
            for base in &adversarial {
                let o = PlanOptions {
                    planner: planner.parse().unwrap(),
                    time_limit: limit,
                    max_iterations: usize::MAX,
                    ..base.clone()
                };
                let t = std::time::Instant::now();
                let r = plan(&problem, wall, &o).unwrap();
                let elapsed = t.elapsed().as_secs_f64();
                assert!(
                    elapsed <= limit + MARGIN + LOADED_ALLOWANCE,
                    "{planner} (resolution {}, range {}): {elapsed} s for a {limit} s limit",
                    o.resolution,
                    o.range
                );
                assert!(!r.solved || r.path.len() >= 4, "{planner}: a reported path has its states");
            }
        }
    }
    // The straight motion start → goal runs along the slit (y = 0.5): valid, so RRT-Connect's
    // straight motion first is off here, for the connect loop to meet the limit.
    let o = PlanOptions {
        time_limit: 1.0,
        max_iterations: usize::MAX,
        range: 1e-11,
        rrtc: RrtConnectOptions { straight_first: Some(false), ..Default::default() },
        ..opts("rrtconnect", 1)
    };
    let t = std::time::Instant::now();
    let r = plan(&problem, wall, &o).unwrap();
    let elapsed = t.elapsed().as_secs_f64();
    assert!(elapsed <= 1.0 + MARGIN + LOADED_ALLOWANCE, "rrtconnect: {elapsed} s for a 1 s limit");
    assert!(!r.solved);
}

/// `max_vertices` bounds the roadmap (and trees), and the result says it stopped the run.
#[test]
fn max_vertices_bounds_every_planner_and_is_reported() {
    let space = RealVector::unit_cube(2).unwrap();
    let problem = Problem::new(space, &[0.05, 0.5], &[0.95, 0.5]);
    let wall = |q: &[f64]| !(q[0] > 0.49 && q[0] < 0.51);
    for planner in PLANNER_NAMES {
        let o = PlanOptions { max_vertices: 50, max_iterations: 100_000, ..opts(planner, 4) };
        let r = plan(&problem, wall, &o).unwrap();
        assert!(!r.solved && r.vertex_limit_reached, "{planner}");
        // RRT-Connect's connect loop may add the last few nodes of one connect.
        assert!(r.vertices <= 52, "{planner}: {} vertices", r.vertices);
        assert!(r.iterations < 100_000, "{planner}");
        let free = plan(&problem, wall, &PlanOptions { max_iterations: 200, ..opts(planner, 4) }).unwrap();
        assert!(!free.vertex_limit_reached, "{planner}");
    }
}

/// A goal tolerance is a goal region for every planner (issue #28: RRT-Connect and EST
/// ignored it): the path ends within it, and RRT-Connect stops when its start tree enters
/// it, even where the goal state itself lies behind a wall the region reaches across.
#[test]
fn every_planner_honours_a_goal_region() {
    let space = RealVector::unit_cube(2).unwrap();
    // A closed wall at x ∈ [0.7, 0.72]: the goal (0.9, 0.5) cannot be reached, but the region
    // of radius 0.25 around it reaches the start side (x ≥ 0.65), so every planner must
    // stop there.
    let wall = |q: &[f64]| !(0.7..=0.72).contains(&q[0]);
    let mut problem = Problem::new(space.clone(), &[0.1, 0.5], &[0.9, 0.5]);
    problem.goal_tolerance = 0.25;
    for planner in PLANNER_NAMES {
        for seed in 0..3 {
            let star = optimizing(planner);
            let o = PlanOptions { max_iterations: if star { 2000 } else { 50_000 }, ..opts(planner, seed) };
            let r = plan(&problem, wall, &o).unwrap();
            assert!(r.solved, "{planner} seed {seed}");
            let end = &r.path[r.path.len() - 2..];
            assert!(space.distance(end, &problem.goal) <= 0.25 + 1e-12, "{planner}: ends at {end:?}");
            assert!(end[0] < 0.7, "{planner} seed {seed}: crossed the wall to {end:?}");
        }
    }
}

/// A start or goal outside the bounds is an error naming it, as OMPL's "invalid start"
/// (issue #28: such a start came back solved, its path leaving the space).
#[test]
fn a_start_or_goal_outside_the_bounds_is_an_error() {
    let se2 = crate::space::Se2::new(&[-1.0, -1.0], &[1.0, 1.0]).unwrap();
    let free = |_: &[f64]| true;
    for (start, goal, what) in [
        ([1.5, 0.2, 0.0], [0.0, 0.0, 0.0], "start"),
        ([0.2, 0.2, 4.0], [0.0, 0.0, 0.0], "start"),
        ([0.0, 0.0, 0.0], [0.0, -1.01, 0.0], "goal"),
    ] {
        for planner in PLANNER_NAMES {
            let e = plan(&Problem::new(se2.clone(), &start, &goal), free, &opts(planner, 1)).unwrap_err();
            let msg = e.to_string();
            assert!(msg.contains(what) && msg.contains("outside the bounds"), "{planner}: {msg}");
        }
    }
    // On the bounds is inside.
    let r =
        plan(&Problem::new(se2, &[1.0, -1.0, std::f64::consts::PI], &[0.0, 0.0, 0.0]), free, &opts("rrt", 1));
    assert!(r.unwrap().solved);
}

/// A certified plan stopped by its stop hook or its clock still returns the path it found:
/// the final re-check runs whatever stopped the planner (a stopped run's re-check failed
/// every motion, an error "failed its final validity re-check", found by `cfree bench`'s
/// memory limit on PRM*).
#[test]
fn stopped_certified_plans_return_their_paths() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Arc;
    let scene = narrow_passage();
    let problem = scene.problem();
    for planner in ["prmstar", "rrtstar", "prm"] {
        // Stopped by the hook after 40 polls (10k iterations): PRM* and RRT* have a path by
        // then on this scene, PRM stops at its first solution.
        let polls = Arc::new(AtomicUsize::new(0));
        let p = polls.clone();
        let o = PlanOptions {
            validation: Validation::Certified,
            max_iterations: usize::MAX,
            time_limit: f64::INFINITY,
            simplify: true,
            stop: Some(StopHook::new(move || p.fetch_add(1, Ordering::Relaxed) + 1 >= 40)),
            ..opts(planner, 1)
        };
        let r = plan_with_clearance(&problem, |q| scene.is_valid(q), scene.clearance_query(), &o).unwrap();
        assert!(r.solved, "{planner}: stopped by the hook");
        // Stopped by the clock, polled inside certified checks too.
        let o = PlanOptions { stop: None, time_limit: 0.3, ..o };
        let r = plan_with_clearance(&problem, |q| scene.is_valid(q), scene.clearance_query(), &o).unwrap();
        assert_eq!(r.validation, Validation::Certified, "{planner}");
    }
}

/// Names as OMPL users write them (issue #28: `RRTstar` was refused).
#[test]
fn choices_parse_as_ompl_spells_them() {
    use crate::sample::{EngineKind, SamplerKind};
    for (name, kind) in [
        ("RRTConnect", PlannerKind::RrtConnect),
        ("rrt-connect", PlannerKind::RrtConnect),
        ("RRT_Connect", PlannerKind::RrtConnect),
        ("RRTstar", PlannerKind::RrtStar),
        ("RRT*", PlannerKind::RrtStar),
        ("PRM*", PlannerKind::PrmStar),
        ("LazyPRM", PlannerKind::LazyPrm),
        ("geometric_PRMstar", PlannerKind::PrmStar),
        (" EST ", PlannerKind::Est),
    ] {
        assert_eq!(name.parse::<PlannerKind>().unwrap(), kind, "{name}");
    }
    assert_eq!("xoshiro256++".parse::<EngineKind>().unwrap(), EngineKind::Xoshiro256pp);
    assert_eq!("MT19937".parse::<EngineKind>().unwrap(), EngineKind::Mt19937);
    assert_eq!("Halton".parse::<SamplerKind>().unwrap(), SamplerKind::Halton);
    assert_eq!("Certified".parse::<Validation>().unwrap(), Validation::Certified);
    // Unknown names still name what was asked and what is known.
    let e = "RRTx".parse::<PlannerKind>().unwrap_err().to_string();
    assert!(e.contains("RRTx") && e.contains("rrtconnect"), "{e}");
    assert!("geometric_".parse::<PlannerKind>().is_err());
    assert!("".parse::<PlannerKind>().is_err());
}
