//! The simplification operations of [`Path`], after OMPL's `PathSimplifier`: reduce
//! vertices, shortcuts between random points along the path, collapse of close vertices,
//! B-spline smoothing, and `simplify`, their sequence. Every change is validated by the
//! [`PathValidator`]; every operation keeps the old path when the new one is not shorter.
//! Cost: see the module doc of `path`.

use super::{length_of, Path, PathValidator};
use crate::local::Known;
use crate::sample::Engine;
use crate::space::Space;
use std::collections::HashSet;
use std::time::Instant;

/// OMPL's default range of a reduce-vertices or shortcut connection, as a fraction of the
/// path (states for reduce, length for shortcut).
pub const DEFAULT_RANGE_RATIO: f64 = 0.33;

/// OMPL's default snapping distance of shortcut points to a vertex, as a fraction of the
/// path's length.
pub const DEFAULT_SNAP_TO_VERTEX: f64 = 0.005;

/// Rounds of [`Path::simplify`]'s sequence at most (OMPL runs one; later rounds run only
/// while a round still shortens the path by [`SIMPLIFY_MIN_GAIN`]).
pub const SIMPLIFY_MAX_ROUNDS: usize = 8;

/// The relative gain below which [`Path::simplify`] stops repeating its sequence.
pub const SIMPLIFY_MIN_GAIN: f64 = 1e-4;

/// A uniform integer in lo..=hi.
fn uniform_int(rng: &mut impl Engine, lo: i64, hi: i64) -> i64 {
    let span = (hi - lo + 1) as f64;
    lo + ((rng.next_unit() * span) as i64).min(hi - lo)
}

/// The relative rounding slack of "not longer": a path of fewer states whose length is within
/// this fraction of the old one counts as no longer (collinear states dropped).
pub(crate) const LENGTH_SLACK: f64 = 1e-12;

impl<S: Space> Path<S> {
    pub(super) fn rows(&self) -> Vec<Vec<f64>> {
        self.to_states()
    }

    /// Replaces the states by `rows` when that is shorter than `before` (or as long, within
    /// [`LENGTH_SLACK`], with fewer states); whether it did.
    pub(super) fn keep_if_shorter(&mut self, rows: Vec<Vec<f64>>, before: f64) -> bool {
        // Fewer states at the same length (collinear states dropped) is a gain too; the slack
        // of 1e-12 of the length absorbs the rounding of a sum of collinear pieces against the
        // one distance that replaces them.
        let fewer = rows.len() < self.len();
        let flat = rows.concat();
        let len = length_of(&self.space, &flat, self.dim);
        if len < before || (fewer && len <= before + LENGTH_SLACK * before) {
            self.states = flat;
            true
        } else {
            false
        }
    }

    /// OMPL's `reduceVertices`: the direct motion first → end; then, up to `max_steps` times
    /// (0 = the number of states) or until `max_empty_steps` tries in a row (0 = the number
    /// of states) changed nothing, two random states at most `range_ratio` of the states
    /// apart are joined directly when the motion between them is valid, the states between
    /// dropped. Returns whether the path changed (got shorter).
    pub fn reduce_vertices(
        &mut self,
        v: &mut impl PathValidator,
        rng: &mut impl Engine,
        max_steps: usize,
        max_empty_steps: usize,
        range_ratio: f64,
    ) -> bool {
        let n = self.len();
        if n < 3 {
            return false;
        }
        let before = self.length();
        let (first, last) = (self.state(0).to_vec(), self.state(n - 1).to_vec());
        if v.motion(&first, &last, Known::Both) {
            return self.keep_if_shorter(vec![first, last], before);
        }
        let max_steps = if max_steps == 0 { n } else { max_steps };
        let max_empty = if max_empty_steps == 0 { n } else { max_empty_steps };
        let mut rows = self.rows();
        let mut changed = false;
        let (mut i, mut nochange) = (0, 0);
        while i < max_steps && nochange < max_empty {
            i += 1;
            nochange += 1;
            let count = rows.len() as i64;
            if count < 3 {
                break;
            }
            let max_n = count - 1;
            let range = 1 + (0.5 + count as f64 * range_ratio).floor() as i64;
            let p1 = uniform_int(rng, 0, max_n);
            let p2 = uniform_int(rng, (p1 - range).max(0), max_n.min(p1 + range));
            if (p1 - p2).abs() < 2 {
                // OMPL does not count this draw as a step (but as an empty one).
                i -= 1;
                continue;
            }
            let (a, b) = (p1.min(p2) as usize, p1.max(p2) as usize);
            let direct = self.space.distance(&rows[a], &rows[b]);
            let along: f64 = (a..b).map(|k| self.space.distance(&rows[k], &rows[k + 1])).sum();
            if direct >= along {
                continue;
            }
            if v.motion(&rows[a], &rows[b], Known::Both) {
                rows.drain(a + 1..b);
                nochange = 0;
                changed = true;
            }
        }
        changed && self.keep_if_shorter(rows, before)
    }

