//! How well a point set covers its region: dispersion and L2-star discrepancy.
//!
//! **Dispersion** δ(P) = sup_{x ∈ X} min_{p ∈ P} ρ(x, p), the radius of the largest empty ball
//! centred in the box X (the lecture's measure of the "holes" that random samples leave).
//! - 2D with the Euclidean metric: **exact**. The supremum of the distance-to-nearest-site is
//!   reached at a Voronoi vertex inside the box, where a Voronoi edge crosses the box
//!   boundary, or at a box corner. Voronoi vertices are the circumcentres of the Delaunay
//!   triangles (`delaunator`), Voronoi edges are the bisectors of Delaunay edges; every
//!   candidate is evaluated exactly with a bucket grid, so the answer is the exact maximum
//!   (up to rounding). Cost O(n log n).
//! - Any other dimension or metric: an **estimate** that is a lower bound: the distance to
//!   the nearest point is evaluated at the box corners (d ≤ 12) and at Halton probe points
//!   (2 048 to 65 536 of them, fewer as n·d grows), then the best eight are refined by
//!   compass search. Cost O(m n d) for m probes; [`Dispersion::exact`] is false.
//!
//! **L2-star discrepancy** (Warnock 1972), for points scaled into [0, 1]^d:
//! T² = 3^{−d} − (2^{1−d}/n) Σ_i Π_k (1 − x_ik²) + (1/n²) Σ_i Σ_j Π_k (1 − max(x_ik, x_jk)),
//! the L2 norm over anchored boxes [0, t) of (fraction of points inside − volume). Exact,
//! O(n² d). [`discrepancy_l2_star`] returns T (not T²).

use super::Halton;
use super::PointSource;
use crate::space::Norm;
use crate::{Error, Result};

/// The largest empty ball of a point set.
#[derive(Debug, Clone, PartialEq)]
pub struct Dispersion {
    /// Its radius: the dispersion.
    pub radius: f64,
    /// Its centre, a point of the box.
    pub center: Vec<f64>,
    /// Whether `radius` is exact (2D Euclidean) or a lower-bound estimate.
    pub exact: bool,
}

/// Validates a flat point set and its box; returns the number of points.
fn check_points(points: &[f64], dim: usize, lower: &[f64], upper: &[f64]) -> Result<usize> {
    if dim == 0 {
        return Err(Error::invalid("dim", dim, "need at least one dimension"));
    }
    if points.is_empty() {
        return Err(Error::invalid("points", "[]", "need at least one point"));
    }
    if !points.len().is_multiple_of(dim) {
        return Err(Error::invalid(
            "points",
            points.len(),
            format!("length must be a multiple of dim = {dim}"),
        ));
    }
    if lower.len() != dim || upper.len() != dim {
        return Err(Error::invalid(
            "bounds",
            format!("{} / {}", lower.len(), upper.len()),
            format!("need {dim} values each"),
        ));
    }
    crate::space::RealVector::new(lower, upper, 2.0)?;
    if let Some((i, v)) = points.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::invalid(
            format!("points[{}][{}]", i / dim, i % dim),
            v,
            "coordinates must be finite",
        ));
    }
    Ok(points.len() / dim)
}

/// The dispersion of `points` (flat, stride `dim`) in the box `[lower, upper]` under `norm`.
pub fn dispersion(
    points: &[f64],
    dim: usize,
    lower: &[f64],
    upper: &[f64],
    norm: Norm,
) -> Result<Dispersion> {
    check_points(points, dim, lower, upper)?;
    if dim == 2 && norm == Norm::L2 {
        Ok(dispersion_2d_exact(points, [lower[0], lower[1]], [upper[0], upper[1]]))
    } else {
        Ok(dispersion_estimate(points, dim, lower, upper, norm))
    }
}

/// A uniform bucket grid over 2D points, for exact nearest-distance queries.
struct Grid2 {
    lo: [f64; 2],
    inv_cell: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
    pts: Vec<[f64; 2]>,
}

