//! Oriented bounding boxes fitted by principal axes (the eigenvectors of the vertices'
//! covariance, by cyclic Jacobi rotations), and the separating-axis lower bound on the
//! distance between two of them: for a unit axis L the gap |t·L| − r_A(L) − r_B(L) never
//! exceeds the distance, so the largest gap over both boxes' six face axes is a bound that
//! a tilted surface patch keeps tight (an AABB of the same patch is fat along its normal).
//! Cost: fitting O(k) per box of k points; the bound ≈ 100 flops.

use glam::{DMat3, DVec3};

/// A box: centre, unit axes (columns of a rotation) and half extents along them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Obb {
    pub c: DVec3,
    pub axes: DMat3,
    pub e: DVec3,
}

/// The eigenvectors of a symmetric matrix (columns), by cyclic Jacobi rotations.
fn eigenvectors(m: DMat3) -> DMat3 {
    let mut a = m.to_cols_array_2d(); // a[col][row]; symmetric, so also rows
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..16 {
        let off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        let diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
        if off <= 1e-30 * diag.max(1e-300) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q].abs() <= 1e-300 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A ← Jᵀ A J, V ← V J for the rotation J in the (p, q) plane.
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    // v[row][col]: column k is the k-th eigenvector.
    let col = |k: usize| DVec3::new(v[0][k], v[1][k], v[2][k]);
    let (x, y) = (col(0).normalize(), col(1));
    let y = (y - x * x.dot(y)).normalize();
    DMat3::from_cols(x, y, x.cross(y))
}

impl Obb {
    /// The box of `points` (at least one) along their principal axes.
    pub(crate) fn fit(points: impl Iterator<Item = DVec3> + Clone) -> Obb {
        let (mut n, mut mean) = (0.0, DVec3::ZERO);
        for p in points.clone() {
            mean += p;
            n += 1.0;
        }
        mean /= n;
        let mut cov = DMat3::ZERO;
        for p in points.clone() {
            let d = p - mean;
            cov += DMat3::from_cols(d * d.x, d * d.y, d * d.z);
        }
        let axes = if cov.to_cols_array().iter().all(|v| v.is_finite()) && n > 1.0 {
            eigenvectors(cov)
        } else {
            DMat3::IDENTITY
        };
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for p in points {
            let q = axes.transpose() * p;
            lo = lo.min(q);
            hi = hi.max(q);
        }
        Obb { c: axes * ((lo + hi) * 0.5), axes, e: (hi - lo) * 0.5 }
    }

    /// A lower bound on the distance between this box and `b` whose centre and axes are
    /// already expressed in this box's frame (`bc`, `bax`).
    #[inline]
    pub(crate) fn gap(&self, bc: DVec3, bax: &DMat3, be: DVec3) -> f64 {
        let t = bc - self.c;
        // C[i][j] = A_i · B_j.
        let at = self.axes.transpose();
        let c = at * *bax;
        let ac = DMat3::from_cols(c.x_axis.abs(), c.y_axis.abs(), c.z_axis.abs());
        let ta = at * t;
        let tb = bax.transpose() * t;
        // Along A's axes: radius of B = Σ_j e_B,j |C_ij|; along B's: Σ_i e_A,i |C_ij|.
        let rb = ac * be;
        let ra = ac.transpose() * self.e;
        let ga = ta.abs() - self.e - rb;
        let gb = tb.abs() - be - ra;
        ga.max_element().max(gb.max_element()).max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::{Engine, Pcg64};
    use rand_core::SeedableRng;

    #[test]
    fn fitted_boxes_hold_their_points_and_bound_distances() {
        let mut rng = Pcg64::seed_from_u64(8);
        let mut u = || rng.next_unit() - 0.5;
        for _ in 0..300 {
            // A thin tilted slab of points: the box is thin along its normal.
            let rot = glam::DQuat::from_euler(glam::EulerRot::XYZ, u() * 6.0, u() * 6.0, u() * 6.0);
            let shift = DVec3::new(u(), u(), u()) * 4.0;
            let pts: Vec<DVec3> =
                (0..20).map(|_| rot * DVec3::new(u(), u() * 0.5, u() * 0.01) + shift).collect();
            let b = Obb::fit(pts.iter().copied());
            for p in &pts {
                let q = b.axes.transpose() * (*p - b.c);
                assert!(q.abs().cmple(b.e + 1e-12).all(), "{q:?} outside {:?}", b.e);
            }
            assert!(b.e.min_element() < 0.011, "{:?}", b.e);
            assert!((b.axes.determinant() - 1.0).abs() < 1e-9);
            // The gap to another cloud is never above the least point-to-point distance.
            let other: Vec<DVec3> = (0..20).map(|_| DVec3::new(u(), u(), u()) + DVec3::X * 1.5).collect();
            let o = Obb::fit(other.iter().copied());
            let g = b.gap(o.c, &o.axes, o.e);
            let least = pts
                .iter()
                .flat_map(|p| other.iter().map(move |q| (*p - *q).length()))
                .fold(f64::INFINITY, f64::min);
            assert!(g <= least + 1e-12, "{g} > {least}");
        }
        // Identical boxes overlap: no gap; boxes apart along x: the exact gap.
        let one = Obb { c: DVec3::ZERO, axes: DMat3::IDENTITY, e: DVec3::ONE };
        assert_eq!(one.gap(DVec3::ZERO, &DMat3::IDENTITY, DVec3::ONE), 0.0);
        assert!((one.gap(DVec3::new(3.5, 0.0, 0.0), &DMat3::IDENTITY, DVec3::ONE) - 1.5).abs() < 1e-15);
    }
}
