//! The hot path: forward kinematics and sphere collision checks fused and vectorised over
//! [`LANES`] configurations at once (the states of one motion, as VAMP's "raked" motion
//! validation), built at run time from the loaded model — no code generated per robot.
//!
//! Layout: structure of arrays over a fixed lane count, `[f32; LANES]` per number (8 lanes =
//! one AVX2 register). The whole check is compiled twice from one `#[inline(always)]` body:
//! once with `avx2` enabled, chosen at run time by `is_x86_feature_detected!`, and once for
//! the x86-64 baseline (or any other target). FK is plain loops the compiler vectorises; the
//! sphere tests go through explicit per-instruction-set operations (`simd.rs`: `std::arch`
//! AVX2 intrinsics, or loops), so their compare masks stay in vector registers. Rust never
//! contracts `a * b + c` into a fused multiply-add and the body calls no libm function, so
//! both builds compute bit-identical numbers (tested).
//!
//! Per batch: FK for the links that carry spheres (links above every planned joint, or
//! below held joints only, are constants computed once; held joint values are folded into
//! the joint's fixed origin); then links in the exact checker's order ([`Checker`]'s plan:
//! tip first, each with the obstacles within its reach), each link's bounding sphere
//! against each obstacle before its spheres — an obstacle whose world box (padded by the
//! margin) misses the box around that bounding sphere in all lanes is skipped, one scalar
//! test for the 8 states (the states of one motion are close, so most obstacles go here) — (which go to world coordinates only when a lane
//! needs them); then the self-collision pairs, link bounding spheres first, then each sphere
//! of one link against the other link's bounding sphere, then sphere pairs. The first test
//! that hits in any still-open lane ends the batch (early exit).
//!
//! Exactness. The lanes compute in f32 with every radius inflated by `delta`, a bound of
//! the f32 rounding error (see [`LaneChecker::margin`]), so they never say "free" where the
//! f64 [`Checker`] says "collision". A lane they flag is decided at once when the same test
//! still hits with the radii shrunk by `delta` (pairs: by 2 `delta`): then f64 finds that
//! collision too. Otherwise the f64 checker decides the state, and its answer is final. So
//! [`LaneChecker`] answers exactly what [`Checker::is_valid`] answers, state by state, and
//! the f64 check runs only for states within `delta` of contact.
//!
//! Cost per batch of 8: about one FK (one sin/cos polynomial per moving joint, 36
//! multiplications per link) and the tests the culling leaves, all 8-wide; no allocation.

use super::check::{Checker, Robot};
use super::env::{Environment, Shape};
use super::fk::POSE_LEN;
use super::model::JointKind;
use super::pose::{self, Iso};

mod cull;
mod kernels;
mod simd;
#[cfg(test)]
mod tests;

use kernels::*;

/// Configurations checked together.
pub const LANES: usize = 8;

type F = [f32; LANES];
type Mask = u32;
const ALL: Mask = (1 << LANES) - 1;
const ZERO: F = [0.0; LANES];

/// Where a joint's value comes from: `mul · q[g] + off` for group coordinate `g`.
#[derive(Debug, Clone, Copy)]
struct Var {
    g: usize,
    mul: f64,
    off: f64,
}

#[derive(Debug, Clone, Copy)]
enum Motion {
    /// No motion (a fixed joint, or a held joint folded into the origin).
    Fixed,
    /// Rotation about coordinate axis k by `sign · value`: columns i and j mix.
    Axis { i: usize, j: usize, sign: f64, v: Var },
    /// Rotation about a unit axis (Rodrigues).
    Rodrigues { axis: [f32; 3], v: Var },
    /// Translation along a unit axis.
    Prismatic { axis: [f32; 3], v: Var },
}

/// One step of FK: `pose[child] = pose[parent] · origin · M(value)`.
#[derive(Debug, Clone)]
struct Op {
    parent: usize,
    child: usize,
    origin: [f32; POSE_LEN],
    motion: Motion,
}

#[derive(Debug, Clone, Copy)]
enum Sh {
    Box([f32; 3]),
    Cylinder(f32, f32),
    Sphere(f32),
}

/// An obstacle in f32: rotation rows, translation, shape.
#[derive(Debug, Clone)]
struct Obs {
    r: [f32; 9],
    t: [f32; 3],
    shape: Sh,
}

