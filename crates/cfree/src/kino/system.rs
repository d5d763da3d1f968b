//! Systems ẋ = f(x, u) and the ones cfree ships: kinematic unicycle and car, second-order
//! car, double-integrator point mass in 2D and 3D, pendulum. Each names its state space
//! (sampling, distance and bounds for the planner) and its control box. Cost: a few flops
//! per derivative.

use super::ControlSpace;
use crate::fastmath::sin_cos;
use crate::space::{AnySpace, Compound, RealVector, Se2, So2, Space};
use crate::{Error, Result};

/// A controlled system ẋ = f(x, u): integrated by [`super::Integrator`], planned for by
/// [`super::plan`] through [`super::OdeSimulator`].
pub trait System: std::fmt::Debug + Send + Sync {
    /// A short name, e.g. `unicycle`.
    fn name(&self) -> &'static str;

    /// The state space: its bounds are the states a planner may reach, its metric the
    /// distance a planner measures, its sampler the states it aims for.
    fn state_space(&self) -> &AnySpace;

    /// The control box.
    fn control_space(&self) -> &ControlSpace;

    /// Writes f(x, u) into `dx`; `u` is the control as [`System::prepare_control`] wrote it.
    fn derivative(&self, x: &[f64], u: &[f64], dx: &mut [f64]);

    /// Work done once per control instead of once per derivative (a car's v tan φ / L):
    /// writes the values [`System::derivative`] receives as `u`. Default: the control itself.
    fn prepare_control(&self, u: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.extend_from_slice(u);
    }

    /// Brings a state back to its canonical form after a step (angles wrapped to (−π, π]).
    fn normalize(&self, _x: &mut [f64]) {}

    /// The twist (v, ω) when the system is a planar body with a constant twist under the
    /// prepared control `u`: state exactly (x, y, θ), ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω. RK4
    /// then steps it in closed trigonometric form (`kino/twist.rs`: the same method, one
    /// sin/cos a step instead of four). Default `None` (the generic kernel).
    fn constant_twist(&self, _u: &[f64]) -> Option<(f64, f64)> {
        None
    }

    /// The planar pose (x, y, θ) of the robot's body at state `x`, for collision checks in a
    /// 2D scene; `None` for systems without one (the pendulum).
    fn planar_pose(&self, _x: &[f64]) -> Option<[f64; 3]> {
        None
    }
}

/// The state and control space accessors every shipped system has.
macro_rules! accessors {
    () => {
        fn state_space(&self) -> &AnySpace {
            &self.space
        }
        fn control_space(&self) -> &ControlSpace {
            &self.controls
        }
    };
}

/// Wrapping of θ = x[2] and the planar pose (x, y, θ) of the car-like systems.
macro_rules! planar {
    () => {
        fn normalize(&self, x: &mut [f64]) {
            x[2] = wrap(x[2]);
        }
        fn planar_pose(&self, x: &[f64]) -> Option<[f64; 3]> {
            Some([x[0], x[1], x[2]])
        }
    };
}

fn wrap(a: f64) -> f64 {
    crate::space::wrap_angle(a)
}

fn check_positive(what: &str, v: f64) -> Result<()> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(what, v, "must be finite and > 0"))
    }
}

fn se2(lower: [f64; 2], upper: [f64; 2]) -> Result<AnySpace> {
    Ok(AnySpace::Se2(Se2::new(&lower, &upper)?))
}

/// The steering limit both cars check: φ_max ∈ (0, π/2).
fn check_max_steer(max_steer: f64) -> Result<()> {
    if !(max_steer > 0.0 && max_steer < std::f64::consts::FRAC_PI_2) {
        return Err(Error::invalid("max steer", max_steer, "must lie in (0, π/2)"));
    }
    Ok(())
}

/// The planar kinematics every car-like system shares: ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω.
#[inline]
fn planar_motion(theta: f64, v: f64, omega: f64, dx: &mut [f64]) {
    let (s, c) = sin_cos(theta);
    dx[0] = v * c;
    dx[1] = v * s;
    dx[2] = omega;
}

/// Kinematic unicycle: state (x, y, θ), controls (v, ω): ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω.
#[derive(Debug, Clone)]
pub struct Unicycle {
    space: AnySpace,
    controls: ControlSpace,
}

impl Unicycle {
    /// A unicycle in the box [lower, upper] of the plane with speed and turn-rate bounds.
    pub fn new(lower: [f64; 2], upper: [f64; 2], speed: [f64; 2], turn_rate: f64) -> Result<Self> {
        check_positive("turn rate", turn_rate)?;
        Ok(Unicycle {
            space: se2(lower, upper)?,
            controls: ControlSpace::new(&[speed[0], -turn_rate], &[speed[1], turn_rate])?,
        })
    }
}

impl System for Unicycle {
    fn name(&self) -> &'static str {
        "unicycle"
    }
    accessors!();
    #[inline]
    fn derivative(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        planar_motion(x[2], u[0], u[1], dx);
    }
    fn constant_twist(&self, u: &[f64]) -> Option<(f64, f64)> {
        Some((u[0], u[1]))
    }
    planar!();
}

