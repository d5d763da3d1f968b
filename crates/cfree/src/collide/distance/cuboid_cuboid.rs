//! Box–box: 0 when the separating-axis test finds an overlap, else GJK on the two boxes'
//! support functions (exact for polytopes up to rounding).

use crate::collide::gjk::gjk_distance;
use crate::collide::intersect::cuboid_cuboid;
use crate::collide::Pose;
use glam::DVec3;

/// The point of a box (half extents `e`, pose `p`) farthest along world direction `d`.
fn support(e: DVec3, p: &Pose, d: DVec3) -> DVec3 {
    let l = p.rotation.conjugate() * d;
    let corner = DVec3::new(e.x.copysign(l.x), e.y.copysign(l.y), e.z.copysign(l.z));
    p.transform_point(corner)
}

pub(super) fn distance(ea: [f64; 3], pa: &Pose, eb: [f64; 3], pb: &Pose) -> f64 {
    if cuboid_cuboid(ea, pa, eb, pb) {
        return 0.0;
    }
    let (a, b) = (DVec3::from_array(ea), DVec3::from_array(eb));
    gjk_distance(|d| support(a, pa, d), |d| support(b, pb, d), pa.translation - pb.translation)
}
