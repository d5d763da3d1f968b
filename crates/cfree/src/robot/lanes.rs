//! The hot path: forward kinematics and sphere collision checks fused and vectorised over
//! [`LANES`] configurations at once (the states of one motion, as VAMP's "raked" motion
//! validation), built at run time from the loaded model — no code generated per robot.
//!
//! Layout: structure of arrays over a fixed lane count, `[f32; LANES]` per number, in plain
//! loops the compiler vectorises (8 lanes = one AVX2 register). The whole check is compiled
//! twice from one `#[inline(always)]` body: once with `avx2` enabled, chosen at run time by
//! `is_x86_feature_detected!`, and once for the x86-64 baseline (or any other target). Rust
//! never contracts `a * b + c` into a fused multiply-add and the body calls no libm function,
//! so both builds compute bit-identical numbers (tested).
//!
//! Per batch: FK for the links that carry spheres (links above every planned joint, or
//! below held joints only, are constants computed once; held joint values are folded into
//! the joint's fixed origin); then links in the exact checker's order ([`Checker`]'s plan:
//! tip first, each with the obstacles within its reach), each link's bounding sphere
//! against each obstacle before its spheres (which go to world coordinates only when a lane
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
        flag_body(&mut s, active)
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

/// What the checks read and the scratch they write.
struct Scene<'s> {
    ranges: &'s [std::ops::Range<usize>],
    centers: &'s [[f32; 3]],
    radii: &'s [f32],
    radii0: &'s [f32],
    delta: f32,
    bounds: &'s [([f32; 3], f32)],
    plan: &'s [(usize, Vec<usize>)],
    self_pairs: &'s [(usize, usize)],
    obstacles: &'s [Obs],
    poses: &'s [[F; POSE_LEN]],
    world: &'s mut [[F; 3]],
    bworld: &'s mut [[F; 3]],
    sphere_done: &'s mut [bool],
    bound_done: &'s mut [bool],
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn fk_avx2(ops: &[Op], q: &[[f64; LANES]], poses: &mut [[F; POSE_LEN]]) {
    fk_body(ops, q, poses)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn flag_avx2(s: &mut Scene, active: Mask) -> (Mask, Mask) {
    flag_body(s, active)
}

const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
/// 1.5 · 2⁵²: adding it rounds an f64 below 2⁵¹ in magnitude to an integer (ties to even),
/// whose low mantissa bits are that integer modulo 4.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;
#[allow(clippy::excessive_precision)] // fdlibm's constants, as published
const PIO2_1: f64 = 1.570_796_326_734_125_614_17; // first 33 bits of π/2
#[allow(clippy::excessive_precision)]
const PIO2_2: f64 = 6.077_100_506_506_192_249_32e-11; // the rest (fdlibm's pio2_1t)

/// (sin, cos) of each lane in f32: reduction by π/2 in f64 (exact for |x| ≤ 1e4), the
/// minimax polynomials of Cephes' `sinf`/`cosf` on [−π/4, π/4] (within 2 f32 ulp).
#[inline(always)]
#[allow(clippy::excessive_precision)]
fn sin_cos(x: &[f64; LANES]) -> (F, F) {
    let mut s = ZERO;
    let mut c = ZERO;
    for i in 0..LANES {
        let y = x[i] * FRAC_2_PI;
        let t = y + ROUND_MAGIC;
        let k = t - ROUND_MAGIC;
        let quadrant = t.to_bits() as u32 & 3;
        let r = ((x[i] - k * PIO2_1) - k * PIO2_2) as f32;
        let z = r * r;
        let sr = r + r * z * (-1.666_665_461_1e-1 + z * (8.332_160_873_6e-3 + z * -1.951_529_589_1e-4));
        let cr = 1.0 - 0.5 * z
            + z * z
                * (4.166_664_568_298_827e-2 + z * (-1.388_731_625_493_765e-3 + z * 2.443_315_711_809_948e-5));
        let (mut si, mut ci) = if quadrant & 1 == 1 { (cr, sr) } else { (sr, cr) };
        if quadrant & 2 != 0 {
            si = -si;
        }
        if (quadrant + 1) & 2 != 0 {
            ci = -ci;
        }
        s[i] = si;
        c[i] = ci;
    }
    (s, c)
}

#[inline(always)]
fn values(v: Var, q: &[[f64; LANES]]) -> [f64; LANES] {
    let qg = &q[v.g];
    let mut x = [0.0; LANES];
    for i in 0..LANES {
        x[i] = v.mul * qg[i] + v.off;
    }
    x
}

#[inline(always)]
fn fk_body(ops: &[Op], q: &[[f64; LANES]], poses: &mut [[F; POSE_LEN]]) {
    for op in ops {
        let p = poses[op.parent];
        let o = &op.origin;
        let mut m = [ZERO; POSE_LEN];
        // m = p · o (rotation rows, then translation).
        for r in 0..3 {
            for c in 0..3 {
                for l in 0..LANES {
                    m[3 * r + c][l] =
                        p[3 * r][l] * o[c] + p[3 * r + 1][l] * o[3 + c] + p[3 * r + 2][l] * o[6 + c];
                }
            }
            for l in 0..LANES {
                m[9 + r][l] =
                    p[3 * r][l] * o[9] + p[3 * r + 1][l] * o[10] + p[3 * r + 2][l] * o[11] + p[9 + r][l];
            }
        }
        match op.motion {
            Motion::Fixed => {}
            Motion::Axis { i, j, sign, v } => {
                let mut x = values(v, q);
                for xl in x.iter_mut() {
                    *xl *= sign;
                }
                let (s, c) = sin_cos(&x);
                for r in 0..3 {
                    let (a, b) = (m[3 * r + i], m[3 * r + j]);
                    for l in 0..LANES {
                        m[3 * r + i][l] = c[l] * a[l] + s[l] * b[l];
                        m[3 * r + j][l] = c[l] * b[l] - s[l] * a[l];
                    }
                }
            }
            Motion::Rodrigues { axis, v } => {
                let (s, c) = sin_cos(&values(v, q));
                let [ax, ay, az] = axis;
                let mut rot = [ZERO; 9];
                for l in 0..LANES {
                    let (s, c) = (s[l], c[l]);
                    let w = 1.0 - c;
                    rot[0][l] = c + ax * ax * w;
                    rot[1][l] = ax * ay * w - az * s;
                    rot[2][l] = ax * az * w + ay * s;
                    rot[3][l] = ay * ax * w + az * s;
                    rot[4][l] = c + ay * ay * w;
                    rot[5][l] = ay * az * w - ax * s;
                    rot[6][l] = az * ax * w - ay * s;
                    rot[7][l] = az * ay * w + ax * s;
                    rot[8][l] = c + az * az * w;
                }
                let base = m;
                for r in 0..3 {
                    for c in 0..3 {
                        for l in 0..LANES {
                            m[3 * r + c][l] = base[3 * r][l] * rot[c][l]
                                + base[3 * r + 1][l] * rot[3 + c][l]
                                + base[3 * r + 2][l] * rot[6 + c][l];
                        }
                    }
                }
            }
            Motion::Prismatic { axis, v } => {
                let x = values(v, q);
                for r in 0..3 {
                    for l in 0..LANES {
                        let x32 = x[l] as f32;
                        m[9 + r][l] += x32
                            * (m[3 * r][l] * axis[0] + m[3 * r + 1][l] * axis[1] + m[3 * r + 2][l] * axis[2]);
                    }
                }
            }
        }
        poses[op.child] = m;
    }
}

/// The point `c` (link frame) in the world, per lane.
#[inline(always)]
fn transform(t: &[F; POSE_LEN], c: [f32; 3]) -> [F; 3] {
    let mut w = [ZERO; 3];
    for r in 0..3 {
        for l in 0..LANES {
            w[r][l] = t[3 * r][l] * c[0] + t[3 * r + 1][l] * c[1] + t[3 * r + 2][l] * c[2] + t[9 + r][l];
        }
    }
    w
}

/// Per lane, 1 where a test hit and 0 elsewhere: OR-ed over many tests in vector registers,
/// turned into a bit mask once ([`mask`]).
type Hits = [u32; LANES];

#[inline(always)]
fn mask(b: &Hits) -> Mask {
    let mut m = 0;
    for (i, &x) in b.iter().enumerate() {
        m |= x << i;
    }
    m
}

/// `lo²`, or −1 (no square distance is ≤ it) when `lo` ≤ 0.
#[inline(always)]
fn sq_or_never(lo: f32) -> f32 {
    if lo > 0.0 {
        lo * lo
    } else {
        -1.0
    }
}

#[inline(always)]
fn sub_s(a: &F, b: f32) -> F {
    let mut o = ZERO;
    for l in 0..LANES {
        o[l] = a[l] - b;
    }
    o
}

#[inline(always)]
fn sub(a: &F, b: &F) -> F {
    let mut o = ZERO;
    for l in 0..LANES {
        o[l] = a[l] - b[l];
    }
    o
}

/// x·a + y·b + z·c per lane (a dot product of lanes with constants).
#[inline(always)]
fn dot_s(x: &F, y: &F, z: &F, a: f32, b: f32, c: f32) -> F {
    let mut o = ZERO;
    for l in 0..LANES {
        o[l] = x[l] * a + y[l] * b + z[l] * c;
    }
    o
}

/// x² + y² + z² per lane.
#[inline(always)]
fn norm2(x: &F, y: &F, z: &F) -> F {
    let mut o = ZERO;
    for l in 0..LANES {
        o[l] = x[l] * x[l] + y[l] * y[l] + z[l] * z[l];
    }
    o
}

/// max(|p| − h, 0) per lane.
#[inline(always)]
fn excess(p: &F, h: f32) -> F {
    let mut o = ZERO;
    for l in 0..LANES {
        o[l] = (p[l].abs() - h).max(0.0);
    }
    o
}

/// acc |= (g ≤ t) per lane.
#[inline(always)]
fn or_le(acc: &mut Hits, g: &F, t: f32) {
    for l in 0..LANES {
        acc[l] |= (g[l] <= t) as u32;
    }
}

/// OR into `acc` the lanes where the sphere (c, r) meets the obstacle (touching counts):
/// with `sphere_r2` = (r + R)² for a sphere obstacle of radius R, and `r2` = r² for boxes
/// and cylinders. Branch-free: no bounding test first. Written as whole-lane operations so
/// that each is one vector instruction.
#[inline(always)]
fn hits_into(acc: &mut Hits, o: &Obs, c: &[F; 3], sphere_r2: f32, r2: f32) {
    let (x, y, z) = (sub_s(&c[0], o.t[0]), sub_s(&c[1], o.t[1]), sub_s(&c[2], o.t[2]));
    match o.shape {
        Sh::Sphere(_) => or_le(acc, &norm2(&x, &y, &z), sphere_r2),
        Sh::Box(h) => {
            // p = Rᵀ d: column a of R dotted with d.
            let ex = excess(&dot_s(&x, &y, &z, o.r[0], o.r[3], o.r[6]), h[0]);
            let ey = excess(&dot_s(&x, &y, &z, o.r[1], o.r[4], o.r[7]), h[1]);
            let ez = excess(&dot_s(&x, &y, &z, o.r[2], o.r[5], o.r[8]), h[2]);
            or_le(acc, &norm2(&ex, &ey, &ez), r2);
        }
        Sh::Cylinder(radius, half) => {
            let px = dot_s(&x, &y, &z, o.r[0], o.r[3], o.r[6]);
            let py = dot_s(&x, &y, &z, o.r[1], o.r[4], o.r[7]);
            let pz = dot_s(&x, &y, &z, o.r[2], o.r[5], o.r[8]);
            let mut er = ZERO;
            for l in 0..LANES {
                er[l] = ((px[l] * px[l] + py[l] * py[l]).sqrt() - radius).max(0.0);
            }
            let ez = excess(&pz, half);
            let mut g = ZERO;
            for l in 0..LANES {
                g[l] = er[l] * er[l] + ez[l] * ez[l];
            }
            or_le(acc, &g, r2);
        }
    }
}

/// [`hits_into`] for the sphere of radius `r` (inflated) or, when `sure`, of radius
/// `r0 − δ` (r0 the sphere's own radius; no lane when that is ≤ 0).
#[inline(always)]
fn sphere_vs_obstacle(acc: &mut Hits, o: &Obs, c: &[F; 3], r: f32, r0: f32, delta: f32, sure: bool) {
    let radius = match o.shape {
        Sh::Sphere(radius) => radius,
        _ => 0.0,
    };
    if sure {
        hits_into(acc, o, c, sq_or_never(r0 + radius - delta), sq_or_never(r0 - delta));
    } else {
        hits_into(acc, o, c, (r + radius) * (r + radius), r * r);
    }
}

/// OR into `acc` the lanes where the square distance of a and b is ≤ `rr2`.
#[inline(always)]
fn pair_into(acc: &mut Hits, a: &[F; 3], b: &[F; 3], rr2: f32) {
    let (x, y, z) = (sub(&a[0], &b[0]), sub(&a[1], &b[1]), sub(&a[2], &b[2]));
    or_le(acc, &norm2(&x, &y, &z), rr2);
}

impl Scene<'_> {
    #[inline(always)]
    fn link_bound(&mut self, l: usize) -> [F; 3] {
        if !self.bound_done[l] {
            self.bound_done[l] = true;
            self.bworld[l] = transform(&self.poses[l], self.bounds[l].0);
        }
        self.bworld[l]
    }

    #[inline(always)]
    fn link_spheres(&mut self, l: usize) {
        if !self.sphere_done[l] {
            self.sphere_done[l] = true;
            for i in self.ranges[l].clone() {
                self.world[i] = transform(&self.poses[l], self.centers[i]);
            }
        }
    }
}

