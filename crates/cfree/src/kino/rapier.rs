//! Rapier 2D behind the [`Simulator`] interface: rigid bodies, joints and contacts; a saved
//! state is a clone of the world's sets (bodies, colliders, joints, islands, broad and
//! narrow phase, so warm-started contacts restart exactly), a restore clones them back.
//! Cost: O(world) a save or restore (tens of µs for 100 bodies); `step(dt)` takes
//! ⌈dt / h⌉ physics steps.
//!
//! The robot is one rigid body, actuated by velocity (u = (v_x, v_y[, ω]), set before each
//! physics step: a robot that pushes) or by force (u = (f_x, f_y[, τ]), or a torque alone
//! for a wheel). The state the planner sees is each observed body's pose (x, y, θ), with its
//! velocities (v_x, v_y, ω) when asked. Two scenes ship: [`RapierSim::push_box`] (top-down,
//! a disc robot pushes a box) and [`RapierSim::hill`] (side view, a wheel driven by a weak
//! motor must swing back and forth to climb out of a valley). [`RapierSim::contacts`] lists
//! the world's contact points as [`BodyContact`]s: the crate's one geometric contact type
//! with the relative normal velocity and its class.
//!
//! What the 2D and 3D simulators share — the struct, the saved world, save / restore /
//! apply / step — is written once, in the `rapier_sim!` macro here; each dimension adds its
//! constructor, scenes, actuation and state reading.

use super::{ControlSpace, Simulator};
use crate::collide::Contact;
use crate::space::{AnySpace, Compound, Metric, RealVector, Se2, Space};
use crate::{Error, Result};
use glam::DVec2;
use rapier2d_f64::prelude::*;

/// How the robot's control acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Actuation {
    /// u = (v_x, v_y) or (v_x, v_y, ω): the robot's velocity, set before each physics step.
    Velocity,
    /// u = (f_x, f_y) or (f_x, f_y, τ): a force (and torque) on the robot's centre of mass.
    Force,
    /// u = (τ): a torque about the robot's centre (a driven wheel).
    Torque,
}

/// A contact between two bodies as the lecture classifies it, from the relative normal
/// velocity v_rel = n · (v_2(p) − v_1(p)) at the contact point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactKind {
    /// v_rel > tolerance: the bodies move apart.
    Separating,
    /// |v_rel| ≤ tolerance.
    Resting,
    /// v_rel < −tolerance: the bodies move into each other.
    Colliding,
}

/// One contact point of a simulated world: the crate's geometric [`Contact`] with the
/// relative normal velocity there and its class. It dereferences to the contact: `point_a`
/// is the point on the first collider, `point_b = point_a − depth · normal` on the second,
/// the normal is a unit vector from the first towards the second, `depth` ≥ 0 when touching
/// or overlapping, and the features are the colliders' handle indices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyContact {
    /// Where the colliders touch and how deep (world coordinates).
    pub contact: Contact<DVec2>,
    /// Relative normal velocity.
    pub v_rel: f64,
    /// Separating, resting or colliding.
    pub kind: ContactKind,
}

impl std::ops::Deref for BodyContact {
    type Target = Contact<DVec2>;
    fn deref(&self) -> &Contact<DVec2> {
        &self.contact
    }
}

impl ContactKind {
    /// The class of relative normal velocity `v_rel` with tolerance `tol`.
    pub fn classify(v_rel: f64, tol: f64) -> ContactKind {
        if v_rel > tol {
            ContactKind::Separating
        } else if v_rel < -tol {
            ContactKind::Colliding
        } else {
            ContactKind::Resting
        }
    }
}

