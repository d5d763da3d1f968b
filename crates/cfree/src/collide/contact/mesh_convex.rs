//! Contacts and closest points of a triangle mesh and a convex shape: one contact per
//! triangle whose box overlaps the shape's (the convex pair query on each), or, inside a
//! solid mesh without touching it, one contact through the nearest triangle's plane; the
//! closest points from the nearest triangle (branch and bound) and GJK on it. Cost: the tree
//! traversal plus one pair query per candidate triangle.

use super::convex_convex::{core, pair_closest, pair_contact, unit, Core};
use super::{ClosestPoints, Contact};
use crate::collide::mesh::{nearest_to_convex, TriMesh};
use crate::collide::{aabb, Pose, Shape};
use crate::Result;
use glam::DVec3;

pub(super) fn mesh_convex_closest(
    ms: &Shape,
    m: &TriMesh,
    pm: &Pose,
    s: &Shape,
    ps: &Pose,
    scale: f64,
) -> Result<ClosestPoints> {
    if crate::collide::intersects(ms, pm, s, ps)? {
        return Ok(ClosestPoints::touching(super::contact(ms, pm, s, ps)?, ps.translation));
    }
    let (_, k) = nearest_to_convex(m, pm, s, ps);
    let rel = pm.inv_mul(ps);
    let (cs, rs) = core(s, &rel);
    let c = pair_closest(&Core::Triangle(*m.leaf_corners(k)), 0.0, &cs, rs, scale);
    Ok(ClosestPoints { feature_a: m.leaf_triangle(k), ..c }.moved(pm))
}

/// The outward unit normal of the triangle at leaf `k` of a solid mesh.
fn outward(m: &TriMesh, k: usize) -> DVec3 {
    let t = m.leaf_corners(k);
    unit((t[1] - t[0]).cross(t[2] - t[0])) * m.outward_sign()
}

/// A convex set inside a solid mesh without touching its surface: one contact through the
/// plane of the nearest triangle `k` (mesh frame): B's deepest point along the outward
/// normal, and the depth that brings it to the plane.
pub(super) fn inside_contact(m: &TriMesh, k: usize, support_b: impl Fn(DVec3) -> DVec3) -> Contact {
    let n = outward(m, k);
    let x = support_b(-n);
    let depth = n.dot(m.leaf_corners(k)[0] - x).max(0.0);
    Contact {
        point_a: x + n * depth,
        point_b: x,
        normal: n,
        depth,
        feature_a: m.leaf_triangle(k),
        feature_b: 0,
    }
}

/// Contacts of a mesh and a convex shape at `rel` in the mesh's frame (mesh frame out).
pub(super) fn mesh_convex_contacts(
    m: &TriMesh,
    s: &Shape,
    rel: &Pose,
    max: usize,
    scale: f64,
) -> Vec<Contact> {
    let b = aabb(s, rel);
    let (cs, rs) = core(s, rel);
    let mut out = Vec::new();
    m.leaves_in_box(b.lo, b.hi, |k, t| {
        if let Some(c) = pair_contact(&Core::Triangle(*t), 0.0, &cs, rs, scale) {
            out.push(Contact { feature_a: m.leaf_triangle(k), ..c });
        }
        out.len() >= max
    });
    if out.is_empty() && m.is_solid() && m.contains_point(rel.translation) {
        let (_, k) = nearest_to_convex(m, &Pose::IDENTITY, s, rel);
        out.push(inside_contact(m, k, |d| cs.support(d) + unit(d) * rs));
    }
    out
}
