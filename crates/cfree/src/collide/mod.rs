//! Collision detection and distance for 3D primitives: the question a planner asks
//! ("is this configuration free?") and the distance behind it.
//!
//! Shapes: spheres, capsules, cylinders, boxes (cuboids), convex hulls, triangles and
//! triangle meshes ([`TriMesh`], loaded from STL / OBJ), placed by rigid poses.
//! Detection ([`intersects`]): exact tests for every pair of spheres, capsules and boxes,
//! GJK for every pair with a cylinder or hull (`convex.rs`), and mesh queries over an AABB
//! tree with triangle–triangle / triangle–box separating axes or GJK per triangle
//! ([`mesh`], `triangle.rs`). Distance ([`distance()`]): closed forms, GJK, and a
//! nearest-first branch and bound for meshes (AABB and oriented-box bounds, `obb.rs`).
//! Determination ([`contact`], [`contacts`], [`closest_points`]): GJK with witnesses and EPA
//! (`gjk/`), one contact per touching triangle for meshes (`contact/`). A [`World`] with a
//! static AABB tree as broad phase (`tree.rs`, shared with the planar world), and
//! [`SweepAndPrune`] for many moving objects. Bounding volumes: AABBs, oriented boxes
//! (`obb.rs`), k-DOPs ([`kdop`]: 8 in 2D; 6, 14, 18, 26 in 3D). 2D shapes and queries:
//! [`planar`]. Mesh files are read by [`crate::io`]. Still to come (see the collision
//! issue): OBB / k-DOP / sphere trees as a choice per mesh.
//!
//! | folder / file | what |
//! |---|---|
//! | `intersect/`, `distance/` | one file per primitive pair, and the dispatcher |
//! | `contact/` | [`Contact`], [`ClosestPoints`]; convex–convex, mesh–convex, mesh–mesh |
//! | `gjk/` | GJK (distance, yes/no, with witnesses), its simplex step, EPA |
//! | `closest.rs` | the one set of closest-point kernels (segment, triangle, tetrahedron, box) |
//! | `mesh/` | [`TriMesh`], its tree, its queries, generated meshes |
//! | `world.rs`, `tree.rs`, `sap.rs` | the world of obstacles, the static broad phase, sweep and prune |
//!
//! Conventions (other libraries differ; these follow FCL/coal):
//! - units are whatever the caller uses, consistently; angles in radians;
//! - a [`Shape::Capsule`] is the set of points within `radius` of the segment from
//!   (0, 0, −half_height) to (0, 0, +half_height): its axis is **z** (parry's `Capsule::new_y`
//!   is along y);
//! - a [`Shape::Cylinder`] is the disc of `radius` about the **z** axis swept over
//!   z ∈ [−half_height, half_height] (parry's `Cylinder` is along y);
//! - a [`Shape::Cuboid`] is centred on its frame with `half_extents` along x, y, z;
//! - shapes are solid: one inside another intersects;
//! - [`distance()`] is ≥ 0: the gap between separated shapes, 0 when they touch or overlap
//!   (penetration depth is a determination query, not a distance);
//! - a [`Contact`]'s normal is a unit vector from A towards B, and moving B by
//!   `depth · normal` separates the pair (for a mesh, from that triangle); features are
//!   triangle indices for meshes, 0 for primitives;
//! - touching counts as intersecting.
//!
//! Layout as parry's: one file per shape pair under [`intersect`](mod@intersect) / [`distance`](mod@distance), and a
//! dispatcher that picks the pair. Cost: every pair is O(1) (box–box: the 15 separating axes
//! of Gottschalk's OBB test, and GJK for the distance; capsule–box: a golden-section search
//! over the segment, 80 point–box distances, after cheap accept/reject tests).

mod closest;
mod contact;
mod gjk;
pub mod hull;
pub mod kdop;
pub mod mesh;
mod obb;
pub mod planar;
mod pose;
mod sap;
mod shape;
mod tree;
mod triangle;
mod world;

mod convex;
pub mod distance;
pub mod intersect;

pub use contact::{closest_points, contact, contacts, ClosestPoints, Contact};
pub use distance::{distance, distance_below};
pub use intersect::intersects;
pub use mesh::{icosphere, load_mesh, parse_obj, parse_stl, torus, Bv, Split, TriMesh};
pub use pose::Pose;
pub use sap::SweepAndPrune;
pub use shape::{Hull, Shape, HULL_CLIMB_MIN};
pub use world::{aabb, Aabb, Robot, World};

#[cfg(test)]
mod tests;
#[cfg(test)]
use tests as tests_support;