#[inline(always)]
fn flag_body(s: &mut Scene, active: Mask) -> (Mask, Mask) {
    let plan = s.plan;
    let delta = s.delta;
    for (l, near) in plan {
        let l = *l;
        let bw = s.link_bound(l);
        let br = s.bounds[l].1;
        // One branch per link: its bounding sphere against all its obstacles at once (a
        // branch per obstacle was mispredicted often enough to cost more than the tests).
        let mut any = [0; LANES];
        for &k in near {
            sphere_vs_obstacle(&mut any, &s.obstacles[k], &bw, br, -1.0, delta, false);
        }
        if mask(&any) & active == 0 {
            continue;
        }
        for &k in near {
            let o = &s.obstacles[k];
            let mut b = [0; LANES];
            sphere_vs_obstacle(&mut b, o, &bw, br, -1.0, delta, false);
            if mask(&b) & active == 0 {
                continue;
            }
            s.link_spheres(l);
            let mut h = [0; LANES];
            for i in s.ranges[l].clone() {
                sphere_vs_obstacle(&mut h, o, &s.world[i], s.radii[i], s.radii0[i], delta, false);
            }
            let h = mask(&h) & active;
            if h != 0 {
                // Rare (once per state in collision or near contact): the sure collisions.
                let mut sure = [0; LANES];
                for i in s.ranges[l].clone() {
                    sphere_vs_obstacle(&mut sure, o, &s.world[i], s.radii[i], s.radii0[i], delta, true);
                }
                return (h, mask(&sure) & h);
            }
        }
    }
    let pairs = s.self_pairs;
    // The pairs' bounding spheres all at once first: most free states have no pair near.
    let mut any = [0; LANES];
    for &(a, b) in pairs {
        let (ra, rb) = (s.bounds[a].1, s.bounds[b].1);
        let (ba, bb) = (s.link_bound(a), s.link_bound(b));
        pair_into(&mut any, &ba, &bb, (ra + rb) * (ra + rb));
    }
    if mask(&any) & active == 0 {
        return (0, 0);
    }
    for &(a, b) in pairs {
        let (ra, rb) = (s.bounds[a].1, s.bounds[b].1);
        let (ba, bb) = (s.link_bound(a), s.link_bound(b));
        let mut near = [0; LANES];
        pair_into(&mut near, &ba, &bb, (ra + rb) * (ra + rb));
        if mask(&near) & active == 0 {
            continue;
        }
        s.link_spheres(a);
        s.link_spheres(b);
        let mut h = [0; LANES];
        for i in s.ranges[a].clone() {
            let wi = s.world[i];
            let ri = s.radii[i];
            let mut ni = [0; LANES];
            pair_into(&mut ni, &wi, &bb, (ri + rb) * (ri + rb));
            if mask(&ni) & active == 0 {
                continue;
            }
            for k in s.ranges[b].clone() {
                let rr = ri + s.radii[k];
                pair_into(&mut h, &wi, &s.world[k], rr * rr);
            }
        }
        let h = mask(&h) & active;
        if h != 0 {
            // Each centre is within δ of its f64 value: the distance within 2δ.
            let mut sure = [0; LANES];
            for i in s.ranges[a].clone() {
                for k in s.ranges[b].clone() {
                    let lo2 = sq_or_never(s.radii0[i] + s.radii0[k] - 2.0 * delta);
                    pair_into(&mut sure, &s.world[i], &s.world[k], lo2);
                }
            }
            return (h, mask(&sure) & h);
        }
    }
    (0, 0)
}
