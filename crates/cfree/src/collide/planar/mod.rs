//! Planar (2D) collision: shapes of the plane placed by SE(2) poses, and the same queries
//! as in 3D — detection ([`intersects`]), distance and closest points ([`distance()`],
//! [`closest_points`]), determination ([`contact`], [`contacts`]) — plus a [`World`] of
//! static obstacles for planar robots.
//!
//! Shapes ([`Shape`]): point, segment, circle, capsule, rectangle (oriented by its pose),
//! triangle, convex polygon (the hull of points) and simple polygon (non-convex,
//! triangulated by ear clipping, [`Polygon`]). Every convex shape is a convex core — a
//! point, a segment or a polygon — plus a radius, so one exact separating-axis routine
//! serves every pair (`core.rs`); circles and rectangles also have closed forms.
//!
//! Conventions (as the 3D module's, FCL's):
//! - angles in radians, counter-clockwise; a pose maps x ↦ R(θ) x + t;
//! - a [`Shape::Capsule`] is the set of points within `radius` of the segment from
//!   (−half_length, 0) to (half_length, 0): its axis is **x** (parry2d's `Capsule::new_y` is
//!   along y);
//! - a [`Shape::Rectangle`] is centred on its frame with `half_extents` along x and y;
//! - shapes are solid: one inside another intersects (a simple polygon is its region, not
//!   its outline);
//! - [`distance()`] ≥ 0, 0 when touching or overlapping; touching counts as intersecting;
//! - a [`Contact`]'s normal is a unit vector from A towards B; moving B by `depth · normal`
//!   separates the pair; `point_a − point_b = depth · normal`; features are triangle
//!   indices of a simple polygon, 0 for convex shapes.
//!
//! Planar scenes written with 3D prisms and balls centred on z = 0 are converted to these
//! shapes by [`section`] (exact for shapes symmetric about that plane).
//!
//! Cost: tens of nanoseconds for a pair of primitives (rectangle–rectangle: 4 axes);
//! O(n + m) in the vertex counts for the distance and contact of convex polygons (their
//! Minkowski difference, `diff.rs`), O((n + m)²) for their detection by separating axes; a simple polygon visits its triangles
//! whose boxes overlap the other shape's box.

mod core;
mod diff;
mod polygon;
mod pose;
mod query;
mod section;
mod shape;
mod world;

pub use polygon::Polygon;
pub use pose::Pose;
pub use query::{closest_points, contact, contacts, distance, intersects, ClosestPoints, Contact};
pub use section::{planar_pose, section};
pub use shape::{Aabb, Shape};
pub use world::{Robot, World};

#[cfg(test)]
mod tests;
