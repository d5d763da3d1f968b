//! Sphere–box: the centre, in the box frame, clamped to the box, is within r.

use crate::collide::Pose;
use glam::DVec3;

pub(super) fn test(r: f64, ps: &Pose, e: [f64; 3], pb: &Pose) -> bool {
    let c = pb.rotation.conjugate() * (ps.translation - pb.translation);
    let e = DVec3::from_array(e);
    (c.abs() - e).max(DVec3::ZERO).length_squared() <= r * r
}
