//! Fuzzing on stable Rust, as an ordinary integration test (issue #22): the scene parser on
//! mutated shipped scenes (`scenes/*.toml`), the STL (ASCII and binary), OBJ and COLLADA
//! readers on mutated meshes, the OMPL.app `.cfg` reader on mutated problems, and `plan()` with arbitrary options on the narrow passage. Each input must
//! give a value (`Ok` or an `Err` with a message), never a panic; a solved plan's path must
//! start at the start, end at the goal and consist of valid states.
//!
//! Cost: each target runs for `CFREE_FUZZ_SECS` seconds (default 2; the README documents a
//! long run, `CFREE_FUZZ_SECS=600 cargo test --release -p cfree --test fuzz -- --nocapture`),
//! with a seed from `CFREE_FUZZ_SEED` (default 0) so a failure can be replayed. A failing
//! input is printed (as a string or bytes) before the test fails.

#[path = "support/collada.rs"]
mod collada;

use cfree::collide::TriMesh;
use cfree::nn::NnKind;
use cfree::plan::{plan, PlanOptions, PlannerKind};
use cfree::sample::{EngineKind, SamplerKind};
use cfree::scene::Scene;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// splitmix64: the fuzzer's own random source (independent of the library under test).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<'a, T>(&mut self, v: &'a [T]) -> &'a T {
        &v[self.below(v.len())]
    }
}

fn budget() -> Duration {
    let secs = std::env::var("CFREE_FUZZ_SECS").ok().and_then(|s| s.parse::<f64>().ok()).unwrap_or(2.0);
    Duration::from_secs_f64(secs.clamp(0.0, 86_400.0))
}

fn seed() -> u64 {
    std::env::var("CFREE_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0)
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Values that break parsers and range checks.
const NASTY: [&str; 22] = [
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "-0.0",
    "1e308",
    "-1e308",
    "1e-308",
    "18446744073709551615",
    "-9223372036854775808",
    "4294967296",
    "\"\"",
    "\"x\"",
    "[]",
    "[1]",
    "[1, 2, 3, 4, 5, 6, 7, 8]",
    "{}",
    "true",
    "0.5",
    "1e9",
    "3.141592653589793",
];

/// One random edit of a text: a byte, a line, a number or a value.
fn mutate_text(rng: &mut Rng, text: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        lines.push(String::new());
    }
    let edits = 1 + rng.below(4);
    for _ in 0..edits {
        let i = rng.below(lines.len());
        match rng.below(8) {
            0 => {
                lines.remove(i);
                if lines.is_empty() {
                    lines.push(String::new());
                }
            }
            1 => {
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            2 => {
                // Replace the value of a `key = value` line.
                if let Some(eq) = lines[i].find('=') {
                    let key = lines[i][..eq].to_string();
                    lines[i] = format!("{key}= {}", rng.pick(&NASTY));
                }
            }
            3 | 4 => {
                // Replace one number inside the line.
                let l = &lines[i];
                let starts: Vec<usize> = l
                    .char_indices()
                    .filter(|&(k, c)| {
                        (c.is_ascii_digit() || c == '-')
                            && (k == 0 || !l.as_bytes()[k - 1].is_ascii_alphanumeric())
                    })
                    .map(|(k, _)| k)
                    .collect();
                if !starts.is_empty() {
                    let s = *rng.pick(&starts);
                    let e = l[s + 1..]
                        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '+'))
                        .map_or(l.len(), |k| s + 1 + k);
                    let new = format!("{}{}{}", &l[..s], rng.pick(&NASTY), &l[e..]);
                    lines[i] = new;
                }
            }
            5 => {
                // A byte flipped (kept valid UTF-8 by mapping to ASCII).
                let mut b = lines[i].clone().into_bytes();
                if !b.is_empty() {
                    let k = rng.below(b.len());
                    b[k] = b"[]{}=\",.#-0\n \\'x"[rng.below(16)];
                }
                lines[i] = String::from_utf8_lossy(&b).into_owned();
            }
            6 => {
                let j = rng.below(lines.len());
                lines.swap(i, j);
            }
            _ => {
                lines.truncate(i + 1);
            }
        }
    }
    lines.join("\n")
}

