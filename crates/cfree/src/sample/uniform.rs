//! [`sample_uniform`]: one uniform configuration of any space from any engine, without a
//! [`super::SpaceSampler`] (no state kept). Cost: `unit_dim` engine draws and one
//! `map_unit`; no allocation up to 32 unit coordinates.

use super::Engine;
use crate::space::Space;

/// Draws a uniform configuration with any engine: fills `unit_dim` numbers and maps them.
pub fn sample_uniform<S: Space + ?Sized, E: Engine + ?Sized>(space: &S, rng: &mut E, out: &mut [f64]) {
    let k = space.unit_dim();
    let mut buf = [0.0f64; 32];
    if k <= buf.len() {
        for u in &mut buf[..k] {
            *u = rng.next_unit();
        }
        space.map_unit(&buf[..k], out);
    } else {
        let u: Vec<f64> = (0..k).map(|_| rng.next_unit()).collect();
        space.map_unit(&u, out);
    }
}