impl Grid2 {
    fn new(pts: Vec<[f64; 2]>) -> Self {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in &pts {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let w = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-300);
        let side = (pts.len() as f64).sqrt().ceil().max(1.0);
        let cell = w / side;
        let nx = (((hi[0] - lo[0]) / cell) as usize + 1).min(1 << 15);
        let ny = (((hi[1] - lo[1]) / cell) as usize + 1).min(1 << 15);
        let mut g =
            Grid2 { lo, inv_cell: 1.0 / cell, cell, nx, ny, start: vec![0; nx * ny + 1], items: vec![], pts };
        let cells: Vec<usize> = g.pts.iter().map(|p| g.cell_of(p).1).collect();
        for &c in &cells {
            g.start[c + 1] += 1;
        }
        for i in 0..nx * ny {
            g.start[i + 1] += g.start[i];
        }
        let mut fill = g.start.clone();
        g.items = vec![0; g.pts.len()];
        for (i, &c) in cells.iter().enumerate() {
            g.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        g
    }

    fn cell_xy(&self, p: &[f64; 2]) -> (isize, isize) {
        (
            ((p[0] - self.lo[0]) * self.inv_cell).floor() as isize,
            ((p[1] - self.lo[1]) * self.inv_cell).floor() as isize,
        )
    }

    fn cell_of(&self, p: &[f64; 2]) -> ((isize, isize), usize) {
        let (x, y) = self.cell_xy(p);
        let cx = x.clamp(0, self.nx as isize - 1) as usize;
        let cy = y.clamp(0, self.ny as isize - 1) as usize;
        ((x, y), cy * self.nx + cx)
    }

    /// Exact distance from `q` to the nearest point.
    fn nearest_distance(&self, q: [f64; 2]) -> f64 {
        let (cx, cy) = self.cell_xy(&q);
        let cx = cx.clamp(-1, self.nx as isize);
        let cy = cy.clamp(-1, self.ny as isize);
        let mut best2 = f64::INFINITY;
        let max_ring = self.nx.max(self.ny) as isize + 2;
        for ring in 0..=max_ring {
            // Any point in ring ≥ r is at least (r − 1) cells away from q.
            let reach = (ring - 1).max(0) as f64 * self.cell;
            if reach * reach > best2 {
                break;
            }
            for y in cy - ring..=cy + ring {
                if y < 0 || y >= self.ny as isize {
                    continue;
                }
                let step = if y == cy - ring || y == cy + ring { 1 } else { (2 * ring).max(1) };
                let mut x = cx - ring;
                while x <= cx + ring {
                    if x >= 0 && x < self.nx as isize {
                        let c = y as usize * self.nx + x as usize;
                        for &i in &self.items[self.start[c] as usize..self.start[c + 1] as usize] {
                            let p = self.pts[i as usize];
                            let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
                            best2 = best2.min(d2);
                        }
                    }
                    x += step;
                }
            }
        }
        best2.sqrt()
    }
}

/// Candidate points where a bisector of `a` and `b` crosses the box boundary.
fn bisector_on_box(a: [f64; 2], b: [f64; 2], lo: [f64; 2], hi: [f64; 2], out: &mut Vec<[f64; 2]>) {
    let m = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
    let n = [b[0] - a[0], b[1] - a[1]];
    // Points x with (x − m)·n = 0.
    for &x0 in &[lo[0], hi[0]] {
        if n[1] != 0.0 {
            let y = m[1] - (x0 - m[0]) * n[0] / n[1];
            if y >= lo[1] && y <= hi[1] {
                out.push([x0, y]);
            }
        }
    }
    for &y0 in &[lo[1], hi[1]] {
        if n[0] != 0.0 {
            let x = m[0] - (y0 - m[1]) * n[1] / n[0];
            if x >= lo[0] && x <= hi[0] {
                out.push([x, y0]);
            }
        }
    }
}

fn circumcenter(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Option<[f64; 2]> {
    let (bx, by) = (b[0] - a[0], b[1] - a[1]);
    let (cx, cy) = (c[0] - a[0], c[1] - a[1]);
    let d = 2.0 * (bx * cy - by * cx);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let b2 = bx * bx + by * by;
    let c2 = cx * cx + cy * cy;
    let ux = (cy * b2 - by * c2) / d;
    let uy = (bx * c2 - cx * b2) / d;
    let p = [a[0] + ux, a[1] + uy];
    p[0].is_finite().then_some(p)
}

/// The Delaunay edges of a 2D point set (all consecutive pairs along the line when the
/// points are collinear), as index pairs, and its triangles.
fn delaunay(pts: &[[f64; 2]]) -> (Vec<(usize, usize)>, Vec<[usize; 3]>) {
    let dp: Vec<delaunator::Point> = pts.iter().map(|p| delaunator::Point { x: p[0], y: p[1] }).collect();
    let t = delaunator::triangulate(&dp);
    if t.triangles.is_empty() {
        // Collinear (or fewer than three distinct points): the Voronoi edges separate
        // neighbours along the line.
        let mut idx: Vec<usize> = (0..pts.len()).collect();
        let (p0, p1) = (pts[0], pts[pts.len() - 1]);
        let dir = [p1[0] - p0[0], p1[1] - p0[1]];
        let key = |i: &usize| (pts[*i][0] - p0[0]) * dir[0] + (pts[*i][1] - p0[1]) * dir[1];
        idx.sort_by(|a, b| key(a).total_cmp(&key(b)));
        return (idx.windows(2).map(|w| (w[0], w[1])).collect(), vec![]);
    }
    let mut edges = Vec::with_capacity(t.triangles.len());
    for e in 0..t.triangles.len() {
        let opp = t.halfedges[e];
        if opp == delaunator::EMPTY || e < opp {
            let next = if e % 3 == 2 { e - 2 } else { e + 1 };
            edges.push((t.triangles[e], t.triangles[next]));
        }
    }
    let tris = t.triangles.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    (edges, tris)
}

fn dispersion_2d_exact(points: &[f64], lo: [f64; 2], hi: [f64; 2]) -> Dispersion {
    let pts: Vec<[f64; 2]> = points.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let (edges, tris) = delaunay(&pts);
    let mut cand: Vec<[f64; 2]> = vec![lo, [hi[0], lo[1]], hi, [lo[0], hi[1]]];
    for t in &tris {
        if let Some(c) = circumcenter(pts[t[0]], pts[t[1]], pts[t[2]]) {
            if c[0] >= lo[0] && c[0] <= hi[0] && c[1] >= lo[1] && c[1] <= hi[1] {
                cand.push(c);
            }
        }
    }
    for &(a, b) in &edges {
        bisector_on_box(pts[a], pts[b], lo, hi, &mut cand);
    }
    let grid = Grid2::new(pts);
    let mut best = (f64::NEG_INFINITY, lo);
    for c in cand {
        let d = grid.nearest_distance(c);
        if d > best.0 {
            best = (d, c);
        }
    }
    Dispersion { radius: best.0, center: best.1.to_vec(), exact: true }
}

/// The Voronoi diagram of 2D points clipped to the box, as segments `[x0, y0, x1, y1]`.
pub fn voronoi_edges_2d(points: &[f64], lower: &[f64], upper: &[f64]) -> Result<Vec<[f64; 4]>> {
    check_points(points, 2, lower, upper)?;
    let (lo, hi) = ([lower[0], lower[1]], [upper[0], upper[1]]);
    let pts: Vec<[f64; 2]> = points.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let dp: Vec<delaunator::Point> = pts.iter().map(|p| delaunator::Point { x: p[0], y: p[1] }).collect();
    let t = delaunator::triangulate(&dp);
    let big = 4.0 * ((hi[0] - lo[0]) + (hi[1] - lo[1])).max(1.0);
    let centre = |tri: usize| {
        circumcenter(pts[t.triangles[3 * tri]], pts[t.triangles[3 * tri + 1]], pts[t.triangles[3 * tri + 2]])
    };
    let mut out = Vec::new();
    for e in 0..t.triangles.len() {
        let opp = t.halfedges[e];
        let Some(c0) = centre(e / 3) else { continue };
        let seg = if opp == delaunator::EMPTY {
            // Hull edge: a ray from the circumcentre, perpendicular to the edge, away from
            // the triangle's third vertex.
            let next = if e % 3 == 2 { e - 2 } else { e + 1 };
            let third = pts[t.triangles[if next % 3 == 2 { next - 2 } else { next + 1 }]];
            let (a, b) = (pts[t.triangles[e]], pts[t.triangles[next]]);
            let mut n = [-(b[1] - a[1]), b[0] - a[0]];
            let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            if (third[0] - mid[0]) * n[0] + (third[1] - mid[1]) * n[1] > 0.0 {
                n = [-n[0], -n[1]];
            }
            let len = (n[0] * n[0] + n[1] * n[1]).sqrt();
            [c0[0], c0[1], c0[0] + big * n[0] / len, c0[1] + big * n[1] / len]
        } else if e < opp {
            let Some(c1) = centre(opp / 3) else { continue };
            [c0[0], c0[1], c1[0], c1[1]]
        } else {
            continue;
        };
        if let Some(s) = clip_segment(seg, lo, hi) {
            out.push(s);
        }
    }
    Ok(out)
}

/// Liang–Barsky clipping of a segment to a box.
fn clip_segment(s: [f64; 4], lo: [f64; 2], hi: [f64; 2]) -> Option<[f64; 4]> {
    let (dx, dy) = (s[2] - s[0], s[3] - s[1]);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, s[0] - lo[0]), (dx, hi[0] - s[0]), (-dy, s[1] - lo[1]), (dy, hi[1] - s[1])] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then(|| [s[0] + t0 * dx, s[1] + t0 * dy, s[0] + t1 * dx, s[1] + t1 * dy])
}

