//! EPA, the expanding polytope algorithm (van den Bergen 2001): penetration depth and
//! direction of two overlapping convex sets. Starting from GJK's simplex around the origin
//! (blown up to a tetrahedron when GJK ended on a face, an edge or a vertex), it grows a
//! polytope inside the Minkowski difference A − B: the face nearest the origin is pushed
//! out by the support point along its normal until that support adds less than a tolerance.
//! The nearest face then gives the depth d, the unit normal n (from A towards B: moving B
//! by d·n separates them) and, by its barycentric coordinates, the deepest points of A and
//! B. Exact for polytopes up to rounding; curved shapes stop at a relative gap of 1e-9 or
//! after 128 supports. Cost: O(k²) for k supports (tens for boxes and hulls).

use super::simplex::Vert;
use glam::DVec3;

/// A penetration: depth ≥ 0, unit normal from A to B, and the points of A and B deepest in
/// the other (`pa − pb = depth · normal`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Penetration {
    pub depth: f64,
    pub normal: DVec3,
    pub pa: DVec3,
    pub pb: DVec3,
}

#[derive(Clone, Copy)]
struct Face {
    v: [usize; 3],
    n: DVec3,
    d: f64,
    alive: bool,
}

fn face(verts: &[Vert], v: [usize; 3]) -> Option<Face> {
    let (a, b, c) = (verts[v[0]].w, verts[v[1]].w, verts[v[2]].w);
    let n = (b - a).cross(c - a);
    let l = n.length();
    let scale = (b - a).length_squared().max((c - a).length_squared());
    if l.is_nan() || l <= 1e-14 * scale {
        return None;
    }
    let n = n / l;
    Some(Face { v, n, d: n.dot(a), alive: true })
}

/// Barycentric weights of the projection of the origin onto triangle abc, clamped into the
/// triangle, and whether it fell inside (within 1e-9) before clamping.
fn projection_weights(a: DVec3, b: DVec3, c: DVec3) -> ([f64; 3], bool) {
    let (v0, v1, v2) = (b - a, c - a, -a);
    let (d00, d01, d11, d20, d21) = (v0.dot(v0), v0.dot(v1), v1.dot(v1), v2.dot(v0), v2.dot(v1));
    let den = d00 * d11 - d01 * d01;
    if den.abs() <= 0.0 {
        return ([1.0, 0.0, 0.0], false);
    }
    let v = (d11 * d20 - d01 * d21) / den;
    let w = (d00 * d21 - d01 * d20) / den;
    let inside = v >= -1e-9 && w >= -1e-9 && v + w <= 1.0 + 1e-9;
    let v = v.clamp(0.0, 1.0);
    let w = w.clamp(0.0, 1.0 - v);
    ([1.0 - v - w, v, w], inside)
}

/// Grows `simplex` (1 to 4 vertices holding the origin) to a tetrahedron with supports in
/// fresh directions. None when A − B is flat there (the sets only touch: depth 0).
fn tetrahedron(support: &impl Fn(DVec3) -> Vert, mut s: Vec<Vert>, scale: f64) -> Option<Vec<Vert>> {
    let tiny = 1e-12 * scale;
    let axes = [DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z];
    if s.len() == 1 {
        let w = axes.iter().map(|&d| support(d)).find(|w| (w.w - s[0].w).length() > tiny)?;
        s.push(w);
    }
    if s.len() == 2 {
        let d = (s[1].w - s[0].w).normalize();
        let p = d.any_orthonormal_vector();
        let q = d.cross(p);
        let off_line = |w: &Vert| {
            let r = w.w - s[0].w;
            (r - d * r.dot(d)).length() > tiny
        };
        let w = [p, -p, q, -q].iter().map(|&e| support(e)).find(off_line)?;
        s.push(w);
    }
    if s.len() == 3 {
        let n = (s[1].w - s[0].w).cross(s[2].w - s[0].w).normalize();
        let off_plane = |w: &Vert| n.dot(w.w - s[0].w).abs() > tiny;
        // The side away from the origin first, so the tetrahedron encloses it.
        let first = if n.dot(s[0].w) > 0.0 { -n } else { n };
        let w = [first, -first].iter().map(|&e| support(e)).find(off_plane)?;
        s.push(w);
    }
    Some(s)
}

