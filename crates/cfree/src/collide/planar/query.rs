//! The pair queries: detection, distance, closest points and contacts, dispatched on the
//! shapes. Circles and rectangles have closed forms (the calls planners make most); every
//! other convex pair runs on cores (`core.rs`); a simple polygon runs the pair query on each
//! of its triangles whose box overlaps the other shape's box.

use super::core::{
    cores_nearest, cores_overlap, cores_penetration, incident_point, interval, Core, Penetration,
};
use super::diff::Diff;
use super::{Aabb, Pose, Shape};
use crate::Result;
use glam::DVec2;

/// One contact between two planar shapes: the crate's [`crate::collide::Contact`] over
/// `DVec2` (conventions as in 3D, see [`super`]; features are a simple polygon's triangles).
pub type Contact = crate::collide::Contact<DVec2>;

/// The nearest points of two planar shapes: [`crate::collide::ClosestPoints`] over `DVec2`.
pub type ClosestPoints = crate::collide::ClosestPoints<DVec2>;

/// Calls `f(feature, core)` for each convex piece of `s` at `p` whose box overlaps `bound`
/// (every piece when there is none), until `f` returns false; false if it did.
fn pieces(s: &Shape, p: &Pose, bound: Option<&Aabb>, f: &mut dyn FnMut(u32, &Core) -> bool) -> bool {
    match s {
        Shape::Polygon(poly) => {
            for i in 0..poly.triangles().len() {
                let t = poly.triangle(i).map(|v| p.transform_point(v));
                if let Some(b) = bound {
                    if !Aabb::of(t.into_iter()).overlaps(b) {
                        continue;
                    }
                }
                if !f(i as u32, &Core::new(t.into_iter(), 0.0, false)) {
                    return false;
                }
            }
            true
        }
        _ => f(0, &s.core(p).expect("a convex shape")),
    }
}

/// Calls `f(fa, ca, fb, cb)` on each pair of pieces with overlapping boxes (or every pair
/// when `all`), until it returns false.
fn piece_pairs(
    a: &Shape,
    pa: &Pose,
    b: &Shape,
    pb: &Pose,
    all: bool,
    f: &mut dyn FnMut(u32, &Core, u32, &Core) -> bool,
) {
    let fa = (!all).then(|| b.aabb(pb));
    pieces(a, pa, fa.as_ref(), &mut |ia, ca| {
        let bound = (!all).then(|| {
            let x = Aabb::of(ca.pts().iter().copied());
            Aabb { lo: x.lo - DVec2::splat(ca.r), hi: x.hi + DVec2::splat(ca.r) }
        });
        pieces(b, pb, bound.as_ref(), &mut |ib, cb| f(ia, ca, ib, cb))
    });
}

fn check(pa: &Pose, pb: &Pose) -> Result<()> {
    pa.check("pose of the first shape")?;
    pb.check("pose of the second shape")
}

/// Whether two cores with margins intersect (touching counts).
fn core_intersects(a: &Core, b: &Core) -> bool {
    let r = a.r + b.r;
    cores_overlap(a, b) || (r > 0.0 && cores_nearest(a, b).0 <= r)
}

/// Two oriented rectangles: the four separating axes.
fn rect_rect(ea: [f64; 2], pa: &Pose, eb: [f64; 2], pb: &Pose) -> bool {
    let rel = pa.inv_mul(pb);
    let (c, s) = (rel.rotation.x, rel.rotation.y);
    let (ac, as_) = (c.abs(), s.abs());
    let t = rel.translation;
    // A's axes (x, y) in A's frame; B's axes are (c, s) and (−s, c).
    if t.x.abs() > ea[0] + ac * eb[0] + as_ * eb[1] || t.y.abs() > ea[1] + as_ * eb[0] + ac * eb[1] {
        return false;
    }
    let tb = DVec2::new(c * t.x + s * t.y, -s * t.x + c * t.y);
    !(tb.x.abs() > eb[0] + ac * ea[0] + as_ * ea[1] || tb.y.abs() > eb[1] + as_ * ea[0] + ac * ea[1])
}

/// A circle against an oriented rectangle.
fn circle_rect(r: f64, pc: &Pose, e: [f64; 2], pr: &Pose) -> bool {
    let q = pr.inv_mul_point(pc.translation);
    let d = (q.abs() - DVec2::from_array(e)).max(DVec2::ZERO);
    d.length_squared() <= r * r
}

