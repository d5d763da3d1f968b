//! The primitive shapes, each in its own frame (see the module conventions).

use crate::{Error, Result};
use glam::DVec3;
use std::sync::Arc;

/// A convex polyhedron computed from points ([`super::hull`]): its corners and faces, shared
/// by every copy of the shape. The support function scans the corners (O(n)) up to
/// [`HULL_CLIMB_MIN`] of them, and climbs from corner to neighbour above (O(√n) steps on
/// round hulls).
#[derive(Debug, Clone, PartialEq)]
pub struct Hull {
    points: Vec<DVec3>,
    poly: super::hull::Polytope,
}

/// Corners from which the support function climbs instead of scanning.
pub const HULL_CLIMB_MIN: usize = 48;

impl Hull {
    /// The corners (the extreme input points, in input order); for a set without volume
    /// (coplanar, collinear, < 4 points) its distinct points.
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }

    /// The faces, normals, edges and neighbours (empty for a set without volume).
    pub fn polytope(&self) -> &super::hull::Polytope {
        &self.poly
    }

    /// Whether this hull at `pose` and `other` at `other_pose` overlap, by the separating-axis
    /// test over face normals and edge pairs (exact for convex polyhedra; O(f·v + e²·v), for
    /// small hulls and as GJK's cross-check). Errors when either has no faces.
    pub fn sat_overlaps(&self, pose: &super::Pose, other: &Hull, other_pose: &super::Pose) -> Result<bool> {
        if self.poly.faces.is_empty() || other.poly.faces.is_empty() {
            return Err(Error::invalid(
                "hull",
                self.points.len(),
                "the separating-axis test needs hulls with volume",
            ));
        }
        let rel = pose.inv_mul(other_pose);
        Ok(super::hull::polytopes_overlap(
            &self.points,
            &self.poly,
            &other.points,
            &other.poly,
            glam::DMat3::from_quat(rel.rotation),
            rel.translation,
        ))
    }

    /// The point farthest along `d`.
    #[inline]
    pub fn support(&self, d: DVec3) -> DVec3 {
        if self.points.len() >= HULL_CLIMB_MIN && !self.poly.faces.is_empty() {
            return self.points[super::hull::support_climb(&self.points, &self.poly, d, 0)];
        }
        let mut best = self.points[0];
        let mut bd = best.dot(d);
        for &p in &self.points[1..] {
            let v = p.dot(d);
            if v > bd {
                bd = v;
                best = p;
            }
        }
        best
    }
}

/// A solid 3D primitive.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A ball of the given radius, centred on the origin.
    Sphere {
        /// Radius ≥ 0.
        radius: f64,
    },
    /// Points within `radius` of the segment (0, 0, ±half_height).
    Capsule {
        /// Half the length of the axis segment, ≥ 0.
        half_height: f64,
        /// Radius ≥ 0.
        radius: f64,
    },
    /// A solid circular cylinder: radius `radius` about the z axis, z ∈ [−half_height,
    /// half_height] (FCL / coal convention; parry's cylinder is along y).
    Cylinder {
        /// Half the height, ≥ 0.
        half_height: f64,
        /// Radius ≥ 0.
        radius: f64,
    },
    /// The convex hull of a set of points in the shape's frame (a convex polyhedron; a
    /// planar polygon extruded by [`Shape::prism`]).
    ConvexHull(Arc<Hull>),
    /// A triangle mesh (a surface; solid when declared so, see [`super::TriMesh::solid`]).
    Mesh(Arc<super::TriMesh>),
    /// An axis-aligned box centred on the origin.
    Cuboid {
        /// Half the side lengths along x, y, z, each ≥ 0.
        half_extents: [f64; 3],
    },
}

fn dimension(what: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(what, v, "must be finite and ≥ 0"))
    }
}

impl Shape {
    /// A sphere.
    pub fn sphere(radius: f64) -> Result<Self> {
        Ok(Shape::Sphere { radius: dimension("sphere radius", radius)? })
    }

    /// A capsule along z.
    pub fn capsule(half_height: f64, radius: f64) -> Result<Self> {
        Ok(Shape::Capsule {
            half_height: dimension("capsule half_height", half_height)?,
            radius: dimension("capsule radius", radius)?,
        })
    }

