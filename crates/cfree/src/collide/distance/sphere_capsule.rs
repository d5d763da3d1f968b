//! Sphere–capsule: distance from the centre to the axis segment, minus both radii.

use crate::collide::closest::point_segment;
use crate::collide::Pose;
use glam::DVec3;

pub(super) fn distance(rs: f64, ps: &Pose, h: f64, rc: f64, pc: &Pose) -> f64 {
    let a = pc.transform_point(DVec3::new(0.0, 0.0, -h));
    let b = pc.transform_point(DVec3::new(0.0, 0.0, h));
    let c = ps.translation;
    (point_segment(c, a, b) - c).length() - rs - rc
}
