//! Sphere–sphere: |c1 − c2| ≤ r1 + r2 (squared, no root).

use crate::collide::Pose;

pub(super) fn test(r1: f64, p1: &Pose, r2: f64, p2: &Pose) -> bool {
    let r = r1 + r2;
    (p1.translation - p2.translation).length_squared() <= r * r
}
