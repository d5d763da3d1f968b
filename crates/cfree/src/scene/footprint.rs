//! Robot and obstacle outlines seen from above (+z), for drawing: [`footprint`] of one shape
//! and [`World::footprints`]. Cost: O(vertices log vertices) per shape (a convex hull).

use crate::collide::{Pose, Shape, World};

/// The outline of a shape seen from above (+z), as a convex polygon in the xy plane:
/// boxes and capsules by the convex hull of their projected corners / end circles, spheres
/// by a 32-gon. For drawing.
pub fn footprint(shape: &Shape, pose: &Pose) -> Vec<[f64; 2]> {
    let mut pts = vec![];
    let circle = |c: glam::DVec3, r: f64, pts: &mut Vec<[f64; 2]>| {
        for i in 0..32 {
            let a = i as f64 * std::f64::consts::TAU / 32.0;
            pts.push([c.x + r * a.cos(), c.y + r * a.sin()]);
        }
    };
    match *shape {
        Shape::Sphere { radius } => circle(pose.translation, radius, &mut pts),
        Shape::Capsule { half_height, radius } | Shape::Cylinder { half_height, radius } => {
            // (A tilted cylinder's end discs project to ellipses; their hull is drawn as
            // circles', which covers them.)
            for z in [-half_height, half_height] {
                circle(pose.transform_point(glam::DVec3::new(0.0, 0.0, z)), radius, &mut pts);
            }
        }
        Shape::Mesh(ref m) => {
            for &p in m.vertices() {
                let w = pose.transform_point(p);
                pts.push([w.x, w.y]);
            }
        }
        Shape::ConvexHull(ref hull) => {
            for &p in hull.points() {
                let w = pose.transform_point(p);
                pts.push([w.x, w.y]);
            }
        }
        Shape::Cuboid { half_extents: h } => {
            for i in 0..8 {
                let c = glam::DVec3::new(
                    if i & 1 == 0 { -h[0] } else { h[0] },
                    if i & 2 == 0 { -h[1] } else { h[1] },
                    if i & 4 == 0 { -h[2] } else { h[2] },
                );
                let p = pose.transform_point(c);
                pts.push([p.x, p.y]);
            }
        }
    }
    hull(pts)
}

/// Andrew's monotone chain: the convex hull, counter-clockwise.
fn hull(mut p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross =
        |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut h: Vec<[f64; 2]> = vec![];
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in iter {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}

impl World {
    /// Obstacles' footprints from above, for drawing.
    pub fn footprints(&self) -> Vec<Vec<[f64; 2]>> {
        self.obstacles().map(|(s, p)| footprint(s, p)).collect()
    }
}
