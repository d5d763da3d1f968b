//! Capsule–box: distance from the axis segment to the box (golden-section search along the
//! segment, where it is convex), minus the radius.

use crate::collide::closest::segment_box;
use crate::collide::Pose;
use glam::DVec3;

pub(super) fn distance(h: f64, r: f64, pc: &Pose, e: [f64; 3], pb: &Pose) -> f64 {
    let rel = pb.inv_mul(pc);
    let a = rel.transform_point(DVec3::new(0.0, 0.0, -h));
    let b = rel.transform_point(DVec3::new(0.0, 0.0, h));
    segment_box(a, b, DVec3::from_array(e)) - r
}
