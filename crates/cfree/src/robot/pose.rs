//! Rigid transforms as 12 numbers, the layout forward kinematics writes: a rotation matrix
//! row after row (`r[0..9]`, x' = R x + t) then the translation (`r[9..12]`).
//!
//! URDF's `rpy` is the fixed-axis roll–pitch–yaw rotation R = Rz(yaw) Ry(pitch) Rx(roll).
//! A revolute joint's motion is Rodrigues' rotation R = I + sin q K + (1 − cos q) K² about its
//! unit axis (K the cross-product matrix); a prismatic joint translates by q along its axis.
//! Cost: a composition is 36 multiplications; no allocation.

/// A rigid transform: rotation rows then translation.
pub type Iso = [f64; 12];

/// The identity transform.
pub const IDENTITY: Iso = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];

/// The transform of a URDF `<origin xyz rpy>`.
pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Iso {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    [
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
        xyz[0],
        xyz[1],
        xyz[2],
    ]
}

/// The transform with rotation of unit quaternion `[x, y, z, w]` (normalised here) and
/// translation `t`.
pub fn from_quat_translation(q: [f64; 4], t: [f64; 3]) -> Iso {
    let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
    let (x, y, z, w) = if n > 0.0 { (q[0] / n, q[1] / n, q[2] / n, q[3] / n) } else { (0.0, 0.0, 0.0, 1.0) };
    [
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - z * w),
        2.0 * (x * z + y * w),
        2.0 * (x * y + z * w),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - x * w),
        2.0 * (x * z - y * w),
        2.0 * (y * z + x * w),
        1.0 - 2.0 * (x * x + y * y),
        t[0],
        t[1],
        t[2],
    ]
}

/// a · b.
#[inline]
pub fn mul(a: &Iso, b: &Iso) -> Iso {
    let mut o = [0.0; 12];
    for i in 0..3 {
        for j in 0..3 {
            o[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
        }
        o[9 + i] = a[3 * i] * b[9] + a[3 * i + 1] * b[10] + a[3 * i + 2] * b[11] + a[9 + i];
    }
    o
}

/// a applied to the point p.
#[inline]
pub fn apply(a: &Iso, p: [f64; 3]) -> [f64; 3] {
    [
        a[0] * p[0] + a[1] * p[1] + a[2] * p[2] + a[9],
        a[3] * p[0] + a[4] * p[1] + a[5] * p[2] + a[10],
        a[6] * p[0] + a[7] * p[1] + a[8] * p[2] + a[11],
    ]
}

/// a⁻¹ applied to the point p: Rᵀ (p − t).
#[inline]
pub fn apply_inverse(a: &Iso, p: [f64; 3]) -> [f64; 3] {
    let d = [p[0] - a[9], p[1] - a[10], p[2] - a[11]];
    [
        a[0] * d[0] + a[3] * d[1] + a[6] * d[2],
        a[1] * d[0] + a[4] * d[1] + a[7] * d[2],
        a[2] * d[0] + a[5] * d[1] + a[8] * d[2],
    ]
}

/// Rotation by `q` about the unit `axis` (Rodrigues), no translation.
#[inline]
pub fn rotation(axis: [f64; 3], q: f64) -> Iso {
    let (s, c) = q.sin_cos();
    let v = 1.0 - c;
    let [x, y, z] = axis;
    [
        c + x * x * v,
        x * y * v - z * s,
        x * z * v + y * s,
        y * x * v + z * s,
        c + y * y * v,
        y * z * v - x * s,
        z * x * v - y * s,
        z * y * v + x * s,
        c + z * z * v,
        0.0,
        0.0,
        0.0,
    ]
}

/// Translation by `q` along `axis`.
#[inline]
pub fn translation(axis: [f64; 3], q: f64) -> Iso {
    let mut o = IDENTITY;
    o[9] = axis[0] * q;
    o[10] = axis[1] * q;
    o[11] = axis[2] * q;
    o
}

/// The 4 × 4 homogeneous matrix of `a`, row after row.
pub fn to_matrix(a: &Iso) -> [f64; 16] {
    [a[0], a[1], a[2], a[9], a[3], a[4], a[5], a[10], a[6], a[7], a[8], a[11], 0.0, 0.0, 0.0, 1.0]
}
