//! MotionBenchMaker benchmark: every problem of one robot, planned with a cfree planner
//! (RRT-Connect by default) on the sphere model, every returned path re-checked at a fine
//! resolution.
//!
//! ```sh
//! cargo run --release -p cfree --example mbm -- --robot panda [--data ../shared/data/robots]
//!     [--planner rrtconnect] [--seed 0] [--time-limit S] [--simplify] [--csv out.csv] [--limit N] [--exact]
//!     [--state-cost] [--rrtc default|plain|all|straight,domain,balance,equal]
//! ```
//!
//! `--rrtc` sets RRT-Connect's optional mechanisms ([`RrtConnectOptions`]): `default` leaves
//! them to the library's rule, `plain` turns all off, `all` all on, a list turns on those
//! named and off the others.
//!
//! `--state-cost` also times, on each set's first problem, 80,000 random states checked
//! by [`Checker`] one at a time and by [`LaneChecker`] 8 at a time, and prints ns per state.
//!
//! States and motions are checked by [`LaneChecker`] (FK and sphere tests over 8 states of a
//! motion at once, f32 lanes confirmed in f64: the same answers as [`Checker`]), motions
//! through [`plan_chunked`] in chunks of [`LANES`] states; `--exact` plans with the scalar
//! f64 [`Checker`] one state at a time instead (the same paths, for comparison).
//!
//! The problems are read from `<data>/<robot>/problems.tar.bz2`, unpacked with `tar` into a
//! temporary folder. Settings follow VAMP 0.6.4's defaults (`vamp.constants`): motions checked
//! every 1/32 (L2, radians), RRT-Connect range 1.0 (Panda, Fetch) or 1.5 (UR5), no time limit,
//! 1,000,000 iterations. Planning time is the wall time of
//! `plan` (start/goal checks, planning, and the final re-check of every returned motion).

use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

use std::cell::RefCell;

use cfree::plan::{plan, plan_chunked, PlanOptions, PlannerKind, Problem, RrtConnectOptions};
use cfree::robot::{mbm, Checker, LaneChecker, Robot, LANES};
use cfree::space::{Metric, Space};

const SETS: [&str; 7] =
    ["table_pick", "table_under_pick", "box", "bookshelf_small", "bookshelf_tall", "bookshelf_thin", "cage"];

struct Args {
    robot: String,
    data: PathBuf,
    planner: PlannerKind,
    seed: u64,
    simplify: bool,
    csv: Option<PathBuf>,
    limit: usize,
    sets: Vec<String>,
    exact: bool,
    state_cost: bool,
    time_limit: f64,
    rrtc: RrtConnectOptions,
}

/// `--rrtc`'s value.
fn rrtc(v: &str) -> Result<RrtConnectOptions, String> {
    Ok(match v {
        "default" => RrtConnectOptions::default(),
        "plain" => RrtConnectOptions::PLAIN,
        "all" => RrtConnectOptions::ALL,
        list => {
            let mut o = RrtConnectOptions::PLAIN;
            for k in list.split(',') {
                match k {
                    "straight" => o.straight_first = Some(true),
                    "domain" => o.dynamic_domain = Some(true),
                    "balance" => o.balance = Some(true),
                    "equal" => o.equal_steps = Some(true),
                    _ => {
                        return Err(format!(
                            "--rrtc: unknown mechanism {k} (straight, domain, balance, equal)"
                        ))
                    }
                }
            }
            o
        }
    })
}

fn args() -> Result<Args, String> {
    let mut a = Args {
        robot: "panda".into(),
        data: PathBuf::from("../shared/data/robots"),
        planner: PlannerKind::RrtConnect,
        seed: 0,
        simplify: false,
        csv: None,
        limit: usize::MAX,
        sets: SETS.iter().map(|s| s.to_string()).collect(),
        exact: false,
        state_cost: false,
        time_limit: PlanOptions::default().time_limit,
        rrtc: RrtConnectOptions::default(),
    };
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let mut val = || it.next().ok_or(format!("{k} needs a value"));
        match k.as_str() {
            "--robot" => a.robot = val()?,
            "--data" => a.data = PathBuf::from(val()?),
            "--planner" => a.planner = val()?.parse().map_err(|e: cfree::Error| e.to_string())?,
            "--seed" => a.seed = val()?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--simplify" => a.simplify = true,
            "--exact" => a.exact = true,
            "--state-cost" => a.state_cost = true,
            "--csv" => a.csv = Some(PathBuf::from(val()?)),
            "--time-limit" => a.time_limit = val()?.parse().map_err(|e| format!("--time-limit: {e}"))?,
            "--rrtc" => a.rrtc = rrtc(&val()?)?,
            "--limit" => a.limit = val()?.parse().map_err(|e| format!("--limit: {e}"))?,
            "--sets" => a.sets = val()?.split(',').map(str::to_string).collect(),
            _ => return Err(format!("unknown argument {k}")),
        }
    }
    Ok(a)
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
}

