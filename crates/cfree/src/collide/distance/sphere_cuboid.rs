//! Sphere–box: distance from the centre (in the box frame) to the box, minus the radius.

use crate::collide::closest::point_box;
use crate::collide::Pose;
use glam::DVec3;

pub(super) fn distance(r: f64, ps: &Pose, e: [f64; 3], pb: &Pose) -> f64 {
    let c = pb.rotation.conjugate() * (ps.translation - pb.translation);
    point_box(c, DVec3::from_array(e)) - r
}
