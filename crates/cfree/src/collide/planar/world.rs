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
use glam::DVec2;
use std::sync::atomic::{AtomicU64, Ordering};

/// Worlds with more obstacles than this get a box tree.
pub const BVH_MIN_OBSTACLES: usize = 12;

#[derive(Debug, Clone)]
struct Node {
    bb: Aabb,
    /// Leaf: (start, len) into `order`; inner: (left, right) node ids.
    a: u32,
    b: u32,
    leaf: bool,
}

fn union(a: &Aabb, b: &Aabb) -> Aabb {
    Aabb { lo: a.lo.min(b.lo), hi: a.hi.max(b.hi) }
}

fn build(nodes: &mut Vec<Node>, order: &mut [u32], base: u32, boxes: &[Aabb]) -> u32 {
    let bb = order.iter().map(|&i| boxes[i as usize]).reduce(|a, b| union(&a, &b)).expect("non-empty");
    let id = nodes.len() as u32;
    if order.len() <= 4 {
        nodes.push(Node { bb, a: base, b: order.len() as u32, leaf: true });
        return id;
    }
    let c = |i: u32| (boxes[i as usize].lo + boxes[i as usize].hi) * 0.5;
    let (mut lo, mut hi) = (DVec2::INFINITY, DVec2::NEG_INFINITY);
    for &i in order.iter() {
        lo = lo.min(c(i));
        hi = hi.max(c(i));
    }
    let ext = hi - lo;
    let axis = usize::from(ext.y > ext.x);
    let mid = order.len() / 2;
    order.select_nth_unstable_by(mid, |&x, &y| c(x)[axis].total_cmp(&c(y)[axis]).then(x.cmp(&y)));
    nodes.push(Node { bb, a: 0, b: 0, leaf: false });
    let (l, r) = order.split_at_mut(mid);
    let left = build(nodes, l, base, boxes);
    let right = build(nodes, r, base + mid as u32, boxes);
    nodes[id as usize].a = left;
    nodes[id as usize].b = right;
    id
}

/// Static planar obstacles, each a shape at a pose.
#[derive(Debug, Default)]
pub struct World {
    obstacles: Vec<(Shape, Pose, Aabb)>,
    tree: Vec<Node>,
    order: Vec<u32>,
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
        let mut out = Vec::with_capacity(obstacles.len());
        for (i, (s, p)) in obstacles.into_iter().enumerate() {
            p.check(&format!("obstacle {i} pose"))?;
            let bb = s.aabb(&p);
            out.push((s, p, bb));
        }
        let mut w = World { obstacles: out, ..Default::default() };
        if w.obstacles.len() > BVH_MIN_OBSTACLES {
            let boxes: Vec<Aabb> = w.obstacles.iter().map(|o| o.2).collect();
            let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
            let mut nodes = vec![];
            build(&mut nodes, &mut order, 0, &boxes);
            w.tree = nodes;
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

    /// Whether `robot` with its body frame at `pose` touches no obstacle. Errors on a
    /// non-finite pose.
    pub fn is_free(&self, robot: &Robot, pose: &Pose) -> Result<bool> {
        if !pose.is_finite() {
            return Err(Error::invalid("robot pose", format!("{pose:?}"), "poses must be finite"));
        }
        let (mut nb, mut nn) = (0u64, 0u64);
        let mut free = true;
        'parts: for (shape, local) in &robot.parts {
            let p = pose.mul(local);
            let bb = shape.aabb(&p);
            let mut hits = |i: usize, nb: &mut u64| -> Result<bool> {
                let (os, op, ob) = &self.obstacles[i];
                *nb += 1;
                if !bb.overlaps(ob) {
                    return Ok(false);
                }
                nn += 1;
                intersects(shape, &p, os, op)
            };
            if self.tree.is_empty() {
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
                let node = &self.tree[stack[top] as usize];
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
                    stack[top] = node.a;
                    stack[top + 1] = node.b;
                    top += 2;
                }
            }
        }
        // A load and a store, not a locked add: the counters are exact from one thread and
        // may miss counts under concurrent checks (a locked add cost a quarter of a check).
        self.box_tests.store(self.box_tests.load(Ordering::Relaxed) + nb, Ordering::Relaxed);
        self.narrow_tests.store(self.narrow_tests.load(Ordering::Relaxed) + nn, Ordering::Relaxed);
        Ok(free)
    }

    /// (box tests, narrow-phase tests) made so far.
    pub fn counters(&self) -> (u64, u64) {
        (self.box_tests.load(Ordering::Relaxed), self.narrow_tests.load(Ordering::Relaxed))
    }
}
