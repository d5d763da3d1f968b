//! Determination: how two placed shapes collide ([`contact`], [`contacts`]) and where they
//! are nearest ([`closest_points`]).
//!
//! Convex pairs: a sphere is a point and a capsule a segment, each inflated by its radius
//! (the "core and margin" of Bullet and parry); GJK with witnesses runs on the cores. Cores
//! apart: the closest points, moved by the radii along the line between them, give the
//! distance or the contact (exact for spheres and capsules). Cores overlapping (or no radius:
//! boxes, cylinders, hulls, triangles): EPA on the full shapes gives the depth, the normal
//! and the deepest points. Meshes: one contact per touching triangle (mesh–convex) or
//! triangle pair (mesh–mesh), found by the detection traversal, with the triangle indices as
//! features; a shape inside a solid mesh without touching its surface gets one contact
//! through the nearest triangle's plane. Closest points of meshes: the nearest triangle (or
//! pair) by branch and bound, then GJK on it.
//!
//! Conventions (FCL's): the normal is a unit vector from A towards B, so moving B by
//! `depth · normal` separates the pair (for a mesh contact: from that triangle); `depth ≥ 0`;
//! `point_a` is the point of A deepest inside B and `point_b` that of B inside A
//! (`point_a − point_b = depth · normal`); features are triangle indices for meshes and 0 for
//! primitives. Cost: a contact of two primitives ≈ GJK + EPA (≈ 1–5 µs for boxes); meshes add
//! the traversal and one pair query per touching triangle.

use super::gjk::gjk_closest;
use super::gjk::epa;
use super::intersect::check_pose;
use super::mesh::{leaf_pairs, nearest_pair, nearest_to_convex, TriMesh};
use super::triangle::{tri_support, tri_tri};
use super::{aabb, Pose, Shape};
use crate::Result;
use glam::DVec3;

/// One contact between two shapes (see the module conventions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// The point of A deepest inside B (world frame).
    pub point_a: DVec3,
    /// The point of B deepest inside A (world frame).
    pub point_b: DVec3,
    /// Unit normal from A towards B (world frame).
    pub normal: DVec3,
    /// Penetration depth, ≥ 0 (0 when touching).
    pub depth: f64,
    /// The triangle of A (a mesh) that touches, or 0.
    pub feature_a: u32,
    /// The triangle of B (a mesh) that touches, or 0.
    pub feature_b: u32,
}

impl Contact {
    /// The midpoint of the two deepest points, where a physics step applies the impulse.
    pub fn point(&self) -> DVec3 {
        (self.point_a + self.point_b) * 0.5
    }

    fn of(p: super::gjk::Penetration) -> Contact {
        Contact { point_a: p.pa, point_b: p.pb, normal: p.normal, depth: p.depth, feature_a: 0, feature_b: 0 }
    }

