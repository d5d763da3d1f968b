//! Convex cores with a margin: every convex planar shape is a convex polygon (1 vertex: a
//! point, 2: a segment, ≥ 3: counter-clockwise) inflated by a radius — a circle is a point
//! plus its radius, a capsule a segment plus its radius. The pair queries on cores:
//!
//! - overlap by separating axes: the edge normals of both (and a segment's direction) are
//!   every axis the Minkowski difference of two convex polygons has, so "no axis separates"
//!   is exact; touching counts as overlapping;
//! - distance of disjoint cores: the nearest vertex–edge pair (one of the two nearest
//!   points of disjoint convex polygons is a vertex), O(n m);
//! - penetration of overlapping cores: the axis of least overlap, which is exact in the
//!   plane (the depth of the origin in the Minkowski difference is its least support value
//!   over the facet normals, and the facet normals are among the edge normals of A and B).
//!
//! Cost: O(n m) for the vertex–edge scan, O((n + m)²) for the axes; shapes have a handful of
//! vertices, so a query is tens of nanoseconds.

use glam::DVec2;

/// Vertices kept inline (no allocation) up to this many.
const INLINE: usize = 8;

/// A convex polygon in a common frame, inflated by `r`.
#[derive(Debug, Clone)]
pub(crate) struct Core {
    buf: [DVec2; INLINE],
    n: usize,
    heap: Vec<DVec2>,
    /// The margin (radius).
    pub r: f64,
    /// Whether opposite edges are parallel in pairs (a rectangle): half the axes suffice.
    symmetric: bool,
}

#[inline]
pub(crate) fn perp(v: DVec2) -> DVec2 {
    DVec2::new(v.y, -v.x)
}

/// The nearest point to `p` on the segment [a, b].
#[inline]
pub(crate) fn point_segment(p: DVec2, a: DVec2, b: DVec2) -> DVec2 {
    let ab = b - a;
    let l2 = ab.length_squared();
    if l2 <= 0.0 {
        return a;
    }
    a + ab * ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
}

impl Core {
    /// A core from its vertices (convex, counter-clockwise when ≥ 3) and margin.
    #[inline(always)]
    pub(crate) fn new(pts: impl ExactSizeIterator<Item = DVec2>, r: f64, symmetric: bool) -> Core {
        let n = pts.len();
        let mut c = Core { buf: [DVec2::ZERO; INLINE], n, heap: Vec::new(), r, symmetric };
        if n <= INLINE {
            for (slot, p) in c.buf.iter_mut().zip(pts) {
                *slot = p;
            }
        } else {
            c.heap = pts.collect();
        }
        if n == 2 && c.buf[0] == c.buf[1] {
            c.n = 1;
        }
        c
    }

    /// The vertices.
    #[inline]
    pub(crate) fn pts(&self) -> &[DVec2] {
        if self.n <= INLINE {
            &self.buf[..self.n]
        } else {
            &self.heap
        }
    }

    /// The edges as (start, end); a point is one zero-length edge.
    fn edges(&self) -> impl Iterator<Item = (DVec2, DVec2)> + '_ {
        let p = self.pts();
        let n = p.len();
        let count = match n {
            1 | 2 => 1,
            _ => n,
        };
        (0..count).map(move |i| (p[i], p[(i + 1) % n]))
    }

    #[inline(always)]
    fn project(&self, u: DVec2) -> (f64, f64) {
        interval(self.pts(), u)
    }
}

/// The interval [min, max] of the points' projections on `u` (at least one point).
#[inline(always)]
pub(crate) fn interval(v: &[DVec2], u: DVec2) -> (f64, f64) {
    let mut lo = v[0].dot(u);
    let mut hi = lo;
    for q in &v[1..] {
        let d = q.dot(u);
        if d < lo {
            lo = d;
        }
        if d > hi {
            hi = d;
        }
    }
    (lo, hi)
}

/// Calls `f` on each candidate axis of `c` until it returns false; false if one did.
#[inline(always)]
fn all_axes(c: &Core, mut f: impl FnMut(DVec2) -> bool) -> bool {
    let p = c.pts();
    match p.len() {
        1 => true,
        2 => f(perp(p[1] - p[0])) && f(p[1] - p[0]),
        n => {
            let m = if c.symmetric { n / 2 } else { n };
            (0..m).all(|i| f(perp(p[(i + 1) % n] - p[i])))
        }
    }
}