    /// OMPL's `shortcutPath`: up to `max_steps` times (0 = the number of states) or until
    /// `max_empty_steps` tries in a row (0 = the number of states) changed nothing, a random
    /// point p0 anywhere along the path and a random point p1 within `range_ratio` of the
    /// path's length of it (each snapped to a vertex closer than `snap_to_vertex` of the
    /// length) are joined directly when that is shorter than the path between them and the
    /// motion is valid: points inside segments become new states (a partial shortcut,
    /// which cuts corners that vertex-to-vertex connections cannot). The pieces of the old
    /// segments that the new states split are re-validated too. Returns whether the path
    /// changed (got shorter).
    pub fn shortcut(
        &mut self,
        v: &mut impl PathValidator,
        rng: &mut impl Engine,
        max_steps: usize,
        max_empty_steps: usize,
        range_ratio: f64,
        snap_to_vertex: f64,
    ) -> bool {
        let n = self.len();
        if n < 3 {
            return false;
        }
        let before = self.length();
        let max_steps = if max_steps == 0 { n } else { max_steps };
        let max_empty = if max_empty_steps == 0 { n } else { max_empty_steps };
        let mut rows = self.rows();
        let dist = |rows: &[Vec<f64>]| {
            let mut d = vec![0.0; rows.len()];
            for j in 1..rows.len() {
                d[j] = d[j - 1] + self.space.distance(&rows[j - 1], &rows[j]);
            }
            d
        };
        let mut dists = dist(&rows);
        let mut changed = false;
        let mut nochange = 0;
        let mut s0 = vec![0.0; self.dim];
        let mut s1 = vec![0.0; self.dim];
        // Where a point along the path falls: its segment, and the vertex it snaps to.
        let locate = |dists: &[f64], p: f64, threshold: f64| -> (i64, i64) {
            let mut pos = dists.partition_point(|&d| d < p).min(dists.len() - 1);
            if pos == 0 || dists[pos] - p <= threshold {
                return (pos as i64, pos as i64);
            }
            while pos > 0 && p < dists[pos] {
                pos -= 1;
            }
            let index = if p - dists[pos] <= threshold { pos as i64 } else { -1 };
            (pos as i64, index)
        };
        for _ in 0..max_steps {
            if nochange >= max_empty {
                break;
            }
            nochange += 1;
            let total = *dists.last().expect("at least 3 states");
            if total.is_nan() || total <= 0.0 {
                break;
            }
            let threshold = total * snap_to_vertex;
            let rd = range_ratio * total;
            let p0 = rng.next_unit() * total;
            let (lo, hi) = ((p0 - rd).max(0.0), (p0 + rd).min(total));
            let p1 = lo + rng.next_unit() * (hi - lo);
            let (mut pos0, mut index0) = locate(&dists, p0, threshold);
            let (mut pos1, mut index1) = locate(&dists, p1, threshold);
            if pos0 == pos1
                || index0 == pos1
                || index1 == pos0
                || pos0 + 1 == index1
                || pos1 + 1 == index0
                || (index0 >= 0 && index1 >= 0 && (index0 - index1).abs() < 2)
            {
                continue;
            }
            let (mut q0, mut q1) = (p0, p1);
            if pos0 > pos1 {
                std::mem::swap(&mut pos0, &mut pos1);
                std::mem::swap(&mut index0, &mut index1);
                std::mem::swap(&mut q0, &mut q1);
            }
            let (pos0, pos1) = (pos0 as usize, pos1 as usize);
            let point = |pos: usize, index: i64, p: f64, out: &mut Vec<f64>| {
                if index >= 0 {
                    out.copy_from_slice(&rows[index as usize]);
                } else {
                    let t = (p - dists[pos]) / (dists[pos + 1] - dists[pos]);
                    self.space.interpolate(&rows[pos], &rows[pos + 1], t.clamp(0.0, 1.0), out);
                }
            };
            point(pos0, index0, q0, &mut s0);
            point(pos1, index1, q1, &mut s1);
            // The path from s0 to s1, against the direct motion.
            let head = if index0 >= 0 {
                dists[pos0 + 1] - dists[pos0]
            } else {
                self.space.distance(&s0, &rows[pos0 + 1])
            };
            let tail = if index1 >= 0 { 0.0 } else { self.space.distance(&rows[pos1], &s1) };
            let along = head + (dists[pos1] - dists[pos0 + 1]) + tail;
            let direct = self.space.distance(&s0, &s1);
            if direct >= along * (1.0 - 1e-12) {
                continue;
            }
            let ok = (index0 >= 0 || v.state(&s0))
                && (index1 >= 0 || v.state(&s1))
                && v.motion(&s0, &s1, Known::Both)
                && (index0 >= 0 || v.motion(&rows[pos0], &s0, Known::Both))
                && (index1 >= 0 || v.motion(&s1, &rows[pos1 + 1], Known::Both));
            if !ok {
                continue;
            }
            let mut next: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
            next.extend(rows[..=pos0].iter().cloned());
            if index0 < 0 {
                next.push(s0.clone());
            }
            if index1 < 0 {
                next.push(s1.clone());
                next.extend(rows[pos1 + 1..].iter().cloned());
            } else {
                next.extend(rows[pos1..].iter().cloned());
            }
            rows = next;
            dists = dist(&rows);
            changed = true;
            nochange = 0;
        }
        changed && self.keep_if_shorter(rows, before)
    }

