//! # cfree — sampling-based motion planning
//!
//! The routines every sampling-based planner stands on, and the planners built from them:
//!
//! | module | what it gives |
//! |---|---|
//! | [`space`] | configuration spaces and their metrics: R^n with L1/L2/L∞/Lp, SO(2), SO(3), weighted compounds, SE(2), SE(3), the car spaces (Dubins, Reeds–Shepp) |
//! | [`sample`] | random engines (the C `rand()` LCG, minstd, MT19937, PCG64, xoshiro256++), quasi-random sequences (Halton, Hammersley, Sobol), samplers into any space, dispersion and L2-star discrepancy |
//! | [`nn`] | nearest neighbours: linear scan, kd-tree (exact on every space above) and GNAT (any metric), one contract |
//! | [`collide`] | collision detection, distance, contacts and closest points for 2D and 3D shapes, convex hulls and triangle meshes; worlds with a broad phase; sweep and prune |
//! | [`io`] | geometry file formats (STL, OBJ) |
//! | [`local`] | steering and motion validation; Dubins and Reeds–Shepp paths (re-exported from `space::car`) |
//! | [`robot`] | arms from URDF: kinematic tree, planning groups, FK (single and batched), sphere models, MotionBenchMaker problems |
//! | [`plan`] | RRT, RRT-Connect, EST, PRM, Lazy PRM, RRT*, PRM* behind one [`plan::plan`]; shortcutting; reusable roadmaps |
//! | [`kino`] | kinodynamic planning: controls, systems, integrators, simulators (ODE, Rapier 2D/3D), control-based RRT and EST |
//! | [`scene`] | the one `Scene` type and its file formats (TOML) |
//!
//! Layers depend one way: space ← sample, nn, collide, io ← local ← plan, kino ← scene ← the
//! command line and Python (`tests/layers.rs` checks it). Choices made by name (planner,
//! sampler, engine, structure) are typed in the core ([`plan::PlannerKind`],
//! [`sample::SamplerKind`], [`sample::EngineKind`], [`nn::NnKind`]) and parsed from their names
//! once, at the edges.
//!
//! Configurations are `&[f64]` views; containers store them flat with stride `dim`.
//! Every random choice flows from a seeded engine: same seed, same answer.

#![warn(missing_docs)]
#![allow(clippy::needless_range_loop)] // index loops read best in numeric kernels

// First: the macro for typed choices that the modules below use.
#[macro_use]
mod names;

pub mod collide;
pub mod error;
mod fastmath;
pub mod io;
pub mod kino;
pub mod local;
pub mod nn;
pub mod plan;
pub mod robot;
pub mod sample;
pub mod scene;
pub mod space;

pub use error::{Error, Result};
