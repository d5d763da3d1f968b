//! Capsule–capsule: distance between the axis segments, minus both radii.

use crate::collide::closest::segment_segment;
use crate::collide::Pose;
use glam::DVec3;

pub(super) fn distance(h1: f64, r1: f64, p1: &Pose, h2: f64, r2: f64, p2: &Pose) -> f64 {
    let (c1, c2) = segment_segment(
        p1.transform_point(DVec3::new(0.0, 0.0, -h1)),
        p1.transform_point(DVec3::new(0.0, 0.0, h1)),
        p2.transform_point(DVec3::new(0.0, 0.0, -h2)),
        p2.transform_point(DVec3::new(0.0, 0.0, h2)),
    );
    (c1 - c2).length() - r1 - r2
}