/// Batched, vectorised state checks for one robot among one set of obstacles, answering as
/// the f64 [`Checker`] does; holds its scratch buffers (no allocation per call).
#[derive(Debug, Clone)]
pub struct LaneChecker<'a> {
    exact: Checker<'a>,
    dim: usize,
    ops: Vec<Op>,
    /// Per link: sphere index range.
    ranges: Vec<std::ops::Range<usize>>,
    /// Sphere centres in their link frame, inflated radii and radii.
    centers: Vec<[f32; 3]>,
    radii: Vec<f32>,
    radii0: Vec<f32>,
    /// Per link: bounding centre in the link frame and inflated radius.
    bounds: Vec<([f32; 3], f32)>,
    plan: Vec<(usize, Vec<usize>)>,
    self_pairs: Vec<(usize, usize)>,
    obstacles: Vec<Obs>,
    /// Per obstacle: its world axis-aligned box, padded by the margin and rounded outwards
    /// to f32 (lower x, y, z, upper x, y, z), for the link-batch culling of `flag`.
    aabbs: Vec<[f32; 6]>,
    always_invalid: bool,
    /// Lanes are used (false: every check goes to the f64 checker, e.g. joint values too
    /// large for the f32 reduction).
    enabled: bool,
    avx2: bool,
    delta: f32,
    // Scratch, per batch.
    q: Vec<[f64; LANES]>,
    poses: Vec<[F; POSE_LEN]>,
    world: Vec<[F; 3]>,
    bworld: Vec<[F; 3]>,
    sphere_done: Vec<bool>,
    bound_done: Vec<bool>,
    lane_checks: u64,
    exact_checks: u64,
}

/// f32 unit roundoff.
const EPS32: f64 = f32::EPSILON as f64 / 2.0;