/// The penetration of A and B, given GJK's final simplex around the origin.
pub(crate) fn epa(
    support_a: impl Fn(DVec3) -> DVec3,
    support_b: impl Fn(DVec3) -> DVec3,
    simplex: &[Vert],
    scale: f64,
) -> Penetration {
    let support = |d: DVec3| {
        let (a, b) = (support_a(d), support_b(-d));
        Vert { w: a - b, a, b }
    };
    let touching = |s: &Vert| {
        // Flat difference: the sets touch; any normal of the contact plane will do.
        let n = if s.w.length_squared() > 0.0 { s.w.normalize() } else { DVec3::Z };
        Penetration { depth: 0.0, normal: n, pa: s.a, pb: s.b }
    };
    let Some(mut verts) = tetrahedron(&support, simplex.to_vec(), scale) else {
        return touching(&simplex[0]);
    };
    let mut faces: Vec<Face> = Vec::with_capacity(64);
    for [p, q, r, o] in [[0, 1, 2, 3], [0, 3, 1, 2], [0, 2, 3, 1], [1, 3, 2, 0]] {
        let Some(mut f) = face(&verts, [p, q, r]) else { return touching(&simplex[0]) };
        if f.n.dot(verts[o].w - verts[p].w) > 0.0 {
            f = face(&verts, [p, r, q]).expect("a flipped face keeps its area");
        }
        faces.push(f);
    }
    let tol = 1e-9 * scale.max(1e-300);
    let mut best = faces[0];
    for _ in 0..128 {
        let Some(f) = faces.iter().filter(|f| f.alive).min_by(|a, b| a.d.total_cmp(&b.d)).copied() else {
            break;
        };
        best = f;
        let w = support(f.n);
        if w.w.dot(f.n) - f.d <= tol.max(1e-9 * f.d.abs()) || verts.iter().any(|x| x.w == w.w) {
            break;
        }
        let k = verts.len();
        verts.push(w);
        let before = faces.clone();
        // Remove the faces that see w; the horizon is their edges not shared between two.
        let mut edges: Vec<(usize, usize)> = Vec::new();
        for g in faces.iter_mut().filter(|g| g.alive) {
            if g.n.dot(w.w - verts[g.v[0]].w) > 1e-12 * scale {
                g.alive = false;
                for (a, b) in [(g.v[0], g.v[1]), (g.v[1], g.v[2]), (g.v[2], g.v[0])] {
                    if let Some(i) = edges.iter().position(|&e| e == (b, a)) {
                        edges.swap_remove(i);
                    } else {
                        edges.push((a, b));
                    }
                }
            }
        }
        let mut ok = true;
        for (a, b) in edges {
            match face(&verts, [a, b, k]) {
                Some(g) => faces.push(g),
                None => ok = false,
            }
        }
        faces.retain(|g| g.alive);
        // A closed triangulated sphere has 2V − 4 faces: anything else (a sliver face, or a
        // visible region that rounding split in two, as happens near convergence on curved
        // shapes) means the polytope is no longer sound: undo the step, keep the best face.
        if !ok || faces.len() + 4 != 2 * verts.len() {
            faces = before;
            verts.pop();
            break;
        }
    }
    // A flat facet of A − B is split into coplanar triangles of (nearly) equal distance: the
    // origin's projection lies in one of them, not always in the one picked.
    let inside = faces
        .iter()
        .filter(|g| g.alive && g.d <= best.d + tol && g.n.dot(best.n) > 1.0 - 1e-9)
        .find(|g| projection_weights(verts[g.v[0]].w, verts[g.v[1]].w, verts[g.v[2]].w).1);
    if let Some(g) = inside {
        best = Face { d: best.d, ..*g };
    }
    let [i, j, k] = best.v;
    let (wts, _) = projection_weights(verts[i].w, verts[j].w, verts[k].w);
    let pa = verts[i].a * wts[0] + verts[j].a * wts[1] + verts[k].a * wts[2];
    let pb = verts[i].b * wts[0] + verts[j].b * wts[1] + verts[k].b * wts[2];
    Penetration { depth: best.d.max(0.0), normal: best.n, pa, pb }
}

#[cfg(test)]
mod tests {
    use super::super::gjk_closest;
    use super::*;

    #[test]
    fn overlapping_boxes_give_the_axis_of_least_overlap() {
        let bx = |c: DVec3, e: DVec3| {
            move |d: DVec3| c + DVec3::new(e.x.copysign(d.x), e.y.copysign(d.y), e.z.copysign(d.z))
        };
        let (a, b) = (bx(DVec3::ZERO, DVec3::splat(0.5)), bx(DVec3::new(0.8, 0.1, 0.0), DVec3::splat(0.5)));
        let g = gjk_closest(a, b, -DVec3::X, 1e-12);
        assert_eq!(g.distance, 0.0);
        let p = epa(a, b, &g.simplex[..g.n], 1.0);
        assert!((p.depth - 0.2).abs() < 1e-12, "{p:?}");
        assert!((p.normal - DVec3::X).length() < 1e-12, "{p:?}");
        assert!((p.pa - p.pb - p.normal * p.depth).length() < 1e-12);
        // Concentric (GJK's simplex passes through the origin): depth 1 along some axis.
        let b = bx(DVec3::ZERO, DVec3::new(0.5, 0.6, 0.7));
        let g = gjk_closest(a, b, DVec3::X, 1e-12);
        let p = epa(a, b, &g.simplex[..g.n], 1.0);
        assert!((p.depth - 1.0).abs() < 1e-12 && (p.normal.x.abs() - 1.0).abs() < 1e-12, "{p:?}");
    }
}
