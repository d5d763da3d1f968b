//! Valid-state samplers, OMPL's: states drawn until one passes the validity check, either
//! uniformly or biased towards the obstacles' boundaries (the classic narrow-passage
//! samplers). Each takes its uniform draws from a caller's source (the planner's sampler)
//! and every other random choice from a seeded [`Engine`], so the same seed gives the same
//! states.
//!
//! | name | OMPL class | one attempt |
//! |---|---|---|
//! | `uniform` | `UniformValidStateSampler` | a uniform state, valid? |
//! | `obstacle` | `ObstacleBasedValidStateSampler` (Amato et al. 1998) | a valid and an invalid uniform state (each up to `attempts` draws), then the last valid state on the motion from the valid one towards the invalid one |
//! | `gaussian` | `GaussianValidStateSampler` (Boor, Overmars & van der Stappen 1999) | a uniform state and one Gaussian-near it (std dev σ); if exactly one is valid, that one |
//! | `bridge` | `BridgeTestValidStateSampler` (Hsu et al. 2003) | an invalid uniform state and an invalid Gaussian-near one; their midpoint, if valid |
//!
//! Every sampler makes up to `attempts` attempts (OMPL's default 100) and reports failure
//! after them. σ defaults to [`STD_DEV_EXTENT_FRACTION`] of the space's largest distance, as
//! OMPL's `setStdDev` default (`magic::STD_DEV_AS_SPACE_EXTENT_FRACTION`). A Gaussian-near
//! state takes each coordinate of R^n and angle blocks from a normal around the centre
//! (OMPL's `sampleGaussian`), then the bounds are enforced; in spaces with quaternions or
//! opaque metrics it is the state at distance |N(0, σ)| towards a uniform state.
//! Cost per attempt: one or two uniform draws and one or two validity checks (obstacle: up
//! to 2·attempts draws and checks, then one check per `step` along the motion).

use super::Engine;
use crate::space::{Space, Topology};

named_choice! {
    /// Which valid-state sampler (parsed with `FromStr`, error `valid sampler`).
    pub enum ValidSamplerKind("valid sampler") {
        /// Uniform states until one is valid.
        Uniform = "uniform" | "uniformvalidstatesampler",
        /// Obstacle-based: the last valid state towards an invalid one.
        ObstacleBased = "obstacle" | "obstaclebased" | "obstaclebasedvalidstatesampler",
        /// Gaussian: one of a near pair that straddles an obstacle's boundary.
        Gaussian = "gaussian" | "gaussianvalidstatesampler",
        /// Bridge test: the valid midpoint of two invalid states.
        BridgeTest = "bridge" | "bridgetest" | "bridgetestvalidstatesampler",
    }
}

/// The names of the valid-state samplers.
pub const VALID_SAMPLER_NAMES: [&str; 4] = ValidSamplerKind::NAMES;

/// OMPL's default attempts per sample (`magic::MAX_VALID_SAMPLE_ATTEMPTS`).
pub const VALID_SAMPLE_ATTEMPTS: usize = 100;

/// The Gaussian and bridge-test std dev as a fraction of the space's largest distance
/// (OMPL's `magic::STD_DEV_AS_SPACE_EXTENT_FRACTION`).
pub const STD_DEV_EXTENT_FRACTION: f64 = 0.1;

/// A valid-state sampler: its kind and OMPL's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidSampler {
    /// Which sampler.
    pub kind: ValidSamplerKind,
    /// Attempts before a sample fails ([`VALID_SAMPLE_ATTEMPTS`]).
    pub attempts: usize,
    /// σ of the Gaussian-near draws (Gaussian, bridge test), in the metric's units.
    pub std_dev: f64,
    /// Spacing of the states the obstacle-based sampler checks along its motion.
    pub step: f64,
}

impl ValidSampler {
    /// The sampler `kind` with OMPL's defaults for `space`: 100 attempts, σ = 0.1 of the
    /// space's extent, motion steps of 0.01 of it.
    pub fn new<S: Space + ?Sized>(kind: ValidSamplerKind, space: &S) -> Self {
        let extent = space.max_extent();
        ValidSampler {
            kind,
            attempts: VALID_SAMPLE_ATTEMPTS,
            std_dev: STD_DEV_EXTENT_FRACTION * extent,
            step: 0.01 * extent,
        }
    }

