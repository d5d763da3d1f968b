//! Discrete-orientation polytopes (k-DOPs): the tightest slab along each of k/2 fixed
//! directions, the bounding volume between the AABB (k = 6) and the convex hull. 2D: k = 8
//! (x, y and the two diagonals). 3D: k = 14 (axes and the four cube diagonals), 18 (axes and
//! the six face diagonals) and 26 (all thirteen). The directions are fixed in the world, so
//! a moving object's DOP is refitted from its points (k/2 dot products per point), not
//! rotated.
//!
//! Cost: fitting O(k n); overlap and union O(k). Overlap is conservative — boxes whose slabs
//! all overlap may still be apart — and exact in the other direction: disjoint slabs along
//! any direction prove the contents apart.

use glam::{DVec2, DVec3};

const D14: [[f64; 3]; 7] = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [1.0, 1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, -1.0],
    [1.0, -1.0, -1.0],
];
const D18: [[f64; 3]; 9] = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [1.0, 1.0, 0.0],
    [1.0, 0.0, 1.0],
    [0.0, 1.0, 1.0],
    [1.0, -1.0, 0.0],
    [1.0, 0.0, -1.0],
    [0.0, 1.0, -1.0],
];

/// The k/2 directions of a 3D k-DOP (k = 6, 14, 18 or 26), unnormalised.
pub fn directions_3d(k: usize) -> Option<Vec<DVec3>> {
    let v = |a: &[[f64; 3]]| a.iter().map(|d| DVec3::from_array(*d)).collect::<Vec<_>>();
    match k {
        6 => Some(v(&D14[..3])),
        14 => Some(v(&D14)),
        18 => Some(v(&D18)),
        26 => {
            let mut d = v(&D18);
            d.extend(v(&D14[3..]));
            Some(d)
        }
        _ => None,
    }
}

/// A 3D k-DOP: `lo[i] ≤ d_i · x ≤ hi[i]` for each direction `d_i`.
#[derive(Debug, Clone, PartialEq)]
pub struct Kdop3 {
    dirs: std::sync::Arc<[DVec3]>,
    /// Lower slab bounds, one per direction.
    pub lo: Vec<f64>,
    /// Upper slab bounds, one per direction.
    pub hi: Vec<f64>,
}

impl Kdop3 {
    /// The k-DOP of a set of points (k = 6, 14, 18 or 26); errors on another k or no points.
    pub fn fit(k: usize, points: &[DVec3]) -> crate::Result<Kdop3> {
        let dirs =
            directions_3d(k).ok_or_else(|| crate::Error::invalid("k", k, "must be 6, 14, 18 or 26"))?;
        if points.is_empty() {
            return Err(crate::Error::invalid("points", 0, "need at least one point"));
        }
        let (mut lo, mut hi) = (vec![f64::INFINITY; dirs.len()], vec![f64::NEG_INFINITY; dirs.len()]);
        for p in points {
            for (i, d) in dirs.iter().enumerate() {
                let x = d.dot(*p);
                lo[i] = lo[i].min(x);
                hi[i] = hi[i].max(x);
            }
        }
        Ok(Kdop3 { dirs: dirs.into(), lo, hi })
    }

    /// k, the number of bounding planes.
    pub fn k(&self) -> usize {
        2 * self.dirs.len()
    }

    /// Whether every slab overlaps (touching counts); both must have the same k.
    pub fn overlaps(&self, o: &Kdop3) -> bool {
        debug_assert_eq!(self.dirs.len(), o.dirs.len());
        (0..self.lo.len()).all(|i| self.lo[i] <= o.hi[i] && o.lo[i] <= self.hi[i])
    }

    /// Whether the point satisfies every slab.
    pub fn contains(&self, p: DVec3) -> bool {
        self.dirs.iter().enumerate().all(|(i, d)| {
            let x = d.dot(p);
            self.lo[i] <= x && x <= self.hi[i]
        })
    }

    /// The smallest k-DOP holding both (same k).
    pub fn union(&self, o: &Kdop3) -> Kdop3 {
        Kdop3 {
            dirs: self.dirs.clone(),
            lo: self.lo.iter().zip(&o.lo).map(|(a, b)| a.min(*b)).collect(),
            hi: self.hi.iter().zip(&o.hi).map(|(a, b)| a.max(*b)).collect(),
        }
    }
}

/// The four directions of the planar 8-DOP.
const D8: [DVec2; 4] = [DVec2::X, DVec2::Y, DVec2::new(1.0, 1.0), DVec2::new(1.0, -1.0)];

/// A planar 8-DOP: the box and the two diagonal slabs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kdop8 {
    /// Lower slab bounds along x, y, x + y, x − y.
    pub lo: [f64; 4],
    /// Upper slab bounds.
    pub hi: [f64; 4],
}

impl Kdop8 {
    /// The 8-DOP of a set of points; errors when there are none.
    pub fn fit(points: &[DVec2]) -> crate::Result<Kdop8> {
        if points.is_empty() {
            return Err(crate::Error::invalid("points", 0, "need at least one point"));
        }
        let mut k = Kdop8 { lo: [f64::INFINITY; 4], hi: [f64::NEG_INFINITY; 4] };
        for p in points {
            for (i, d) in D8.iter().enumerate() {
                let x = d.dot(*p);
                k.lo[i] = k.lo[i].min(x);
                k.hi[i] = k.hi[i].max(x);
            }
        }
        Ok(k)
    }

