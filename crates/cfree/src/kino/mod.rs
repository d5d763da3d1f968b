//! Kinodynamic planning: robots that cannot follow straight lines, whose local planner is a
//! simulation — start from a tree node's saved state, hold a control for Δt, read where the
//! robot ends up.
//!
//! - [`ControlSpace`]: bounded controls, sampled by any engine or sequence.
//! - [`System`]: ẋ = f(x, u), with the shipped [`Unicycle`], [`KinematicCar`],
//!   [`SecondOrderCar`], [`DoubleIntegrator`] (2D / 3D) and [`Pendulum`].
//! - [`Integrator`]: explicit Euler, midpoint, Runge–Kutta 4 at a fixed step; RK4 of a
//!   planar constant-twist system ([`System::constant_twist`]: the unicycle, the kinematic
//!   car) runs in closed trigonometric form (`twist.rs`: the same method, one sin/cos a step).
//! - [`Simulator`]: save, restore, apply, step, read — [`OdeSimulator`] for systems, and a
//!   physics engine (Rapier, with the `physics` cargo feature, on by default) or a Python
//!   class behind the same interface.
//! - [`propagate`]: hold a control while every step is valid; optionally locate the first
//!   contact t_c by bisection to a tolerance ε.
//! - [`plan`]: control-based RRT and EST, and SST (Stable Sparse RRT: anytime,
//!   asymptotically near-optimal in the trajectory's [`KinoObjective`]); [`replay`]
//!   reproduces a solution from its edges.
//!
//! Conventions: states are flat `f64` vectors laid out as the system's state space; a
//! control is held constant over an edge; times are seconds. A state that is not finite, is
//! outside the state space's bounds or is rejected by the validity callback ends an edge —
//! a NaN state never enters a tree.

mod control;
mod integrate;
mod planner;
mod propagate;
#[cfg(feature = "physics")]
mod rapier;
#[cfg(feature = "physics")]
mod rapier3d;
mod run;
mod simulator;
mod sst;
mod system;
mod tree;
mod twist;

pub use control::ControlSpace;
pub use integrate::{Integrator, Scratch, INTEGRATOR_NAMES};
pub use planner::{
    replay, KinoObjective, KinoOptions, KinoPlannerKind, KinoProblem, KinoResult, KinoTree,
    KINO_PLANNER_NAMES,
};
pub use propagate::{
    advance, check_contact_tolerance, propagate, Edge, PropagateOptions, Propagated, DEADLINE_POLL_STEPS,
};
#[cfg(feature = "physics")]
pub use rapier::{Actuation, BodyContact, ContactKind, RapierSaved, RapierSim};
#[cfg(feature = "physics")]
pub use rapier3d::{Rapier3Saved, Rapier3Sim};
pub use simulator::{OdeSimulator, Simulator};
pub use sst::{DEFAULT_PRUNING_RADIUS, DEFAULT_SELECTION_RADIUS};
pub use system::{AnySystem, DoubleIntegrator, KinematicCar, Pendulum, SecondOrderCar, System, Unicycle};

/// Plans from `problem.start` to the goal region with simulator `sim`, which must be in (or
/// restore to) the start state; `is_valid` judges each stepped state (the space's bounds are
/// checked too). Control-based RRT and EST return their first trajectory, SST improves it
/// until the limit or [`KinoOptions::cost_threshold`] ([`KinoOptions::planner`] picks).
pub fn plan<S, Sim, V>(
    problem: &KinoProblem<S>,
    sim: &mut Sim,
    is_valid: V,
    opts: &KinoOptions,
) -> crate::Result<KinoResult<Sim::Saved>>
where
    S: crate::space::Space + Clone,
    Sim: Simulator + ?Sized,
    V: FnMut(&[f64]) -> bool,
{
    planner::check_query(problem, sim, opts)?;
    match opts.planner {
        KinoPlannerKind::Sst => sst::plan(problem, sim, is_valid, opts),
        KinoPlannerKind::Rrt | KinoPlannerKind::Est => tree::plan_tree(problem, sim, is_valid, opts),
    }
}

#[cfg(test)]
mod sst_tests;
#[cfg(test)]
mod tests;