/// Kinematic car (bicycle model, Dubins-like when the speed is fixed): state (x, y, θ),
/// controls (v, φ) with steering angle |φ| ≤ φ_max: θ̇ = v tan φ / L for wheelbase L.
#[derive(Debug, Clone)]
pub struct KinematicCar {
    space: AnySpace,
    controls: ControlSpace,
    wheelbase: f64,
}

impl KinematicCar {
    /// A car in the box [lower, upper] with speed bounds, steering limit (radians, < π/2) and
    /// wheelbase; its smallest turning radius is L / tan φ_max.
    pub fn new(
        lower: [f64; 2],
        upper: [f64; 2],
        speed: [f64; 2],
        max_steer: f64,
        wheelbase: f64,
    ) -> Result<Self> {
        check_positive("wheelbase", wheelbase)?;
        check_max_steer(max_steer)?;
        Ok(KinematicCar {
            space: se2(lower, upper)?,
            controls: ControlSpace::new(&[speed[0], -max_steer], &[speed[1], max_steer])?,
            wheelbase,
        })
    }
}

impl System for KinematicCar {
    fn name(&self) -> &'static str {
        "car"
    }
    accessors!();
    #[inline]
    fn derivative(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        // `u` is the prepared control (v, θ̇).
        planar_motion(x[2], u[0], u[1], dx);
    }
    /// (v, v tan φ / L): the turn rate is constant along an edge.
    fn prepare_control(&self, u: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.extend_from_slice(&[u[0], u[0] * u[1].tan() / self.wheelbase]);
    }
    fn constant_twist(&self, u: &[f64]) -> Option<(f64, f64)> {
        Some((u[0], u[1]))
    }
    planar!();
}

/// Second-order car: state (x, y, θ, v, φ), controls (a, ψ) = (acceleration, steering rate):
/// ẋ = v cos θ, ẏ = v sin θ, θ̇ = v tan φ / L, v̇ = a, φ̇ = ψ. Speed and steering angle are
/// bounded by the state space (leaving the bounds makes a state invalid).
#[derive(Debug, Clone)]
pub struct SecondOrderCar {
    space: AnySpace,
    controls: ControlSpace,
    wheelbase: f64,
}

impl SecondOrderCar {
    /// A car in [lower, upper] with speed bounds, steering limit, wheelbase, and bounds on
    /// acceleration and steering rate. Distance: SE(2) (weights 1, 0.25) plus 0.1 × |(v, φ)|.
    pub fn new(
        lower: [f64; 2],
        upper: [f64; 2],
        speed: [f64; 2],
        max_steer: f64,
        wheelbase: f64,
        max_accel: f64,
        max_steer_rate: f64,
    ) -> Result<Self> {
        check_positive("wheelbase", wheelbase)?;
        check_positive("max accel", max_accel)?;
        check_positive("max steer rate", max_steer_rate)?;
        check_max_steer(max_steer)?;
        let pose: Box<dyn Space> = Box::new(Se2::new(&lower, &upper)?);
        let rates: Box<dyn Space> =
            Box::new(RealVector::new(&[speed[0], -max_steer], &[speed[1], max_steer], 2.0)?);
        Ok(SecondOrderCar {
            space: AnySpace::Compound(Compound::new(vec![(pose, 1.0), (rates, 0.1)], 2.0)?),
            controls: ControlSpace::new(&[-max_accel, -max_steer_rate], &[max_accel, max_steer_rate])?,
            wheelbase,
        })
    }
}

impl System for SecondOrderCar {
    fn name(&self) -> &'static str {
        "car2"
    }
    accessors!();
    #[inline]
    fn derivative(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        planar_motion(x[2], x[3], x[3] * x[4].tan() / self.wheelbase, dx);
        dx[3] = u[0];
        dx[4] = u[1];
    }
    planar!();
}

/// Double-integrator point mass in 2D or 3D: state (p, v) ∈ R^{2d}, control a ∈ R^d:
/// ṗ = v, v̇ = a. The state space is the box of positions × the box of velocities (L2).
#[derive(Debug, Clone)]
pub struct DoubleIntegrator {
    space: AnySpace,
    controls: ControlSpace,
    d: usize,
}

impl DoubleIntegrator {
    /// Positions in [lower, upper] (d = 2 or 3 coordinates), |v_i| ≤ max_speed, |a_i| ≤ max_accel.
    pub fn new(lower: &[f64], upper: &[f64], max_speed: f64, max_accel: f64) -> Result<Self> {
        let d = lower.len();
        if d != 2 && d != 3 {
            return Err(Error::invalid("position bounds", format!("{lower:?}"), "need 2 or 3 coordinates"));
        }
        check_positive("max speed", max_speed)?;
        check_positive("max accel", max_accel)?;
        if upper.len() != d {
            return Err(Error::invalid(
                "position bounds",
                format!("{upper:?}"),
                format!("need {d} coordinates"),
            ));
        }
        let mut lo = lower.to_vec();
        let mut hi = upper.to_vec();
        lo.extend(std::iter::repeat_n(-max_speed, d));
        hi.extend(std::iter::repeat_n(max_speed, d));
        Ok(DoubleIntegrator {
            space: AnySpace::Real(RealVector::new(&lo, &hi, 2.0)?),
            controls: ControlSpace::new(&vec![-max_accel; d], &vec![max_accel; d])?,
            d,
        })
    }

