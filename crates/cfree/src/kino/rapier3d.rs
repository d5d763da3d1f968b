//! Rapier 3D behind the [`Simulator`] interface, as [`super::RapierSim`] is in 2D: a saved
//! state clones the world's sets (bodies, colliders, joints, islands, broad and narrow
//! phase), `step(dt)` takes ⌈dt / h⌉ physics steps, the robot is one body actuated by
//! velocity (u = (v_x, v_y), its vertical motion left to gravity) or by force
//! (u = (f_x, f_y, f_z)). The state the planner sees is each observed body's position
//! (x, y, z), with its linear velocity when asked. Scene: [`Rapier3Sim::push_box`], a ball
//! robot pushing a box over a floor with friction under gravity. Cost: O(world) a save or
//! restore.

use super::{Actuation, ControlSpace, Simulator};
use crate::space::{AnySpace, Metric, RealVector, Space};
use crate::{Error, Result};
use rapier3d_f64::prelude::*;

super::rapier::rapier_sim!(
    Rapier3Sim,
    Rapier3Saved,
    "A Rapier 3D world with one actuated robot body.",
    "A saved Rapier 3D world."
);

impl std::fmt::Debug for Rapier3Sim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Rapier3Sim").field("bodies", &self.world.bodies.len()).finish()
    }
}

impl Rapier3Sim {
    /// Wraps `world`; as [`super::RapierSim::new`] with 3 (or 6, with velocities) state
    /// coordinates per observed body. Velocity actuation takes 2 controls, force 3.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        world: PhysicsWorld,
        robot: RigidBodyHandle,
        observed: Vec<RigidBodyHandle>,
        velocities: bool,
        actuation: Actuation,
        controls: ControlSpace,
        h: f64,
        space: AnySpace,
    ) -> Result<Self> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(Error::invalid("physics step", h, "must be finite and > 0"));
        }
        for b in observed.iter().chain([&robot]) {
            if world.bodies.get(*b).is_none() {
                return Err(Error::invalid("body", format!("{b:?}"), "is not a body of the world"));
            }
        }
        let need = match actuation {
            Actuation::Velocity => 2,
            Actuation::Force => 3,
            Actuation::Torque => 3,
        };
        if controls.dim() != need {
            return Err(Error::invalid(
                "controls",
                controls.dim(),
                format!("{actuation:?} actuation takes {need}"),
            ));
        }
        let per = if velocities { 6 } else { 3 };
        if space.dim() != per * observed.len() {
            return Err(Error::invalid(
                "state space",
                space.dim(),
                format!("{} observed bodies need {} coordinates", observed.len(), per * observed.len()),
            ));
        }
        let u = vec![0.0; need];
        Ok(Rapier3Sim { world, robot, observed, velocities, actuation, controls, u, h, space })
    }

    /// A floor over [0, 10]² (friction 0.8, walls 0.5 high around it), a ball robot
    /// (radius 0.3, |v_x|, |v_y| ≤ 1.5) at `robot` and a 0.8 m box cube at `box_at`, gravity
    /// −9.81 along z. State: robot (x, y, z) then box (x, y, z); distance weighs the robot by 0.3.
    pub fn push_box(robot: [f64; 2], box_at: [f64; 2]) -> Result<Self> {
        for (what, v) in [("robot", robot), ("box", box_at)] {
            for (i, x) in v.iter().enumerate() {
                if !x.is_finite() {
                    return Err(Error::invalid(format!("{what}[{i}]"), x, "a start position must be finite"));
                }
            }
        }
        let v = Vector::new;
        let mut w = PhysicsWorld::new();
        w.gravity = v(0.0, 0.0, -9.81);
        w.insert_collider(
            ColliderBuilder::cuboid(6.0, 6.0, 0.5).translation(v(5.0, 5.0, -0.5)).friction(0.8),
            None,
        );
        for (c, he) in [
            ([5.0, -0.25, 0.25], [5.5, 0.25, 0.25]),
            ([5.0, 10.25, 0.25], [5.5, 0.25, 0.25]),
            ([-0.25, 5.0, 0.25], [0.25, 5.5, 0.25]),
            ([10.25, 5.0, 0.25], [0.25, 5.5, 0.25]),
        ] {
            w.insert_collider(
                ColliderBuilder::cuboid(he[0], he[1], he[2]).translation(v(c[0], c[1], c[2])),
                None,
            );
        }
        let (r, _) = w.insert(
            RigidBodyBuilder::dynamic().translation(v(robot[0], robot[1], 0.3)).can_sleep(false),
            ColliderBuilder::ball(0.3).density(5.0).friction(0.2),
        );
        let (b, _) = w.insert(
            RigidBodyBuilder::dynamic().translation(v(box_at[0], box_at[1], 0.4)).can_sleep(false),
            ColliderBuilder::cuboid(0.4, 0.4, 0.4).density(1.0).friction(0.5),
        );
        let parts: Vec<(Box<dyn Space>, f64)> = vec![
            (Box::new(RealVector::new(&[0.0, 0.0, -1.0], &[10.0, 10.0, 3.0], 2.0)?), 0.3),
            (Box::new(RealVector::new(&[0.0, 0.0, -1.0], &[10.0, 10.0, 3.0], 2.0)?), 1.0),
        ];
        let space = AnySpace::Compound(crate::space::Compound::new(parts, 2.0)?);
        let controls = ControlSpace::new(&[-1.5, -1.5], &[1.5, 1.5])?;
        Rapier3Sim::new(w, r, vec![r, b], false, Actuation::Velocity, controls, 1.0 / 60.0, space)
    }

    fn actuate(&mut self) {
        let u = &self.u;
        let Some(rb) = self.world.bodies.get_mut(self.robot) else { return };
        match self.actuation {
            Actuation::Velocity => {
                let vz = rb.linvel().z;
                rb.set_linvel(Vector::new(u[0], u[1], vz), true);
            }
            Actuation::Force => {
                rb.reset_forces(true);
                rb.add_force(Vector::new(u[0], u[1], u[2]), true);
            }
            Actuation::Torque => {
                rb.reset_torques(true);
                rb.add_torque(Vector::new(u[0], u[1], u[2]), true);
            }
        }
    }

    /// Each observed body's (x, y, z), with (v_x, v_y, v_z) when velocities are observed.
    fn read_observed(&self, out: &mut [f64]) {
        let per = if self.velocities { 6 } else { 3 };
        for (i, h) in self.observed.iter().enumerate() {
            let rb = &self.world.bodies[*h];
            let t = rb.translation();
            let o = &mut out[i * per..];
            o[..3].copy_from_slice(&[t.x, t.y, t.z]);
            if self.velocities {
                let v = rb.linvel();
                o[3..6].copy_from_slice(&[v.x, v.y, v.z]);
            }
        }
    }
}
