//! A scene's kinodynamic part (`[system]`): the shipped systems integrated at a fixed step,
//! or a Rapier world, with the planner defaults of a control-based planner and the goal
//! region's coordinates; and the queries and simulators a kinodynamic scene hands out.
//! Cost: building a Rapier world for the Rapier systems; nothing per check.

use super::schema::FileSystem;
use super::{bad, fixed, Scene};
use crate::kino::{
    AnySystem, DoubleIntegrator, Integrator, KinematicCar, KinoOptions, KinoProblem, SecondOrderCar, System,
    Unicycle,
};
#[cfg(feature = "physics")]
use crate::kino::{Rapier3Sim, RapierSim};
use crate::space::AnySpace;
use crate::{Error, Result};

/// The names accepted by a scene's `system.type`.
pub const SYSTEM_NAMES: [&str; 7] =
    ["unicycle", "car", "car2", "double_integrator", "rapier_push_box", "rapier_hill", "rapier3d_push_box"];

/// What propagates a kinodynamic scene's states.
#[derive(Debug, Clone)]
pub enum KinoModel {
    /// A shipped system integrated at a fixed step.
    Ode {
        /// The system.
        system: AnySystem,
        /// The integrator.
        integrator: Integrator,
        /// The integration step.
        h: f64,
    },
    /// [`crate::kino::RapierSim::push_box`]; the start state places the robot and the box.
    RapierPushBox,
    /// [`crate::kino::RapierSim::hill`]; the start state's x places the wheel.
    RapierHill,
    /// [`crate::kino::Rapier3Sim::push_box`]; the start state places the robot and the box.
    Rapier3PushBox,
}

/// A kinodynamic scene: the model, the planner defaults and the goal region's coordinates.
#[derive(Debug, Clone)]
pub struct KinoSetup {
    /// What propagates states.
    pub model: KinoModel,
    /// Planner defaults (`[planner]` and `[system]`).
    pub options: KinoOptions,
    /// Coordinates the goal region constrains (empty: the whole state).
    pub goal_coords: Vec<usize>,
}

impl Scene {
    /// A kinodynamic scene's query (`None` for a geometric scene).
    pub fn kino_problem(&self) -> Option<KinoProblem<AnySpace>> {
        let k = self.kino.as_ref()?;
        Some(
            KinoProblem::new(self.space.clone(), &self.start, &self.goal, self.goal_tolerance)
                .with_goal_coords(&k.goal_coords),
        )
    }

    /// A Rapier scene's simulator, set to the start state (`None` for other scenes).
    #[cfg(feature = "physics")]
    pub fn rapier(&self) -> Option<Result<RapierSim>> {
        let s = &self.start;
        match self.kino.as_ref()?.model {
            KinoModel::RapierPushBox => Some(RapierSim::push_box([s[0], s[1]], [s[3], s[4]])),
            KinoModel::RapierHill => Some(RapierSim::hill(s[0])), // the wheel rests at its x
            _ => None,
        }
    }

    /// A Rapier 3D scene's simulator, set to the start state (`None` for other scenes).
    #[cfg(feature = "physics")]
    pub fn rapier3d(&self) -> Option<Result<Rapier3Sim>> {
        let s = &self.start;
        match self.kino.as_ref()?.model {
            KinoModel::Rapier3PushBox => Some(Rapier3Sim::push_box([s[0], s[1]], [s[3], s[4]])),
            _ => None,
        }
    }
}

fn num(origin: &str, field: &str, v: Option<f64>) -> Result<f64> {
    v.ok_or_else(|| bad(origin, &format!("system.{field}"), "nothing", "this system needs it"))
}