    /// OMPL's `collapseCloseVertices`: up to `max_steps` times (0 = the number of states) or
    /// until `max_empty_steps` tries in a row (0 = the number of states) changed nothing,
    /// the closest pair of non-consecutive states is joined directly when the motion is
    /// valid (the states between dropped; a pair whose motion is invalid is not tried
    /// again). Returns whether the path changed (got shorter). Cost: O(n²) distances per step.
    pub fn collapse_close_vertices(
        &mut self,
        v: &mut impl PathValidator,
        max_steps: usize,
        max_empty_steps: usize,
    ) -> bool {
        let n = self.len();
        if n < 3 {
            return false;
        }
        let before = self.length();
        let max_steps = if max_steps == 0 { n } else { max_steps };
        let max_empty = if max_empty_steps == 0 { n } else { max_empty_steps };
        let mut rows = self.rows();
        // Original ids of the states, to remember the pairs that failed.
        let mut ids: Vec<usize> = (0..n).collect();
        let mut failed: HashSet<(usize, usize)> = HashSet::new();
        let mut changed = false;
        let mut nochange = 0;
        for _ in 0..max_steps {
            if nochange >= max_empty {
                break;
            }
            nochange += 1;
            let mut best: Option<(f64, usize, usize)> = None;
            for i in 0..rows.len() {
                for j in i + 2..rows.len() {
                    if failed.contains(&(ids[i], ids[j])) {
                        continue;
                    }
                    let d = self.space.distance(&rows[i], &rows[j]);
                    if best.is_none_or(|(b, _, _)| d < b) {
                        best = Some((d, i, j));
                    }
                }
            }
            let Some((d, i, j)) = best else { break };
            let along: f64 = (i..j).map(|k| self.space.distance(&rows[k], &rows[k + 1])).sum();
            if d < along && v.motion(&rows[i], &rows[j], Known::Both) {
                rows.drain(i + 1..j);
                ids.drain(i + 1..j);
                changed = true;
                nochange = 0;
            } else {
                failed.insert((ids[i], ids[j]));
            }
        }
        changed && self.keep_if_shorter(rows, before)
    }