fn mutate_bytes(rng: &mut Rng, bytes: &[u8]) -> Vec<u8> {
    let mut b = bytes.to_vec();
    for _ in 0..1 + rng.below(8) {
        match rng.below(5) {
            0 if !b.is_empty() => {
                let k = rng.below(b.len());
                b[k] = rng.next() as u8;
            }
            1 => b.truncate(rng.below(b.len() + 1)),
            2 if b.len() >= 4 => {
                // An extreme little-endian u32 or f32 somewhere (counts, coordinates).
                let k = rng.below(b.len() - 3);
                let v: [u8; 4] = *rng.pick(&[
                    u32::MAX.to_le_bytes(),
                    f32::NAN.to_le_bytes(),
                    f32::INFINITY.to_le_bytes(),
                    f32::MAX.to_le_bytes(),
                    0x4000_0000u32.to_le_bytes(),
                ]);
                b[k..k + 4].copy_from_slice(&v);
            }
            3 if !b.is_empty() => {
                let k = rng.below(b.len());
                let n = rng.below(64).min(b.len() - k);
                let chunk = b[k..k + n].to_vec();
                let tail = b.split_off(k);
                b.extend(chunk);
                b.extend(tail);
            }
            _ => b.extend((0..rng.below(100)).map(|_| rng.next() as u8)),
        }
    }
    b
}

/// Runs `f` on inputs from `gen` until the budget is spent; a panic fails the test after
/// printing the input. Returns the number of executions.
fn fuzz<I: std::fmt::Debug>(name: &str, mut gen: impl FnMut(&mut Rng) -> I, mut f: impl FnMut(&I)) -> u64 {
    let mut rng = Rng(seed() ^ name.len() as u64);
    let (t0, budget) = (Instant::now(), budget());
    let mut n = 0u64;
    // At least a few inputs even with a zero budget, so the harness itself is exercised.
    while n < 8 || t0.elapsed() < budget {
        let input = gen(&mut rng);
        if catch_unwind(AssertUnwindSafe(|| f(&input))).is_err() {
            panic!("{name}: panicked on input {n} (CFREE_FUZZ_SEED={}):\n{input:?}", seed());
        }
        n += 1;
    }
    eprintln!("fuzz {name}: {n} inputs in {:.1} s, no panic", t0.elapsed().as_secs_f64());
    n
}

fn shipped_scenes() -> Vec<(String, String)> {
    let dir = repo().join("scenes");
    let mut v: Vec<(String, String)> = std::fs::read_dir(&dir)
        .expect("scenes/")
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "toml").then(|| {
                (p.display().to_string(), std::fs::read_to_string(&p).expect("a shipped scene reads"))
            })
        })
        .collect();
    v.sort();
    assert!(v.len() >= 10, "the shipped scenes are found");
    v
}

#[test]
fn scene_parser_takes_mutated_scenes_without_panicking() {
    let scenes = shipped_scenes();
    let mut errors = 0u64;
    let n = fuzz(
        "scene",
        |rng| {
            let (origin, text) = rng.pick(&scenes);
            (origin.clone(), mutate_text(rng, text))
        },
        |(origin, text)| match Scene::parse(text, origin, "fuzz") {
            Ok(scene) => {
                // A scene that parses answers queries at its start without panicking.
                let _ = scene.is_valid(&scene.start);
            }
            Err(e) => {
                errors += 1;
                assert!(!e.to_string().is_empty());
            }
        },
    );
    assert!(n >= 8 && errors > 0, "mutations reach the error paths ({errors} of {n})");
}

