//! Fixed-step explicit integrators for ẋ = f(x, u) with u held constant over the step:
//! Euler (order 1, one evaluation of f a step), midpoint (order 2, two) and classic
//! Runge–Kutta 4 (order 4, four). The global error after a fixed time shrinks as h^order
//! (tested on a system with a known solution).

use super::System;
use crate::{Error, Result};

/// The names accepted by [`Integrator::from_name`].
pub const INTEGRATOR_NAMES: [&str; 3] = ["euler", "midpoint", "rk4"];

/// An explicit fixed-step method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// x + h f(x, u).
    Euler,
    /// x + h f(x + h/2 f(x, u), u).
    Midpoint,
    /// Classic fourth-order Runge–Kutta.
    #[default]
    Rk4,
}

/// States up to this size integrate in stack buffers.
const SMALL: usize = 8;

/// Buffers reused between steps (four derivative evaluations and one stage state).
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    k: [Vec<f64>; 4],
    stage: Vec<f64>,
}

impl Scratch {
    fn fit(&mut self, n: usize) {
        if self.stage.len() != n {
            for k in &mut self.k {
                k.resize(n, 0.0);
            }
            self.stage.resize(n, 0.0);
        }
    }
}

impl Integrator {
    /// The integrator called `name` (one of [`INTEGRATOR_NAMES`]).
    pub fn from_name(name: &str) -> Result<Self> {
        match name {
            "euler" => Ok(Integrator::Euler),
            "midpoint" => Ok(Integrator::Midpoint),
            "rk4" | "runge_kutta" => Ok(Integrator::Rk4),
            _ => Err(Error::UnknownName {
                what: "integrator".into(),
                name: name.into(),
                expected: INTEGRATOR_NAMES.join(", "),
            }),
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Euler => "euler",
            Integrator::Midpoint => "midpoint",
            Integrator::Rk4 => "rk4",
        }
    }

    /// The order of the global error.
    pub fn order(self) -> u32 {
        match self {
            Integrator::Euler => 1,
            Integrator::Midpoint => 2,
            Integrator::Rk4 => 4,
        }
    }

    /// One step of length `h` from `x` under control `u` (as [`System::prepare_control`]
    /// wrote it), in place; the state is then normalised by the system (angles wrapped).
    pub fn step<S: System + ?Sized>(self, sys: &S, x: &mut [f64], u: &[f64], h: f64, scratch: &mut Scratch) {
        let n = x.len();
        if n <= SMALL {
            // Stack buffers for small states: no heap indirection in the hot loop.
            let mut k = [[0.0; SMALL]; 4];
            let mut stage = [0.0; SMALL];
            self.kernel(sys, x, u, h, &mut k, &mut stage, n);
            sys.normalize(x);
            return;
        }
        scratch.fit(n);
        let Scratch { k, stage } = scratch;
        self.kernel(sys, x, u, h, k, stage, n);
        sys.normalize(x);
    }

    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn kernel<S: System + ?Sized, K: AsMut<[f64]>>(
        self,
        sys: &S,
        x: &mut [f64],
        u: &[f64],
        h: f64,
        k: &mut [K; 4],
        stage: &mut [f64],
        n: usize,
    ) {
        let [k1, k2, k3, k4] = k;
        let (k1, k2, k3, k4) =
            (&mut k1.as_mut()[..n], &mut k2.as_mut()[..n], &mut k3.as_mut()[..n], &mut k4.as_mut()[..n]);
        let stage = &mut stage[..n];
        let x = &mut x[..n];
        match self {
            Integrator::Euler => {
                sys.derivative(x, u, k1);
                for i in 0..n {
                    x[i] += h * k1[i];
                }
            }
            Integrator::Midpoint => {
                sys.derivative(x, u, k1);
                for i in 0..n {
                    stage[i] = x[i] + 0.5 * h * k1[i];
                }
                sys.derivative(stage, u, k2);
                for i in 0..n {
                    x[i] += h * k2[i];
                }
            }
            Integrator::Rk4 => {
                sys.derivative(x, u, k1);
                for i in 0..n {
                    stage[i] = x[i] + 0.5 * h * k1[i];
                }
                sys.derivative(stage, u, k2);
                for i in 0..n {
                    stage[i] = x[i] + 0.5 * h * k2[i];
                }
                sys.derivative(stage, u, k3);
                for i in 0..n {
                    stage[i] = x[i] + h * k3[i];
                }
                sys.derivative(stage, u, k4);
                let h6 = h / 6.0;
                for i in 0..n {
                    x[i] += h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
                }
            }
        }
    }
}