    /// OMPL's `smoothBSpline`: up to `max_steps` passes, each subdividing the path and then
    /// moving every other state b (between a and c) to the midpoint of the midpoints of
    /// a–b and b–c when both new motions are valid, the move is longer than `min_change`
    /// and it shortens the path there; a pass that moves nothing ends it. Returns whether
    /// the path changed (got shorter); when it did not, the path is left as it was (not
    /// subdivided).
    pub fn smooth_bspline(&mut self, v: &mut impl PathValidator, max_steps: usize, min_change: f64) -> bool {
        if self.len() < 3 {
            return false;
        }
        let before = self.length();
        let old = self.states.clone();
        let (mut t1, mut t2) = (vec![0.0; self.dim], vec![0.0; self.dim]);
        for _ in 0..max_steps {
            let snapshot = self.states.clone();
            self.subdivide();
            let mut rows = self.rows();
            let n1 = rows.len() - 1;
            // The midpoints and the pieces of the old segments are new motions: each is
            // validated (the first and last here, the others at the vertex they touch); a
            // pass with a piece the validator rejects is undone, and ends the smoothing.
            let mut ok = (1..n1).step_by(2).all(|k| v.state(&rows[k]))
                && v.motion(&rows[0], &rows[1], Known::Both)
                && v.motion(&rows[n1 - 1], &rows[n1], Known::Both);
            let mut moved = 0;
            let mut i = 2;
            while ok && i < n1 {
                self.space.interpolate(&rows[i - 1], &rows[i], 0.5, &mut t1);
                self.space.interpolate(&rows[i], &rows[i + 1], 0.5, &mut t2);
                let m = t1.clone();
                self.space.interpolate(&m, &t2, 0.5, &mut t1);
                let old_local =
                    self.space.distance(&rows[i - 1], &rows[i]) + self.space.distance(&rows[i], &rows[i + 1]);
                let new_local =
                    self.space.distance(&rows[i - 1], &t1) + self.space.distance(&t1, &rows[i + 1]);
                if self.space.distance(&rows[i], &t1) > min_change
                    && new_local < old_local
                    && v.state(&t1)
                    && v.motion(&rows[i - 1], &t1, Known::Both)
                    && v.motion(&t1, &rows[i + 1], Known::Both)
                {
                    rows[i].copy_from_slice(&t1);
                    moved += 1;
                } else {
                    ok = v.motion(&rows[i - 1], &rows[i], Known::Both)
                        && v.motion(&rows[i], &rows[i + 1], Known::Both);
                }
                i += 2;
            }
            if !ok || moved == 0 {
                self.states = snapshot;
                break;
            }
            self.states = rows.concat();
        }
        if self.length() < before {
            true
        } else {
            self.states = old;
            false
        }
    }

    /// OMPL's `simplify`: reduce vertices, collapse close vertices, reduce vertices again
    /// (up to 5 times while it helps), shortcut (up to 5 times while it helps), then a
    /// B-spline smoothing (3 passes, changes above 1% of the length); each step once at
    /// least, the repeats only before `deadline` (`None`: no deadline). Beyond OMPL's: two
    /// more shortcut passes (4n steps each, ranges 0.1 and 0.5 of the length) and a reduce
    /// close each round, and the whole sequence runs again (up to `SIMPLIFY_MAX_ROUNDS`, 8,
    /// rounds, before the deadline) while a round still shortens the path by
    /// `SIMPLIFY_MIN_GAIN`, 1e-4 of its length. Returns whether the path got shorter.
    pub fn simplify(
        &mut self,
        v: &mut impl PathValidator,
        rng: &mut impl Engine,
        deadline: Option<Instant>,
    ) -> bool {
        if self.len() < 3 {
            return false;
        }
        let time_left = || deadline.is_none_or(|d| Instant::now() < d);
        let start = self.length();
        for round in 0..SIMPLIFY_MAX_ROUNDS {
            if round > 0 && !time_left() {
                break;
            }
            let before = self.length();
            let mut more = self.reduce_vertices(v, rng, 0, 0, DEFAULT_RANGE_RATIO);
            if round == 0 || time_left() {
                self.collapse_close_vertices(v, 0, 0);
            }
            let mut times = 0;
            while more && time_left() && times < 5 {
                times += 1;
                more = self.reduce_vertices(v, rng, 0, 0, DEFAULT_RANGE_RATIO);
            }
            let mut times = 0;
            loop {
                let more = self.shortcut(v, rng, 0, 0, DEFAULT_RANGE_RATIO, DEFAULT_SNAP_TO_VERTEX);
                times += 1;
                if !(more && time_left() && times < 5) {
                    break;
                }
            }
            if round == 0 || time_left() {
                let min_change = self.length() / 100.0;
                self.smooth_bspline(v, 3, min_change);
            }
            // Beyond OMPL: short-range shortcuts tighten the corners the spline left, long
            // ones the detours; then drop the states they made redundant.
            if round == 0 || time_left() {
                for range in [0.1, 0.5] {
                    let n = self.len();
                    self.shortcut(v, rng, 4 * n, 0, range, DEFAULT_SNAP_TO_VERTEX);
                }
                self.reduce_vertices(v, rng, 0, 0, DEFAULT_RANGE_RATIO);
            }
            if before - self.length() <= SIMPLIFY_MIN_GAIN * before {
                break;
            }
        }
        self.length() < start
    }

    /// OMPL's `simplifyMax`: [`Path::simplify`] without a deadline.
    pub fn simplify_max(&mut self, v: &mut impl PathValidator, rng: &mut impl Engine) -> bool {
        self.simplify(v, rng, None)
    }
}