fn nearest_brute(points: &[f64], dim: usize, q: &[f64], norm: Norm) -> f64 {
    points.chunks_exact(dim).map(|p| norm.distance(p, q)).fold(f64::INFINITY, f64::min)
}

fn dispersion_estimate(points: &[f64], dim: usize, lower: &[f64], upper: &[f64], norm: Norm) -> Dispersion {
    let n = points.len() / dim;
    let m = ((2.0e8 / (n * dim) as f64) as usize).clamp(2048, 65_536);
    let mut probes: Vec<Vec<f64>> = Vec::with_capacity(m + 4096);
    if dim <= 12 {
        for mask in 0..(1usize << dim) {
            probes.push((0..dim).map(|k| if mask >> k & 1 == 1 { upper[k] } else { lower[k] }).collect());
        }
    }
    let mut h = Halton::new(dim.min(super::MAX_HALTON_DIM)).expect("dim checked").with_start(1);
    let mut u = vec![0.0; dim];
    for _ in 0..m {
        h.next_point(&mut u);
        probes.push((0..dim).map(|k| lower[k] + u[k] * (upper[k] - lower[k])).collect());
    }
    let mut scored: Vec<(f64, usize)> =
        probes.iter().enumerate().map(|(i, p)| (nearest_brute(points, dim, p, norm), i)).collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    let extent = (0..dim).map(|k| upper[k] - lower[k]).fold(0.0, f64::max);
    let mut best = (scored[0].0, probes[scored[0].1].clone());
    for &(score, i) in scored.iter().take(8) {
        let mut x = probes[i].clone();
        let mut fx = score;
        let mut step = extent / (m as f64).powf(1.0 / dim as f64);
        let mut iters = 0;
        while step > 1e-9 * extent.max(1e-300) && iters < 400 {
            iters += 1;
            let mut improved = false;
            for k in 0..dim {
                for s in [step, -step] {
                    let old = x[k];
                    x[k] = (old + s).clamp(lower[k], upper[k]);
                    let f = nearest_brute(points, dim, &x, norm);
                    if f > fx {
                        fx = f;
                        improved = true;
                    } else {
                        x[k] = old;
                    }
                }
            }
            if !improved {
                step /= 2.0;
            }
        }
        if fx > best.0 {
            best = (fx, x);
        }
    }
    Dispersion { radius: best.0, center: best.1, exact: false }
}

