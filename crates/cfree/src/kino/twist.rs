//! RK4 steps in closed trigonometric form for planar systems with a constant twist: state
//! (x, y, θ), ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω with (v, ω) fixed by the control (the unicycle,
//! the kinematic car; [`System::constant_twist`] says which). The rule that picks it:
//! [`super::OdeSimulator`] steps with it whenever the integrator is RK4 and the system
//! reports a constant twist; any other system or integrator takes the generic kernel.
//!
//! Why it is the same method: with θ̇ = ω constant, RK4's four stages see the headings θ,
//! θ + ωh/2 (twice) and θ + ωh, so one step is
//! x += h/6 · v (cos θ + 4 cos(θ + ωh/2) + cos(θ + ωh)), and the same with sin for y; θ is
//! advanced by the generic kernel's own expression (bit for bit). The shifted sines and
//! cosines come from the angle-addition formulas with sin/cos of ωh/2 and ωh computed once
//! per `step(dt)`, so a sub-step costs one sin/cos pair instead of four: x and y equal the
//! generic kernel's up to rounding (tested to 1e-12 over long propagations).
//!
//! Cost per sub-step: one [`sin_cos`] and about 20 flops; per `step(dt)` two more sin/cos.

use super::System;
use crate::fastmath::sin_cos;

/// `n` RK4 sub-steps of length `h` of the constant-twist system `sys` with twist (v, ω),
/// in place (the state normalised by the system after each, as the generic kernel does).
pub(super) fn rk4<S: System + ?Sized>(sys: &S, x: &mut [f64], (v, w): (f64, f64), h: f64, n: u64) {
    let (sa, ca) = sin_cos(0.5 * h * w);
    let (sb, cb) = sin_cos(h * w);
    let h6 = h / 6.0;
    // The generic kernel's θ update with k1 = k2 = k3 = k4 = ω.
    let dtheta = h6 * (w + 2.0 * (w + w) + w);
    for _ in 0..n {
        let (s, c) = sin_cos(x[2]);
        let (c2, s2) = (c * ca - s * sa, s * ca + c * sa);
        let (c4, s4) = (c * cb - s * sb, s * cb + c * sb);
        x[0] += h6 * v * (c + 4.0 * c2 + c4);
        x[1] += h6 * v * (s + 4.0 * s2 + s4);
        x[2] += dtheta;
        sys.normalize(x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kino::{Integrator, KinematicCar, Scratch, Unicycle};
    use rand_core::{RngCore, SeedableRng};

    fn unit(rng: &mut rand_pcg::Pcg64) -> f64 {
        (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// The closed form against the generic RK4 kernel: 2,000 random states and controls of
    /// both systems, 500 sub-steps each (10 s at 0.02 s).
    #[test]
    fn equals_the_generic_rk4_kernel() {
        let car = KinematicCar::new([-50.0, -50.0], [50.0, 50.0], [-1.0, 2.0], 0.6, 0.5).unwrap();
        let uni = Unicycle::new([-50.0, -50.0], [50.0, 50.0], [-1.0, 2.0], 1.5).unwrap();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let mut worst = 0.0f64;
        for k in 0..2000 {
            let sys: &dyn System = if k % 2 == 0 { &car } else { &uni };
            let x0 = [
                unit(&mut rng) * 4.0 - 2.0,
                unit(&mut rng) * 4.0 - 2.0,
                (unit(&mut rng) * 2.0 - 1.0) * std::f64::consts::PI,
            ];
            let u = [unit(&mut rng) * 3.0 - 1.0, (unit(&mut rng) * 2.0 - 1.0) * 0.6];
            let mut p = vec![];
            sys.prepare_control(&u, &mut p);
            let twist = sys.constant_twist(&p).expect("a constant-twist system");
            let (mut a, mut b) = (x0, x0);
            let mut scratch = Scratch::default();
            for _ in 0..500 {
                Integrator::Rk4.step(sys, &mut a, &p, 0.02, &mut scratch);
            }
            rk4(sys, &mut b, twist, 0.02, 500);
            assert_eq!(a[2], b[2], "θ is the generic kernel's bit for bit");
            worst = worst.max((a[0] - b[0]).abs()).max((a[1] - b[1]).abs());
        }
        assert!(worst < 1e-12, "x, y differ by {worst}");
    }

    #[test]
    fn other_systems_have_no_constant_twist() {
        use crate::kino::{DoubleIntegrator, SecondOrderCar};
        let c2 = SecondOrderCar::new([0.0; 2], [1.0; 2], [-1.0, 1.0], 0.5, 0.3, 1.0, 1.0).unwrap();
        let di = DoubleIntegrator::new(&[0.0; 2], &[1.0; 2], 1.0, 1.0).unwrap();
        assert!(c2.constant_twist(&[0.1, 0.1]).is_none() && di.constant_twist(&[0.1, 0.1]).is_none());
    }
}