/// Whether the cores themselves (margins ignored) overlap; touching counts.
#[inline]
pub(crate) fn cores_overlap(a: &Core, b: &Core) -> bool {
    if a.n == 1 && b.n == 1 {
        return a.pts()[0] == b.pts()[0];
    }
    let check = |u: DVec2| {
        let (a0, a1) = a.project(u);
        let (b0, b1) = b.project(u);
        a1 >= b0 && b1 >= a0
    };
    all_axes(a, check) && all_axes(b, check)
}

/// The nearest points of two disjoint cores (margins ignored): (distance, on A, on B).
pub(crate) fn cores_nearest(a: &Core, b: &Core) -> (f64, DVec2, DVec2) {
    let mut best = (f64::INFINITY, DVec2::ZERO, DVec2::ZERO);
    for &p in a.pts() {
        for (s, e) in b.edges() {
            let q = point_segment(p, s, e);
            let d = p.distance_squared(q);
            if d < best.0 {
                best = (d, p, q);
            }
        }
    }
    for &p in b.pts() {
        for (s, e) in a.edges() {
            let q = point_segment(p, s, e);
            let d = p.distance_squared(q);
            if d < best.0 {
                best = (d, q, p);
            }
        }
    }
    (best.0.sqrt(), best.1, best.2)
}

/// The penetration of two overlapping cores: depth ≥ 0 along the unit `normal` (from A to
/// B: moving B by depth · normal makes the cores touch) and whether the axis is an edge
/// normal of B (B's face is the reference, A's vertex the incident feature).
pub(crate) struct Penetration {
    pub depth: f64,
    pub normal: DVec2,
    pub reference_b: bool,
}

/// The least-overlap axis of two overlapping cores (margins ignored).
pub(crate) fn cores_penetration(a: &Core, b: &Core) -> Penetration {
    let mut best = Penetration { depth: f64::INFINITY, normal: DVec2::X, reference_b: false };
    let mut try_axis = |u: DVec2, reference_b: bool| {
        let l = u.length();
        if l > 0.0 {
            let u = u / l;
            let (a0, a1) = a.project(u);
            let (b0, b1) = b.project(u);
            let (plus, minus) = (a1 - b0, b1 - a0);
            let (d, n) = if plus <= minus { (plus, u) } else { (minus, -u) };
            if d < best.depth {
                best = Penetration { depth: d.max(0.0), normal: n, reference_b };
            }
        }
        true
    };
    all_axes(a, |u| try_axis(u, false));
    all_axes(b, |u| try_axis(u, true));
    if a.n == 1 && b.n == 1 {
        // Two points: neither has an axis.
        try_axis(DVec2::X, false);
        try_axis(DVec2::Y, false);
    }
    if !best.depth.is_finite() {
        best.depth = 0.0;
    }
    best
}

/// The extreme vertex or edge of a core along `dir` (vertices within `tol` of the top):
/// its tangent range along `t` and the vertices at either end.
fn extreme(c: &Core, dir: DVec2, t: DVec2, tol: f64) -> (f64, f64, DVec2, DVec2) {
    let pts = c.pts();
    let top = pts.iter().map(|p| p.dot(dir)).fold(f64::NEG_INFINITY, f64::max);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut plo, mut phi) = (pts[0], pts[0]);
    for &p in pts {
        if p.dot(dir) >= top - tol {
            let s = p.dot(t);
            if s < lo {
                lo = s;
                plo = p;
            }
            if s > hi {
                hi = s;
                phi = p;
            }
        }
    }
    (lo, hi, plo, phi)
}

/// The contact point on the incident core's surface core (margin not added): the midpoint
/// of the part of its deepest feature along `dir` that faces the reference core's face
/// (its extreme along −dir); the deepest vertex when that is a vertex.
pub(crate) fn incident_point(incident: &Core, reference: &Core, dir: DVec2, tol: f64) -> DVec2 {
    let t = perp(dir);
    let (lo, hi, plo, phi) = extreme(incident, dir, t, tol);
    if hi - lo <= tol {
        return plo;
    }
    let (rlo, rhi, _, _) = extreme(reference, -dir, t, tol);
    let (a, b) = (lo.max(rlo), hi.min(rhi));
    let mid = if a <= b { 0.5 * (a + b) } else { 0.5 * (lo + hi) };
    plo.lerp(phi, (mid - lo) / (hi - lo))
}