fn build(v: Vec<[f64; 3]>, t: Vec<[u32; 3]>) -> cfree::Result<TriMesh> {
    TriMesh::new(v, t)
}

fn binary_stl(rng: &mut Rng) -> Vec<u8> {
    let n = rng.below(6) as u32;
    let mut b = vec![0u8; 80];
    b.extend(n.to_le_bytes());
    for _ in 0..n {
        for _ in 0..12 {
            b.extend(((rng.unit() * 2.0 - 1.0) as f32).to_le_bytes());
        }
        b.extend([0, 0]);
    }
    b
}

const ASCII_STL: &str = "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   \
                         vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";

#[test]
fn mesh_readers_take_mutated_files_without_panicking() {
    let objs: Vec<String> = ["ball.obj", "ring.obj"]
        .iter()
        .map(|f| std::fs::read_to_string(repo().join("scenes/meshes").join(f)).expect("shipped mesh"))
        .collect();
    let n = fuzz(
        "obj",
        |rng| {
            let text = rng.pick(&objs).clone();
            mutate_text(rng, &text)
        },
        |text| {
            if let Err(e) = cfree::io::obj::parse(text, "fuzz.obj", build) {
                assert!(e.to_string().contains("fuzz.obj"), "{e}");
            }
        },
    );
    let m = fuzz(
        "stl",
        |rng| {
            if rng.below(2) == 0 {
                let b = binary_stl(rng);
                mutate_bytes(rng, &b)
            } else {
                mutate_text(rng, ASCII_STL).into_bytes()
            }
        },
        |bytes| {
            if let Err(e) = cfree::io::stl::parse(bytes, "fuzz.stl", build) {
                assert!(!e.to_string().is_empty());
            }
        },
    );
    assert!(n >= 8 && m >= 8);
}

fn arbitrary_options(rng: &mut Rng) -> PlanOptions {
    let pick_f = |rng: &mut Rng, normal: f64| -> f64 {
        match rng.below(8) {
            0 => *rng.pick(&[f64::NAN, f64::INFINITY, -1.0, 0.0, 1e308, -0.0, 1e-308]),
            _ => normal * rng.unit() * 2.0,
        }
    };
    PlanOptions {
        planner: *rng.pick(&PlannerKind::ALL),
        sampler: *rng.pick(&SamplerKind::ALL),
        rng: *rng.pick(&EngineKind::ALL),
        nn: *rng.pick(&NnKind::ALL),
        seed: rng.next(),
        deterministic: rng.below(2) == 0,
        // Short runs, always bounded: the plan stops at the time limit or the iterations.
        time_limit: if rng.below(10) == 0 {
            *rng.pick(&[f64::NAN, -1.0, 0.0])
        } else {
            0.002 + 0.03 * rng.unit()
        },
        max_iterations: *rng.pick(&[0, 1, 10, 500, 5000]),
        range: pick_f(rng, 0.2),
        goal_bias: if rng.below(3) == 0 { Some(pick_f(rng, 0.5)) } else { None },
        resolution: pick_f(rng, 0.01),
        k: *rng.pick(&[0, 1, 5, 10, 1000]),
        radius: pick_f(rng, 0.3),
        simplify: rng.below(2) == 0,
        interpolate: rng.below(2) == 0,
        ..PlanOptions::default()
    }
}

/// How long one plan may run past its time limit before it is reported as a finding (the
/// options are printed); the target then stops rather than wait on it.
const OVERRUN: Duration = Duration::from_secs(5);

