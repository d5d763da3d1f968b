//! A world of static obstacles and a robot made of primitives on its body frame: the one
//! call planners make, `is_free(pose)`, for rigid bodies in SE(2) and SE(3).
//!
//! Broad phase: each part's world-space AABB against the obstacles' precomputed AABBs — a
//! linear scan up to [`BVH_MIN_OBSTACLES`] obstacles, above that a static AABB tree built
//! once (top-down, median split on the widest axis of the centroids, leaves of up to 4),
//! O(log n + hits) per part. Narrow phase: the exact pair test of [`super::intersects`] for
//! the overlapping pairs only, stopping at the first collision. Counters of AABB tests
//! (tree nodes included) and narrow-phase tests explain a planner's time.

use super::{intersects, Pose, Shape};
use crate::{Error, Result};
use glam::DVec3;

/// An axis-aligned box `[lo, hi]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub lo: DVec3,
    /// Upper corner.
    pub hi: DVec3,
}

impl Aabb {
    /// Whether two boxes overlap (touching counts).
    #[inline]
    pub fn overlaps(&self, o: &Aabb) -> bool {
        self.lo.cmple(o.hi).all() && o.lo.cmple(self.hi).all()
    }
}

/// The world-space AABB of a shape at a pose.
pub fn aabb(shape: &Shape, pose: &Pose) -> Aabb {
    let c = pose.translation;
    match *shape {
        Shape::Sphere { radius } => Aabb { lo: c - radius, hi: c + radius },
        Shape::Capsule { half_height, radius } => {
            let a = pose.transform_point(DVec3::new(0.0, 0.0, -half_height));
            let b = pose.transform_point(DVec3::new(0.0, 0.0, half_height));
            Aabb { lo: a.min(b) - radius, hi: a.max(b) + radius }
        }
        Shape::Cylinder { half_height, radius } => {
            // Along each world axis: the axis segment's extent plus the disc's, r·√(1 − a_i²).
            let a = pose.rotation * DVec3::Z;
            let ext = DVec3::new(
                half_height * a.x.abs() + radius * (1.0 - a.x * a.x).max(0.0).sqrt(),
                half_height * a.y.abs() + radius * (1.0 - a.y * a.y).max(0.0).sqrt(),
                half_height * a.z.abs() + radius * (1.0 - a.z * a.z).max(0.0).sqrt(),
            );
            Aabb { lo: c - ext, hi: c + ext }
        }
        Shape::Mesh(ref m) => {
            let (lo, hi) = m.bounds();
            let (lo, hi) = super::mesh::moved_box(pose, &glam::DMat3::from_quat(pose.rotation), lo, hi);
            Aabb { lo, hi }
        }
        Shape::ConvexHull(ref h) => {
            let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            for &p in h.points() {
                let w = pose.transform_point(p);
                lo = lo.min(w);
                hi = hi.max(w);
            }
            Aabb { lo, hi }
        }
        Shape::Cuboid { half_extents } => {
            let m = glam::DMat3::from_quat(pose.rotation);
            let e = DVec3::from_array(half_extents);
            let ext = DVec3::new(m.row(0).abs().dot(e), m.row(1).abs().dot(e), m.row(2).abs().dot(e));
            Aabb { lo: c - ext, hi: c + ext }
        }
    }
}

/// Worlds with more obstacles than this get an AABB tree.
pub const BVH_MIN_OBSTACLES: usize = 12;

super::tree::tree_box!(Aabb, 3);

/// Static obstacles, each a shape at a pose.
#[derive(Debug, Default)]
pub struct World {
    obstacles: Vec<(Shape, Pose)>,
    bvh: super::tree::StaticTree<Aabb>,
    /// The obstacles' boxes, for the clearance query's early exits.
    boxes: Vec<Aabb>,
    counters: super::tree::Counters,
}

/// A robot: shapes attached to its body frame.
#[derive(Debug, Clone, Default)]
pub struct Robot {
    /// Each part and its pose in the body frame.
    pub parts: Vec<(Shape, Pose)>,
}

