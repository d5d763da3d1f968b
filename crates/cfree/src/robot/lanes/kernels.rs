//! The lane kernels: FK over [`LANES`] configurations and the culled sphere tests, each
//! compiled twice from one `#[inline(always)]` body (AVX2, chosen at run time, and the
//! baseline), with the f32 arithmetic they share and the `sin`/`cos` polynomial. No
//! allocation; the cost is that of the module's doc (one FK and the culled tests a batch).

use super::cull::{overlaps, sphere_lanes_box};
#[cfg(target_arch = "x86_64")]
use super::simd::Avx2;
use super::simd::{Baseline, Isa};
use super::{Mask, Motion, Obs, Op, Sh, Var, F, LANES, ZERO};
use crate::robot::fk::POSE_LEN;

/// What the checks read and the scratch they write.
pub(super) struct Scene<'s> {
    pub(super) ranges: &'s [std::ops::Range<usize>],
    pub(super) centers: &'s [[f32; 3]],
    pub(super) radii: &'s [f32],
    pub(super) radii0: &'s [f32],
    pub(super) delta: f32,
    pub(super) bounds: &'s [([f32; 3], f32)],
    pub(super) plan: &'s [(usize, Vec<usize>)],
    pub(super) self_pairs: &'s [(usize, usize)],
    pub(super) obstacles: &'s [Obs],
    pub(super) aabbs: &'s [[f32; 6]],
    pub(super) poses: &'s [[F; POSE_LEN]],
    pub(super) world: &'s mut [[F; 3]],
    pub(super) bworld: &'s mut [[F; 3]],
    pub(super) sphere_done: &'s mut [bool],
    pub(super) bound_done: &'s mut [bool],
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(super) unsafe fn fk_avx2(ops: &[Op], q: &[[f64; LANES]], poses: &mut [[F; POSE_LEN]]) {
    fk_body(ops, q, poses)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
pub(super) unsafe fn flag_avx2(s: &mut Scene, active: Mask) -> (Mask, Mask) {
    flag_body::<Avx2>(s, active)
}

/// The baseline build's checks.
pub(super) fn flag_baseline(s: &mut Scene, active: Mask) -> (Mask, Mask) {
    flag_body::<Baseline>(s, active)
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
pub(super) fn sin_cos(x: &[f64; LANES]) -> (F, F) {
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
pub(super) fn fk_body(ops: &[Op], q: &[[f64; LANES]], poses: &mut [[F; POSE_LEN]]) {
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
pub(super) fn transform(t: &[F; POSE_LEN], c: [f32; 3]) -> [F; 3] {
    let mut w = [ZERO; 3];
    for r in 0..3 {
        for l in 0..LANES {
            w[r][l] = t[3 * r][l] * c[0] + t[3 * r + 1][l] * c[1] + t[3 * r + 2][l] * c[2] + t[9 + r][l];
        }
    }
    w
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

/// x·a + y·b + z·c per lane (a dot product of lanes with constants).
#[inline(always)]
fn dot_s<I: Isa>(x: I::V, y: I::V, z: I::V, a: f32, b: f32, c: f32) -> I::V {
    I::add(I::add(I::mul(x, I::splat(a)), I::mul(y, I::splat(b))), I::mul(z, I::splat(c)))
}

/// x² + y² + z² per lane.
#[inline(always)]
fn norm2<I: Isa>(x: I::V, y: I::V, z: I::V) -> I::V {
    I::add(I::add(I::mul(x, x), I::mul(y, y)), I::mul(z, z))
}

/// max(|p| − h, 0) per lane.
#[inline(always)]
fn excess<I: Isa>(p: I::V, h: f32) -> I::V {
    I::max0(I::sub(I::abs(p), I::splat(h)))
}

/// acc |= (g ≤ t) per lane.
#[inline(always)]
fn or_le<I: Isa>(acc: &mut I::M, g: I::V, t: f32) {
    *acc = I::or(*acc, I::le(g, I::splat(t)));
}

/// OR into `acc` the lanes where the sphere (c, r) meets the obstacle (touching counts):
/// with `sphere_r2` = (r + R)² for a sphere obstacle of radius R, and `r2` = r² for boxes
/// and cylinders. Branch-free: no bounding test first; one vector instruction per step.
#[inline(always)]
fn hits_into<I: Isa>(acc: &mut I::M, o: &Obs, c: &[F; 3], sphere_r2: f32, r2: f32) {
    let x = I::sub(I::load(&c[0]), I::splat(o.t[0]));
    let y = I::sub(I::load(&c[1]), I::splat(o.t[1]));
    let z = I::sub(I::load(&c[2]), I::splat(o.t[2]));
    match o.shape {
        Sh::Sphere(_) => or_le::<I>(acc, norm2::<I>(x, y, z), sphere_r2),
        Sh::Box(h) => {
            // p = Rᵀ d: column a of R dotted with d.
            let ex = excess::<I>(dot_s::<I>(x, y, z, o.r[0], o.r[3], o.r[6]), h[0]);
            let ey = excess::<I>(dot_s::<I>(x, y, z, o.r[1], o.r[4], o.r[7]), h[1]);
            let ez = excess::<I>(dot_s::<I>(x, y, z, o.r[2], o.r[5], o.r[8]), h[2]);
            or_le::<I>(acc, norm2::<I>(ex, ey, ez), r2);
        }
        Sh::Cylinder(radius, half) => {
            let px = dot_s::<I>(x, y, z, o.r[0], o.r[3], o.r[6]);
            let py = dot_s::<I>(x, y, z, o.r[1], o.r[4], o.r[7]);
            let pz = dot_s::<I>(x, y, z, o.r[2], o.r[5], o.r[8]);
            let rho = I::sqrt(I::add(I::mul(px, px), I::mul(py, py)));
            let er = I::max0(I::sub(rho, I::splat(radius)));
            let ez = excess::<I>(pz, half);
            or_le::<I>(acc, I::add(I::mul(er, er), I::mul(ez, ez)), r2);
        }
    }
}

/// [`hits_into`] for the sphere of radius `r` (inflated) or, when `sure`, of radius
/// `r0 − δ` (r0 the sphere's own radius; no lane when that is ≤ 0).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn sphere_vs_obstacle<I: Isa>(acc: &mut I::M, o: &Obs, c: &[F; 3], r: f32, r0: f32, delta: f32, sure: bool) {
    let radius = match o.shape {
        Sh::Sphere(radius) => radius,
        _ => 0.0,
    };
    if sure {
        hits_into::<I>(acc, o, c, sq_or_never(r0 + radius - delta), sq_or_never(r0 - delta));
    } else {
        hits_into::<I>(acc, o, c, (r + radius) * (r + radius), r * r);
    }
}

/// OR into `acc` the lanes where the square distance of a and b is ≤ `rr2`.
#[inline(always)]
fn pair_into<I: Isa>(acc: &mut I::M, a: &[F; 3], b: &[F; 3], rr2: f32) {
    let x = I::sub(I::load(&a[0]), I::load(&b[0]));
    let y = I::sub(I::load(&a[1]), I::load(&b[1]));
    let z = I::sub(I::load(&a[2]), I::load(&b[2]));
    or_le::<I>(acc, norm2::<I>(x, y, z), rr2);
}

/// [`transform`] through `I`'s instructions (the same operations in the same order).
#[inline(always)]
fn transform_into<I: Isa>(t: &[F; POSE_LEN], c: [f32; 3], out: &mut [F; 3]) {
    for r in 0..3 {
        let xy = I::add(
            I::mul(I::load(&t[3 * r]), I::splat(c[0])),
            I::mul(I::load(&t[3 * r + 1]), I::splat(c[1])),
        );
        let xyz = I::add(xy, I::mul(I::load(&t[3 * r + 2]), I::splat(c[2])));
        I::store(I::add(xyz, I::load(&t[9 + r])), &mut out[r]);
    }
}

impl Scene<'_> {
    #[inline(always)]
    fn link_bound<I: Isa>(&mut self, l: usize) -> [F; 3] {
        if !self.bound_done[l] {
            self.bound_done[l] = true;
            transform_into::<I>(&self.poses[l], self.bounds[l].0, &mut self.bworld[l]);
        }
        self.bworld[l]
    }

    #[inline(always)]
    fn link_spheres<I: Isa>(&mut self, l: usize) {
        if !self.sphere_done[l] {
            self.sphere_done[l] = true;
            for i in self.ranges[l].clone() {
                transform_into::<I>(&self.poses[l], self.centers[i], &mut self.world[i]);
            }
        }
    }
}

#[inline(always)]
fn flag_body<I: Isa>(s: &mut Scene, active: Mask) -> (Mask, Mask) {
    let plan = s.plan;
    let delta = s.delta;
    for (l, near) in plan {
        let l = *l;
        let bw = s.link_bound::<I>(l);
        let br = s.bounds[l].1;
        // The box around the link's bounding sphere in all lanes (exact min/max, scalar:
        // the same bits in both builds) culls the obstacles whose padded box it misses.
        let lanes_box = sphere_lanes_box(&bw, br);
        // One branch per link: its bounding sphere against all its remaining obstacles at
        // once (a branch per lane test was mispredicted often enough to cost more than the
        // tests).
        let mut any = I::none();
        for &k in near {
            if overlaps(&lanes_box, &s.aabbs[k]) {
                sphere_vs_obstacle::<I>(&mut any, &s.obstacles[k], &bw, br, -1.0, delta, false);
            }
        }
        if I::bits(any) & active == 0 {
            continue;
        }
        for &k in near {
            if !overlaps(&lanes_box, &s.aabbs[k]) {
                continue;
            }
            let o = &s.obstacles[k];
            let mut b = I::none();
            sphere_vs_obstacle::<I>(&mut b, o, &bw, br, -1.0, delta, false);
            if I::bits(b) & active == 0 {
                continue;
            }
            s.link_spheres::<I>(l);
            let mut h = I::none();
            for i in s.ranges[l].clone() {
                sphere_vs_obstacle::<I>(&mut h, o, &s.world[i], s.radii[i], s.radii0[i], delta, false);
            }
            let h = I::bits(h) & active;
            if h != 0 {
                // Rare (once per state in collision or near contact): the sure collisions.
                let mut sure = I::none();
                for i in s.ranges[l].clone() {
                    sphere_vs_obstacle::<I>(&mut sure, o, &s.world[i], s.radii[i], s.radii0[i], delta, true);
                }
                return (h, I::bits(sure) & h);
            }
        }
    }
    let pairs = s.self_pairs;
    // The pairs' bounding spheres all at once first: most free states have no pair near.
    let mut any = I::none();
    for &(a, b) in pairs {
        let (ra, rb) = (s.bounds[a].1, s.bounds[b].1);
        let (ba, bb) = (s.link_bound::<I>(a), s.link_bound::<I>(b));
        pair_into::<I>(&mut any, &ba, &bb, (ra + rb) * (ra + rb));
    }
    if I::bits(any) & active == 0 {
        return (0, 0);
    }
    for &(a, b) in pairs {
        let (ra, rb) = (s.bounds[a].1, s.bounds[b].1);
        let (ba, bb) = (s.link_bound::<I>(a), s.link_bound::<I>(b));
        let mut near = I::none();
        pair_into::<I>(&mut near, &ba, &bb, (ra + rb) * (ra + rb));
        if I::bits(near) & active == 0 {
            continue;
        }
        s.link_spheres::<I>(a);
        s.link_spheres::<I>(b);
        let mut h = I::none();
        for i in s.ranges[a].clone() {
            let wi = s.world[i];
            let ri = s.radii[i];
            let mut ni = I::none();
            pair_into::<I>(&mut ni, &wi, &bb, (ri + rb) * (ri + rb));
            if I::bits(ni) & active == 0 {
                continue;
            }
            for k in s.ranges[b].clone() {
                let rr = ri + s.radii[k];
                pair_into::<I>(&mut h, &wi, &s.world[k], rr * rr);
            }
        }
        let h = I::bits(h) & active;
        if h != 0 {
            // Each centre is within δ of its f64 value: the distance within 2δ.
            let mut sure = I::none();
            for i in s.ranges[a].clone() {
                for k in s.ranges[b].clone() {
                    let lo2 = sq_or_never(s.radii0[i] + s.radii0[k] - 2.0 * delta);
                    pair_into::<I>(&mut sure, &s.world[i], &s.world[k], lo2);
                }
            }
            return (h, I::bits(sure) & h);
        }
    }
    (0, 0)
}