    fn flipped(self) -> Contact {
        Contact {
            point_a: self.point_b,
            point_b: self.point_a,
            normal: -self.normal,
            depth: self.depth,
            feature_a: self.feature_b,
            feature_b: self.feature_a,
        }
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

/// The nearest points of two shapes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestPoints {
    /// Their distance, ≥ 0 (0 when they touch or overlap).
    pub distance: f64,
    /// The point of A nearest B (world frame); on overlap, a point of the intersection.
    pub point_a: DVec3,
    /// The point of B nearest A (world frame); on overlap, equal to `point_a`.
    pub point_b: DVec3,
    /// The triangle of A (a mesh) that holds `point_a`, or 0.
    pub feature_a: u32,
    /// The triangle of B (a mesh) that holds `point_b`, or 0.
    pub feature_b: u32,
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

    fn flipped(self) -> ClosestPoints {
        ClosestPoints {
            point_a: self.point_b,
            point_b: self.point_a,
            feature_a: self.feature_b,
            feature_b: self.feature_a,
            ..self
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

/// The inner part of a convex shape, in some frame: a point (sphere), a segment (capsule),
/// a triangle, or the whole shape.
#[derive(Clone, Copy)]
enum Core<'a> {
    Point(DVec3),
    Segment(DVec3, DVec3),
    Triangle([DVec3; 3]),
    Whole(&'a Shape, Pose),
}

impl Core<'_> {
    #[inline]
    fn support(&self, d: DVec3) -> DVec3 {
        match *self {
            Core::Point(p) => p,
            Core::Segment(a, b) => {
                if (b - a).dot(d) > 0.0 {
                    b
                } else {
                    a
                }
            }
            Core::Triangle(ref t) => tri_support(t, d),
            Core::Whole(s, ref p) => p.transform_point(s.local_support(p.rotation.conjugate() * d)),
        }
    }

    fn centre(&self) -> DVec3 {
        match *self {
            Core::Point(p) => p,
            Core::Segment(a, b) => (a + b) * 0.5,
            Core::Triangle(t) => (t[0] + t[1] + t[2]) / 3.0,
            Core::Whole(_, p) => p.translation,
        }
    }
}

/// A convex primitive (not a mesh) at `p` as core and radius.
fn core<'a>(s: &'a Shape, p: &Pose) -> (Core<'a>, f64) {
    match *s {
        Shape::Sphere { radius } => (Core::Point(p.translation), radius),
        Shape::Capsule { half_height, radius } => (
            Core::Segment(
                p.transform_point(DVec3::new(0.0, 0.0, -half_height)),
                p.transform_point(DVec3::new(0.0, 0.0, half_height)),
            ),
            radius,
        ),
        _ => (Core::Whole(s, *p), 0.0),
    }
}

fn unit(d: DVec3) -> DVec3 {
    let l = d.length();
    if l > 0.0 {
        d / l
    } else {
        DVec3::X
    }
}

/// The penetration of two overlapping convex sets (cores with radii): EPA on the full sets.
fn deep(a: &Core<'_>, ra: f64, b: &Core<'_>, rb: f64, scale: f64) -> Contact {
    let fa = |d: DVec3| a.support(d) + unit(d) * ra;
    let fb = |d: DVec3| b.support(d) + unit(d) * rb;
    let g = gjk_closest(fa, fb, a.centre() - b.centre(), 1e-12 * scale);
    Contact::of(epa(fa, fb, &g.simplex[..g.n], scale))
}

/// The contact of two convex sets, None when they are apart by more than the tolerance.
fn pair_contact(a: &Core<'_>, ra: f64, b: &Core<'_>, rb: f64, scale: f64) -> Option<Contact> {
    let eps = 1e-12 * scale;
    let g = gjk_closest(|d| a.support(d), |d| b.support(d), a.centre() - b.centre(), eps);
    if g.distance > ra + rb + eps {
        return None;
    }
    if g.distance > eps {
        let n = (g.pb - g.pa) / g.distance;
        return Some(Contact {
            point_a: g.pa + n * ra,
            point_b: g.pb - n * rb,
            normal: n,
            depth: (ra + rb - g.distance).max(0.0),
            feature_a: 0,
            feature_b: 0,
        });
    }
    if ra == 0.0 && rb == 0.0 {
        return Some(Contact::of(epa(|d| a.support(d), |d| b.support(d), &g.simplex[..g.n], scale)));
    }
    Some(deep(a, ra, b, rb, scale))
}

/// The closest points of two convex sets (on overlap, the contact's midpoint twice).
fn pair_closest(a: &Core<'_>, ra: f64, b: &Core<'_>, rb: f64, scale: f64) -> ClosestPoints {
    let eps = 1e-12 * scale;
    let g = gjk_closest(|d| a.support(d), |d| b.support(d), a.centre() - b.centre(), eps);
    if g.distance > ra + rb {
        let n = (g.pb - g.pa) / g.distance;
        return ClosestPoints {
            distance: g.distance - ra - rb,
            point_a: g.pa + n * ra,
            point_b: g.pb - n * rb,
            feature_a: 0,
            feature_b: 0,
        };
    }
    let c = pair_contact(a, ra, b, rb, scale).unwrap_or_else(|| deep(a, ra, b, rb, scale));
    ClosestPoints::touching(Some(c), c.point())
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
        (Shape::Mesh(m), Shape::Mesh(n)) => {
            if super::intersects(a, pa, b, pb)? {
                ClosestPoints::touching(contact(a, pa, b, pb)?, pa.translation)
            } else {
                let rel = pa.inv_mul(pb);
                let (_, ka, kb) = nearest_pair(m, n, &rel);
                let tb = n.leaf_corners(kb).map(|p| rel.transform_point(p));
                let c =
                    pair_closest(&Core::Triangle(*m.leaf_corners(ka)), 0.0, &Core::Triangle(tb), 0.0, scale);
                ClosestPoints { feature_a: m.leaf_triangle(ka), feature_b: n.leaf_triangle(kb), ..c }
                    .moved(pa)
            }
        }
        (Shape::Mesh(m), s) => mesh_convex_closest(a, m, pa, s, pb, scale)?,
        (s, Shape::Mesh(m)) => mesh_convex_closest(b, m, pb, s, pa, scale)?.flipped(),
        _ => {
            let ((ca, ra), (cb, rb)) = (core(a, pa), core(b, pb));
            pair_closest(&ca, ra, &cb, rb, scale)
        }
    })
}

fn mesh_convex_closest(
    ms: &Shape,
    m: &TriMesh,
    pm: &Pose,
    s: &Shape,
    ps: &Pose,
    scale: f64,
) -> Result<ClosestPoints> {
    if super::intersects(ms, pm, s, ps)? {
        return Ok(ClosestPoints::touching(contact(ms, pm, s, ps)?, ps.translation));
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
fn inside_contact(m: &TriMesh, k: usize, support_b: impl Fn(DVec3) -> DVec3) -> Contact {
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
fn mesh_convex_contacts(m: &TriMesh, s: &Shape, rel: &Pose, max: usize, scale: f64) -> Vec<Contact> {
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

/// Contacts of two meshes, b at `rel` in a's frame (a's frame out).
fn mesh_mesh_contacts(a: &TriMesh, b: &TriMesh, rel: &Pose, max: usize, scale: f64) -> Vec<Contact> {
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