    /// The number of position coordinates (2 or 3).
    pub fn position_dim(&self) -> usize {
        self.d
    }
}

impl System for DoubleIntegrator {
    fn name(&self) -> &'static str {
        if self.d == 2 {
            "double_integrator_2d"
        } else {
            "double_integrator_3d"
        }
    }
    accessors!();
    #[inline]
    fn derivative(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let d = self.d;
        dx[..d].copy_from_slice(&x[d..2 * d]);
        dx[d..2 * d].copy_from_slice(&u[..d]);
    }
    fn planar_pose(&self, x: &[f64]) -> Option<[f64; 3]> {
        (self.d == 2).then(|| [x[0], x[1], 0.0])
    }
}

/// Damped pendulum: state (θ, ω) with θ = 0 hanging down, control τ (torque):
/// θ̇ = ω, ω̇ = −(g / l) sin θ − b ω + τ / (m l²).
#[derive(Debug, Clone)]
pub struct Pendulum {
    space: AnySpace,
    controls: ControlSpace,
    /// Gravity over length, g / l.
    g_over_l: f64,
    damping: f64,
    inertia: f64,
}

impl Pendulum {
    /// A pendulum of mass `m`, length `l`, damping `b` ≥ 0, |ω| ≤ max_speed, |τ| ≤ max_torque
    /// (g = 9.81). Distance: |θ| on SO(2) plus 0.5 |ω|.
    pub fn new(mass: f64, length: f64, damping: f64, max_speed: f64, max_torque: f64) -> Result<Self> {
        check_positive("mass", mass)?;
        check_positive("length", length)?;
        check_positive("max speed", max_speed)?;
        check_positive("max torque", max_torque)?;
        if !(damping >= 0.0 && damping.is_finite()) {
            return Err(Error::invalid("damping", damping, "must be finite and ≥ 0"));
        }
        let angle: Box<dyn Space> = Box::new(So2::new());
        let rate: Box<dyn Space> = Box::new(RealVector::new(&[-max_speed], &[max_speed], 2.0)?);
        Ok(Pendulum {
            space: AnySpace::Compound(Compound::new(vec![(angle, 1.0), (rate, 0.5)], 2.0)?),
            controls: ControlSpace::new(&[-max_torque], &[max_torque])?,
            g_over_l: 9.81 / length,
            damping,
            inertia: mass * length * length,
        })
    }
}

impl System for Pendulum {
    fn name(&self) -> &'static str {
        "pendulum"
    }
    accessors!();
    #[inline]
    fn derivative(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -self.g_over_l * sin_cos(x[0]).0 - self.damping * x[1] + u[0] / self.inertia;
    }
    fn normalize(&self, x: &mut [f64]) {
        x[0] = wrap(x[0]);
    }
}

/// Any shipped system, for systems chosen at run time (scene files, Python).
#[derive(Debug, Clone)]
pub enum AnySystem {
    /// [`Unicycle`]
    Unicycle(Unicycle),
    /// [`KinematicCar`]
    Car(KinematicCar),
    /// [`SecondOrderCar`]
    Car2(SecondOrderCar),
    /// [`DoubleIntegrator`]
    DoubleIntegrator(DoubleIntegrator),
    /// [`Pendulum`]
    Pendulum(Pendulum),
}

macro_rules! each_system {
    ($self:ident, $s:ident => $e:expr) => {
        match $self {
            AnySystem::Unicycle($s) => $e,
            AnySystem::Car($s) => $e,
            AnySystem::Car2($s) => $e,
            AnySystem::DoubleIntegrator($s) => $e,
            AnySystem::Pendulum($s) => $e,
        }
    };
}

impl System for AnySystem {
    fn name(&self) -> &'static str {
        each_system!(self, s => s.name())
    }
    fn state_space(&self) -> &AnySpace {
        each_system!(self, s => s.state_space())
    }
    fn control_space(&self) -> &ControlSpace {
        each_system!(self, s => s.control_space())
    }
    #[inline]
    fn derivative(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        each_system!(self, s => s.derivative(x, u, dx))
    }
    fn prepare_control(&self, u: &[f64], out: &mut Vec<f64>) {
        each_system!(self, s => s.prepare_control(u, out))
    }
    fn normalize(&self, x: &mut [f64]) {
        each_system!(self, s => s.normalize(x))
    }
    fn planar_pose(&self, x: &[f64]) -> Option<[f64; 3]> {
        each_system!(self, s => s.planar_pose(x))
    }
    fn constant_twist(&self, u: &[f64]) -> Option<(f64, f64)> {
        each_system!(self, s => s.constant_twist(u))
    }
}
