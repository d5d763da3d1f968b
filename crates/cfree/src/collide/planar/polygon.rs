//! Simple (non-convex) polygons: validated (finite, no repeated or collinear-spike vertices,
//! no two edges crossing), oriented counter-clockwise, and cut into triangles by ear
//! clipping so that every query runs on convex pieces. The triangles cover exactly the
//! polygon's region, so a shape inside the polygon intersects it with no ray-parity step.
//!
//! Cost: validation O(n²) (every pair of edges), ear clipping O(n²) for typical polygons
//! (O(n³) worst case); both once, at construction. A query visits every triangle whose box
//! overlaps the other shape's box, O(n).

use crate::{Error, Result};
use glam::DVec2;

/// A simple polygon with its triangulation.
#[derive(Debug, Clone)]
pub struct Polygon {
    vertices: Vec<DVec2>,
    triangles: Vec<[u32; 3]>,
}

#[inline]
fn cross(a: DVec2, b: DVec2) -> f64 {
    a.perp_dot(b)
}

/// Whether the closed segments [p1, q1] and [p2, q2] share a point.
pub(crate) fn segments_meet(p1: DVec2, q1: DVec2, p2: DVec2, q2: DVec2) -> bool {
    let d1 = cross(q2 - p2, p1 - p2);
    let d2 = cross(q2 - p2, q1 - p2);
    let d3 = cross(q1 - p1, p2 - p1);
    let d4 = cross(q1 - p1, q2 - p1);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    let on = |a: DVec2, b: DVec2, p: DVec2, d: f64| {
        d == 0.0 && p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
    };
    on(p2, q2, p1, d1) || on(p2, q2, q1, d2) || on(p1, q1, p2, d3) || on(p1, q1, q2, d4)
}

/// Whether `p` lies in the closed triangle (a, b, c) given counter-clockwise.
fn in_triangle(p: DVec2, a: DVec2, b: DVec2, c: DVec2) -> bool {
    cross(b - a, p - a) >= 0.0 && cross(c - b, p - b) >= 0.0 && cross(a - c, p - c) >= 0.0
}

/// Twice the signed area (positive when counter-clockwise).
fn signed_area2(v: &[DVec2]) -> f64 {
    (0..v.len()).map(|i| cross(v[i], v[(i + 1) % v.len()])).sum()
}

impl Polygon {
    /// A polygon from its vertices in order (either orientation). Repeated consecutive
    /// vertices and vertices in the middle of a straight edge are dropped. Errors on fewer
    /// than 3 distinct vertices, a non-finite coordinate, zero area, or edges that cross or
    /// touch (not a simple polygon), naming the vertex or edges.
    pub fn new(vertices: &[[f64; 2]]) -> Result<Polygon> {
        for (i, v) in vertices.iter().enumerate() {
            if !v[0].is_finite() || !v[1].is_finite() {
                return Err(Error::invalid(
                    format!("polygon vertex {i}"),
                    format!("{v:?}"),
                    "must be finite",
                ));
            }
        }
        let mut v: Vec<DVec2> = Vec::with_capacity(vertices.len());
        for p in vertices.iter().map(|p| DVec2::from_array(*p)) {
            if v.last() != Some(&p) {
                v.push(p);
            }
        }
        while v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        // Drop vertices in the middle of a straight run (collinear and between).
        let mut changed = true;
        while changed && v.len() >= 3 {
            changed = false;
            let n = v.len();
            for i in 0..n {
                let (a, b, c) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
                if cross(b - a, c - b) == 0.0 && (b - a).dot(c - b) > 0.0 {
                    v.remove(i);
                    changed = true;
                    break;
                }
            }
        }
        if v.len() < 3 {
            return Err(Error::invalid(
                "polygon vertices",
                format!("{} distinct, non-collinear", v.len()),
                "need at least 3",
            ));
        }
        let area2 = signed_area2(&v);
        if area2 == 0.0 || !area2.is_finite() {
            return Err(Error::invalid(
                "polygon vertices",
                format!("area {}", area2 / 2.0),
                "area must be > 0",
            ));
        }
        let n = v.len();
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            for j in i + 1..n {
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                let (c, d) = (v[j], v[(j + 1) % n]);
                let bad = if adjacent {
                    // Adjacent edges share one vertex; they must not fold back on each other.
                    let (shared, p, q) = if j == i + 1 { (b, a, d) } else { (a, b, c) };
                    cross(p - shared, q - shared) == 0.0 && (p - shared).dot(q - shared) > 0.0
                } else {
                    segments_meet(a, b, c, d)
                };
                if bad {
                    return Err(Error::invalid(
                        "polygon",
                        format!("edges {i} ({a} to {b}) and {j} ({c} to {d})"),
                        "edges must not cross or touch (a simple polygon)",
                    ));
                }
            }
        }
        if area2 < 0.0 {
            v.reverse();
        }
        let triangles = ear_clip(&v)?;
        Ok(Polygon { vertices: v, triangles })
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// The triangles (indices into [`Polygon::vertices`], counter-clockwise); n − 2 of them.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The corners of triangle `i`.
    #[inline]
    pub fn triangle(&self, i: usize) -> [DVec2; 3] {
        self.triangles[i].map(|k| self.vertices[k as usize])
    }

