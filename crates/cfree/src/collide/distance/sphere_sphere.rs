//! Sphere–sphere: |c1 − c2| − r1 − r2.

use crate::collide::Pose;

pub(super) fn distance(r1: f64, p1: &Pose, r2: f64, p2: &Pose) -> f64 {
    (p1.translation - p2.translation).length() - r1 - r2
}
