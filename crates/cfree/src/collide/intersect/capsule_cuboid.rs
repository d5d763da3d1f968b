//! Capsule–box: the axis segment's distance to the box ≤ r. Cheap decisions first — the
//! segment's midpoint or an endpoint within r (intersecting), or the midpoint farther than
//! r + half the segment (separated: the point–box distance is 1-Lipschitz) — and only the
//! undecided cases pay for the golden-section search along the segment.

use crate::collide::closest::{point_box, segment_box};
use crate::collide::Pose;
use glam::DVec3;

pub(super) fn test(h: f64, r: f64, pc: &Pose, e: [f64; 3], pb: &Pose) -> bool {
    let rel = pb.inv_mul(pc);
    let a = rel.transform_point(DVec3::new(0.0, 0.0, -h));
    let b = rel.transform_point(DVec3::new(0.0, 0.0, h));
    let e = DVec3::from_array(e);
    let m = (a + b) * 0.5;
    let fm = point_box(m, e);
    if fm <= r {
        return true;
    }
    if fm - h > r {
        return false;
    }
    if point_box(a, e) <= r || point_box(b, e) <= r {
        return true;
    }
    segment_box(a, b, e) <= r
}