impl Robot {
    /// An upper bound on the distance from the body frame's origin to any point of the robot
    /// (the farthest corner of each part's box in the body frame).
    pub fn radius(&self) -> f64 {
        self.parts
            .iter()
            .map(|(s, p)| {
                let b = aabb(s, p);
                b.lo.abs().max(b.hi.abs()).length()
            })
            .fold(0.0, f64::max)
    }
}

impl World {
    /// A world of `obstacles` (shape, pose); errors on a non-finite pose.
    pub fn new(obstacles: Vec<(Shape, Pose)>) -> Result<Self> {
        for (i, (_, p)) in obstacles.iter().enumerate() {
            if !p.is_finite() {
                return Err(Error::invalid(
                    format!("obstacle {i} pose"),
                    format!("{p:?}"),
                    "poses must be finite",
                ));
            }
        }
        let boxes: Vec<Aabb> = obstacles.iter().map(|(s, p)| aabb(s, p)).collect();
        let w = World {
            bvh: super::tree::StaticTree::new(boxes.clone(), BVH_MIN_OBSTACLES),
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

    /// Whether `robot` with its body frame at `pose` touches no obstacle.
    pub fn is_free(&self, robot: &Robot, pose: &Pose) -> Result<bool> {
        if !pose.is_finite() {
            return Err(Error::invalid("robot pose", format!("{pose:?}"), "poses must be finite"));
        }
        let (mut nb, mut nn) = (0u64, 0u64);
        let mut free = true;
        for (shape, local) in &robot.parts {
            let p = pose.mul(local);
            let bb = aabb(shape, &p);
            // The broad phase's overlapping obstacles, then the exact test; true on a collision.
            let hit = self.bvh.any(&bb, &mut nb, |i| {
                nn += 1;
                let (os, op) = &self.obstacles[i];
                intersects(shape, &p, os, op)
            })?;
            if hit {
                free = false;
                break;
            }
        }
        self.counters.add(nb, nn);
        Ok(free)
    }

    /// The clearance of `robot` at `pose`: its distance to the nearest obstacle (0 when it
    /// touches or overlaps one), exact below `enough` and otherwise some value ≥ `enough`.
    /// Obstacles whose box is at least the best distance so far (or `enough`) from the
    /// part's box are skipped (the box gap is a lower bound of the distance), and the near
    /// ones are asked [`super::distance_below`] the best so far, so a mesh pair stops
    /// descending at that bound. Cost: a box gap per obstacle and part, a bounded distance
    /// query for the near ones.
    ///
    /// In collision the answer is 0: crossing surfaces, and a shape inside a solid mesh.
    /// Detection's touching tolerance (1e-12 · size) is not a distance's: a pair that
    /// [`World::is_free`] calls touching may have a distance of that order.
    pub fn clearance(&self, robot: &Robot, pose: &Pose, enough: f64) -> Result<f64> {
        if !pose.is_finite() {
            return Err(Error::invalid("robot pose", format!("{pose:?}"), "poses must be finite"));
        }
        let mut best = if enough.is_nan() { f64::INFINITY } else { enough };
        for (shape, local) in &robot.parts {
            let p = pose.mul(local);
            let bb = aabb(shape, &p);
            for (i, ob) in self.boxes.iter().enumerate() {
                let gap = (ob.lo - bb.hi).max(bb.lo - ob.hi).max(DVec3::ZERO).length();
                if gap >= best {
                    continue;
                }
                let (os, op) = &self.obstacles[i];
                best = best.min(super::distance_below(shape, &p, os, op, best)?);
                if best <= 0.0 {
                    return Ok(0.0);
                }
            }
        }
        Ok(best)
    }

    /// Whether the clearance of `robot` at `pose` is at least `d` ([`World::clearance`]
    /// stopping as soon as that is known).
    pub fn clearance_at_least(&self, robot: &Robot, pose: &Pose, d: f64) -> Result<bool> {
        Ok(self.clearance(robot, pose, d)? >= d)
    }

    /// (AABB tests, narrow-phase tests) made so far.
    pub fn counters(&self) -> (u64, u64) {
        self.counters.get()
    }
}