/// How many motions of the path collide at some state every `step` (L2).
fn recheck(space: &impl Space, path: &[f64], d: usize, step: f64, checker: &mut LaneChecker) -> usize {
    let mut bad = 0;
    let mut states = Vec::new();
    let mut q = vec![0.0; d];
    for w in path.chunks_exact(d).collect::<Vec<_>>().windows(2) {
        let n = (space.distance(w[0], w[1]) / step).ceil().max(1.0) as usize;
        states.clear();
        for i in 0..=n {
            space.interpolate(w[0], w[1], i as f64 / n as f64, &mut q);
            states.extend_from_slice(&q);
        }
        bad += usize::from(!checker.all_valid(&states));
    }
    bad
}

/// The least time per state over chunks of 1,000 states (the least is the one the other
/// processes of a loaded machine did not interrupt).
fn least_per_state(qs: &[f64], d: usize, mut check: impl FnMut(&[f64]) -> usize) -> (f64, usize) {
    let (mut best, mut valid) = (f64::INFINITY, 0);
    for c in qs.chunks(1000 * d) {
        let t = Instant::now();
        valid += check(c);
        best = best.min(t.elapsed().as_secs_f64() / (c.len() / d) as f64);
    }
    (best * 1e9, valid)
}

/// Prints ns per state (the least over chunks of 1,000) for the f64 checker and the lanes,
/// on random states and on free states only.
fn state_cost(robot: &Robot, env: &cfree::robot::Environment, set: &str) {
    let d = robot.group.dim();
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    let mut qs = Vec::with_capacity(80_000 * d);
    for _ in 0..80_000 {
        for k in 0..d {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let u = (x >> 11) as f64 / (1u64 << 53) as f64;
            let (lo, hi) = (robot.group.lower[k].max(-3.2), robot.group.upper[k].min(3.2));
            qs.push(lo + u * (hi - lo));
        }
    }
    let mut exact = Checker::new(robot, env);
    let mut lanes = LaneChecker::new(robot, env);
    let mut out = vec![false; 1000];
    let (te, valid) = least_per_state(&qs, d, |c| c.chunks_exact(d).filter(|q| exact.is_valid(q)).count());
    let (tl, valid_l) = least_per_state(&qs, d, |c| {
        let o = &mut out[..c.len() / d];
        lanes.check_rows(c, o);
        o.iter().filter(|&&v| v).count()
    });
    let free: Vec<f64> =
        qs.chunks_exact(d).filter(|q| exact.is_valid(q)).flat_map(|q| q.iter().copied()).collect();
    let (tfe, _) = least_per_state(&free, d, |c| c.chunks_exact(d).filter(|q| exact.is_valid(q)).count());
    // 8 at a time, as a motion's states (no early exit: every test runs).
    let (tf, _) = least_per_state(&free, d, |c| c.chunks(8 * d).filter(|c| lanes.all_valid(c)).count());
    println!(
        "state cost {set}: random states f64 {te:.0} ns, lanes {tl:.0} ns; free states f64 {tfe:.0} ns, lanes {tf:.0} ns ({valid} valid of 80000, same answers {}, avx2 {})",
        valid == valid_l,
        lanes.uses_avx2()
    );
}

