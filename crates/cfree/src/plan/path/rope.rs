//! OMPL's two newer path operations on [`Path`]: [`Path::rope_shortcut`] (`ropeShortcutPath`,
//! RRT-Rope's deterministic shortening: subdivide at a step, then join each state to the
//! farthest one it sees) and [`Path::perturb`] (`perturbPath`: random local moves of points
//! on the path, kept when they lower an additive motion cost — the operation for costs that
//! are not the metric, which shortcutting cannot improve). Every change is validated by the
//! [`PathValidator`]; the first and last states never change.
//!
//! Costs: `rope_shortcut` on m states after subdivision (m ≈ length / delta) makes at most
//! m − 2 − i motion checks from state i, and restarts from the first state after each
//! shortcut, so O(m²) checks per shortcut in the worst case (an already straight path: m),
//! plus one check of each piece the subdivisions make (about one pass over the path and
//! one over each shortcut);
//! `perturb` two state and four motion checks per step at most, O(n) cost evaluations per
//! accepted step for n states.

use super::{length_of, Path, PathValidator};
use crate::local::Known;
use crate::sample::Engine;
use crate::space::Space;

/// OMPL's default `delta` of `ropeShortcutPath`, as a fraction of the space's extent (OMPL's
/// default is an absolute 1.0, which is too coarse for unit spaces and too fine for large
/// ones).
pub const DEFAULT_ROPE_DELTA_FRACTION: f64 = 0.01;

/// OMPL's default `equivalenceTolerance` of `ropeShortcutPath`: a stretch whose length is
/// within this fraction of `delta` of its direct motion is taken as straight already.
pub const DEFAULT_ROPE_EQUIVALENCE: f64 = 0.1;

/// OMPL's focus of the half-normal that picks where `perturbPath` moves the path: the
/// distance along the cost-sorted segments has a standard deviation of the length / 20.
const PERTURB_FOCUS: f64 = 20.0;

/// The states spread evenly between `a` and `b` (neither included) so that consecutive ones
/// are at most `delta` apart: ⌊d / delta⌋ of them, as OMPL's.
fn fill<S: Space>(space: &S, a: &[f64], b: &[f64], delta: f64) -> Vec<Vec<f64>> {
    let d = space.distance(a, b);
    if d.is_nan() || d <= delta {
        return vec![];
    }
    let k = ((d / delta).floor() as usize).min(1 << 20);
    let t = 1.0 / (k + 1) as f64;
    (1..=k)
        .map(|j| {
            let mut q = vec![0.0; a.len()];
            space.interpolate(a, b, t * j as f64, &mut q);
            q
        })
        .collect()
}

/// A point at distance `at` along the path (clamped to it): `(pos, index)` as OMPL's
/// `selectAlongPath` — `index` the vertex it snaps to (closer than `threshold`), else −1 and
/// the point lies in segment `pos` → `pos + 1`.
fn locate(dists: &[f64], at: f64, threshold: f64) -> (usize, i64) {
    let at = at.clamp(0.0, *dists.last().expect("a path has states"));
    let mut pos = dists.partition_point(|&d| d < at).min(dists.len() - 1);
    if pos == 0 || dists[pos] - at < threshold {
        return (pos, pos as i64);
    }
    while pos > 0 && at < dists[pos] {
        pos -= 1;
    }
    let index = if at - dists[pos] < threshold { pos as i64 } else { -1 };
    (pos, index)
}

/// [`fill`], when every piece between consecutive states (and every new state) passes `v`:
/// under discrete validation the pieces of a valid motion are checked at other states than
/// the motion was, so each is checked as it will stand in the path. `None` when one fails
/// (a point of the motion found in collision).
fn fill_checked<S: Space>(
    space: &S,
    v: &mut impl PathValidator,
    a: &[f64],
    b: &[f64],
    delta: f64,
) -> Option<Vec<Vec<f64>>> {
    let mid = fill(space, a, b, delta);
    let ok = mid.iter().all(|q| v.state(q))
        && (mid.is_empty()
            || std::iter::once(a)
                .chain(mid.iter().map(|q| q.as_slice()))
                .zip(mid.iter().map(|q| q.as_slice()).chain(std::iter::once(b)))
                .all(|(p, q)| v.motion(p, q, Known::Both)));
    ok.then_some(mid)
}

