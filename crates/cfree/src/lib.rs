//! # cfree — sampling-based motion planning
//!
//! The low-level routines every sampling-based planner stands on, and (as they land) the
//! planners built from them:
//!
//! - [`space`]: configuration spaces and their metrics — R^n with L1/L2/L∞/Lp, SO(2), SO(3),
//!   weighted compounds, SE(2) and SE(3), and the car spaces (Dubins, Reeds–Shepp).
//! - [`sample`]: random engines (the C `rand()` LCG, minstd, MT19937, PCG64, xoshiro256++),
//!   quasi-random sequences (Halton, Hammersley, Sobol), samplers that map any of them into
//!   any space, and quality measures (dispersion, L2-star discrepancy).
//! - [`nn`]: nearest-neighbour search — linear scan, kd-tree (exact on every space above,
//!   wrap-around and antipodal quaternions included) and GNAT (any metric).
//! - [`collide`]: collision detection and distance for 3D primitives (spheres, capsules,
//!   cylinders, boxes), a world of obstacles and `is_free` for rigid robots (first part).
//! - [`local`]: straight-line steering, motion validation, and (re-exported from
//!   `space::car`) Dubins and Reeds–Shepp paths and their spaces.
//! - [`plan`]: RRT, RRT-Connect, EST, PRM, Lazy PRM, RRT*, PRM* behind one `plan()`, path
//!   shortcutting, reusable roadmaps.
//! - [`scene`]: planning scenes from TOML files: the one `Scene` type.
//! - [`kino`]: kinodynamic planning over simulators.
//!
//! Layers depend one way: space ← sample, nn, collide ← local ← plan, kino ← scene ← the
//! command line and Python. Choices made by name (planner, sampler, engine, structure) are
//! typed in the core (`PlannerKind`, `SamplerKind`, `EngineKind`, `NnKind`) and parsed from
//! their names once, at the edges.
//!
//! Configurations are `&[f64]` views; containers store them flat with stride `dim`.
//! Every random choice flows from a seeded engine: same seed, same answer.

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
pub mod sample;
pub mod scene;
pub mod space;

pub use error::{Error, Result};
