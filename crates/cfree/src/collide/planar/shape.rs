//! Planar shapes, each in its own frame: point, segment, circle, capsule, rectangle,
//! triangle, convex polygon (a hull of points) and simple polygon (non-convex,
//! triangulated). Every shape but the simple polygon is a convex core plus a radius
//! (`core.rs`); the polygon is a set of triangles.

use super::core::Core;
use super::polygon::Polygon;
use super::Pose;
use crate::{Error, Result};
use glam::DVec2;
use std::sync::Arc;

/// A planar shape (see the module conventions in [`super`]).
#[derive(Debug, Clone)]
pub enum Shape {
    /// The origin.
    Point,
    /// The segment from `a` to `b`.
    Segment {
        /// One end.
        a: DVec2,
        /// The other end.
        b: DVec2,
    },
    /// A disc of the given radius about the origin.
    Circle {
        /// Radius ≥ 0.
        radius: f64,
    },
    /// Points within `radius` of the segment (±half_length, 0): the axis is **x**.
    Capsule {
        /// Half the length of the axis segment, ≥ 0.
        half_length: f64,
        /// Radius ≥ 0.
        radius: f64,
    },
    /// An axis-aligned rectangle centred on the origin (oriented by its pose).
    Rectangle {
        /// Half the side lengths along x and y, each ≥ 0.
        half_extents: [f64; 2],
    },
    /// A triangle, corners counter-clockwise.
    Triangle([DVec2; 3]),
    /// A convex polygon: the hull of the given points, counter-clockwise.
    ConvexPolygon(Arc<[DVec2]>),
    /// A simple, possibly non-convex polygon (a solid region).
    Polygon(Arc<Polygon>),
}

fn dimension(what: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(Error::invalid(what, v, "must be finite and ≥ 0"))
    }
}

fn finite_point(what: &str, p: [f64; 2]) -> Result<DVec2> {
    if p[0].is_finite() && p[1].is_finite() {
        Ok(DVec2::from_array(p))
    } else {
        Err(Error::invalid(what, format!("{p:?}"), "must be finite"))
    }
}