impl<S: Space> Path<S> {
    /// OMPL's `ropeShortcutPath` (Petit and Desbiens, RRT-Rope, 2021): the path is subdivided
    /// so that consecutive states are at most `delta` apart; then from each state i in turn,
    /// the farthest state j that a valid direct motion reaches replaces the stretch between
    /// them (subdivided at `delta` again) when that is shorter, and the scan starts over from
    /// the first state. A stretch within `equivalence_tolerance` × `delta` of its direct
    /// motion is taken as straight (the scan moves on to the next i); a direct motion from i
    /// to the goal ends the operation. Deterministic: no random choices. Returns whether the
    /// path changed (got shorter); the subdivision is kept only with a shortcut. `delta`
    /// must be > 0 (0 or less: nothing is done, false). Beyond OMPL's: every piece the
    /// subdivisions make is validated as it stands (a segment of the path whose pieces do
    /// not all pass stays whole; a shortcut whose pieces do not is not taken), so the result
    /// passes `v` segment by segment.
    pub fn rope_shortcut(
        &mut self,
        v: &mut impl PathValidator,
        delta: f64,
        equivalence_tolerance: f64,
    ) -> bool {
        if self.len() < 3 || !(delta > 0.0 && delta.is_finite()) {
            return false;
        }
        let before = self.length();
        let old = self.rows();
        let mut rows = vec![old[0].clone()];
        for w in old.windows(2) {
            // A segment whose pieces do not all pass stays whole.
            rows.extend(fill_checked(&self.space, v, &w[0], &w[1], delta).unwrap_or_default());
            rows.push(w[1].clone());
        }
        let cumulative = |rows: &[Vec<f64>]| {
            let mut c = vec![0.0; rows.len()];
            for k in 1..rows.len() {
                c[k] = c[k - 1] + self.space.distance(&rows[k - 1], &rows[k]);
            }
            c
        };
        let mut costs = cumulative(&rows);
        let equivalent = equivalence_tolerance.max(0.0) * delta;
        let mut changed = false;
        let mut i = 0;
        // Each shortcut shortens by more than `equivalent`; the cap bounds the work where
        // that is 0 (a zero tolerance) and rounding could shorten forever.
        let mut cuts_left = 4 * rows.len() + 16;
        'scan: while i + 2 < rows.len() && cuts_left > 0 {
            let mut j = rows.len() - 1;
            while j > i + 1 {
                if v.motion(&rows[i], &rows[j], Known::Both) {
                    let direct = self.space.distance(&rows[i], &rows[j]);
                    let along = costs[j] - costs[i];
                    if along - direct < equivalent {
                        if j == rows.len() - 1 {
                            break 'scan;
                        }
                        break;
                    }
                    // A shortcut whose pieces do not all pass is not taken.
                    let mid = if direct < along {
                        fill_checked(&self.space, v, &rows[i], &rows[j], delta)
                    } else {
                        None
                    };
                    if let Some(mid) = mid {
                        let last = j == rows.len() - 1;
                        rows.splice(i + 1..j, mid);
                        costs = cumulative(&rows);
                        changed = true;
                        cuts_left -= 1;
                        if last {
                            break 'scan;
                        }
                        i = 0;
                        continue 'scan;
                    }
                }
                j -= 1;
            }
            i += 1;
        }
        changed && self.keep_if_shorter(rows, before)
    }

    /// OMPL's `perturbPath`: up to `max_steps` times (0 = the number of states) or until
    /// `max_empty_steps` tries in a row (0 = the number of states) changed nothing, a point
    /// of the path is picked — along the segments sorted by decreasing `motion_cost`, at a
    /// half-normal distance (standard deviation the length / 20), so mostly on the costliest
    /// segments — and moved `step_size` towards a uniform sample; the stretch from
    /// `step_size` / 2 before it to `step_size` / 2 after it (points snapped to a vertex
    /// closer than `snap_to_vertex` of the length) is replaced by the motions through the
    /// moved point when they are valid and their cost is lower. `motion_cost(a, b)` is an
    /// additive motion cost (the objective's; the metric distance gives length, which
    /// shortcutting improves faster). Returns whether the path changed; the path's total
    /// cost never rises (the old path is kept if rounding would make it), its length may.
    #[allow(clippy::too_many_arguments)]
    pub fn perturb(
        &mut self,
        v: &mut impl PathValidator,
        rng: &mut impl Engine,
        motion_cost: &mut impl FnMut(&[f64], &[f64]) -> f64,
        step_size: f64,
        max_steps: usize,
        max_empty_steps: usize,
        snap_to_vertex: f64,
    ) -> bool {
        let n = self.len();
        if n < 2 || !(step_size > 0.0 && step_size.is_finite()) {
            return false;
        }
        let max_steps = if max_steps == 0 { n } else { max_steps };
        let max_empty = if max_empty_steps == 0 { n } else { max_empty_steps };
        let mut rows = self.rows();
        let total_cost = |rows: &[Vec<f64>], c: &mut dyn FnMut(&[f64], &[f64]) -> f64| -> f64 {
            rows.windows(2).map(|w| c(&w[0], &w[1])).sum()
        };
        let before = total_cost(&rows, motion_cost);
        let (mut sample, mut unit) = (vec![0.0; self.dim], vec![0.0; self.space.unit_dim()]);
        let (mut s_before, mut s_after, mut s_new) =
            (vec![0.0; self.dim], vec![0.0; self.dim], vec![0.0; self.dim]);
        let mut changed = false;
        let mut nochange = 0;
        for _ in 0..max_steps {
            if nochange >= max_empty {
                break;
            }
            nochange += 1;
            let mut dists = vec![0.0; rows.len()];
            for k in 1..rows.len() {
                dists[k] = dists[k - 1] + self.space.distance(&rows[k - 1], &rows[k]);
            }
            let length = *dists.last().expect("at least 2 states");
            if !(length > 0.0 && length.is_finite()) {
                break;
            }
            // Segments by decreasing cost (ties by index), and a distance into that order.
            let mut order: Vec<(f64, f64, usize)> = (0..rows.len() - 1)
                .map(|k| (dists[k + 1] - dists[k], motion_cost(&rows[k], &rows[k + 1]), k))
                .collect();
            order.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.2.cmp(&b.2)));
            let mut bias = half_normal(rng, length, PERTURB_FOCUS);
            let mut z = 0;
            if bias >= length {
                z = order.len() - 1;
                bias = order[z].0;
            } else {
                while z + 1 < order.len() && bias - order[z].0 > f64::EPSILON {
                    bias -= order[z].0;
                    z += 1;
                }
            }
            let at = dists[order[z].2] + bias.min(order[z].0);
            let threshold = length * snap_to_vertex.max(0.0);
            let point = |pos: usize, index: i64, at: f64, out: &mut [f64]| {
                if index >= 0 {
                    out.copy_from_slice(&rows[index as usize]);
                } else {
                    let t = (at.clamp(0.0, length) - dists[pos]) / (dists[pos + 1] - dists[pos]);
                    self.space.interpolate(&rows[pos], &rows[pos + 1], t.clamp(0.0, 1.0), out);
                }
            };
            let (pos_mid, index_mid) = locate(&dists, at, threshold);
            let (pos_b, index_b) = locate(&dists, at - step_size / 2.0, threshold);
            let (pos_a, index_a) = locate(&dists, at + step_size / 2.0, threshold);
            if index_b >= 0 && index_b == index_a {
                continue;
            }
            // The first state kept before the new stretch, and the first one kept after it.
            let keep_to = if index_b >= 0 { index_b as usize } else { pos_b };
            let keep_from = if index_a >= 0 { index_a as usize } else { pos_a + 1 };
            if keep_from <= keep_to || (index_b >= 0 && index_b as usize == rows.len() - 1) || index_a == 0 {
                continue;
            }
            point(pos_mid, index_mid, at, &mut s_new);
            point(pos_b, index_b, at - step_size / 2.0, &mut s_before);
            point(pos_a, index_a, at + step_size / 2.0, &mut s_after);
            // A step of step_size from the picked point towards a uniform sample.
            rng.fill_units(&mut unit);
            self.space.map_unit(&unit, &mut sample);
            let d = self.space.distance(&s_new, &sample);
            if d.is_nan() || d <= 0.0 {
                continue;
            }
            let picked = s_new.clone();
            self.space.interpolate(&picked, &sample, (step_size / d).min(1.0), &mut s_new);
            // The cost of the stretch it would replace, against the new one.
            let mut along = 0.0;
            let mut prev: &[f64] = &s_before;
            for row in &rows[keep_to + 1..keep_from] {
                along += motion_cost(prev, row);
                prev = row;
            }
            along += motion_cost(prev, &s_after);
            let new_cost = motion_cost(&s_before, &s_new) + motion_cost(&s_new, &s_after);
            if new_cost.is_nan() || new_cost >= along {
                continue;
            }
            let ok = (index_b >= 0 || v.state(&s_before))
                && (index_a >= 0 || v.state(&s_after))
                && v.state(&s_new)
                && (index_b >= 0 || v.motion(&rows[keep_to], &s_before, Known::Both))
                && v.motion(&s_before, &s_new, Known::Both)
                && v.motion(&s_new, &s_after, Known::Both)
                && (index_a >= 0 || v.motion(&s_after, &rows[keep_from], Known::Both));
            if !ok {
                continue;
            }
            let mut next: Vec<Vec<f64>> = Vec::with_capacity(rows.len() + 3);
            next.extend(rows[..=keep_to].iter().cloned());
            if index_b < 0 {
                next.push(s_before.clone());
            }
            next.push(s_new.clone());
            if index_a < 0 {
                next.push(s_after.clone());
            }
            next.extend(rows[keep_from..].iter().cloned());
            rows = next;
            changed = true;
            nochange = 0;
        }
        if changed && total_cost(&rows, motion_cost) < before {
            self.states = rows.concat();
            debug_assert!(length_of(&self.space, &self.states, self.dim).is_finite());
            true
        } else {
            false
        }
    }
}

/// OMPL's `halfNormalReal(-length, 0, focus)`, negated: a distance in [0, length], half-normal
/// around 0 with standard deviation length / focus.
fn half_normal(rng: &mut impl Engine, length: f64, focus: f64) -> f64 {
    // Box–Muller; 1 − u keeps the logarithm finite.
    let (u1, u2) = (1.0 - rng.next_unit(), rng.next_unit());
    let g = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
    (g.abs() * length / focus).min(length)
}
