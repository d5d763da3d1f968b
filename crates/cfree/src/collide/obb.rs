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

impl Obb {
    /// Whether this box and `b` (centre and axes in this box's frame) overlap: the 15-axis
    /// separating-axis test (Gottschalk et al.'s OBB-tree test): both boxes' face normals and
    /// the nine edge–edge cross products. Touching counts as overlapping; a small relative
    /// term absorbs the rounding of near-parallel cross axes. ≈ 200 flops.
    pub(crate) fn overlaps(&self, bc: DVec3, bax: &DMat3, be: DVec3) -> bool {
        let at = self.axes.transpose();
        let c = at * *bax; // column j: B_j in A's frame, so r[i][j] = A_i · B_j
        let r = [c.x_axis.to_array(), c.y_axis.to_array(), c.z_axis.to_array()];
        let rr = |i: usize, j: usize| r[j][i];
        let eps = 1e-12;
        let ar = |i: usize, j: usize| rr(i, j).abs() + eps;
        let t = (at * (bc - self.c)).to_array();
        let (a, b) = (self.e.to_array(), be.to_array());
        for i in 0..3 {
            if t[i].abs() > a[i] + b[0] * ar(i, 0) + b[1] * ar(i, 1) + b[2] * ar(i, 2) {
                return false;
            }
        }
        for j in 0..3 {
            let tj = t[0] * rr(0, j) + t[1] * rr(1, j) + t[2] * rr(2, j);
            if tj.abs() > b[j] + a[0] * ar(0, j) + a[1] * ar(1, j) + a[2] * ar(2, j) {
                return false;
            }
        }
        for i in 0..3 {
            let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
            for j in 0..3 {
                let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
                let ra = a[i1] * ar(i2, j) + a[i2] * ar(i1, j);
                let rb = b[j1] * ar(i, j2) + b[j2] * ar(i, j1);
                if (t[i2] * rr(i1, j) - t[i1] * rr(i2, j)).abs() > ra + rb {
                    return false;
                }
            }
        }
        true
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
        // The 15-axis test: never "apart" for boxes sharing a point, and "apart" whenever
        // the face-axis gap is positive.
        let mut edge_only = 0;
        for _ in 0..3000 {
            let rot = |u: &mut dyn FnMut() -> f64| {
                DMat3::from_quat(glam::DQuat::from_euler(
                    glam::EulerRot::XYZ,
                    u() * 6.0,
                    u() * 6.0,
                    u() * 6.0,
                ))
            };
            let (ra, rb) = (rot(&mut u), rot(&mut u));
            let a = Obb { c: DVec3::ZERO, axes: ra, e: DVec3::new(u() + 0.6, u() + 0.6, u() + 0.6) };
            let (bc, be) = (DVec3::new(u(), u(), u()) * 5.0, DVec3::new(u() + 0.6, u() + 0.6, u() + 0.6));
            let apart = !a.overlaps(bc, &rb, be);
            if a.gap(bc, &rb, be) > 0.0 {
                assert!(apart);
            } else if apart {
                edge_only += 1;
            }
            // A point of both (sampled in b) proves overlap.
            for _ in 0..20 {
                let p = bc + rb * (DVec3::new(u(), u(), u()) * 2.0 * be);
                let q = ra.transpose() * (p - a.c);
                if q.abs().cmple(a.e).all() {
                    assert!(!apart, "a point of both, yet apart");
                }
            }
        }
        assert!(edge_only > 0, "no pair separated by an edge-edge axis alone");
        // Identical boxes overlap: no gap; boxes apart along x: the exact gap.
        let one = Obb { c: DVec3::ZERO, axes: DMat3::IDENTITY, e: DVec3::ONE };
        assert_eq!(one.gap(DVec3::ZERO, &DMat3::IDENTITY, DVec3::ONE), 0.0);
        assert!((one.gap(DVec3::new(3.5, 0.0, 0.0), &DMat3::IDENTITY, DVec3::ONE) - 1.5).abs() < 1e-15);
    }
}
