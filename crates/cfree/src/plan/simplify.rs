//! Path post-processing: length, shortcutting, re-interpolation.
//!
//! `shortcut` follows OMPL's `PathSimplifier`: first *reduce vertices* (pick two random
//! waypoints, join them directly when the motion is valid, dropping those between), then
//! *partial shortcuts* between random points inside segments (which also cut corners the
//! waypoints cannot), then reduce again. Every accepted shortcut was validated by the motion
//! validator; the result never gets longer (each step is kept only if it shortens). Cost:
//! O(n) motion checks per pass for n waypoints.

use super::ctx::Ctx;
use crate::local::Known;
use crate::space::Space;

/// Sum of the distances between consecutive states.
pub fn path_length<S: Space + ?Sized>(space: &S, path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum()
}

/// The path with states inserted so that consecutive states are at most `step` apart
/// (along each segment's geodesic); waypoints are kept.
pub fn interpolate_path<S: Space + ?Sized>(space: &S, path: &[Vec<f64>], step: f64) -> Vec<Vec<f64>> {
    let Some(first) = path.first() else { return vec![] };
    let mut out = vec![first.clone()];
    for w in path.windows(2) {
        let d = space.distance(&w[0], &w[1]);
        let n = if step > 0.0 { ((d / step).ceil() as usize).clamp(1, 1 << 20) } else { 1 };
        for i in 1..n {
            let mut q = vec![0.0; w[0].len()];
            space.interpolate(&w[0], &w[1], i as f64 / n as f64, &mut q);
            out.push(q);
        }
        out.push(w[1].clone());
    }
    out
}

fn reduce_vertices<S: Space + Clone, V: FnMut(&[f64]) -> bool>(
    ctx: &mut Ctx<'_, S, V>,
    mut path: Vec<Vec<f64>>,
) -> Vec<Vec<f64>> {
    // Direct connection first: the straight answer when it is free.
    if path.len() > 2 && ctx.motion_known(&path[0].clone(), &path[path.len() - 1].clone(), Known::Both) {
        let last = path.pop().expect("non-empty");
        path.truncate(1);
        path.push(last);
        return path;
    }
    let max_steps = path.len();
    let mut empty = 0;
    for _ in 0..max_steps {
        if path.len() <= 2 || empty > max_steps / 2 {
            break;
        }
        let n = path.len();
        let i = ctx.index(n);
        let span = 1 + ctx.index(((n as f64 * 0.33) as usize).max(2));
        let j = if ctx.unit() < 0.5 { i + span } else { i.wrapping_sub(span) };
        let (i, j) = (i.min(j), i.max(j));
        if j >= n || j - i < 2 {
            empty += 1;
            continue;
        }
        let (a, b) = (path[i].clone(), path[j].clone());
        if ctx.motion_known(&a, &b, Known::Both) {
            path.drain(i + 1..j);
            empty = 0;
        } else {
            empty += 1;
        }
    }
    path
}

fn partial_shortcuts<S: Space + Clone, V: FnMut(&[f64]) -> bool>(
    ctx: &mut Ctx<'_, S, V>,
    mut path: Vec<Vec<f64>>,
) -> Vec<Vec<f64>> {
    let tries = 2 * path.len() + 20;
    let mut fails = 0;
    for _ in 0..tries {
        if path.len() < 3 || fails > path.len() + 10 {
            break;
        }
        let n = path.len();
        // Two points on segments s1 < s2: fractions t1, t2 along them.
        let (mut s1, mut s2) = (ctx.index(n - 1), ctx.index(n - 1));
        if s1 == s2 {
            fails += 1;
            continue;
        }
        if s1 > s2 {
            std::mem::swap(&mut s1, &mut s2);
        }
        let (t1, t2) = (ctx.unit(), ctx.unit());
        let mut p1 = vec![0.0; path[0].len()];
        let mut p2 = p1.clone();
        ctx.space.interpolate(&path[s1], &path[s1 + 1], t1, &mut p1);
        ctx.space.interpolate(&path[s2], &path[s2 + 1], t2, &mut p2);
        let old = ctx.space.distance(&p1, &path[s1 + 1])
            + path_length(&ctx.space, &path[s1 + 1..=s2])
            + ctx.space.distance(&path[s2], &p2);
        let new = ctx.space.distance(&p1, &p2);
        if new >= old * (1.0 - 1e-9) {
            fails += 1;
            continue;
        }
        // The pieces a → p1 and p2 → b are sub-geodesics of validated segments, but they
        // are re-validated so that the whole new path is checked as it will be reported
        // (p2 by the first motion, p1 by the second).
        if ctx.motion(&p1, &p2)
            && ctx.motion(&path[s1].clone(), &p1)
            && ctx.motion_known(&p2, &path[s2 + 1].clone(), Known::Both)
        {
            let tail = path.split_off(s2 + 1);
            path.truncate(s1 + 1);
            path.push(p1);
            path.push(p2);
            path.extend(tail);
            fails = 0;
        } else {
            fails += 1;
        }
    }
    path
}

/// Drops waypoints that are within 1e-12 of their neighbour (left by partial shortcuts at
/// t = 0 or 1).
fn dedup<S: Space>(space: &S, mut path: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let mut i = 1;
    while i < path.len() {
        if space.distance(&path[i - 1], &path[i]) <= 1e-12 && (i + 1 < path.len() || path.len() > 2) {
            if i + 1 == path.len() {
                path.remove(i - 1);
            } else {
                path.remove(i);
            }
        } else {
            i += 1;
        }
    }
    path
}

/// Shortens a valid path by shortcutting; the result starts and ends at the same states.
pub(crate) fn shortcut<S: Space + Clone, V: FnMut(&[f64]) -> bool>(
    ctx: &mut Ctx<'_, S, V>,
    path: Vec<Vec<f64>>,
) -> Vec<Vec<f64>> {
    let before = path_length(&ctx.space, &path);
    let p = reduce_vertices(ctx, path.clone());
    let p = partial_shortcuts(ctx, p);
    let p = reduce_vertices(ctx, p);
    let p = dedup(&ctx.space, p);
    if path_length(&ctx.space, &p) <= before {
        p
    } else {
        path
    }
}