    /// Draws a valid state into `out`: `uniform` writes a uniform state, `rng` makes every
    /// other random choice, `valid` checks a state. False when no attempt succeeded (`out`
    /// then holds no valid state).
    pub fn sample<S, E>(
        &self,
        space: &S,
        uniform: &mut dyn FnMut(&mut [f64]),
        rng: &mut E,
        valid: &mut dyn FnMut(&[f64]) -> bool,
        out: &mut [f64],
    ) -> bool
    where
        S: Space + ?Sized,
        E: Engine + ?Sized,
    {
        let attempts = self.attempts.max(1);
        let mut tmp = vec![0.0; out.len()];
        match self.kind {
            ValidSamplerKind::Uniform => (0..attempts).any(|_| {
                uniform(out);
                valid(out)
            }),
            ValidSamplerKind::ObstacleBased => {
                if !(0..attempts).any(|_| {
                    uniform(out);
                    valid(out)
                }) {
                    return false;
                }
                if !(0..attempts).any(|_| {
                    uniform(&mut tmp);
                    !valid(&tmp)
                }) {
                    // Nothing invalid found (a nearly free space): the valid state is the answer.
                    return true;
                }
                // Walk from the valid state towards the invalid one; keep the last valid.
                let d = space.distance(out, &tmp);
                let n = if self.step > 0.0 { ((d / self.step).ceil() as usize).clamp(1, 1 << 20) } else { 1 };
                let (mut q, mut last) = (vec![0.0; out.len()], out.to_vec());
                for i in 1..=n {
                    space.interpolate(out, &tmp, i as f64 / n as f64, &mut q);
                    if !valid(&q) {
                        break;
                    }
                    last.copy_from_slice(&q);
                }
                out.copy_from_slice(&last);
                true
            }
            ValidSamplerKind::Gaussian => (0..attempts).any(|_| {
                uniform(out);
                let v1 = valid(out);
                gaussian_near(space, uniform, rng, out, self.std_dev, &mut tmp);
                let v2 = valid(&tmp);
                if v1 != v2 {
                    if v2 {
                        out.copy_from_slice(&tmp);
                    }
                    return true;
                }
                false
            }),
            ValidSamplerKind::BridgeTest => {
                let mut mid = vec![0.0; out.len()];
                let ok = (0..attempts).any(|_| {
                    uniform(out);
                    if valid(out) {
                        return false;
                    }
                    gaussian_near(space, uniform, rng, out, self.std_dev, &mut tmp);
                    if valid(&tmp) {
                        return false;
                    }
                    space.interpolate(&tmp, out, 0.5, &mut mid);
                    valid(&mid)
                });
                if ok {
                    out.copy_from_slice(&mid);
                }
                ok
            }
        }
    }
}

/// A standard normal variate from two uniform draws (Box–Muller).
pub fn standard_normal<E: Engine + ?Sized>(rng: &mut E) -> f64 {
    let u1 = 1.0 - rng.next_unit(); // (0, 1]
    let u2 = rng.next_unit();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A state near `centre` (std dev `sigma`) into `out` — see the module's doc.
pub fn gaussian_near<S, E>(
    space: &S,
    uniform: &mut dyn FnMut(&mut [f64]),
    rng: &mut E,
    centre: &[f64],
    sigma: f64,
    out: &mut [f64],
) where
    S: Space + ?Sized,
    E: Engine + ?Sized,
{
    fn plain(t: &Topology) -> bool {
        match t {
            Topology::Real { .. } | Topology::Angle => true,
            Topology::Product { parts, .. } => parts.iter().all(|(p, _)| plain(p)),
            _ => false,
        }
    }
    if plain(&space.topology()) {
        for (o, c) in out.iter_mut().zip(centre) {
            *o = c + sigma * standard_normal(rng);
        }
        space.enforce_bounds(out);
        return;
    }
    let mut towards = vec![0.0; out.len()];
    uniform(&mut towards);
    let want = (sigma * standard_normal(rng)).abs();
    let d = space.distance(centre, &towards);
    if d > 0.0 && want < d {
        space.interpolate(centre, &towards, want / d, out);
    } else {
        out.copy_from_slice(&towards);
    }
}
