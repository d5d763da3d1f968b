//! A planar world of static obstacles and a robot made of planar shapes on its body frame:
//! `is_free(pose)` for rigid bodies in SE(2), the call a planner makes per state.
//!
//! Broad phase: each part's world box against the obstacles' precomputed boxes — up to
//! [`BVH_MIN_OBSTACLES`], all of them at once (the boxes stored column by column, compared
//! without a branch into a bit mask of the overlapping ones, ~2 instructions a box); above
//! that, a static box tree built once (median split on the widest axis of the centres,
//! leaves of up to 4), O(log n + hits) per part. Narrow phase: [`intersects`] on the
//! overlapping pairs, in obstacle order, stopping at the first collision.
//! Counters of box tests and narrow-phase tests explain a planner's time.

use super::query::{distance, intersects_finite};
use super::{Aabb, Pose, Shape};
use crate::{Error, Result};

/// Worlds with more obstacles than this get a box tree.
pub const BVH_MIN_OBSTACLES: usize = 12;

/// Lanes of the column broad phase (≥ [`BVH_MIN_OBSTACLES`]).
const COLUMN: usize = 16;

crate::collide::tree::tree_box!(Aabb, 2);

/// Bit i set when box i of the first `n` in `c` overlaps `bb` (touching counts, as in
/// [`Aabb::overlaps`]): two boxes a step in SSE2 lanes, compared without a branch.
#[inline]
fn overlap_mask(c: &[[f64; COLUMN]; 4], n: usize, bb: &Aabb) -> u32 {
    let [lx, ly, hx, hy] = c;
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        let mut mask = 0u32;
        // SAFETY: SSE2 is part of x86-64; the loads read lanes i, i + 1 < COLUMN.
        unsafe {
            let (blx, bly) = (_mm_set1_pd(bb.lo.x), _mm_set1_pd(bb.lo.y));
            let (bhx, bhy) = (_mm_set1_pd(bb.hi.x), _mm_set1_pd(bb.hi.y));
            let n = n.min(COLUMN);
            let mut i = 0;
            while i < n {
                let ld = |col: &[f64; COLUMN]| _mm_loadu_pd(col.as_ptr().add(i));
                let o = _mm_and_pd(
                    _mm_and_pd(_mm_cmple_pd(blx, ld(hx)), _mm_cmple_pd(ld(lx), bhx)),
                    _mm_and_pd(_mm_cmple_pd(bly, ld(hy)), _mm_cmple_pd(ld(ly), bhy)),
                );
                mask |= (_mm_movemask_pd(o) as u32) << i;
                i += 2;
            }
        }
        mask
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let mut mask = 0u32;
        for i in 0..n.min(COLUMN) {
            let o = (bb.lo.x <= hx[i]) & (lx[i] <= bb.hi.x) & (bb.lo.y <= hy[i]) & (ly[i] <= bb.hi.y);
            mask |= (o as u32) << i;
        }
        mask
    }
}

/// Static planar obstacles, each a shape at a pose.
#[derive(Debug, Default)]
pub struct World {
    obstacles: Vec<(Shape, Pose)>,
    tree: crate::collide::tree::StaticTree<Aabb>,
    /// Up to [`BVH_MIN_OBSTACLES`] obstacles: their boxes by column (lo x, lo y, hi x, hi y),
    /// padded to [`COLUMN`] with empty boxes (lo = +∞, hi = −∞: they overlap nothing).
    columns: Option<Box<[[f64; COLUMN]; 4]>>,
    /// The obstacles' boxes, for the clearance query's early exits.
    boxes: Vec<Aabb>,
    counters: crate::collide::tree::Counters,
}

/// A planar robot: shapes attached to its body frame.
#[derive(Debug, Clone, Default)]
pub struct Robot {
    /// Each part and its pose in the body frame.
    pub parts: Vec<(Shape, Pose)>,
}

impl Robot {
    /// An upper bound on the distance from the body frame's origin to any point of the robot
    /// (the farthest corner of each part's box in the body frame): the `r` of a rigid motion
    /// bound ([`crate::local::rigid_motion_bound`]).
    pub fn radius(&self) -> f64 {
        self.parts
            .iter()
            .map(|(s, p)| {
                let b = s.aabb(p);
                b.lo.abs().max(b.hi.abs()).length()
            })
            .fold(0.0, f64::max)
    }
}

impl World {
    /// A world of `obstacles` (shape, pose); errors on a non-finite pose, naming the obstacle.
    pub fn new(obstacles: Vec<(Shape, Pose)>) -> Result<Self> {
        for (i, (_, p)) in obstacles.iter().enumerate() {
            p.check(&format!("obstacle {i} pose"))?;
        }
        let boxes: Vec<Aabb> = obstacles.iter().map(|(s, p)| s.aabb(p)).collect();
        let columns = (boxes.len() <= BVH_MIN_OBSTACLES).then(|| {
            let (inf, ninf) = (f64::INFINITY, f64::NEG_INFINITY);
            let mut c = Box::new([[inf; COLUMN], [inf; COLUMN], [ninf; COLUMN], [ninf; COLUMN]]);
            for (i, b) in boxes.iter().enumerate() {
                (c[0][i], c[1][i], c[2][i], c[3][i]) = (b.lo.x, b.lo.y, b.hi.x, b.hi.y);
            }
            c
        });
        let w = World {
            columns,
            tree: crate::collide::tree::StaticTree::new(boxes.clone(), BVH_MIN_OBSTACLES),
            boxes,
            obstacles,
            ..Default::default()
        };
        Ok(w)
    }

