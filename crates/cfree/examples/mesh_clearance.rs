//! The clearance queries certified validation makes on a mesh scene, recorded and timed:
//! plans the scene (RRT-Connect, certified, a few seeds) recording every
//! `(state, enough)` the validator asks, then times `Scene::clearance` on them with the
//! `enough` asked and with `enough = ∞` (the exact distance), and writes the meshes and the
//! poses as JSON for `bench/collide/mesh_vs_coal.py`, which asks coal and python-fcl the
//! same distances. Cost: the plans (up to `seeds × time` seconds) and the timed queries.
//!
//! Run: `cargo run --release -p cfree --example mesh_clearance -- PROBLEM.cfg OUT.json [seeds] [time] [max_queries]`

use cfree::collide::{Pose, Shape};
use cfree::local::Clearance;
use cfree::plan::{plan_with_clearance, PlanOptions, Validation};
use cfree::scene::Scene;
use std::fmt::Write as _;
use std::time::Instant;

struct Recorder<'s, C> {
    inner: C,
    scene: &'s Scene,
    out: &'s mut Vec<(Vec<f64>, f64)>,
}

impl<C: Clearance> Clearance for Recorder<'_, C> {
    fn clearance(&mut self, q: &[f64], enough: f64) -> f64 {
        // Only free states ask for a distance (the scene answers 0 for the others after its
        // validity check).
        if self.scene.is_valid(q) {
            self.out.push((q.to_vec(), enough));
        }
        self.inner.clearance(q, enough)
    }
    fn motion_bound(&self, a: &[f64], b: &[f64]) -> f64 {
        self.inner.motion_bound(a, b)
    }
}

fn mesh_json(s: &Shape, pose: &Pose, out: &mut String) {
    let Shape::Mesh(m) = s else { panic!("a mesh scene has mesh shapes only, found {}", s.name()) };
    let v: Vec<String> = m.vertices().iter().map(|p| format!("[{},{},{}]", p.x, p.y, p.z)).collect();
    let t: Vec<String> = m.triangles().iter().map(|t| format!("[{},{},{}]", t[0], t[1], t[2])).collect();
    write!(
        out,
        "{{\"vertices\":[{}],\"triangles\":[{}],\"pose\":{}}}",
        v.join(","),
        t.join(","),
        pose_json(pose)
    )
    .unwrap();
}

fn pose_json(p: &Pose) -> String {
    let (q, t) = (p.rotation, p.translation);
    format!("[{},{},{},{},{},{},{}]", t.x, t.y, t.z, q.x, q.y, q.z, q.w)
}

fn main() -> cfree::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: mesh_clearance PROBLEM.cfg OUT.json [seeds=3] [time=5] [max_queries=4000]");
        std::process::exit(2);
    }
    let num = |i: usize, d: f64| args.get(i).map_or(d, |s| s.parse().expect("a number"));
    let (seeds, time, max_q) = (num(3, 3.0) as u64, num(4, 5.0), num(5, 4000.0) as usize);
    let scene = Scene::load(&args[1])?;
    let mut queries = Vec::new();
    for seed in 1..=seeds {
        let opts = PlanOptions {
            seed,
            time_limit: time,
            simplify: false,
            validation: Validation::Certified,
            ..scene.planner.clone()
        };
        let mut out = vec![];
        let rec = Recorder { inner: scene.clearance_query(), scene: &scene, out: &mut out };
        let r = plan_with_clearance(&scene.problem(), |q| scene.is_valid(q), rec, &opts)?;
        eprintln!("seed {seed}: solved {} in {:.3} s, {} distance queries", r.solved, r.time, out.len());
        queries.extend(out);
    }
    // An even spread over the recorded queries, at most max_q of them.
    let step = queries.len().div_ceil(max_q.max(1)).max(1);
    let queries: Vec<_> = queries.into_iter().step_by(step).collect();
    let time_it = |enough: Option<f64>| {
        let mut sink = 0.0;
        let t = Instant::now();
        let mut n = 0;
        while n == 0 || t.elapsed().as_secs_f64() < 1.0 {
            for (q, e) in &queries {
                sink += scene.clearance(q, enough.unwrap_or(*e));
            }
            n += 1;
        }
        (t.elapsed().as_secs_f64() / (n * queries.len()) as f64 * 1e6, sink)
    };
    let (us_enough, _) = time_it(None);
    let (us_exact, _) = time_it(Some(f64::INFINITY));
    println!(
        "{}: {} queries; cfree clearance {:.1} us (with the validator's enough), {:.1} us (exact)",
        args[1],
        queries.len(),
        us_enough,
        us_exact
    );
    let mut out = String::new();
    write!(out, "{{\"problem\":{:?},\"us_enough\":{us_enough},\"us_exact\":{us_exact},\"robot\":[", args[1])
        .unwrap();
    for (k, (s, p)) in scene.robot.parts.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        mesh_json(s, p, &mut out);
    }
    out.push_str("],\"world\":[");
    for (k, (s, p)) in scene.world.obstacles().enumerate() {
        if k > 0 {
            out.push(',');
        }
        mesh_json(s, p, &mut out);
    }
    out.push_str("],\"queries\":[");
    for (k, (q, e)) in queries.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        let pose = scene.pose(q)?;
        let exact = scene.clearance(q, f64::INFINITY);
        let bounded = scene.clearance(q, *e);
        write!(
            out,
            "{{\"pose\":{},\"enough\":{e},\"exact\":{exact},\"bounded\":{bounded}}}",
            pose_json(&pose)
        )
        .unwrap();
    }
    out.push_str("]}");
    std::fs::write(&args[2], out).map_err(|e| cfree::Error::invalid("output", &args[2], e.to_string()))?;
    Ok(())
}
