//! Robot arms from URDF: the kinematic tree, planning groups, forward kinematics (single and
//! batched), the sphere collision model, obstacles and MotionBenchMaker problems.
//!
//! | file | what | cost |
//! |---|---|---|
//! | `model.rs` | [`Model`]: links and joints from a URDF (`urdf-rs`); revolute, continuous, prismatic, fixed, mimic; errors for loops, two roots, unknown or floating/planar joints | O(links), once |
//! | `pose.rs` | [`Iso`]: rigid transforms as 12 numbers (rotation rows, translation) | 36 mul per composition |
//! | `fk.rs` | [`Model::fk`], [`Model::fk_batch`]: every link's pose in the root frame | O(links) per configuration, no allocation |
//! | `srdf.rs` | [`Srdf`]: groups and `disable_collisions` | O(file), once |
//! | `group.rs` | [`Group`]: the planned joints, the held ones, the configuration space | O(dof) |
//! | `spheres.rs` | [`SphereModel`]: spheres per link, bounding spheres, self-collision pairs | O(spheres²), once |
//! | `env.rs` | [`Environment`]: boxes, exact cylinders, spheres; exact sphere tests | O(obstacles) per sphere |
//! | `check.rs` | [`Robot`], [`Checker`]: state validity with early exit and bounding-sphere culling | FK + O(spheres × obstacles) worst case |
//! | `clearance.rs` | [`ArmClearance`]: exact sphere-model clearance (early exit at `enough`) and a joint-space bound on how fast any sphere centre moves, for certified motions | FK + the pairs not culled per query; O(spheres × dof) per motion bound |
//! | `lanes/` | [`LaneChecker`]: FK and sphere checks fused over 8 configurations in f32 lanes (AVX2 chosen at run time), f64-confirmed: the same answers as [`Checker`] | one FK and the culled tests per 8 states |
//! | `mbm.rs` | MotionBenchMaker scene and request YAML | O(file) |
//!
//! Forward kinematics follows the URDF: T_child = T_parent · T_origin(xyz, rpy) · M(q), with
//! rpy the fixed-axis rotation Rz(y) Ry(p) Rx(r) and M a rotation about (or translation along)
//! the joint axis; poses agree with Pinocchio's to 1e-12 (`python/tests/test_robot.py`).
//! Joint variables are the moving joints that mimic no other, in link (breadth-first) order;
//! a [`Group`] picks some of them and holds the others.

mod check;
mod clearance;
mod env;
mod fk;
mod group;
mod lanes;
pub mod mbm;
mod model;
pub mod pose;
mod spheres;
mod srdf;

pub use check::{Checker, Robot};
pub use clearance::ArmClearance;
pub use env::{Environment, Obstacle, Shape};
pub use fk::POSE_LEN;
pub use group::Group;
pub use lanes::{LaneChecker, LANES};
pub use model::{Collision, Geometry, Joint, JointKind, Link, Model};
pub use pose::Iso;
pub use spheres::SphereModel;
pub use srdf::{GroupMember, Srdf};

#[cfg(test)]
mod clearance_tests;
#[cfg(test)]
mod tests;