/// The convex hull, counter-clockwise, without collinear points (Andrew's monotone chain).
pub(crate) fn hull(mut p: Vec<DVec2>) -> Vec<DVec2> {
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mut h: Vec<DVec2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        let it: Box<dyn Iterator<Item = &DVec2>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in it {
            while h.len() >= start + 2
                && (h[h.len() - 1] - h[h.len() - 2]).perp_dot(q - h[h.len() - 2]) <= 0.0
            {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}

impl Shape {
    /// A point at the origin.
    pub fn point() -> Self {
        Shape::Point
    }

    /// The segment from `a` to `b`; errors on a non-finite end.
    pub fn segment(a: [f64; 2], b: [f64; 2]) -> Result<Self> {
        Ok(Shape::Segment { a: finite_point("segment end a", a)?, b: finite_point("segment end b", b)? })
    }

    /// A circle; errors unless the radius is finite and ≥ 0.
    pub fn circle(radius: f64) -> Result<Self> {
        Ok(Shape::Circle { radius: dimension("circle radius", radius)? })
    }

    /// A capsule along x; errors unless both sizes are finite and ≥ 0.
    pub fn capsule(half_length: f64, radius: f64) -> Result<Self> {
        Ok(Shape::Capsule {
            half_length: dimension("capsule half_length", half_length)?,
            radius: dimension("capsule radius", radius)?,
        })
    }

    /// A rectangle with the given half side lengths; errors unless both are finite and ≥ 0.
    pub fn rectangle(half_extents: [f64; 2]) -> Result<Self> {
        Ok(Shape::Rectangle {
            half_extents: [
                dimension("rectangle half_extents[0]", half_extents[0])?,
                dimension("rectangle half_extents[1]", half_extents[1])?,
            ],
        })
    }

    /// A triangle (either orientation); errors on a non-finite corner or zero area.
    pub fn triangle(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Result<Self> {
        let (a, b, c) = (
            finite_point("triangle corner a", a)?,
            finite_point("triangle corner b", b)?,
            finite_point("triangle corner c", c)?,
        );
        let area2 = (b - a).perp_dot(c - a);
        if area2 == 0.0 {
            return Err(Error::invalid(
                "triangle",
                format!("{a}, {b}, {c}"),
                "corners must not be collinear",
            ));
        }
        Ok(Shape::Triangle(if area2 > 0.0 { [a, b, c] } else { [a, c, b] }))
    }

    /// The convex hull of the points; errors on a non-finite point or fewer than 3 points
    /// not on one line.
    pub fn convex_polygon(points: &[[f64; 2]]) -> Result<Self> {
        let p = points
            .iter()
            .enumerate()
            .map(|(i, p)| finite_point(&format!("convex polygon point {i}"), *p))
            .collect::<Result<Vec<_>>>()?;
        let h = hull(p);
        if h.len() < 3 {
            return Err(Error::invalid(
                "convex polygon",
                format!("{} points", points.len()),
                "needs at least 3 points not on one line",
            ));
        }
        Ok(Shape::ConvexPolygon(h.into()))
    }

    /// A simple polygon from its vertices in order (see [`Polygon::new`]).
    pub fn polygon(vertices: &[[f64; 2]]) -> Result<Self> {
        Ok(Shape::Polygon(Arc::new(Polygon::new(vertices)?)))
    }

    /// The shape's name, for messages.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Point => "point",
            Shape::Segment { .. } => "segment",
            Shape::Circle { .. } => "circle",
            Shape::Capsule { .. } => "capsule",
            Shape::Rectangle { .. } => "rectangle",
            Shape::Triangle(_) => "triangle",
            Shape::ConvexPolygon(_) => "convex polygon",
            Shape::Polygon(_) => "polygon",
        }
    }

    /// The convex core placed at `pose` (None for a simple polygon, which has pieces).
    #[inline(always)]
    pub(crate) fn core(&self, pose: &Pose) -> Option<Core> {
        let t = |p: DVec2| pose.transform_point(p);
        Some(match self {
            Shape::Point => Core::new(std::iter::once(pose.translation), 0.0, false),
            Shape::Segment { a, b } => Core::new([t(*a), t(*b)].into_iter(), 0.0, false),
            Shape::Circle { radius } => Core::new(std::iter::once(pose.translation), *radius, false),
            Shape::Capsule { half_length: h, radius } => {
                Core::new([t(DVec2::new(-h, 0.0)), t(DVec2::new(*h, 0.0))].into_iter(), *radius, false)
            }
            Shape::Rectangle { half_extents: [x, y] } => {
                let (x, y) = (*x, *y);
                if x > 0.0 && y > 0.0 {
                    let pts = [DVec2::new(-x, -y), DVec2::new(x, -y), DVec2::new(x, y), DVec2::new(-x, y)];
                    Core::new(pts.map(t).into_iter(), 0.0, true)
                } else if x > 0.0 || y > 0.0 {
                    Core::new([t(DVec2::new(-x, -y)), t(DVec2::new(x, y))].into_iter(), 0.0, false)
                } else {
                    Core::new(std::iter::once(pose.translation), 0.0, false)
                }
            }
            Shape::Triangle(c) => Core::new(c.map(t).into_iter(), 0.0, false),
            Shape::ConvexPolygon(v) => Core::new(v.iter().map(|p| t(*p)), 0.0, false),
            Shape::Polygon(_) => return None,
        })
    }

    /// The world-space bounding box at `pose`.
    #[inline]
    pub fn aabb(&self, pose: &Pose) -> Aabb {
        // A rectangle inline (the robot part of most planar scenes, boxed per state checked);
        // the rest by call.
        match self {
            Shape::Rectangle { half_extents } => rectangle_aabb(*half_extents, pose),
            _ => self.aabb_other(pose),
        }
    }

    fn aabb_other(&self, pose: &Pose) -> Aabb {
        let r = pose.rotation;
        match self {
            Shape::Circle { radius } => Aabb::around(pose.translation, DVec2::splat(*radius)),
            Shape::Rectangle { half_extents } => rectangle_aabb(*half_extents, pose),
            Shape::Capsule { half_length, radius } => {
                let e = DVec2::new(r.x.abs(), r.y.abs()) * *half_length + DVec2::splat(*radius);
                Aabb::around(pose.translation, e)
            }
            Shape::Polygon(p) => Aabb::of(p.vertices().iter().map(|v| pose.transform_point(*v))),
            _ => {
                let c = self.core(pose).expect("convex");
                Aabb::of(c.pts().iter().copied())
            }
        }
    }

    /// The boundary at `pose` as a closed polyline (counter-clockwise, last point not
    /// repeated), for drawing: corners of polygonal shapes exactly; a circle as a regular
    /// `segments`-gon (≥ 3) and each end of a capsule as half of one; a segment as its two
    /// ends, a point as itself. Cost O(vertices + segments).
    pub fn outline(&self, pose: &Pose, segments: usize) -> Vec<DVec2> {
        let n = segments.max(3);
        let arc = |c: DVec2, r: f64, from: f64, span: f64, k: usize, out: &mut Vec<DVec2>| {
            for i in 0..=k {
                let (s, co) = (from + span * i as f64 / k as f64).sin_cos();
                out.push(c + DVec2::new(co, s) * r);
            }
        };
        let mut local = Vec::new();
        match self {
            Shape::Point => local.push(DVec2::ZERO),
            Shape::Segment { a, b } => local.extend([*a, *b]),
            Shape::Circle { radius } => {
                arc(DVec2::ZERO, *radius, 0.0, std::f64::consts::TAU, n, &mut local);
                local.pop();
            }
            Shape::Capsule { half_length, radius } => {
                let half = n.div_ceil(2);
                let pi = std::f64::consts::PI;
                arc(DVec2::new(*half_length, 0.0), *radius, -pi / 2.0, pi, half, &mut local);
                arc(DVec2::new(-half_length, 0.0), *radius, pi / 2.0, pi, half, &mut local);
            }
            Shape::Rectangle { half_extents: [x, y] } => {
                local.extend([DVec2::new(-x, -y), DVec2::new(*x, -y), DVec2::new(*x, *y), DVec2::new(-x, *y)])
            }
            Shape::Triangle(t) => local.extend(t),
            Shape::ConvexPolygon(v) => local.extend(v.iter()),
            Shape::Polygon(p) => local.extend(p.vertices()),
        }
        local.into_iter().map(|v| pose.transform_point(v)).collect()
    }
}

/// An axis-aligned box `[lo, hi]` of the plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub lo: DVec2,
    /// Upper corner.
    pub hi: DVec2,
}

/// The box of a rectangle of half extents `[x, y]` at `pose`.
#[inline(always)]
fn rectangle_aabb([x, y]: [f64; 2], pose: &Pose) -> Aabb {
    let r = pose.rotation;
    let e = DVec2::new(r.x.abs() * x + r.y.abs() * y, r.y.abs() * x + r.x.abs() * y);
    Aabb::around(pose.translation, e)
}

impl Aabb {
    /// The box of centre `c` and half extents `e`.
    pub fn around(c: DVec2, e: DVec2) -> Aabb {
        Aabb { lo: c - e, hi: c + e }
    }

    /// The box of a set of points.
    pub fn of(pts: impl Iterator<Item = DVec2>) -> Aabb {
        let mut b = Aabb { lo: DVec2::INFINITY, hi: DVec2::NEG_INFINITY };
        for p in pts {
            b.lo = b.lo.min(p);
            b.hi = b.hi.max(p);
        }
        b
    }

    /// Whether two boxes overlap (touching counts).
    #[inline]
    pub fn overlaps(&self, o: &Aabb) -> bool {
        // Four comparisons and one branch (a short-circuit was two mispredicted branches).
        (self.lo.cmple(o.hi) & o.lo.cmple(self.hi)).all()
    }
}
