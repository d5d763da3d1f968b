//! Checking a path, and OMPL's `checkAndRepair`: an interior state whose motions are invalid
//! is replaced by a valid state sampled near it, so that both its motions are valid. Cost:
//! one state check per state and one motion check per segment; a repair at most `attempts`
//! samples and two motion checks each.

use super::{Path, PathValidator};
use crate::local::Known;
use crate::sample::Engine;
use crate::space::Space;

impl<S: Space> Path<S> {
    /// Whether every state is valid and every motion between consecutive states is.
    pub fn check(&self, v: &mut impl PathValidator) -> bool {
        let n = self.len();
        (0..n).all(|i| v.state(self.state(i)))
            && (1..n).all(|i| v.motion(self.state(i - 1), self.state(i), Known::Both))
    }

    /// A state near `center`: the geodesic from it towards a uniform sample of the space,
    /// cut at a uniform distance in [0, radius).
    fn sample_near(&self, rng: &mut impl Engine, center: &[f64], radius: f64, out: &mut [f64]) {
        let mut u = vec![0.0; self.space.unit_dim()];
        rng.fill_units(&mut u);
        let mut far = vec![0.0; self.dim];
        self.space.map_unit(&u, &mut far);
        let d = self.space.distance(center, &far);
        let r = radius * rng.next_unit();
        let t = if d > r && d > 0.0 { r / d } else { 1.0 };
        self.space.interpolate(center, &far, t, out);
        self.space.enforce_bounds(out);
    }

    /// OMPL's `checkAndRepair`: walks the path; where the motion into state i (or, for the
    /// state before the last, out of it) is invalid, state i is replaced by a valid state
    /// sampled near it (near the midpoint of its neighbours' span when it is itself
    /// invalid), up to `attempts` samples. The first and last states are never changed (a
    /// path invalid there cannot be repaired). Returns (whether the path was valid, whether
    /// it is valid now); a failed repair leaves the path as it was.
    pub fn check_and_repair(
        &mut self,
        v: &mut impl PathValidator,
        rng: &mut impl Engine,
        attempts: usize,
    ) -> (bool, bool) {
        let n = self.len();
        if n == 0 {
            return (true, true);
        }
        if !v.state(self.state(0)) || !v.state(self.state(n - 1)) {
            return (false, false);
        }
        if n == 1 {
            return (true, true);
        }
        if self.check(v) {
            return (true, true);
        }
        let old = self.states.clone();
        let d = self.dim;
        let mut q = vec![0.0; d];
        let mut center = vec![0.0; d];
        // Whether state i and the motion into it are valid, and out of it too when the next state is
        // the last (which cannot move).
        fn ok_at<S: Space>(p: &Path<S>, v: &mut impl PathValidator, i: usize) -> bool {
            let n = p.len();
            v.state(p.state(i))
                && v.motion(p.state(i - 1), p.state(i), Known::Both)
                && (i + 2 != n || v.motion(p.state(i), p.state(i + 1), Known::Both))
        }
        let mut repaired = n > 2 || v.motion(self.state(0), self.state(1), Known::Both);
        for i in 1..n.saturating_sub(1) {
            if ok_at(self, v, i) {
                continue;
            }
            let radius = if v.state(self.state(i)) {
                center.copy_from_slice(self.state(i));
                self.space.distance(self.state(i - 1), self.state(i))
            } else {
                let next = (i + 1..n - 1).find(|&j| v.state(self.state(j))).unwrap_or(n - 1);
                self.space.interpolate(self.state(i - 1), self.state(next), 0.5, &mut center);
                self.space
                    .distance(self.state(i - 1), &center)
                    .max(self.space.distance(self.state(i - 1), self.state(i)))
            };
            let prev = self.states[i * d..(i + 1) * d].to_vec();
            let mut fixed = false;
            for _ in 0..attempts {
                self.sample_near(rng, &center, radius, &mut q);
                if !v.state(&q) {
                    continue;
                }
                self.states[i * d..(i + 1) * d].copy_from_slice(&q);
                if ok_at(self, v, i) {
                    fixed = true;
                    break;
                }
                self.states[i * d..(i + 1) * d].copy_from_slice(&prev);
            }
            if !fixed {
                repaired = false;
                break;
            }
        }
        if !repaired {
            self.states = old;
        }
        (false, repaired)
    }
}