/// What the 2D and 3D Rapier simulators share, written once: the simulator struct, its
/// saved-world type, the accessors, and every [`Simulator`] method but reading the state
/// (each dimension's `read_observed`) — save / restore clone the world's sets, `apply`
/// checks and holds the control, `step(dt)` takes ⌈dt / h⌉ physics steps with the control
/// applied (`actuate`) before each. Types resolve at the call site (`rapier2d_f64` or
/// `rapier3d_f64`'s prelude).
macro_rules! rapier_sim {
    ($Sim:ident, $Saved:ident, $doc:literal, $saved_doc:literal) => {
        #[doc = $doc]
        pub struct $Sim {
            world: PhysicsWorld,
            robot: RigidBodyHandle,
            /// The bodies whose poses (and velocities) make up the state, the robot first.
            observed: Vec<RigidBodyHandle>,
            velocities: bool,
            actuation: Actuation,
            controls: ControlSpace,
            /// The control held during the next steps.
            u: Vec<f64>,
            /// The physics step.
            h: f64,
            space: AnySpace,
        }

        #[doc = $saved_doc]
        #[derive(Clone)]
        pub struct $Saved {
            islands: IslandManager,
            broad_phase: BroadPhaseBvh,
            narrow_phase: NarrowPhase,
            bodies: RigidBodySet,
            colliders: ColliderSet,
            impulse_joints: ImpulseJointSet,
            multibody_joints: MultibodyJointSet,
            u: Vec<f64>,
        }

        impl $Sim {
            /// The state space the planner should measure in.
            pub fn space(&self) -> &AnySpace {
                &self.space
            }

            /// The Rapier world.
            pub fn world(&self) -> &PhysicsWorld {
                &self.world
            }

            /// The Rapier world, to add bodies or joints before planning.
            pub fn world_mut(&mut self) -> &mut PhysicsWorld {
                &mut self.world
            }

            /// The physics step h.
            pub fn h(&self) -> f64 {
                self.h
            }
        }

        impl Simulator for $Sim {
            type Saved = $Saved;

            fn state_dim(&self) -> usize {
                self.space.dim()
            }

            fn control_space(&self) -> &ControlSpace {
                &self.controls
            }

            fn save(&self) -> $Saved {
                let w = &self.world;
                $Saved {
                    islands: w.islands.clone(),
                    broad_phase: w.broad_phase.clone(),
                    narrow_phase: w.narrow_phase.clone(),
                    bodies: w.bodies.clone(),
                    colliders: w.colliders.clone(),
                    impulse_joints: w.impulse_joints.clone(),
                    multibody_joints: w.multibody_joints.clone(),
                    u: self.u.clone(),
                }
            }

            fn restore(&mut self, s: &$Saved) -> Result<()> {
                if s.bodies.get(self.robot).is_none() || s.u.len() != self.u.len() {
                    return Err(Error::invalid(
                        "saved state",
                        "a Rapier world",
                        "was not saved from this simulator",
                    ));
                }
                let w = &mut self.world;
                w.islands.clone_from(&s.islands);
                w.broad_phase.clone_from(&s.broad_phase);
                w.narrow_phase.clone_from(&s.narrow_phase);
                w.bodies.clone_from(&s.bodies);
                w.colliders.clone_from(&s.colliders);
                w.impulse_joints.clone_from(&s.impulse_joints);
                w.multibody_joints.clone_from(&s.multibody_joints);
                self.u.clone_from(&s.u);
                Ok(())
            }

            fn apply(&mut self, u: &[f64]) -> Result<()> {
                self.controls.check(u)?;
                self.u.copy_from_slice(u);
                Ok(())
            }

            /// ⌈dt / h⌉ equal physics steps, the control applied before each.
            fn step(&mut self, dt: f64) -> Result<()> {
                if !(dt > 0.0 && dt.is_finite()) {
                    return Err(Error::invalid("time step", dt, "must be finite and > 0"));
                }
                let n = (dt / self.h - 1e-9).ceil().max(1.0);
                if n > 1e7 {
                    return Err(Error::invalid("time step", dt, "needs more than 1e7 physics steps"));
                }
                self.world.integration_parameters.dt = dt / n;
                for _ in 0..n as u64 {
                    self.actuate();
                    self.world.step();
                }
                let rb = &self.world.bodies[self.robot];
                let (t, v) = (rb.translation(), rb.linvel());
                if !(t.is_finite() && v.is_finite()) {
                    return Err(Error::invalid("state", "non-finite robot pose", "the simulation diverged"));
                }
                Ok(())
            }

            fn read_state(&self, out: &mut [f64]) {
                self.read_observed(out)
            }
        }
    };
}
pub(crate) use rapier_sim;

rapier_sim!(
    RapierSim,
    RapierSaved,
    "A Rapier 2D world with one actuated robot body.",
    "A saved Rapier 2D world."
);

impl std::fmt::Debug for RapierSim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RapierSim")
            .field("bodies", &self.world.bodies.len())
            .field("observed", &self.observed.len())
            .field("actuation", &self.actuation)
            .finish()
    }
}

fn v2(x: f64, y: f64) -> Vector {
    Vector::new(x, y)
}