    /// The obstacles (shape, pose).
    pub fn obstacles(&self) -> impl Iterator<Item = (&Shape, &Pose)> {
        self.obstacles.iter().map(|(s, p)| (s, p))
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.obstacles.len()
    }

    /// Whether there are no obstacles.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }

    /// Whether `robot` with its body frame at `pose` touches no obstacle. Errors on a
    /// non-finite pose.
    pub fn is_free(&self, robot: &Robot, pose: &Pose) -> Result<bool> {
        if !pose.is_finite() {
            return Err(Error::invalid("robot pose", format!("{pose:?}"), "poses must be finite"));
        }
        Ok(self.is_free_finite(robot, pose))
    }

    /// [`World::is_free`] for a pose the caller has checked finite (a planner's state,
    /// checked once on its way in): no second check, no `Result`. A non-finite pose gets an
    /// unspecified answer, never a panic.
    #[inline]
    pub(crate) fn is_free_finite(&self, robot: &Robot, pose: &Pose) -> bool {
        let (mut nb, mut nn) = (0u64, 0u64);
        let mut free = true;
        for (shape, local) in &robot.parts {
            // Most robots are one part at the body frame's origin.
            let p = if *local == Pose::IDENTITY { *pose } else { pose.mul(local) };
            let bb = shape.aabb(&p);
            // The broad phase's overlapping obstacles, then the exact test; true on a collision.
            let hit = match &self.columns {
                Some(c) => {
                    let mut mask = overlap_mask(c, self.obstacles.len(), &bb);
                    nb += self.obstacles.len() as u64;
                    let mut hit = false;
                    while mask != 0 {
                        let i = mask.trailing_zeros() as usize;
                        mask &= mask - 1;
                        nn += 1;
                        let (os, op) = &self.obstacles[i];
                        if intersects_finite(shape, &p, os, op) {
                            hit = true;
                            break;
                        }
                    }
                    hit
                }
                // The closure never errs (both poses are finite), so neither does `any`.
                None => matches!(
                    self.tree.any(&bb, &mut nb, |i| {
                        nn += 1;
                        let (os, op) = &self.obstacles[i];
                        Ok(intersects_finite(shape, &p, os, op))
                    }),
                    Ok(true)
                ),
            };
            if hit {
                free = false;
                break;
            }
        }
        self.counters.add(nb, nn);
        free
    }

    /// The clearance of `robot` at `pose`: its distance to the nearest obstacle (0 when it
    /// touches or overlaps one), exact below `enough` and otherwise some value ≥ `enough`
    /// (`f64::INFINITY` for `enough` = ∞ and no obstacles). Obstacles whose box is at least
    /// the best distance so far (or `enough`) from the part's box are skipped: the box gap is
    /// a lower bound of the shapes' distance. Cost: a box gap per obstacle and part, a
    /// distance query for the near ones. Errors on a non-finite pose.
    ///
    /// A simple polygon's distance is to its outline: a robot wholly inside one has a
    /// positive distance, so a caller that certifies motions gates this by [`World::is_free`].
    pub fn clearance(&self, robot: &Robot, pose: &Pose, enough: f64) -> Result<f64> {
        if !pose.is_finite() {
            return Err(Error::invalid("robot pose", format!("{pose:?}"), "poses must be finite"));
        }
        let mut best = if enough.is_nan() { f64::INFINITY } else { enough };
        for (shape, local) in &robot.parts {
            let p = if *local == Pose::IDENTITY { *pose } else { pose.mul(local) };
            let bb = shape.aabb(&p);
            for (i, ob) in self.boxes.iter().enumerate() {
                let gap = (ob.lo - bb.hi).max(bb.lo - ob.hi).max(glam::DVec2::ZERO).length();
                if gap >= best {
                    continue;
                }
                let (os, op) = &self.obstacles[i];
                best = best.min(distance(shape, &p, os, op)?);
                if best <= 0.0 {
                    return Ok(0.0);
                }
            }
        }
        Ok(best)
    }

    /// Whether the clearance of `robot` at `pose` is at least `d`: [`World::clearance`]
    /// stopping as soon as that is known either way.
    pub fn clearance_at_least(&self, robot: &Robot, pose: &Pose, d: f64) -> Result<bool> {
        Ok(self.clearance(robot, pose, d)? >= d)
    }

    /// (box tests, narrow-phase tests) made so far.
    pub fn counters(&self) -> (u64, u64) {
        self.counters.get()
    }
}