/// Whether `a` at `pa` and `b` at `pb` intersect (touching counts). Errors on a non-finite
/// pose.
pub fn intersects(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> Result<bool> {
    check(pa, pb)?;
    Ok(intersects_finite(a, pa, b, pb))
}

/// [`intersects`] for poses known to be finite (a world checks its obstacles' once, and the
/// robot's once per query).
pub(crate) fn intersects_finite(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> bool {
    use Shape::*;
    match (a, b) {
        (Circle { radius: r1 }, Circle { radius: r2 }) => {
            pa.translation.distance_squared(pb.translation) <= (r1 + r2) * (r1 + r2)
        }
        (Rectangle { half_extents: e1 }, Rectangle { half_extents: e2 }) => rect_rect(*e1, pa, *e2, pb),
        (Circle { radius }, Rectangle { half_extents }) => circle_rect(*radius, pa, *half_extents, pb),
        (Rectangle { half_extents }, Circle { radius }) => circle_rect(*radius, pb, *half_extents, pa),
        (Polygon(_), _) | (_, Polygon(_)) => {
            if !a.aabb(pa).overlaps(&b.aabb(pb)) {
                return false;
            }
            if let Some(hit) = polygon_pieces_sat(a, pa, b, pb) {
                return hit;
            }
            let mut hit = false;
            piece_pairs(a, pa, b, pb, false, &mut |_, ca, _, cb| {
                hit = core_intersects(ca, cb);
                !hit
            });
            hit
        }
        _ => match polygon_sat(a, pa, b, pb) {
            Some(hit) => hit,
            None => core_intersects(&a.core(pa).expect("convex"), &b.core(pb).expect("convex")),
        },
    }
}

/// A simple polygon against a polygon without margin, in the simple polygon's frame: the
/// other's vertices are moved there once and tested against each triangle whose box
/// overlaps theirs. None for other pairs.
fn polygon_pieces_sat(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> Option<bool> {
    let (poly, pp, other, po) = match (a, b) {
        (Shape::Polygon(p), o) if !matches!(o, Shape::Polygon(_)) => (p, pa, o, pb),
        (o, Shape::Polygon(p)) if !matches!(o, Shape::Polygon(_)) => (p, pb, o, pa),
        _ => return None,
    };
    let mut buf = [DVec2::ZERO; 4];
    let (vo_local, so) = local_polygon(other, &mut buf)?;
    let (store, n) = moved(vo_local, &pp.inv_mul(po))?;
    let vo = &store[..n];
    let bound = Aabb::of(vo.iter().copied());
    Some((0..poly.triangles().len()).any(|i| {
        let t = poly.triangle(i);
        Aabb::of(t.into_iter()).overlaps(&bound) && sat(&t, false, vo, so)
    }))
}

/// Whether two polygons (vertices in one frame) overlap: no edge normal separates them.
#[inline]
fn sat(va: &[DVec2], sa: bool, vb: &[DVec2], sb: bool) -> bool {
    let separates = |u: DVec2| {
        let (a0, a1) = interval(va, u);
        let (b0, b1) = interval(vb, u);
        a1 < b0 || b1 < a0
    };
    let edges = |v: &[DVec2], sym: bool| {
        let n = v.len();
        let m = if sym { n / 2 } else { n };
        (0..m).any(|i| separates(super::core::perp(v[(i + 1) % n] - v[i])))
    };
    !(edges(va, sa) || edges(vb, sb))
}

/// The vertices of a polygonal shape without margin (rectangle, triangle, convex polygon)
/// in its own frame, and whether opposite edges pair up (half the axes suffice).
#[inline]
fn local_polygon<'a>(s: &'a Shape, buf: &'a mut [DVec2; 4]) -> Option<(&'a [DVec2], bool)> {
    match s {
        Shape::Rectangle { half_extents: [x, y] } if *x > 0.0 && *y > 0.0 => {
            *buf = [DVec2::new(-x, -y), DVec2::new(*x, -y), DVec2::new(*x, *y), DVec2::new(-x, *y)];
            Some((&buf[..], true))
        }
        Shape::Triangle(t) => Some((&t[..], false)),
        Shape::ConvexPolygon(v) => Some((&v[..], false)),
        _ => None,
    }
}

/// Separating axes for two polygons without margins, in A's frame: B's vertices are moved
/// there once (on the stack, up to 16), A's are used as stored. None when a shape is not
/// such a polygon or B has more than 16 vertices.
#[inline]
fn polygon_sat(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> Option<bool> {
    let (mut ba, mut bb) = ([DVec2::ZERO; 4], [DVec2::ZERO; 4]);
    let (va, sa) = local_polygon(a, &mut ba)?;
    let (vb_local, sb) = local_polygon(b, &mut bb)?;
    let (store, n) = moved(vb_local, &pa.inv_mul(pb))?;
    Some(sat(va, sa, &store[..n], sb))
}

/// Up to 16 vertices moved by `rel`, on the stack (None for more).
#[inline]
fn moved(v: &[DVec2], rel: &Pose) -> Option<([DVec2; 16], usize)> {
    if v.len() > 16 {
        return None;
    }
    let mut store = [DVec2::ZERO; 16];
    for (slot, p) in store.iter_mut().zip(v) {
        *slot = rel.transform_point(*p);
    }
    Some((store, v.len()))
}

/// How two cores lie (margins ignored): overlapping (with their Minkowski difference when
/// both are small polygons), or apart with (distance, nearest on A, nearest on B). It lives
/// on the stack for one query, so the large variant is not boxed (that would allocate).
#[allow(clippy::large_enum_variant)]
enum Relation {
    Overlap(Option<Diff>),
    Apart(f64, DVec2, DVec2),
}

/// The relation of two cores: by their Minkowski difference when both are polygons
/// (`diff.rs`, O(n + m)), else by separating axes and the vertex–edge scan (`core.rs`).
fn relation(a: &Core, b: &Core) -> Relation {
    match Diff::new(a, b) {
        Some(d) => match d.nearest(a, b) {
            Some((x, qa, qb)) => Relation::Apart(x, qa, qb),
            None => Relation::Overlap(Some(d)),
        },
        None if cores_overlap(a, b) => Relation::Overlap(None),
        None => {
            let (x, qa, qb) = cores_nearest(a, b);
            Relation::Apart(x, qa, qb)
        }
    }
}

/// The nearest points of two cores with margins; distance 0 (and both points at the
/// contact point) when they intersect.
fn core_closest(a: &Core, b: &Core, scale: f64) -> ClosestPoints {
    let touching = |c: Contact| ClosestPoints {
        distance: 0.0,
        point_a: c.point(),
        point_b: c.point(),
        feature_a: 0,
        feature_b: 0,
    };
    let r = a.r + b.r;
    match relation(a, b) {
        Relation::Apart(d, qa, qb) if d > r => {
            let n = (qb - qa) / d;
            ClosestPoints {
                distance: d - r,
                point_a: qa + n * a.r,
                point_b: qb - n * b.r,
                feature_a: 0,
                feature_b: 0,
            }
        }
        _ => touching(core_contact(a, b, scale).expect("overlapping cores, or within the margins")),
    }
}

/// The contact of two cores with margins, or None when they are apart.
fn core_contact(a: &Core, b: &Core, scale: f64) -> Option<Contact> {
    let tol = 1e-9 * scale;
    let r = a.r + b.r;
    let c = |point_a: DVec2, point_b: DVec2, normal: DVec2, depth: f64| Contact {
        point_a,
        point_b,
        normal,
        depth,
        feature_a: 0,
        feature_b: 0,
    };
    match relation(a, b) {
        Relation::Overlap(diff) => {
            let pen: Penetration = diff.as_ref().map_or_else(|| cores_penetration(a, b), Diff::penetration);
            let (n, depth) = (pen.normal, pen.depth + r);
            Some(if pen.reference_b {
                let pa = incident_point(a, b, n, tol) + n * a.r;
                c(pa, pa - n * depth, n, depth)
            } else {
                let pb = incident_point(b, a, -n, tol) - n * b.r;
                c(pb + n * depth, pb, n, depth)
            })
        }
        Relation::Apart(d, _, _) if d > r => None,
        Relation::Apart(d, qa, qb) => {
            let n = if d > 0.0 { (qb - qa) / d } else { DVec2::X };
            Some(c(qa + n * a.r, qb - n * b.r, n, r - d))
        }
    }
}

fn scale_of(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> f64 {
    let (x, y) = (a.aabb(pa), b.aabb(pb));
    (x.hi - x.lo).max(y.hi - y.lo).max_element().max(1e-300)
}

/// The distance between two shapes (0 when they touch or overlap). Errors on a non-finite
/// pose.
pub fn distance(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> Result<f64> {
    check(pa, pb)?;
    use Shape::*;
    Ok(match (a, b) {
        (Circle { radius: r1 }, Circle { radius: r2 }) => {
            (pa.translation.distance(pb.translation) - r1 - r2).max(0.0)
        }
        (Circle { radius }, Rectangle { half_extents: e })
        | (Rectangle { half_extents: e }, Circle { radius }) => {
            let (pc, pr) = if matches!(a, Circle { .. }) { (pa, pb) } else { (pb, pa) };
            let q = pr.inv_mul_point(pc.translation);
            ((q.abs() - DVec2::from_array(*e)).max(DVec2::ZERO).length() - radius).max(0.0)
        }
        (Rectangle { half_extents: e1 }, Rectangle { half_extents: e2 }) => {
            if rect_rect(*e1, pa, *e2, pb) {
                0.0
            } else {
                // Disjoint convex polygons: one of the nearest points is a vertex.
                let corner_gap = |e: [f64; 2], p: &Pose, f: [f64; 2], q: &Pose| {
                    let rel = p.inv_mul(q);
                    let e = DVec2::from_array(e);
                    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                        .map(|(x, y)| {
                            let c = rel.transform_point(DVec2::new(x * f[0], y * f[1]));
                            (c.abs() - e).max(DVec2::ZERO).length_squared()
                        })
                        .into_iter()
                        .fold(f64::INFINITY, f64::min)
                };
                corner_gap(*e1, pa, *e2, pb).min(corner_gap(*e2, pb, *e1, pa)).sqrt()
            }
        }
        (Polygon(_), _) | (_, Polygon(_)) => closest_points(a, pa, b, pb)?.distance,
        _ => {
            let (ca, cb) = (a.core(pa).expect("convex"), b.core(pb).expect("convex"));
            match relation(&ca, &cb) {
                Relation::Overlap(_) => 0.0,
                Relation::Apart(d, _, _) => (d - ca.r - cb.r).max(0.0),
            }
        }
    })
}

/// The nearest points of two shapes and their distance. Errors on a non-finite pose.
pub fn closest_points(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> Result<ClosestPoints> {
    check(pa, pb)?;
    let scale = scale_of(a, pa, b, pb);
    if !matches!(a, Shape::Polygon(_)) && !matches!(b, Shape::Polygon(_)) {
        return Ok(core_closest(&a.core(pa).expect("convex"), &b.core(pb).expect("convex"), scale));
    }
    let mut best: Option<ClosestPoints> = None;
    piece_pairs(a, pa, b, pb, true, &mut |fa, ca, fb, cb| {
        // Branch and bound: skip a pair whose boxes are already farther apart than the best.
        if let Some(x) = best {
            let (ba, bb) = (Aabb::of(ca.pts().iter().copied()), Aabb::of(cb.pts().iter().copied()));
            let gap = (ba.lo - bb.hi).max(bb.lo - ba.hi).max(DVec2::ZERO).length() - ca.r - cb.r;
            if gap >= x.distance {
                return true;
            }
        }
        let c = ClosestPoints { feature_a: fa, feature_b: fb, ..core_closest(ca, cb, scale) };
        if best.is_none_or(|x| c.distance < x.distance) {
            best = Some(c);
        }
        c.distance > 0.0
    });
    Ok(best.expect("every shape has a piece"))
}

/// Every contact of two shapes: one for a convex pair, one per touching pair of triangles
/// when a simple polygon is involved (at most `max` when `max > 0`). Errors on a non-finite
/// pose.
pub fn contacts(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose, max: usize) -> Result<Vec<Contact>> {
    check(pa, pb)?;
    let scale = scale_of(a, pa, b, pb);
    if !matches!(a, Shape::Polygon(_)) && !matches!(b, Shape::Polygon(_)) {
        return Ok(core_contact(&a.core(pa).expect("convex"), &b.core(pb).expect("convex"), scale)
            .into_iter()
            .collect());
    }
    let mut out = Vec::new();
    piece_pairs(a, pa, b, pb, false, &mut |fa, ca, fb, cb| {
        if let Some(c) = core_contact(ca, cb, scale) {
            out.push(Contact { feature_a: fa, feature_b: fb, ..c });
        }
        max == 0 || out.len() < max
    });
    Ok(out)
}

/// The deepest contact of two shapes, or None when they are apart. For a simple polygon
/// it is the deepest over its triangles, whose normal may cross an inner diagonal (as for
/// parry's compound shapes). Errors on a non-finite pose.
pub fn contact(a: &Shape, pa: &Pose, b: &Shape, pb: &Pose) -> Result<Option<Contact>> {
    if let (Shape::Circle { radius: r1 }, Shape::Circle { radius: r2 }) = (a, b) {
        check(pa, pb)?;
        let d = pb.translation - pa.translation;
        let l = d.length();
        let depth = r1 + r2 - l;
        if depth < 0.0 {
            return Ok(None);
        }
        let normal = if l > 0.0 { d / l } else { DVec2::X };
        let point_a = pa.translation + normal * *r1;
        return Ok(Some(Contact {
            point_a,
            point_b: point_a - normal * depth,
            normal,
            depth,
            feature_a: 0,
            feature_b: 0,
        }));
    }
    if !matches!(a, Shape::Polygon(_)) && !matches!(b, Shape::Polygon(_)) {
        check(pa, pb)?;
        let scale = scale_of(a, pa, b, pb);
        return Ok(core_contact(&a.core(pa).expect("convex"), &b.core(pb).expect("convex"), scale));
    }
    Ok(contacts(a, pa, b, pb, 0)?.into_iter().max_by(|x, y| x.depth.total_cmp(&y.depth)))
}