impl RapierSim {
    /// Wraps `world`. `robot` is actuated as `actuation` within `controls`; `observed` (the
    /// robot first, then e.g. a pushed object) make up the state, with velocities when
    /// `velocities`; `space` is the state space the planner measures in (its dimension must
    /// be 3 or 6 per observed body); `h` is the physics step.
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
        if world.bodies.get(robot).is_none() {
            return Err(Error::invalid("robot", format!("{robot:?}"), "is not a body of the world"));
        }
        for b in &observed {
            if world.bodies.get(*b).is_none() {
                return Err(Error::invalid("observed body", format!("{b:?}"), "is not a body of the world"));
            }
        }
        let need = match actuation {
            Actuation::Torque => [1, 1],
            _ => [2, 3],
        };
        if !need.contains(&controls.dim()) {
            return Err(Error::invalid(
                "controls",
                controls.dim(),
                format!("{actuation:?} actuation takes {} or {} controls", need[0], need[1]),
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
        let u = vec![0.0; controls.dim()];
        Ok(RapierSim { world, robot, observed, velocities, actuation, controls, u, h, space })
    }

    /// Top-down table in [0, 10]²: a disc robot (radius 0.3, velocity control |v_i| ≤ 1.5)
    /// at `robot`, a box (0.8 × 0.8, ground friction as damping) at `box_at`, walls around.
    /// State: robot (x, y, θ) then box (x, y, θ); distance weighs the robot by 0.3.
    pub fn push_box(robot: [f64; 2], box_at: [f64; 2]) -> Result<Self> {
        for (what, v) in [("robot", robot), ("box", box_at)] {
            for (i, x) in v.iter().enumerate() {
                if !x.is_finite() {
                    return Err(Error::invalid(format!("{what}[{i}]"), x, "a start position must be finite"));
                }
            }
        }
        let mut w = PhysicsWorld::new();
        w.gravity = v2(0.0, 0.0);
        for (c, he) in [
            ([5.0, -0.5], [5.5, 0.5]),
            ([5.0, 10.5], [5.5, 0.5]),
            ([-0.5, 5.0], [0.5, 5.5]),
            ([10.5, 5.0], [0.5, 5.5]),
        ] {
            w.insert_collider(ColliderBuilder::cuboid(he[0], he[1]).translation(v2(c[0], c[1])), None);
        }
        let (r, _) = w.insert(
            RigidBodyBuilder::dynamic().translation(v2(robot[0], robot[1])).lock_rotations().can_sleep(false),
            ColliderBuilder::ball(0.3).density(5.0).friction(0.3),
        );
        let (b, _) = w.insert(
            RigidBodyBuilder::dynamic()
                .translation(v2(box_at[0], box_at[1]))
                .linear_damping(3.0)
                .angular_damping(3.0)
                .can_sleep(false),
            ColliderBuilder::cuboid(0.4, 0.4).density(1.0).friction(0.5),
        );
        let pose = |wt| -> Result<(Box<dyn Space>, f64)> {
            Ok((Box::new(Se2::with_weights(&[0.0, 0.0], &[10.0, 10.0], 1.0, 0.25)?), wt))
        };
        let space = AnySpace::Compound(Compound::new(vec![pose(0.3)?, pose(1.0)?], 2.0)?);
        let controls = ControlSpace::new(&[-1.5, -1.5], &[1.5, 1.5])?;
        RapierSim::new(w, r, vec![r, b], false, Actuation::Velocity, controls, 1.0 / 60.0, space)
    }

    /// Side view of a valley y = 1 + cos(x · π / 5) over x ∈ [0, 10] (a polyline): a wheel
    /// (radius 0.3) rests at the bottom, x = `start_x`; its motor torque |τ| ≤ 0.25 cannot
    /// climb the slope directly. State: (x, y, θ, v_x, v_y, ω); distance: pose (θ ignored)
    /// plus 0.3 × velocity.
    pub fn hill(start_x: f64) -> Result<Self> {
        if !start_x.is_finite() {
            return Err(Error::invalid("start x", start_x, "a start position must be finite"));
        }
        let mut w = PhysicsWorld::new();
        let ground: Vec<Vector> = (0..=100)
            .map(|i| {
                let x = i as f64 * 0.1;
                v2(x, 1.0 + (x * std::f64::consts::PI / 5.0).cos())
            })
            .collect();
        w.insert_collider(ColliderBuilder::polyline(ground, None).friction(1.0), None);
        let y = 1.0 + (start_x * std::f64::consts::PI / 5.0).cos() + 0.3;
        let (r, _) = w.insert(
            RigidBodyBuilder::dynamic().translation(v2(start_x, y)).can_sleep(false),
            ColliderBuilder::ball(0.3).density(1.0).friction(1.0),
        );
        let pose: Box<dyn Space> = Box::new(Se2::with_weights(&[0.0, -1.0], &[10.0, 4.0], 1.0, 0.0)?);
        let vel: Box<dyn Space> =
            Box::new(RealVector::new(&[-20.0, -20.0, -80.0], &[20.0, 20.0, 80.0], 2.0)?);
        let space = AnySpace::Compound(Compound::new(vec![(pose, 1.0), (vel, 0.3)], 2.0)?);
        let controls = ControlSpace::new(&[-0.25], &[0.25])?;
        RapierSim::new(w, r, vec![r], true, Actuation::Torque, controls, 1.0 / 60.0, space)
    }

    /// Every contact point of the world at its current poses and velocities (before the
    /// solver acts on them in the next step), classified with tolerance `tol` on v_rel.
    /// Collision detection is run on the current poses and its result discarded, so the
    /// simulation continues exactly as without the query. Cost: one collision-detection pass
    /// and a save/restore.
    pub fn contacts(&mut self, tol: f64) -> Vec<BodyContact> {
        let saved = self.save();
        self.world.detect_collisions(&(), &());
        let out = self.read_contacts(tol);
        self.restore(&saved).expect("a state saved from this simulator restores");
        out
    }

    fn read_contacts(&self, tol: f64) -> Vec<BodyContact> {
        let mut out = Vec::new();
        let vel_at = |body: Option<RigidBodyHandle>, p: Vector| -> Vector {
            match body.and_then(|b| self.world.bodies.get(b)) {
                Some(rb) => {
                    let r = p - rb.center_of_mass();
                    rb.linvel() + v2(-rb.angvel() * r.y, rb.angvel() * r.x)
                }
                None => Vector::ZERO,
            }
        };
        for pair in self.world.narrow_phase.contact_pairs() {
            let (Some(c1), Some(c2)) =
                (self.world.colliders.get(pair.collider1), self.world.colliders.get(pair.collider2))
            else {
                continue;
            };
            for m in pair.manifolds() {
                let n = m.data.normal;
                for pt in &m.points {
                    if pt.dist > 0.0 {
                        continue;
                    }
                    let p1 = c1.position() * pt.local_p1;
                    let v_rel = n.dot(vel_at(c2.parent(), p1) - vel_at(c1.parent(), p1));
                    let (point_a, normal) = (DVec2::new(p1.x, p1.y), DVec2::new(n.x, n.y));
                    let depth = -pt.dist;
                    let contact = Contact {
                        point_a,
                        point_b: point_a - normal * depth,
                        normal,
                        depth,
                        feature_a: pair.collider1.into_raw_parts().0,
                        feature_b: pair.collider2.into_raw_parts().0,
                    };
                    out.push(BodyContact { contact, v_rel, kind: ContactKind::classify(v_rel, tol) });
                }
            }
        }
        out
    }

    fn actuate(&mut self) {
        let u = &self.u;
        let Some(rb) = self.world.bodies.get_mut(self.robot) else { return };
        match self.actuation {
            Actuation::Velocity => {
                rb.set_linvel(v2(u[0], u[1]), true);
                if u.len() == 3 {
                    rb.set_angvel(u[2], true);
                }
            }
            Actuation::Force => {
                rb.reset_forces(true);
                rb.reset_torques(true);
                rb.add_force(v2(u[0], u[1]), true);
                if u.len() == 3 {
                    rb.add_torque(u[2], true);
                }
            }
            Actuation::Torque => {
                rb.reset_torques(true);
                rb.add_torque(u[0], true);
            }
        }
    }

    /// Each observed body's (x, y, θ), with (v_x, v_y, ω) when velocities are observed.
    fn read_observed(&self, out: &mut [f64]) {
        let per = if self.velocities { 6 } else { 3 };
        for (i, h) in self.observed.iter().enumerate() {
            let rb = &self.world.bodies[*h];
            let t = rb.translation();
            let o = &mut out[i * per..];
            o[0] = t.x;
            o[1] = t.y;
            o[2] = rb.rotation().angle();
            if self.velocities {
                let v = rb.linvel();
                o[3] = v.x;
                o[4] = v.y;
                o[5] = rb.angvel();
            }
        }
    }
}