#[cfg(test)]
pub(crate) fn dispersion_estimate_for_tests(
    points: &[f64],
    dim: usize,
    lower: &[f64],
    upper: &[f64],
    norm: Norm,
) -> f64 {
    dispersion_estimate(points, dim, lower, upper, norm).radius
}

/// The L2-star discrepancy T of `points` (flat, stride `dim`) scaled from `[lower, upper]`
/// into the unit cube (Warnock's formula). Points outside the box are clamped onto it.
pub fn discrepancy_l2_star(points: &[f64], dim: usize, lower: &[f64], upper: &[f64]) -> Result<f64> {
    let n = check_points(points, dim, lower, upper)?;
    let x: Vec<f64> = points
        .chunks_exact(dim)
        .flat_map(|p| {
            (0..dim).map(move |k| {
                let w = upper[k] - lower[k];
                if w > 0.0 {
                    ((p[k] - lower[k]) / w).clamp(0.0, 1.0)
                } else {
                    0.0
                }
            })
        })
        .collect();
    let t1 = 3f64.powi(-(dim as i32));
    let s2: f64 = x.chunks_exact(dim).map(|p| p.iter().map(|v| 1.0 - v * v).product::<f64>()).sum();
    let t2 = 2f64.powi(1 - dim as i32) / n as f64 * s2;
    let mut s3 = 0.0;
    for i in 0..n {
        let pi = &x[i * dim..(i + 1) * dim];
        s3 += pi.iter().map(|v| 1.0 - v).product::<f64>();
        let mut off = 0.0;
        for j in i + 1..n {
            let pj = &x[j * dim..(j + 1) * dim];
            let mut prod = 1.0;
            for k in 0..dim {
                prod *= 1.0 - pi[k].max(pj[k]);
            }
            off += prod;
        }
        s3 += 2.0 * off;
    }
    let t3 = s3 / (n as f64 * n as f64);
    Ok((t1 - t2 + t3).max(0.0).sqrt())
}
