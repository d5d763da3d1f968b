//! The broad phase of both worlds: static axis-aligned boxes in 2D or 3D, scanned linearly
//! when there are few, else held in a tree built once top-down (median split on the widest
//! axis of the box centres, leaves of up to 4); a query visits every stored box that
//! overlaps the query box, O(n) or O(log n + hits). Also shared by the two worlds: the
//! [`TreeBox`] impl of their box types ([`tree_box!`]) and their test [`Counters`].

use crate::Result;
use std::sync::atomic::{AtomicU64, Ordering};

/// A world's counters of box tests (tree nodes included) and narrow-phase tests, added
/// once per query with a relaxed load and store rather than an atomic add (cheaper;
/// concurrent queries on one world may lose counts, never change answers).
#[derive(Debug, Default)]
pub(crate) struct Counters {
    boxes: AtomicU64,
    narrow: AtomicU64,
}

impl Counters {
    /// Adds one query's `boxes` and `narrow` tests.
    #[inline]
    pub(crate) fn add(&self, boxes: u64, narrow: u64) {
        self.boxes.store(self.boxes.load(Ordering::Relaxed) + boxes, Ordering::Relaxed);
        self.narrow.store(self.narrow.load(Ordering::Relaxed) + narrow, Ordering::Relaxed);
    }

    /// (box tests, narrow-phase tests) so far.
    pub(crate) fn get(&self) -> (u64, u64) {
        (self.boxes.load(Ordering::Relaxed), self.narrow.load(Ordering::Relaxed))
    }
}

/// [`TreeBox`] for a box type with `lo` / `hi` corners of `$axes` coordinates (glam
/// vectors: `min`, `max`, indexing) and an inherent `overlaps`.
macro_rules! tree_box {
    ($Box:ty, $axes:literal) => {
        impl $crate::collide::tree::TreeBox for $Box {
            const AXES: usize = $axes;
            fn union(&self, o: &Self) -> Self {
                Self { lo: self.lo.min(o.lo), hi: self.hi.max(o.hi) }
            }
            fn overlaps(&self, o: &Self) -> bool {
                <$Box>::overlaps(self, o)
            }
            fn centre(&self, axis: usize) -> f64 {
                0.5 * (self.lo[axis] + self.hi[axis])
            }
        }
    };
}
pub(crate) use tree_box;

/// An axis-aligned box the tree can hold.
pub(crate) trait TreeBox: Copy {
    /// The smallest box holding both.
    fn union(&self, o: &Self) -> Self;
    /// Whether the boxes overlap (touching counts).
    fn overlaps(&self, o: &Self) -> bool;
    /// The centre's coordinate along `axis`.
    fn centre(&self, axis: usize) -> f64;
    /// Number of axes.
    const AXES: usize;
}

#[derive(Debug, Clone)]
struct Node<B> {
    bb: B,
    /// Leaf: (start, len) into `order`; inner: (left, right) node ids.
    a: u32,
    b: u32,
    leaf: bool,
}

/// The stored boxes, and the tree's nodes and box ids in leaf order (no nodes: a linear
/// scan).
#[derive(Debug, Clone)]
pub(crate) struct StaticTree<B> {
    boxes: Vec<B>,
    nodes: Vec<Node<B>>,
    order: Vec<u32>,
}

impl<B> Default for StaticTree<B> {
    fn default() -> Self {
        StaticTree { boxes: vec![], nodes: vec![], order: vec![] }
    }
}

impl<B: TreeBox> StaticTree<B> {
    /// The broad phase over `boxes`: a linear scan up to `linear_up_to` of them, a tree above.
    pub(crate) fn new(boxes: Vec<B>, linear_up_to: usize) -> Self {
        let mut t = StaticTree { boxes: vec![], nodes: vec![], order: vec![] };
        if boxes.len() > linear_up_to {
            let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
            t.build(&mut order, 0, &boxes);
            t.order = order;
        }
        t.boxes = boxes;
        t
    }

    fn build(&mut self, order: &mut [u32], base: u32, boxes: &[B]) -> u32 {
        let bb = order.iter().map(|&i| boxes[i as usize]).reduce(|a, b| a.union(&b)).expect("non-empty");
        let id = self.nodes.len() as u32;
        if order.len() <= 4 {
            self.nodes.push(Node { bb, a: base, b: order.len() as u32, leaf: true });
            return id;
        }
        let c = |i: u32, axis: usize| boxes[i as usize].centre(axis);
        let spread = |axis: usize| {
            let (lo, hi) = order.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &i| {
                (lo.min(c(i, axis)), hi.max(c(i, axis)))
            });
            hi - lo
        };
        let axis = (1..B::AXES).fold(0, |best, k| if spread(k) > spread(best) { k } else { best });
        let mid = order.len() / 2;
        order.select_nth_unstable_by(mid, |&x, &y| c(x, axis).total_cmp(&c(y, axis)).then(x.cmp(&y)));
        self.nodes.push(Node { bb, a: 0, b: 0, leaf: false });
        let (l, r) = order.split_at_mut(mid);
        let left = self.build(l, base, boxes);
        let right = self.build(r, base + mid as u32, boxes);
        self.nodes[id as usize].a = left;
        self.nodes[id as usize].b = right;
        id
    }

    /// Calls `hit(i)` for each stored box `i` that overlaps `bb` until it returns true;
    /// Ok(true) if one did. `box_tests` counts the boxes and tree nodes tested.
    pub(crate) fn any(
        &self,
        bb: &B,
        box_tests: &mut u64,
        mut hit: impl FnMut(usize) -> Result<bool>,
    ) -> Result<bool> {
        let mut leaf = |i: usize, box_tests: &mut u64| -> Result<bool> {
            *box_tests += 1;
            Ok(bb.overlaps(&self.boxes[i]) && hit(i)?)
        };
        if self.nodes.is_empty() {
            for i in 0..self.boxes.len() {
                if leaf(i, box_tests)? {
                    return Ok(true);
                }
            }
            return Ok(false);
        }
        // Depth ≤ log2(n / 4) + 1 < 64 for any n that fits in memory.
        let mut stack = [0u32; 64];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            *box_tests += 1;
            if !bb.overlaps(&node.bb) {
                continue;
            }
            if node.leaf {
                for &i in &self.order[node.a as usize..(node.a + node.b) as usize] {
                    if leaf(i as usize, box_tests)? {
                        return Ok(true);
                    }
                }
            } else {
                stack[top] = node.a;
                stack[top + 1] = node.b;
                top += 2;
            }
        }
        Ok(false)
    }
}
