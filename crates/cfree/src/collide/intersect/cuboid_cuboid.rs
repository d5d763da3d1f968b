//! Box–box: the separating-axis test over the 15 candidate axes (3 face normals of each box
//! and the 9 edge–edge cross products), after Gottschalk, Lin & Manocha (OBBTree, 1996).
//! A small epsilon on |R| keeps the cross-product axes of (nearly) parallel edges from
//! producing false separations.

use crate::collide::Pose;
use glam::DMat3;

/// Whether boxes of half extents `ea` at `pa` and `eb` at `pb` overlap (touching counts).
pub fn cuboid_cuboid(ea: [f64; 3], pa: &Pose, eb: [f64; 3], pb: &Pose) -> bool {
    let rel = pa.inv_mul(pb);
    let r = DMat3::from_quat(rel.rotation);
    // r.col(j) is B's axis j in A's frame: R[i][j] = r.col(j)[i].
    let m = [r.x_axis.to_array(), r.y_axis.to_array(), r.z_axis.to_array()];
    let rij = |i: usize, j: usize| m[j][i];
    let t = rel.translation.to_array();
    let (a, b) = (ea, eb);
    let eps = 1e-12;
    let mut abs_r = [[0.0f64; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            abs_r[i][j] = rij(i, j).abs() + eps;
        }
    }
    // A's face normals.
    for i in 0..3 {
        let rb = b[0] * abs_r[i][0] + b[1] * abs_r[i][1] + b[2] * abs_r[i][2];
        if t[i].abs() > a[i] + rb {
            return false;
        }
    }
    // B's face normals.
    for j in 0..3 {
        let ra = a[0] * abs_r[0][j] + a[1] * abs_r[1][j] + a[2] * abs_r[2][j];
        let tj = t[0] * rij(0, j) + t[1] * rij(1, j) + t[2] * rij(2, j);
        if tj.abs() > ra + b[j] {
            return false;
        }
    }
    // Edge–edge axes A_i × B_j.
    for i in 0..3 {
        let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
        for j in 0..3 {
            let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
            let ra = a[i1] * abs_r[i2][j] + a[i2] * abs_r[i1][j];
            let rb = b[j1] * abs_r[i][j2] + b[j2] * abs_r[i][j1];
            let tl = t[i2] * rij(i1, j) - t[i1] * rij(i2, j);
            if tl.abs() > ra + rb {
                return false;
            }
        }
    }
    true
}
