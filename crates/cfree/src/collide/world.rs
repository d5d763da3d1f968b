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
use std::sync::atomic::{AtomicU64, Ordering};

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

/// A node of the static obstacle tree: its box, and either children or a range of
/// `order` (the obstacles it holds).
#[derive(Debug, Clone)]
struct BvhNode {
    bb: Aabb,
    /// Leaf: (start, len) into `order`; inner: (left, right) node ids, len = 0 marks inner.
    a: u32,
    b: u32,
    leaf: bool,
}

fn union(a: &Aabb, b: &Aabb) -> Aabb {
    Aabb { lo: a.lo.min(b.lo), hi: a.hi.max(b.hi) }
}

fn build(nodes: &mut Vec<BvhNode>, order: &mut [u32], base: u32, boxes: &[Aabb]) -> u32 {
    let bb = order.iter().map(|&i| boxes[i as usize]).reduce(|a, b| union(&a, &b)).expect("non-empty");
    let id = nodes.len() as u32;
    if order.len() <= 4 {
        nodes.push(BvhNode { bb, a: base, b: order.len() as u32, leaf: true });
        return id;
    }
    let c = |i: u32| (boxes[i as usize].lo + boxes[i as usize].hi) * 0.5;
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for &i in order.iter() {
        lo = lo.min(c(i));
        hi = hi.max(c(i));
    }
    let ext = hi - lo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&x, &y| c(x)[axis].total_cmp(&c(y)[axis]).then(x.cmp(&y)));
    nodes.push(BvhNode { bb, a: 0, b: 0, leaf: false });
    let (l, r) = order.split_at_mut(mid);
    let left = build(nodes, l, base, boxes);
    let right = build(nodes, r, base + mid as u32, boxes);
    nodes[id as usize].a = left;
    nodes[id as usize].b = right;
    id
}

/// Static obstacles, each a shape at a pose.
#[derive(Debug, Default)]
pub struct World {
    obstacles: Vec<(Shape, Pose, Aabb)>,
    bvh: Vec<BvhNode>,
    order: Vec<u32>,
    aabb_tests: AtomicU64,
    narrow_tests: AtomicU64,
}

/// A robot: shapes attached to its body frame.
#[derive(Debug, Clone, Default)]
pub struct Robot {
    /// Each part and its pose in the body frame.
    pub parts: Vec<(Shape, Pose)>,
}

impl World {
    /// A world of `obstacles` (shape, pose); errors on a non-finite pose.
    pub fn new(obstacles: Vec<(Shape, Pose)>) -> Result<Self> {
        let mut out = Vec::with_capacity(obstacles.len());
        for (i, (s, p)) in obstacles.into_iter().enumerate() {
            if !p.is_finite() {
                return Err(Error::invalid(
                    format!("obstacle {i} pose"),
                    format!("{p:?}"),
                    "poses must be finite",
                ));
            }
            let bb = aabb(&s, &p);
            out.push((s, p, bb));
        }
        let mut w = World { obstacles: out, ..Default::default() };
        if w.obstacles.len() > BVH_MIN_OBSTACLES {
            let boxes: Vec<Aabb> = w.obstacles.iter().map(|o| o.2).collect();
            let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
            let mut nodes = vec![];
            build(&mut nodes, &mut order, 0, &boxes);
            w.bvh = nodes;
            w.order = order;
        }
        Ok(w)
    }

    /// The obstacles (shape, pose).
    pub fn obstacles(&self) -> impl Iterator<Item = (&Shape, &Pose)> {
        self.obstacles.iter().map(|(s, p, _)| (s, p))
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
        'parts: for (shape, local) in &robot.parts {
            let p = pose.mul(local);
            let bb = aabb(shape, &p);
            // One obstacle: its AABB, then the exact test; true on a collision.
            let mut hits = |i: usize, nb: &mut u64| -> Result<bool> {
                let (os, op, ob) = &self.obstacles[i];
                *nb += 1;
                if !bb.overlaps(ob) {
                    return Ok(false);
                }
                nn += 1;
                intersects(shape, &p, os, op)
            };
            if self.bvh.is_empty() {
                for i in 0..self.obstacles.len() {
                    if hits(i, &mut nb)? {
                        free = false;
                        break 'parts;
                    }
                }
                continue;
            }
            let mut stack = [0u32; 64];
            let mut top = 1usize;
            while top > 0 {
                top -= 1;
                let node = &self.bvh[stack[top] as usize];
                nb += 1;
                if !bb.overlaps(&node.bb) {
                    continue;
                }
                if node.leaf {
                    for &i in &self.order[node.a as usize..(node.a + node.b) as usize] {
                        if hits(i as usize, &mut nb)? {
                            free = false;
                            break 'parts;
                        }
                    }
                } else {
                    // Depth ≤ log2(n / 4) + 1 < 64 for any n that fits in memory.
                    stack[top] = node.a;
                    stack[top + 1] = node.b;
                    top += 2;
                }
            }
        }
        // A load and a store, not a locked add: the counters are exact from one thread and
        // may miss counts under concurrent checks (a locked add cost a quarter of a check).
        self.aabb_tests.store(self.aabb_tests.load(Ordering::Relaxed) + nb, Ordering::Relaxed);
        self.narrow_tests.store(self.narrow_tests.load(Ordering::Relaxed) + nn, Ordering::Relaxed);
        Ok(free)
    }

    /// (AABB tests, narrow-phase tests) made so far.
    pub fn counters(&self) -> (u64, u64) {
        (self.aabb_tests.load(Ordering::Relaxed), self.narrow_tests.load(Ordering::Relaxed))
    }
}
