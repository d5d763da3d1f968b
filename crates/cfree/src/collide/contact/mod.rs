//! Determination: how two placed shapes collide ([`contact`], [`contacts`]) and where they
//! are nearest ([`closest_points`]), with the one [`Contact`] and [`ClosestPoints`] types of
//! the crate (generic over the vector: `DVec3` here, `DVec2` for [`super::planar`] and the
//! 2D physics simulator's contacts).
//!
//! Convex pairs (`convex_convex.rs`): a sphere is a point and a capsule a segment, each
//! inflated by its radius (the "core and margin" of Bullet and parry); GJK with witnesses
//! runs on the cores. Cores apart: the closest points, moved by the radii along the line
//! between them, give the distance or the contact (exact for spheres and capsules). Cores
//! overlapping (or no radius: boxes, cylinders, hulls, triangles): EPA on the full shapes
//! gives the depth, the normal and the deepest points. Meshes: one contact per touching
//! triangle (`mesh_convex.rs`) or triangle pair (`mesh_mesh.rs`), found by the detection
//! traversal, with the triangle indices as features; a shape inside a solid mesh without
//! touching its surface gets one contact through the nearest triangle's plane. Closest
//! points of meshes: the nearest triangle (or pair) by branch and bound, then GJK on it.
//!
//! Conventions (FCL's): the normal is a unit vector from A towards B, so moving B by
//! `depth · normal` separates the pair (for a mesh contact: from that triangle); `depth ≥ 0`;
//! `point_a` is the point of A deepest inside B and `point_b` that of B inside A
//! (`point_a − point_b = depth · normal`); features are triangle indices for meshes and 0 for
//! primitives. Cost: a contact of two primitives ≈ GJK + EPA (≈ 1–5 µs for boxes); meshes add
//! the traversal and one pair query per touching triangle.

mod convex_convex;
mod mesh_convex;
mod mesh_mesh;

use super::intersect::check_pose;
use super::{Pose, Shape};
use crate::Result;
use convex_convex::{core, pair_closest, pair_contact};
use glam::DVec3;
use mesh_convex::{mesh_convex_closest, mesh_convex_contacts};
use mesh_mesh::{mesh_mesh_closest, mesh_mesh_contacts};
use std::ops::{Add, Mul, Neg};

/// One contact between two shapes (see the module conventions), in 3D (`V = DVec3`) or in
/// the plane (`V = DVec2`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact<V = DVec3> {
    /// The point of A deepest inside B (world frame).
    pub point_a: V,
    /// The point of B deepest inside A (world frame).
    pub point_b: V,
    /// Unit normal from A towards B (world frame): moving B by `depth · normal` separates
    /// the pair.
    pub normal: V,
    /// Penetration depth, ≥ 0 (0 when touching).
    pub depth: f64,
    /// The triangle of A (a mesh or a simple polygon) that touches, or 0 (for a simulated
    /// world's contacts: A's collider).
    pub feature_a: u32,
    /// The triangle of B (a mesh or a simple polygon) that touches, or 0 (for a simulated
    /// world's contacts: B's collider).
    pub feature_b: u32,
}

impl<V: Copy + Add<Output = V> + Mul<f64, Output = V>> Contact<V> {
    /// The midpoint of the two deepest points, where a physics step applies the impulse.
    pub fn point(&self) -> V {
        (self.point_a + self.point_b) * 0.5
    }
}

impl<V: Neg<Output = V>> Contact<V> {
    /// The same contact seen from B: points and features swapped, normal reversed.
    fn flipped(self) -> Contact<V> {
        Contact {
            point_a: self.point_b,
            point_b: self.point_a,
            normal: -self.normal,
            depth: self.depth,
            feature_a: self.feature_b,
            feature_b: self.feature_a,
        }
    }
}

impl Contact {
    fn of(p: super::gjk::Penetration) -> Contact {
        Contact { point_a: p.pa, point_b: p.pb, normal: p.normal, depth: p.depth, feature_a: 0, feature_b: 0 }
    }

    fn moved(self, p: &Pose) -> Contact {
        Contact {
            point_a: p.transform_point(self.point_a),
            point_b: p.transform_point(self.point_b),
            normal: p.rotation * self.normal,
            ..self
        }
    }
}

