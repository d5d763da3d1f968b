//! Sphere–capsule: the centre's distance to the capsule's axis segment ≤ r_s + r_c.

use crate::collide::closest::point_segment;
use crate::collide::Pose;
use glam::DVec3;

pub(super) fn test(rs: f64, ps: &Pose, h: f64, rc: f64, pc: &Pose) -> bool {
    let a = pc.transform_point(DVec3::new(0.0, 0.0, -h));
    let b = pc.transform_point(DVec3::new(0.0, 0.0, h));
    let c = ps.translation;
    let r = rs + rc;
    (point_segment(c, a, b) - c).length_squared() <= r * r
}