    /// The area.
    pub fn area(&self) -> f64 {
        signed_area2(&self.vertices) / 2.0
    }

    /// Whether the polygon is convex (every turn to the left).
    pub fn is_convex(&self) -> bool {
        let (v, n) = (&self.vertices, self.vertices.len());
        (0..n).all(|i| cross(v[(i + 1) % n] - v[i], v[(i + 2) % n] - v[(i + 1) % n]) > 0.0)
    }

    /// Whether the point (in the polygon's frame) lies in the closed region (crossing
    /// parity, boundary included).
    pub fn contains(&self, p: DVec2) -> bool {
        let (v, n) = (&self.vertices, self.vertices.len());
        let mut inside = false;
        for i in 0..n {
            let (a, b) = (v[i], v[(i + 1) % n]);
            if cross(b - a, p - a) == 0.0
                && p.x >= a.x.min(b.x)
                && p.x <= a.x.max(b.x)
                && p.y >= a.y.min(b.y)
                && p.y <= a.y.max(b.y)
            {
                return true;
            }
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if x > p.x {
                    inside = !inside;
                }
            }
        }
        inside
    }
}

/// Triangulates a simple counter-clockwise polygon with no collinear runs.
fn ear_clip(v: &[DVec2]) -> Result<Vec<[u32; 3]>> {
    let n = v.len();
    let mut next: Vec<usize> = (0..n).map(|i| (i + 1) % n).collect();
    let mut prev: Vec<usize> = (0..n).map(|i| (i + n - 1) % n).collect();
    let mut out = Vec::with_capacity(n - 2);
    let mut left = n;
    let mut i = 0;
    let mut since_clip = 0;
    while left > 3 {
        let (a, c) = (prev[i], next[i]);
        let turn = cross(v[i] - v[a], v[c] - v[i]);
        let mut ear = turn > 0.0;
        if ear {
            let mut k = next[c];
            while k != a {
                let p = v[k];
                if p != v[a] && p != v[i] && p != v[c] && in_triangle(p, v[a], v[i], v[c]) {
                    ear = false;
                    break;
                }
                k = next[k];
            }
        }
        if ear || turn == 0.0 {
            if ear {
                out.push([a as u32, i as u32, c as u32]);
            }
            next[a] = c;
            prev[c] = a;
            left -= 1;
            i = a;
            since_clip = 0;
        } else {
            i = c;
            since_clip += 1;
            if since_clip > left {
                return Err(Error::invalid("polygon", format!("{n} vertices"), "could not be triangulated"));
            }
        }
    }
    let (a, c) = (prev[i], next[i]);
    if cross(v[i] - v[a], v[c] - v[i]) != 0.0 {
        out.push([a as u32, i as u32, c as u32]);
    }
    Ok(out)
}