    /// Whether every slab overlaps (touching counts).
    pub fn overlaps(&self, o: &Kdop8) -> bool {
        (0..4).all(|i| self.lo[i] <= o.hi[i] && o.lo[i] <= self.hi[i])
    }

    /// Whether the point satisfies every slab.
    pub fn contains(&self, p: DVec2) -> bool {
        D8.iter().enumerate().all(|(i, d)| {
            let x = d.dot(p);
            self.lo[i] <= x && x <= self.hi[i]
        })
    }

    /// The smallest 8-DOP holding both.
    pub fn union(&self, o: &Kdop8) -> Kdop8 {
        Kdop8 {
            lo: std::array::from_fn(|i| self.lo[i].min(o.lo[i])),
            hi: std::array::from_fn(|i| self.hi[i].max(o.hi[i])),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collide::{intersects, planar, Pose, Shape};
    use crate::sample::{Engine, Pcg64};
    use rand_core::SeedableRng;

    fn cloud(rng: &mut Pcg64, c: DVec3, n: usize) -> Vec<DVec3> {
        (0..n).map(|_| c + DVec3::new(rng.next_unit(), rng.next_unit(), rng.next_unit()) - 0.5).collect()
    }

    #[test]
    fn dops_hold_their_points_and_never_miss_an_intersection() {
        let mut rng = Pcg64::seed_from_u64(17);
        let mut rejected = [0usize; 4];
        let mut overlapping_hulls = 0;
        for _ in 0..3000 {
            let c = (DVec3::new(rng.next_unit(), rng.next_unit(), rng.next_unit()) * 2.0 - 1.0) * 0.9;
            let (a, b) = (cloud(&mut rng, DVec3::ZERO, 8), cloud(&mut rng, c, 8));
            let arr = |v: &[DVec3]| v.iter().map(|p| p.to_array()).collect::<Vec<_>>();
            let (ha, hb) = (Shape::convex_hull(&arr(&a)).unwrap(), Shape::convex_hull(&arr(&b)).unwrap());
            let hit = intersects(&ha, &Pose::IDENTITY, &hb, &Pose::IDENTITY).unwrap();
            overlapping_hulls += usize::from(hit);
            let mut prev_overlap = true;
            for (slot, k) in [6usize, 14, 18, 26].into_iter().enumerate() {
                let (da, db) = (Kdop3::fit(k, &a).unwrap(), Kdop3::fit(k, &b).unwrap());
                assert_eq!(da.k(), k);
                assert!(a.iter().all(|p| da.contains(*p)) && b.iter().all(|p| db.contains(*p)));
                let u = da.union(&db);
                assert!(a.iter().chain(&b).all(|p| u.contains(*p)));
                let o = da.overlaps(&db);
                // Conservative: intersecting contents always overlap.
                assert!(!hit || o, "k = {k} missed an intersection");
                // 14 and 18 use different diagonals; 26 holds all of them, so it is the
                // tightest: its overlap implies every other's.
                if k == 26 {
                    assert!(!o || prev_overlap);
                }
                if k != 26 {
                    prev_overlap &= o;
                }
                rejected[slot] += usize::from(!o);
            }
        }
        assert!(overlapping_hulls > 300, "{overlapping_hulls}");
        // Tighter volumes reject more of the apart pairs than the box does.
        assert!(
            rejected[3] >= rejected[1].max(rejected[2])
                && rejected[1] > rejected[0]
                && rejected[2] > rejected[0],
            "{rejected:?}"
        );
        assert!(Kdop3::fit(10, &[DVec3::ZERO]).is_err() && Kdop3::fit(14, &[]).is_err());
    }

    #[test]
    fn planar_eight_dops_are_conservative_and_tighter_than_boxes() {
        let mut rng = Pcg64::seed_from_u64(5);
        let (mut box_rejects, mut dop_rejects) = (0, 0);
        for _ in 0..5000 {
            let pts = |rng: &mut Pcg64, c: DVec2| -> Vec<DVec2> {
                (0..6).map(|_| c + DVec2::new(rng.next_unit(), rng.next_unit()) - 0.5).collect()
            };
            let c = DVec2::new(rng.next_unit(), rng.next_unit()) * 1.5;
            let (a, b) = (pts(&mut rng, DVec2::ZERO), pts(&mut rng, c));
            let arr = |v: &[DVec2]| v.iter().map(|p| p.to_array()).collect::<Vec<_>>();
            let (Ok(pa), Ok(pb)) =
                (planar::Shape::convex_polygon(&arr(&a)), planar::Shape::convex_polygon(&arr(&b)))
            else {
                continue;
            };
            let hit = planar::intersects(&pa, &planar::Pose::IDENTITY, &pb, &planar::Pose::IDENTITY).unwrap();
            let (da, db) = (Kdop8::fit(&a).unwrap(), Kdop8::fit(&b).unwrap());
            assert!(a.iter().all(|p| da.contains(*p)));
            assert!(a.iter().chain(&b).all(|p| da.union(&db).contains(*p)));
            let o = da.overlaps(&db);
            assert!(!hit || o);
            let (ba, bb) = (planar::Aabb::of(a.iter().copied()), planar::Aabb::of(b.iter().copied()));
            let bo = ba.overlaps(&bb);
            assert!(!o || bo, "an 8-DOP overlap without a box overlap");
            box_rejects += usize::from(!bo);
            dop_rejects += usize::from(!o);
        }
        assert!(dop_rejects > box_rejects, "{dop_rejects} vs {box_rejects}");
        assert!(Kdop8::fit(&[]).is_err());
    }
}