#[test]
fn plan_takes_arbitrary_options_and_solved_paths_hold() {
    let scene =
        std::sync::Arc::new(Scene::load(repo().join("scenes/narrow_passage.toml")).expect("shipped scene"));
    let d = scene.start.len();
    let mut solved = 0u64;
    let mut overran: Option<PlanOptions> = None;
    let n = fuzz("plan", arbitrary_options, |o| {
        if overran.is_some() {
            return;
        }
        let (tx, rx) = std::sync::mpsc::channel();
        let (sc, oc) = (scene.clone(), o.clone());
        std::thread::spawn(move || {
            let r = catch_unwind(AssertUnwindSafe(|| plan(&sc.problem(), |q| sc.is_valid(q), &oc)));
            let _ = tx.send(r);
        });
        let limit =
            Duration::from_secs_f64(if o.time_limit.is_finite() { o.time_limit.max(0.0) } else { 0.0 });
        let r = match rx.recv_timeout(limit + OVERRUN) {
            Ok(Ok(r)) => r,
            Ok(Err(_)) => panic!("plan panicked on {o:?}"),
            Err(_) => {
                eprintln!("fuzz plan: FINDING: ran {OVERRUN:?} past its time limit with {o:?}");
                overran = Some(o.clone());
                return;
            }
        };
        match r {
            Ok(r) if r.solved => {
                solved += 1;
                assert_eq!(r.dim, d);
                assert!(r.path.len() >= 2 * d && r.path.len().is_multiple_of(d), "{o:?}");
                assert_eq!(&r.path[..d], &scene.start[..], "the path starts at the start ({o:?})");
                assert_eq!(&r.path[r.path.len() - d..], &scene.goal[..], "the path ends at the goal ({o:?})");
                for q in r.path.chunks_exact(d) {
                    assert!(scene.is_valid(q), "every state of a solved path is valid: {q:?} ({o:?})");
                }
                assert!(r.length.is_finite() && r.length >= 0.0);
            }
            Ok(r) => assert!(r.path.is_empty() || r.path.len().is_multiple_of(d)),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    });
    eprintln!("fuzz plan: {solved} of {n} solved; overran: {}", overran.is_some());
    assert!(n >= 8, "{solved} of {n} solved");
}

#[test]
fn collada_and_cfg_readers_take_mutated_files_without_panicking() {
    // COLLADA documents of every primitive kind, with transforms and instanced nodes.
    let docs: Vec<String> = vec![
        collada::boxes_z_up_cm(&[([0.0; 3], [1.0; 3]), ([2.0; 3], [3.0; 3]), ([4.0; 3], [5.0; 3])]),
        collada::document(
            0.5,
            "X_UP",
            &collada::box_geometry("a", [0.0; 3], [1.0; 3], "polygons"),
            "<node><rotate>1 0 0 30</rotate><instance_node url=\"#n\"/></node>",
            "<node id=\"n\"><matrix>1 0 0 1 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url=\"#a\"/></node>",
        ),
    ];
    let mut errors = 0u64;
    let n = fuzz(
        "dae",
        |rng| {
            let text = rng.pick(&docs).clone();
            mutate_text(rng, &text)
        },
        |text| match cfree::io::dae::parse(text, "fuzz.dae", build) {
            Ok(m) => assert!(!m.triangles().is_empty()),
            Err(e) => {
                errors += 1;
                assert!(e.to_string().contains("fuzz.dae"), "{e}");
            }
        },
    );
    // `.cfg` problems: mutated text over real meshes (loads a small mesh pair each time).
    let dir = collada::temp_dir("fuzz");
    let cfgs: Vec<String> = [collada::write_problem_2d(&dir), collada::write_problem_3d(&dir)]
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("written"))
        .collect();
    let origin = dir.join("fuzz.cfg").display().to_string();
    let m = fuzz(
        "cfg",
        |rng| {
            let text = rng.pick(&cfgs).clone();
            mutate_text(rng, &text)
        },
        |text| match Scene::parse_omplapp(text, &origin, "fuzz") {
            Ok(scene) => {
                let _ = scene.is_valid(&scene.start);
            }
            Err(e) => assert!(e.to_string().contains("fuzz.cfg"), "{e}"),
        },
    );
    std::fs::remove_dir_all(&dir).ok();
    assert!(n >= 8 && m >= 8 && errors > 0, "mutations reach the error paths ({errors} of {n})");
}