impl<'a> LaneChecker<'a> {
    /// A checker of `robot` among `env`.
    pub fn new(robot: &'a Robot, env: &'a Environment) -> LaneChecker<'a> {
        let exact = Checker::new(robot, env);
        let m = &robot.model;
        let s = &robot.spheres;
        let g = &robot.group;
        let held_poses = exact.poses().to_vec();
        let n = m.links.len();
        // Each variable: a group coordinate or held.
        let mut var_of = vec![None; m.dof()];
        for (gi, &v) in g.active.iter().enumerate() {
            var_of[v] = Some(gi);
        }
        let value = |j: usize| -> Result<Var, f64> {
            let jt = &m.joints[j];
            let (v, mul, off) = match (jt.variable, jt.mimic) {
                (Some(v), _) => (v, 1.0, 0.0),
                (None, Some(mo)) => mo,
                (None, None) => return Err(0.0),
            };
            match var_of[v] {
                Some(gi) => Ok(Var { g: gi, mul, off }),
                None => Err(mul * g.held[v] + off),
            }
        };
        // Links whose pose the checks need: those with spheres, and their ancestors.
        let mut needed = vec![false; n];
        for l in (0..n).rev() {
            if !s.ranges[l].is_empty() {
                needed[l] = true;
            }
            if needed[l] {
                if let Some(j) = m.links[l].parent_joint {
                    needed[m.joints[j].parent] = true;
                }
            }
        }
        let mut constant = vec![false; n];
        constant[0] = true;
        let mut ops = Vec::new();
        let mut enabled = true;
        let mut poses = vec![[ZERO; POSE_LEN]; n];
        let mut scale = 1.0f64;
        for (k, jt) in m.joints.iter().enumerate() {
            let o = &jt.origin;
            scale += (o[9] * o[9] + o[10] * o[10] + o[11] * o[11]).sqrt();
            if jt.kind == JointKind::Prismatic {
                scale += jt.lower.abs().max(jt.upper.abs()).min(1e3);
            }
            let (c, p) = (jt.child, jt.parent);
            let val = value(k);
            if jt.kind == JointKind::Fixed || val.is_err() {
                if constant[p] {
                    constant[c] = true;
                    continue;
                }
                if !needed[c] {
                    continue;
                }
                // Held: fold M(value) into the origin.
                let x = match val {
                    Err(x) => x,
                    Ok(_) => 0.0,
                };
                let mm = match jt.kind {
                    JointKind::Fixed => pose::IDENTITY,
                    JointKind::Prismatic => pose::translation(jt.axis, x),
                    _ => pose::rotation(jt.axis, x),
                };
                ops.push(Op { parent: p, child: c, origin: to32(&pose::mul(o, &mm)), motion: Motion::Fixed });
                continue;
            }
            if !needed[c] {
                continue;
            }
            let v = val.expect("a moving joint");
            if v.mul.abs() > 1e3 || v.off.abs() > 1e3 {
                enabled = false;
            }
            let axis32 = [jt.axis[0] as f32, jt.axis[1] as f32, jt.axis[2] as f32];
            let motion = match jt.kind {
                JointKind::Prismatic => Motion::Prismatic { axis: axis32, v },
                _ => match jt.axis {
                    [x, 0.0, 0.0] if x.abs() == 1.0 => Motion::Axis { i: 1, j: 2, sign: x, v },
                    [0.0, y, 0.0] if y.abs() == 1.0 => Motion::Axis { i: 2, j: 0, sign: y, v },
                    [0.0, 0.0, z] if z.abs() == 1.0 => Motion::Axis { i: 0, j: 1, sign: z, v },
                    _ => Motion::Rodrigues { axis: axis32, v },
                },
            };
            ops.push(Op { parent: p, child: c, origin: to32(o), motion });
        }
        for l in 0..n {
            if constant[l] {
                let t: &Iso = held_poses[l * POSE_LEN..(l + 1) * POSE_LEN].try_into().expect("12 numbers");
                poses[l] = to32(t).map(|x| [x; LANES]);
                scale = scale.max(t[9].abs() + t[10].abs() + t[11].abs());
            }
        }
        let cmax = (0..s.len())
            .map(|i| s.centers[3 * i].abs() + s.centers[3 * i + 1].abs() + s.centers[3 * i + 2].abs())
            .fold(0.0, f64::max);
        scale += cmax;
        let mut obs_scale = 0.0f64;
        let obstacles: Vec<Obs> = env
            .obstacles
            .iter()
            .map(|o| {
                let p = &o.pose;
                obs_scale = obs_scale.max(p[9].abs() + p[10].abs() + p[11].abs() + o.bound);
                let r = std::array::from_fn(|i| p[i] as f32);
                let shape = match o.shape {
                    Shape::Box { half } => Sh::Box(half.map(|h| h as f32)),
                    Shape::Cylinder { radius, half_length } => {
                        Sh::Cylinder(radius as f32, half_length as f32)
                    }
                    Shape::Sphere { radius } => Sh::Sphere(radius as f32),
                };
                Obs { r, t: [p[9] as f32, p[10] as f32, p[11] as f32], shape }
            })
            .collect();
        scale += obs_scale;
        let aabbs = env.obstacles.iter().map(|o| cull::padded_aabb(o, Self::margin_for(scale))).collect();
        if !scale.is_finite() || scale > 1e4 {
            enabled = false;
        }
        let delta = Self::margin_for(scale);
        let d32 = delta as f32;
        let centers = (0..s.len())
            .map(|i| [s.centers[3 * i] as f32, s.centers[3 * i + 1] as f32, s.centers[3 * i + 2] as f32])
            .collect();
        let radii = s.radii.iter().map(|&r| r as f32 + d32).collect();
        let radii0 = s.radii.iter().map(|&r| r as f32).collect();
        let bounds = s.bounds.iter().map(|(c, r)| (c.map(|x| x as f32), *r as f32 + d32)).collect();
        let plan = exact.plan.clone();
        let always_invalid = exact.always_invalid();
        LaneChecker {
            exact,
            dim: g.dim(),
            ops,
            ranges: s.ranges.clone(),
            centers,
            radii,
            radii0,
            bounds,
            plan,
            self_pairs: s.self_pairs.clone(),
            obstacles,
            aabbs,
            always_invalid,
            enabled,
            avx2: detect_avx2(),
            delta: d32,
            q: vec![[0.0; LANES]; g.dim()],
            poses,
            world: vec![[ZERO; 3]; s.len()],
            bworld: vec![[ZERO; 3]; n],
            sphere_done: vec![false; n],
            bound_done: vec![false; n],
            lane_checks: 0,
            exact_checks: 0,
        }
    }

    /// The inflation of every radius, in metres, for a scene of size `scale` (the sum of the
    /// joint offsets, prismatic travel and largest sphere offset, plus the farthest
    /// obstacle's distance and bound): `256 · u · scale + 1e-6` with u = 2⁻²⁴ the f32 unit
    /// roundoff.
    ///
    /// Why it bounds the error: each of the ≲ 10 compositions of FK adds ≲ 3u relative error
    /// to the rotation entries and ≲ 3u · |offset| to the translation; the angles enter
    /// after an f64 reduction, rounded to f32 (u) and through polynomials within 2u; so a
    /// sphere centre is within ≈ 60 u · scale of the f64 centre, and the obstacle-frame
    /// transform and the distance tests add ≲ 6 u · scale. 256 u · scale is 4× that
    /// (about 8e-5 m for the Panda in a MotionBenchMaker scene); the tests measure the
    /// actual deviation on random configurations against a fraction of it.
    pub fn margin(&self) -> f64 {
        self.delta as f64
    }

    fn margin_for(scale: f64) -> f64 {
        256.0 * EPS32 * scale + 1e-6
    }

    /// Whether the AVX2 build runs (else the baseline build).
    pub fn uses_avx2(&self) -> bool {
        self.avx2
    }

    /// Forces the baseline (non-AVX2) build, for tests that compare the two.
    pub fn force_baseline(&mut self, baseline: bool) {
        self.avx2 = !baseline && detect_avx2();
    }

    /// (batches of lanes run, states the f64 checker confirmed).
    pub fn counts(&self) -> (u64, u64) {
        (self.lane_checks, self.exact_checks)
    }

    /// The f64 checker behind it.
    pub fn exact(&mut self) -> &mut Checker<'a> {
        &mut self.exact
    }

    /// Whether the group configuration `q` is valid (as [`Checker::is_valid`]).
    pub fn is_valid(&mut self, q: &[f64]) -> bool {
        let mut out = [false];
        self.check_rows(q, &mut out);
        out[0]
    }

    /// Each row of `qs` (`out.len()` rows of the group's dimension) checked into `out`,
    /// exactly as [`Checker::is_valid`] answers; a wrong length makes every row invalid.
    pub fn check_rows(&mut self, qs: &[f64], out: &mut [bool]) {
        let d = self.dim;
        if qs.len() != out.len() * d {
            out.fill(false);
            return;
        }
        for (rows, o) in qs.chunks(LANES * d).zip(out.chunks_mut(LANES)) {
            self.chunk(rows, o, false);
        }
    }

    /// Whether every row of `qs` is valid, stopping at the first invalid one (lanes after it
    /// are not checked).
    pub fn all_valid(&mut self, qs: &[f64]) -> bool {
        let d = self.dim;
        if d == 0 || !qs.len().is_multiple_of(d) {
            return false;
        }
        let mut o = [false; LANES];
        for rows in qs.chunks(LANES * d) {
            let k = rows.len() / d;
            if !self.chunk(rows, &mut o[..k], true) {
                return false;
            }
        }
        true
    }

    /// For a motion validator (which needs only whether every state of a motion is free):
    /// every entry of `out` true when every row of `states` is valid, else every entry false
    /// (the rows after the first collision found are not checked).
    pub fn motion_rows(&mut self, states: &[f64], out: &mut [bool]) {
        let ok = states.len() == out.len() * self.dim && self.all_valid(states);
        out.fill(ok);
    }

    /// Up to [`LANES`] rows; returns whether all are valid. With `stop`, returns false at the
    /// first confirmed collision (the other entries of `out` are then unspecified).
    fn chunk(&mut self, rows: &[f64], out: &mut [bool], stop: bool) -> bool {
        let d = self.dim;
        let k = out.len();
        let mut active: Mask = 0;
        let mut all = true;
        for r in 0..k {
            let q = &rows[r * d..(r + 1) * d];
            let fine = q.iter().all(|v| v.is_finite() && v.abs() <= 1e4);
            if fine && self.enabled {
                active |= 1 << r;
                out[r] = true;
            } else {
                self.exact_checks += 1;
                out[r] = self.exact.is_valid(q);
                all &= out[r];
                if stop && !out[r] {
                    return false;
                }
            }
        }
        if active == 0 {
            return all;
        }
        // Fill every lane: the open rows, then copies of the first open row.
        let first = active.trailing_zeros() as usize;
        for lane in 0..LANES {
            let r = if lane < k && active & (1 << lane) != 0 { lane } else { first };
            for (g, qg) in self.q.iter_mut().enumerate() {
                qg[lane] = rows[r * d + g];
            }
        }
        self.fk();
        while active != 0 {
            self.lane_checks += 1;
            let (flagged, sure) = self.flag(active);
            if flagged == 0 {
                break;
            }
            if stop && sure != 0 {
                return false;
            }
            for lane in 0..k {
                if flagged & (1 << lane) == 0 {
                    continue;
                }
                let ok = if sure & (1 << lane) != 0 {
                    false
                } else {
                    self.exact_checks += 1;
                    self.exact.is_valid(&rows[lane * d..(lane + 1) * d])
                };
                out[lane] = ok;
                all &= ok;
                if stop && !ok {
                    return false;
                }
                active &= !(1 << lane);
            }
        }
        all
    }

    fn fk(&mut self) {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only where `is_x86_feature_detected!("avx2")` said so.
            unsafe { fk_avx2(&self.ops, &self.q, &mut self.poses) };
            return;
        }
        fk_body(&self.ops, &self.q, &mut self.poses);
    }

    /// Lanes (of `active`) that the first hitting test flags; 0 when every active lane is
    /// free. Uses the poses of the last [`LaneChecker::fk`].
    fn flag(&mut self, active: Mask) -> (Mask, Mask) {
        if self.always_invalid {
            return (active, active);
        }
        self.sphere_done.fill(false);
        self.bound_done.fill(false);
        let mut s = Scene {
            ranges: &self.ranges,
            centers: &self.centers,
            radii: &self.radii,
            radii0: &self.radii0,
            delta: self.delta,
            bounds: &self.bounds,
            plan: &self.plan,
            self_pairs: &self.self_pairs,
            obstacles: &self.obstacles,
            aabbs: &self.aabbs,
            poses: &self.poses,
            world: &mut self.world,
            bworld: &mut self.bworld,
            sphere_done: &mut self.sphere_done,
            bound_done: &mut self.bound_done,
        };
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: as in `fk`.
            return unsafe { flag_avx2(&mut s, active) };
        }
        flag_baseline(&mut s, active)
    }

    /// World sphere centres (f32, every sphere) for up to [`LANES`] configurations, for tests
    /// that compare the two builds and measure the f32 error.
    pub fn sphere_centers(&mut self, rows: &[f64]) -> Vec<[F; 3]> {
        let d = self.dim;
        let k = rows.len() / d.max(1);
        if k == 0 {
            return Vec::new();
        }
        for lane in 0..LANES {
            let r = lane.min(k - 1);
            for (g, qg) in self.q.iter_mut().enumerate() {
                qg[lane] = rows[r * d + g];
            }
        }
        self.fk();
        self.sphere_done.fill(false);
        for l in 0..self.ranges.len() {
            for i in self.ranges[l].clone() {
                self.world[i] = transform(&self.poses[l], self.centers[i]);
            }
        }
        self.world.clone()
    }

    /// The raw lane answer for up to [`LANES`] rows: the masks of lanes the first hitting test
    /// flags with inflated radii (0: all free) and of those it finds in collision with radii
    /// shrunk by the margin (sure collisions), for tests.
    pub fn flag_rows(&mut self, rows: &[f64]) -> (u32, u32) {
        let d = self.dim;
        let k = (rows.len() / d.max(1)).min(LANES);
        if k == 0 {
            return (0, 0);
        }
        for lane in 0..LANES {
            let r = lane.min(k - 1);
            for (g, qg) in self.q.iter_mut().enumerate() {
                qg[lane] = rows[r * d + g];
            }
        }
        self.fk();
        self.flag(if k >= LANES { ALL } else { (1 << k) - 1 })
    }
}

fn to32(t: &Iso) -> [f32; POSE_LEN] {
    t.map(|x| x as f32)
}

fn detect_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