/// The model and state space of a `[system]` table over the `[space]` table's bounds.
pub(super) fn kino_model(
    origin: &str,
    fs: &FileSystem,
    space_kind: &str,
    lo: &[f64],
    hi: &[f64],
) -> Result<(KinoModel, AnySpace)> {
    let sys_err = |e: Error| bad(origin, "system", &fs.kind, &e.to_string());
    let planar = || -> Result<([f64; 2], [f64; 2])> {
        if space_kind != "se2" {
            return Err(bad(origin, "space.type", space_kind, &format!("a {} moves in se2", fs.kind)));
        }
        Ok((fixed::<2>(origin, "space.lower", lo)?, fixed::<2>(origin, "space.upper", hi)?))
    };
    let speed = || -> Result<[f64; 2]> {
        fixed::<2>(
            origin,
            "system.speed",
            fs.speed
                .as_deref()
                .ok_or_else(|| bad(origin, "system.speed", "nothing", "this system needs [min, max]"))?,
        )
    };
    let system = match fs.kind.as_str() {
        "unicycle" => {
            let (l, u) = planar()?;
            AnySystem::Unicycle(
                Unicycle::new(l, u, speed()?, num(origin, "turn_rate", fs.turn_rate)?).map_err(sys_err)?,
            )
        }
        "car" => {
            let (l, u) = planar()?;
            let (st, wb) = (num(origin, "max_steer", fs.max_steer)?, num(origin, "wheelbase", fs.wheelbase)?);
            AnySystem::Car(KinematicCar::new(l, u, speed()?, st, wb).map_err(sys_err)?)
        }
        "car2" => {
            let (l, u) = planar()?;
            AnySystem::Car2(
                SecondOrderCar::new(
                    l,
                    u,
                    speed()?,
                    num(origin, "max_steer", fs.max_steer)?,
                    num(origin, "wheelbase", fs.wheelbase)?,
                    num(origin, "max_accel", fs.max_accel)?,
                    num(origin, "max_steer_rate", fs.max_steer_rate)?,
                )
                .map_err(sys_err)?,
            )
        }
        "double_integrator" => {
            if space_kind != "rn" || lo.len() != 2 {
                return Err(bad(
                    origin,
                    "space",
                    space_kind,
                    "a double integrator in a scene moves in rn with 2 bounds",
                ));
            }
            AnySystem::DoubleIntegrator(
                DoubleIntegrator::new(
                    lo,
                    hi,
                    num(origin, "max_speed", fs.max_speed)?,
                    num(origin, "max_accel", fs.max_accel)?,
                )
                .map_err(sys_err)?,
            )
        }
        #[cfg(not(feature = "physics"))]
        "rapier_push_box" | "rapier_hill" | "rapier3d_push_box" => {
            return Err(bad(
                origin,
                "system.type",
                &fs.kind,
                "this build of cfree has no physics engine (enable the `physics` cargo feature)",
            ));
        }
        #[cfg(feature = "physics")]
        "rapier_push_box" | "rapier_hill" | "rapier3d_push_box" => {
            let (model, space) = match fs.kind.as_str() {
                "rapier_push_box" => {
                    let sim = RapierSim::push_box([1.0, 1.0], [5.0, 5.0]).map_err(sys_err)?;
                    (KinoModel::RapierPushBox, sim.space().clone())
                }
                "rapier_hill" => {
                    (KinoModel::RapierHill, RapierSim::hill(5.0).map_err(sys_err)?.space().clone())
                }
                _ => {
                    let sim = Rapier3Sim::push_box([1.0, 1.0], [5.0, 5.0]).map_err(sys_err)?;
                    (KinoModel::Rapier3PushBox, sim.space().clone())
                }
            };
            if fs.integrator.is_some() || fs.h.is_some() {
                return Err(bad(
                    origin,
                    "system.integrator",
                    &fs.kind,
                    "a Rapier scene steps its own physics",
                ));
            }
            return Ok((model, space));
        }
        other => {
            return Err(bad(
                origin,
                "system.type",
                other,
                &format!("expected one of: {}", SYSTEM_NAMES.join(", ")),
            ))
        }
    };
    let integrator = Integrator::from_name(fs.integrator.as_deref().unwrap_or("rk4")).map_err(|e| {
        bad(origin, "system.integrator", fs.integrator.as_deref().unwrap_or(""), &e.to_string())
    })?;
    let h = fs.h.unwrap_or(0.02);
    if !(h > 0.0 && h.is_finite()) {
        return Err(bad(origin, "system.h", h, "must be finite and > 0"));
    }
    let space = system.state_space().clone();
    Ok((KinoModel::Ode { system, integrator, h }, space))
}

/// The state a simulator is in.
#[cfg(feature = "physics")]
pub(super) fn sim_state<S: crate::kino::Simulator>(sim: &S) -> Vec<f64> {
    let mut x = vec![0.0; sim.state_dim()];
    sim.read_state(&mut x);
    x
}
