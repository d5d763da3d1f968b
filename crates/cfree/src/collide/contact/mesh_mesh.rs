//! Contacts and closest points of two triangle meshes: one contact per pair of leaf
//! triangles that touch (the simultaneous tree descent of detection, Möller's test, then the
//! convex pair query on the triangles), or, one mesh inside the other solid one, a contact
//! through the nearest triangle's plane; closest points from the nearest triangle pair.
//! Cost: the descent plus one pair query per touching triangle pair.

use super::convex_convex::{pair_closest, pair_contact, Core};
use super::mesh_convex::inside_contact;
use super::{ClosestPoints, Contact};
use crate::collide::mesh::{leaf_pairs, nearest_pair, TriMesh};
use crate::collide::triangle::tri_tri;
use crate::collide::{Pose, Shape};
use crate::Result;
use glam::DVec3;

/// Contacts of two meshes, b at `rel` in a's frame (a's frame out).
pub(super) fn mesh_mesh_contacts(
    a: &TriMesh,
    b: &TriMesh,
    rel: &Pose,
    max: usize,
    scale: f64,
) -> Vec<Contact> {
    let eps = 1e-12 * scale;
    let mut out = Vec::new();
    leaf_pairs(a, b, rel, |ka, va, kb, vb| {
        if tri_tri(va, vb, eps) {
            if let Some(c) = pair_contact(&Core::Triangle(*va), 0.0, &Core::Triangle(*vb), 0.0, scale) {
                out.push(Contact { feature_a: a.leaf_triangle(ka), feature_b: b.leaf_triangle(kb), ..c });
            }
        }
        out.len() >= max
    });
    if out.is_empty() {
        let vb = |d: DVec3| rel.transform_point(b.support(rel.rotation.conjugate() * d));
        if a.is_solid() && a.contains_point(rel.transform_point(b.vertices()[b.triangles()[0][0] as usize])) {
            let (_, ka, _) = nearest_pair(a, b, rel);
            out.push(inside_contact(a, ka, vb));
        } else if b.is_solid()
            && b.contains_point(rel.inv_mul_point(a.vertices()[a.triangles()[0][0] as usize]))
        {
            let back = rel.inv_mul(&Pose::IDENTITY);
            let (_, kb, _) = nearest_pair(b, a, &back);
            let va = |d: DVec3| back.transform_point(a.support(back.rotation.conjugate() * d));
            out.push(inside_contact(b, kb, va).flipped().moved(rel));
        }
    }
    out
}

/// The closest points of two meshes `ma` (shape `a` at `pa`) and `mb` (`b` at `pb`): on
/// overlap the deepest contact's midpoint, else GJK on the nearest triangle pair.
pub(super) fn mesh_mesh_closest(
    a: &Shape,
    ma: &TriMesh,
    pa: &Pose,
    b: &Shape,
    mb: &TriMesh,
    pb: &Pose,
    scale: f64,
) -> Result<ClosestPoints> {
    if crate::collide::intersects(a, pa, b, pb)? {
        return Ok(ClosestPoints::touching(super::contact(a, pa, b, pb)?, pa.translation));
    }
    let rel = pa.inv_mul(pb);
    let (_, ka, kb) = nearest_pair(ma, mb, &rel);
    let tb = mb.leaf_corners(kb).map(|p| rel.transform_point(p));
    let c = pair_closest(&Core::Triangle(*ma.leaf_corners(ka)), 0.0, &Core::Triangle(tb), 0.0, scale);
    Ok(ClosestPoints { feature_a: ma.leaf_triangle(ka), feature_b: mb.leaf_triangle(kb), ..c }.moved(pa))
}