fn main() {
    let a = match args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("mbm: {e}");
            std::process::exit(2)
        }
    };
    let dir = a.data.join(&a.robot);
    let archive = dir.join("problems.tar.bz2");
    if !archive.exists() {
        eprintln!("mbm: {} not found (give --data)", archive.display());
        std::process::exit(2)
    }
    let tmp = std::env::temp_dir().join(format!("cfree-mbm-{}-{}", a.robot, std::process::id()));
    std::fs::create_dir_all(&tmp).expect("temporary folder");
    let st = Command::new("tar").arg("xjf").arg(&archive).arg("-C").arg(&tmp).status();
    if !st.is_ok_and(|s| s.success()) {
        eprintln!("mbm: could not unpack {} with tar", archive.display());
        std::process::exit(2)
    }
    let urdf = dir.join(format!("{}.urdf", a.robot));
    let srdf = dir.join(format!("{}.srdf", a.robot));
    let spheres = dir.join(format!("{}_spherized.urdf", a.robot));
    let group = match a.robot.as_str() {
        "panda" => "panda_arm",
        "ur5" => "manipulator",
        "fetch" => "arm_with_torso",
        _ => "",
    };
    let base =
        match Robot::from_urdf(&urdf, Some(&srdf), (!group.is_empty()).then_some(group), Some(&spheres)) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("mbm: {e}");
                std::process::exit(1)
            }
        };
    let range = if a.robot == "ur5" { 1.5 } else { 1.0 };
    let mut csv = String::from(
        "set,index,valid,solved,time_s,iterations,checks,waypoints,length,bad_motions,vertices\n",
    );
    let (mut times, mut total, mut valid, mut solved, mut bad_paths) = (Vec::new(), 0, 0, 0, 0);
    let mut load_time = 0.0;
    let (mut lane_batches, mut confirmed) = (0u64, 0u64);
    let t_all = Instant::now();
    for set in &a.sets {
        for i in 1..=100usize.min(a.limit) {
            let folder = tmp.join("problems").join(format!("{set}_{}", a.robot));
            let t0 = Instant::now();
            let env = mbm::load_scene(folder.join(format!("scene{i:04}.yaml")));
            let mut robot = base.clone();
            let req = mbm::load_request(folder.join(format!("request{i:04}.yaml")), &mut robot);
            load_time += t0.elapsed().as_secs_f64();
            let (env, req) = match (env, req) {
                (Ok(e), Ok(r)) => (e, r),
                (Err(e), _) | (_, Err(e)) => {
                    eprintln!("mbm: {set} {i}: {e}");
                    std::process::exit(1)
                }
            };
            total += 1;
            let space = robot.group.space().expect("joint limits make a space");
            let mut checker = LaneChecker::new(&robot, &env);
            let ok = checker.is_valid(&req.start) && checker.is_valid(&req.goal);
            if !ok {
                csv.push_str(&format!("{set},{i},0,0,,,,,,,\n"));
                continue;
            }
            valid += 1;
            if a.state_cost && i == 1 {
                state_cost(&robot, &env, set);
            }
            let opts = PlanOptions {
                planner: a.planner,
                seed: a.seed,
                range,
                max_step: 1.0 / 32.0,
                max_iterations: 1_000_000,
                time_limit: a.time_limit,
                simplify: a.simplify,
                rrtc: a.rrtc,
                ..PlanOptions::default()
            };
            let problem = Problem::new(space.clone(), &req.start, &req.goal);
            let t = Instant::now();
            let mut counts = (0, 0);
            let res = if a.exact {
                let mut c = Checker::new(&robot, &env);
                plan(&problem, |q: &[f64]| c.is_valid(q), &opts)
            } else {
                let c = RefCell::new(LaneChecker::new(&robot, &env));
                let res = plan_chunked(
                    &problem,
                    |q: &[f64]| c.borrow_mut().is_valid(q),
                    |s: &[f64], o: &mut [bool]| c.borrow_mut().motion_rows(s, o),
                    LANES,
                    &opts,
                );
                counts = c.borrow().counts();
                res
            };
            lane_batches += counts.0;
            confirmed += counts.1;
            let dt = t.elapsed().as_secs_f64();
            match res {
                Ok(r) if r.solved => {
                    solved += 1;
                    times.push(dt);
                    let bad = recheck(&space, &r.path, space.dim(), 1.0 / 1024.0, &mut checker);
                    bad_paths += usize::from(bad > 0);
                    csv.push_str(&format!(
                        "{set},{i},1,1,{dt:.9},{},{},{},{:.6},{bad},{}\n",
                        r.iterations,
                        r.checks,
                        r.path.len() / space.dim(),
                        r.length,
                        r.vertices
                    ));
                }
                Ok(r) => csv.push_str(&format!(
                    "{set},{i},1,0,{dt:.9},{},{},,,,{}\n",
                    r.iterations, r.checks, r.vertices
                )),
                Err(e) => {
                    eprintln!("mbm: {set} {i}: {e}");
                    csv.push_str(&format!("{set},{i},1,0,,,,,,,\n"));
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    times.sort_by(f64::total_cmp);
    let mean = times.iter().sum::<f64>() / times.len().max(1) as f64;
    println!(
        "cfree {} {} (sphere model, {}, seed {}{}, rrtc {:?}): valid {valid} / solved {solved} / total {total}",
        a.robot,
        a.planner.name(),
        if a.exact { "f64 scalar checks" } else { "f32x8 lane checks" },
        a.seed,
        if a.simplify { ", simplified" } else { "" },
        a.rrtc
    );
    println!(
        "planning time: median {:.1} us, mean {:.1} us, p95 {:.1} us, max {:.1} us",
        percentile(&times, 0.5) * 1e6,
        mean * 1e6,
        percentile(&times, 0.95) * 1e6,
        times.last().copied().unwrap_or(f64::NAN) * 1e6
    );
    println!(
        "paths with a motion in collision at 1/1024 rad: {bad_paths} of {solved}; loading {:.3} s, all {:.3} s",
        load_time,
        t_all.elapsed().as_secs_f64()
    );
    if !a.exact {
        println!("lane batches {lane_batches}, states confirmed in f64 {confirmed}");
    }
    if let Some(p) = a.csv {
        if let Err(e) = std::fs::write(&p, csv) {
            eprintln!("mbm: cannot write {}: {e}", p.display());
        }
    }
}