    /// The convex hull of `points` (at least one, all finite): computed once, keeping its
    /// corners, faces and neighbours; interior and duplicate points are dropped.
    pub fn convex_hull(points: &[[f64; 3]]) -> Result<Self> {
        if points.is_empty() {
            return Err(Error::invalid("convex hull points", "[]", "need at least one point"));
        }
        let mut pts: Vec<DVec3> = Vec::with_capacity(points.len());
        for (i, p) in points.iter().enumerate() {
            if let Some(v) = p.iter().find(|v| !v.is_finite()) {
                return Err(Error::invalid(
                    format!("convex hull point {i}"),
                    v,
                    "coordinates must be finite",
                ));
            }
            let q = DVec3::from_array(*p);
            if !pts.contains(&q) {
                pts.push(q);
            }
        }
        let (points, poly) = super::hull::hull(&pts);
        Ok(Shape::ConvexHull(Arc::new(Hull { points, poly })))
    }

    /// A prism: the convex hull of the planar polygon `vertices` (x, y; a non-convex
    /// polygon gives its hull) extruded over z ∈ [−half_height, half_height].
    pub fn prism(vertices: &[[f64; 2]], half_height: f64) -> Result<Self> {
        let h = dimension("prism half_height", half_height)?;
        if vertices.len() < 3 {
            return Err(Error::invalid("polygon vertices", vertices.len(), "need at least 3"));
        }
        let pts: Vec<[f64; 3]> = vertices.iter().flat_map(|v| [[v[0], v[1], -h], [v[0], v[1], h]]).collect();
        Self::convex_hull(&pts)
    }

    /// A cylinder along z.
    pub fn cylinder(half_height: f64, radius: f64) -> Result<Self> {
        Ok(Shape::Cylinder {
            half_height: dimension("cylinder half_height", half_height)?,
            radius: dimension("cylinder radius", radius)?,
        })
    }

    /// The point of the shape (in its own frame) farthest along `d` (any non-zero vector):
    /// the support function that GJK needs.
    pub fn local_support(&self, d: DVec3) -> DVec3 {
        let unit = |v: DVec3| {
            let l = v.length();
            if l > 0.0 {
                v / l
            } else {
                DVec3::X
            }
        };
        match *self {
            Shape::Sphere { radius } => unit(d) * radius,
            Shape::Capsule { half_height, radius } => {
                DVec3::new(0.0, 0.0, half_height.copysign(d.z)) + unit(d) * radius
            }
            Shape::Cylinder { half_height, radius } => {
                let r = (d.x * d.x + d.y * d.y).sqrt();
                let (x, y) = if r > 0.0 { (d.x / r * radius, d.y / r * radius) } else { (radius, 0.0) };
                DVec3::new(x, y, half_height.copysign(d.z))
            }
            Shape::Cuboid { half_extents: e } => {
                DVec3::new(e[0].copysign(d.x), e[1].copysign(d.y), e[2].copysign(d.z))
            }
            Shape::ConvexHull(ref h) => h.support(d),
            // The support of the mesh's vertices: its convex hull's (a mesh is not convex;
            // the narrow phase never runs GJK on a whole mesh).
            Shape::Mesh(ref m) => m.support(d),
        }
    }

    /// A triangle mesh shape.
    pub fn mesh(mesh: super::TriMesh) -> Self {
        Shape::Mesh(Arc::new(mesh))
    }

    /// One triangle with corners a, b, c: a mesh of one face, so it takes the mesh kernels
    /// (triangle–triangle and triangle–box separating axes, GJK against round shapes).
    pub fn triangle(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Result<Self> {
        Ok(Self::mesh(super::TriMesh::new(vec![a, b, c], vec![[0, 1, 2]])?))
    }

    /// The origin of its frame, as a shape (a hull of one point: GJK's support is the point).
    pub fn point() -> Self {
        Shape::ConvexHull(Arc::new(Hull { points: vec![DVec3::ZERO], poly: Default::default() }))
    }

    /// The segment from `a` to `b` (finite; a hull of two points, or one if they coincide).
    pub fn segment(a: [f64; 3], b: [f64; 3]) -> Result<Self> {
        Self::convex_hull(&[a, b])
    }

    /// A box.
    pub fn cuboid(half_extents: [f64; 3]) -> Result<Self> {
        for (k, v) in half_extents.iter().enumerate() {
            dimension(&format!("cuboid half_extents[{k}]"), *v)?;
        }
        Ok(Shape::Cuboid { half_extents })
    }

    /// A short name, for messages.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Sphere { .. } => "sphere",
            Shape::Capsule { .. } => "capsule",
            Shape::Cylinder { .. } => "cylinder",
            Shape::ConvexHull(_) => "convex hull",
            Shape::Mesh(_) => "mesh",
            Shape::Cuboid { .. } => "cuboid",
        }
    }
}