/// The nearest points of two shapes, in 3D (`V = DVec3`) or in the plane (`V = DVec2`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestPoints<V = DVec3> {
    /// Their distance, ≥ 0 (0 when they touch or overlap).
    pub distance: f64,
    /// The point of A nearest B (world frame); on overlap, a point of the intersection.
    pub point_a: V,
    /// The point of B nearest A (world frame); on overlap, equal to `point_a`.
    pub point_b: V,
    /// The triangle of A (a mesh or a simple polygon) that holds `point_a`, or 0.
    pub feature_a: u32,
    /// The triangle of B (a mesh or a simple polygon) that holds `point_b`, or 0.
    pub feature_b: u32,
}

impl<V> ClosestPoints<V> {
    fn flipped(self) -> ClosestPoints<V> {
        ClosestPoints {
            distance: self.distance,
            point_a: self.point_b,
            point_b: self.point_a,
            feature_a: self.feature_b,
            feature_b: self.feature_a,
        }
    }
}

impl ClosestPoints {
    /// Overlapping shapes: distance 0, both points at the contact's midpoint (or at
    /// `fallback` when there is none), the contact's features.
    fn touching(c: Option<Contact>, fallback: DVec3) -> ClosestPoints {
        let p = c.map_or(fallback, |c| c.point());
        ClosestPoints {
            distance: 0.0,
            point_a: p,
            point_b: p,
            feature_a: c.map_or(0, |c| c.feature_a),
            feature_b: c.map_or(0, |c| c.feature_b),
        }
    }

    fn moved(self, p: &Pose) -> ClosestPoints {
        ClosestPoints {
            point_a: p.transform_point(self.point_a),
            point_b: p.transform_point(self.point_b),
            ..self
        }
    }
}

fn scale_of(a: &Shape, b: &Shape) -> f64 {
    1.0 + super::convex::size(a) + super::convex::size(b)
}

/// The contacts of `a` at `pa` and `b` at `pb`: none when apart, one for two convex
/// shapes, one per touching triangle (or triangle pair) for meshes, at most `max` (the
/// first found; 0 means no limit). Errors on a non-finite pose.
pub fn contacts(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose, max: usize) -> Result<Vec<Contact>> {
    check_pose("pose of the first shape", pa)?;
    check_pose("pose of the second shape", pb)?;
    let max = if max == 0 { usize::MAX } else { max };
    let scale = scale_of(a, b);
    Ok(match (a, b) {
        (Shape::Mesh(m), Shape::Mesh(n)) => {
            mesh_mesh_contacts(m, n, &pa.inv_mul(pb), max, scale).into_iter().map(|c| c.moved(pa)).collect()
        }
        (Shape::Mesh(m), s) => {
            mesh_convex_contacts(m, s, &pa.inv_mul(pb), max, scale).into_iter().map(|c| c.moved(pa)).collect()
        }
        (s, Shape::Mesh(m)) => mesh_convex_contacts(m, s, &pb.inv_mul(pa), max, scale)
            .into_iter()
            .map(|c| c.flipped().moved(pb))
            .collect(),
        _ => {
            let ((ca, ra), (cb, rb)) = (core(a, pa), core(b, pb));
            pair_contact(&ca, ra, &cb, rb, scale).into_iter().collect()
        }
    })
}

/// The deepest contact of `a` at `pa` and `b` at `pb`, None when they are apart (touching
/// gives depth 0). Errors on a non-finite pose.
pub fn contact(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> Result<Option<Contact>> {
    Ok(contacts(a, pa, b, pb, 0)?.into_iter().max_by(|x, y| x.depth.total_cmp(&y.depth)))
}

/// The closest points of `a` at `pa` and `b` at `pb` and their distance. Errors on a
/// non-finite pose.
pub fn closest_points(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> Result<ClosestPoints> {
    check_pose("pose of the first shape", pa)?;
    check_pose("pose of the second shape", pb)?;
    let scale = scale_of(a, b);
    Ok(match (a, b) {
        (Shape::Mesh(m), Shape::Mesh(n)) => mesh_mesh_closest(a, m, pa, b, n, pb, scale)?,
        (Shape::Mesh(m), s) => mesh_convex_closest(a, m, pa, s, pb, scale)?,
        (s, Shape::Mesh(m)) => mesh_convex_closest(b, m, pb, s, pa, scale)?.flipped(),
        _ => {
            let ((ca, ra), (cb, rb)) = (core(a, pa), core(b, pb));
            pair_closest(&ca, ra, &cb, rb, scale)
        }
    })
}

#[cfg(test)]
mod tests;
