//! A planar world of static obstacles and a robot made of planar shapes on its body frame:
//! `is_free(pose)` for rigid bodies in SE(2), the call a planner makes per state.
//!
//! Broad phase: each part's world box against the obstacles' precomputed boxes — a linear
//! scan up to [`BVH_MIN_OBSTACLES`], above that a static box tree built once (median split
//! on the widest axis of the centres, leaves of up to 4), O(log n + hits) per part. Narrow
//! phase: [`intersects`] on the overlapping pairs, stopping at the first collision.
//! Counters of box tests and narrow-phase tests explain a planner's time.

use super::{intersects, Aabb, Pose, Shape};
use crate::{Error, Result};
use std::sync::atomic::{AtomicU64, Ordering};

/// Worlds with more obstacles than this get a box tree.
pub const BVH_MIN_OBSTACLES: usize = 12;

impl crate::collide::tree::TreeBox for Aabb {
    const AXES: usize = 2;
    fn union(&self, o: &Self) -> Self {
        Aabb { lo: self.lo.min(o.lo), hi: self.hi.max(o.hi) }
    }
    fn overlaps(&self, o: &Self) -> bool {
        Aabb::overlaps(self, o)
    }
    fn centre(&self, axis: usize) -> f64 {
        0.5 * (self.lo[axis] + self.hi[axis])
    }
}

/// Static planar obstacles, each a shape at a pose.
#[derive(Debug, Default)]
pub struct World {
    obstacles: Vec<(Shape, Pose)>,
    tree: crate::collide::tree::StaticTree<Aabb>,
    box_tests: AtomicU64,
    narrow_tests: AtomicU64,
}

/// A planar robot: shapes attached to its body frame.
#[derive(Debug, Clone, Default)]
pub struct Robot {
    /// Each part and its pose in the body frame.
    pub parts: Vec<(Shape, Pose)>,
}

impl World {
    /// A world of `obstacles` (shape, pose); errors on a non-finite pose, naming the obstacle.
    pub fn new(obstacles: Vec<(Shape, Pose)>) -> Result<Self> {
        for (i, (_, p)) in obstacles.iter().enumerate() {
            p.check(&format!("obstacle {i} pose"))?;
        }
        let boxes: Vec<Aabb> = obstacles.iter().map(|(s, p)| s.aabb(p)).collect();
        let w = World {
            tree: crate::collide::tree::StaticTree::new(boxes, BVH_MIN_OBSTACLES),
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
        let (mut nb, mut nn) = (0u64, 0u64);
        let mut free = true;
        for (shape, local) in &robot.parts {
            let p = pose.mul(local);
            let bb = shape.aabb(&p);
            // The broad phase's overlapping obstacles, then the exact test; true on a collision.
            let hit = self.tree.any(&bb, &mut nb, |i| {
                nn += 1;
                let (os, op) = &self.obstacles[i];
                intersects(shape, &p, os, op)
            })?;
            if hit {
                free = false;
                break;
            }
        }
        self.box_tests.store(self.box_tests.load(Ordering::Relaxed) + nb, Ordering::Relaxed);
        self.narrow_tests.store(self.narrow_tests.load(Ordering::Relaxed) + nn, Ordering::Relaxed);
        Ok(free)
    }

    /// (box tests, narrow-phase tests) made so far.
    pub fn counters(&self) -> (u64, u64) {
        (self.box_tests.load(Ordering::Relaxed), self.narrow_tests.load(Ordering::Relaxed))
    }
}
