//! A static tree over axis-aligned boxes in 2D or 3D, the broad phase of both worlds: built
//! once top-down (median split on the widest axis of the box centres, leaves of up to 4),
//! queried with a box for every stored box it overlaps, O(log n + hits).

use crate::Result;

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

/// The tree: nodes and the stored boxes' ids in leaf order.
#[derive(Debug, Clone)]
pub(crate) struct StaticTree<B> {
    nodes: Vec<Node<B>>,
    order: Vec<u32>,
}

impl<B> Default for StaticTree<B> {
    fn default() -> Self {
        StaticTree { nodes: vec![], order: vec![] }
    }
}

impl<B: TreeBox> StaticTree<B> {
    /// A tree over `boxes` (empty when there are none).
    pub(crate) fn new(boxes: &[B]) -> Self {
        let mut t = StaticTree { nodes: vec![], order: (0..boxes.len() as u32).collect() };
        if !boxes.is_empty() {
            let mut order = std::mem::take(&mut t.order);
            t.build(&mut order, 0, boxes);
            t.order = order;
        }
        t
    }

    /// Whether the tree holds nothing.
    pub(crate) fn is_empty(&self) -> bool {
        self.nodes.is_empty()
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

    /// Calls `hit(i)` for each stored box `i` in a leaf whose box overlaps `bb` until it
    /// returns true; Ok(true) if one did. `visits` counts the nodes tested.
    pub(crate) fn any(
        &self,
        bb: &B,
        visits: &mut u64,
        mut hit: impl FnMut(usize) -> Result<bool>,
    ) -> Result<bool> {
        if self.nodes.is_empty() {
            return Ok(false);
        }
        // Depth ≤ log2(n / 4) + 1 < 64 for any n that fits in memory.
        let mut stack = [0u32; 64];
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            *visits += 1;
            if !bb.overlaps(&node.bb) {
                continue;
            }
            if node.leaf {
                for &i in &self.order[node.a as usize..(node.a + node.b) as usize] {
                    if hit(i as usize)? {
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
