//! Culling of obstacles per link and batch: each obstacle's world axis-aligned box, padded
//! by the lane margin and rounded outwards to f32 (computed once per checker), against the
//! box around a link's bounding sphere in all [`LANES`](super::LANES) lanes (computed per
//! batch: exact min/max over the lanes, then ± the radius). A link-obstacle pair whose boxes
//! miss is skipped before any lane test. Why no answer changes: the lane test's f32 error is
//! below the margin, so a bounding sphere farther than the margin from the obstacle's box in
//! some axis never meets the obstacle there. Cost: 6 min/max reductions of 8 lanes per link
//! and batch, then 6 scalar compares per obstacle (against about 36 vector operations of a
//! box test).

use super::F;
use crate::robot::env::{Obstacle, Shape};

/// The world axis-aligned box of obstacle `o` (a box: Σⱼ |Rᵢⱼ| hⱼ about its centre; a
/// cylinder: |Rᵢ₂| h + r √(Rᵢ₀² + Rᵢ₁²); a sphere: r), padded by `pad` plus 1e-6 of its
/// distance from the origin and rounded outwards to f32. A link's bounding sphere that is
/// farther than the margin from this box in some axis cannot meet the obstacle in the lane
/// test (its f32 error is below the margin), so skipping it changes no answer.
pub(super) fn padded_aabb(o: &Obstacle, pad: f64) -> [f32; 6] {
    let p = &o.pose;
    let row = |i: usize| [p[3 * i], p[3 * i + 1], p[3 * i + 2]];
    let ext = |i: usize| -> f64 {
        let r = row(i);
        match o.shape {
            Shape::Box { half } => r[0].abs() * half[0] + r[1].abs() * half[1] + r[2].abs() * half[2],
            Shape::Cylinder { radius, half_length } => {
                r[2].abs() * half_length + radius * (r[0] * r[0] + r[1] * r[1]).sqrt()
            }
            Shape::Sphere { radius } => radius,
        }
    };
    let mut b = [0.0f32; 6];
    for i in 0..3 {
        let (c, e) = (p[9 + i], ext(i) * (1.0 + 1e-6));
        let pad = pad + 1e-6 * (c.abs() + e);
        b[i] = down32(c - e - pad);
        b[3 + i] = up32(c + e + pad);
    }
    b
}

/// The largest f32 ≤ x (−∞ for NaN: no culling).
fn down32(x: f64) -> f32 {
    let y = x as f32;
    if x.is_nan() {
        f32::NEG_INFINITY
    } else if (y as f64) > x {
        y.next_down()
    } else {
        y
    }
}

/// The least f32 ≥ x (+∞ for NaN).
fn up32(x: f64) -> f32 {
    let y = x as f32;
    if x.is_nan() {
        f32::INFINITY
    } else if (y as f64) < x {
        y.next_up()
    } else {
        y
    }
}

/// The axis-aligned box (lower x, y, z, upper x, y, z) around the spheres of radius `r`
/// at the centres `c` of every lane; min and max are exact, the ± r rounds as in any build.
#[inline(always)]
pub(super) fn sphere_lanes_box(c: &[F; 3], r: f32) -> [f32; 6] {
    let mut b = [0.0; 6];
    for i in 0..3 {
        let (mut lo, mut hi) = (c[i][0], c[i][0]);
        for &x in &c[i][1..] {
            lo = if x < lo { x } else { lo };
            hi = if x > hi { x } else { hi };
        }
        b[i] = lo - r;
        b[3 + i] = hi + r;
    }
    b
}

/// Whether two axis-aligned boxes overlap (touching counts); branch-free.
#[inline(always)]
pub(super) fn overlaps(a: &[f32; 6], b: &[f32; 6]) -> bool {
    (a[0] <= b[3]) & (b[0] <= a[3]) & (a[1] <= b[4]) & (b[1] <= a[4]) & (a[2] <= b[5]) & (b[2] <= a[5])
}
