//! GJK and EPA: distance, detection and penetration of convex sets given only by their
//! support functions (`support(d)` = the point farthest along d).
//!
//! | file | what | cost |
//! |---|---|---|
//! | `simplex.rs` | the simplex step: nearest point of 1–4 vertices to the origin, reduced to its support | O(1) |
//! | `distance.rs` | GJK distance (Gilbert, Johnson & Keerthi 1988) | a few iterations of 2 supports |
//! | `intersect.rs` | GJK as a yes/no test, exits at the first separating plane | fewer iterations |
//! | `witness.rs` | GJK keeping each vertex's support points: the closest points of A and B, and the simplex EPA starts from | as distance |
//! | `epa.rs` | the expanding polytope algorithm (van den Bergen 2001): depth, normal, deepest points | O(k²) for k supports |
//!
//! The closest-point kernels they step with (segment, triangle, tetrahedron) are the
//! crate's one set, [`super::closest`].

mod distance;
mod epa;
mod intersect;
mod simplex;
mod witness;

pub(crate) use distance::gjk_distance;
pub(crate) use epa::{epa, Penetration};
pub(crate) use intersect::gjk_intersects;
pub(crate) use witness::gjk_closest;
