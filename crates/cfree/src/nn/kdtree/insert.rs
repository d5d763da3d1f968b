//! Insertion and removal: a point walks down by the split values widening the boxes on its
//! path (O(d log n)) and joins its leaf, which splits at its median when it overflows (the
//! lower half stays in place, so a split takes room for one new leaf); the lowest subtree on
//! the path that is too tall for its size is rebuilt, as in a scapegoat tree (Galperin &
//! Rivest; α = 0.7), so depth stays O(log n) and the work O(log n) a point, amortised.
//! Removal takes a point out of its leaf in O(leaf size).

use super::node::{Node, NONE};
use super::KdTree;
use crate::space::Metric;

impl<M: Metric> KdTree<M> {
    /// Stores `q` under a new id, with its canonical coordinates.
    pub(super) fn push(&mut self, q: &[f64]) -> usize {
        let id = self.store.push(q);
        let d = self.dim();
        self.canon.resize(self.store.coords.len(), 0.0);
        let (store, canon) = (&self.store, &mut self.canon);
        let (q, c) = (store.get(id), &mut canon[id * d..(id + 1) * d]);
        self.bounder.canonical(q, c);
        self.leaf_of.resize(self.store.alive.len(), NONE);
        id
    }

    /// Stores the rows of `points` (checked) under new ids, with their canonical coordinates,
    /// in one pass each (no reallocation per point); returns the first id.
    pub(super) fn push_many(&mut self, points: &[f64]) -> usize {
        let d = self.dim();
        let first = self.store.alive.len();
        let n = points.len() / d;
        self.store.coords.extend_from_slice(points);
        self.store.alive.resize(first + n, true);
        self.store.live += n;
        if self.bounder.is_euclidean() {
            // Canonical coordinates are the points as given.
            self.canon.extend_from_slice(points);
        } else {
            self.canon.resize(self.store.coords.len(), 0.0);
            let canon = &mut self.canon[first * d..];
            for (q, c) in points.chunks_exact(d).zip(canon.chunks_exact_mut(d)) {
                self.bounder.canonical(q, c);
            }
        }
        self.leaf_of.resize(first + n, NONE);
        first
    }

    /// Inserts stored point `id` into the tree.
    pub(super) fn insert(&mut self, id: usize) {
        let d = self.dim();
        let c = std::mem::take(&mut self.canon);
        let ci = &c[id * d..(id + 1) * d];
        if self.root == NONE {
            let (start, cap) = self.alloc(0);
            self.root = self.new_node(Node::Leaf { start, len: 0, cap, no_split_below: 0 }, ci, ci);
        }
        let mut n = self.root;
        let mut path = std::mem::take(&mut self.path);
        path.clear();
        loop {
            self.widen(n, ci);
            path.push(n);
            match &self.nodes[n as usize] {
                Node::Inner { axis, split, left, right } => {
                    n = if ci[*axis as usize] < *split { *left } else { *right };
                }
                Node::Leaf { .. } => break,
            }
        }
        self.canon = c;
        let Node::Leaf { start, len, cap, no_split_below } = self.nodes[n as usize] else { unreachable!() };
        let (start, cap) = if len < cap {
            (start, cap)
        } else {
            // Full (a leaf that cannot split yet): move it to twice the room.
            let (s2, c2) = self.alloc(2 * cap as usize);
            let (s, l, c) = (start as usize, len as usize, cap as usize);
            self.leaf_ids.copy_within(s..s + l, s2 as usize);
            let d = self.pts_dim;
            for k in 0..d {
                let from = s * d + k * c;
                self.leaf_pts.copy_within(from..from + l, s2 as usize * d + k * c2 as usize);
            }
            (s2, c2)
        };
        self.put(start, cap, len as usize, id as u32);
        self.nodes[n as usize] = Node::Leaf { start, len: len + 1, cap, no_split_below };
        self.leaf_of[id] = n;
        if len as usize + 1 > self.leaf_size && len + 1 >= no_split_below {
            self.split_leaf(n);
        }
        self.rebalance(&path);
        self.path = path;
    }

    /// Whether a subtree of `size` points is too tall at `height` (α = 0.7 weight balance,
    /// two levels of slack so that ordinary incremental trees never trigger it).
    pub(super) fn too_tall(&self, height: usize, size: u32) -> bool {
        // The bound is at least log2⌊size / leaf⌋ + 2: below that, no logarithm is needed.
        if height <= (size as usize / self.leaf_size).max(1).ilog2() as usize + 2 {
            return false;
        }
        const LOG2_INV_ALPHA: f64 = 0.514_573_172_829_758; // log2(1 / 0.7)
        let leaves = (size as f64 / self.leaf_size as f64).max(1.0);
        height as f64 > leaves.log2() / LOG2_INV_ALPHA + 2.0
    }

    /// After an insertion along `path` (root first, the leaf last): rebuilds the lowest
    /// subtree on it that is too tall for its size, if the leaf is too deep for the tree.
    /// Sizes are counted only then, from the leaf up (each ancestor's is its child's plus
    /// its other child's, counted leaf by leaf), so an insertion writes nothing on its way
    /// down, and the count costs no more than the rebuild it leads to (O(size / leaf)).
    pub(super) fn rebalance(&mut self, path: &[u32]) {
        let depth = path.len() - 1;
        if self.leaf_size == usize::MAX || !self.too_tall(depth, self.store.live as u32) {
            return;
        }
        let mut size = self.count(path[depth]);
        for i in (0..depth).rev() {
            let Node::Inner { left, right, .. } = self.nodes[path[i] as usize] else { unreachable!() };
            size += self.count(if left == path[i + 1] { right } else { left });
            if self.too_tall(depth - i, size) {
                self.rebuild_subtree(path[i]);
                return;
            }
        }
    }

    /// Points under node `n`.
    fn count(&self, n: u32) -> u32 {
        let (mut stack, mut size) = (vec![n], 0);
        while let Some(m) = stack.pop() {
            match self.nodes[m as usize] {
                Node::Inner { left, right, .. } => stack.extend([left, right]),
                Node::Leaf { len, .. } => size += len,
            }
        }
        size
    }

    /// Rebuilds the subtree at node `n` in place from the points in its leaves.
    pub(super) fn rebuild_subtree(&mut self, n: u32) {
        let mut ids = vec![];
        let mut stack = vec![n];
        let mut old = 0;
        while let Some(m) = stack.pop() {
            old += 1;
            match self.nodes[m as usize] {
                Node::Inner { left, right, .. } => stack.extend([left, right]),
                Node::Leaf { start, len, cap, .. } => ids.extend_from_slice(self.leaf(start, len, cap).0),
            }
        }
        let new = self.build(&mut ids);
        // The new root's contents move into slot n (its parent points there).
        self.nodes[n as usize] = self.nodes[new as usize].clone();
        let d = self.box_dim;
        self.boxes.copy_within(new as usize * 2 * d..(new as usize + 1) * 2 * d, n as usize * 2 * d);
        if let Node::Leaf { .. } = self.nodes[n as usize] {
            for &i in &ids {
                self.leaf_of[i as usize] = n;
            }
        }
        self.garbage += old;
    }

    /// Splits an overflowing leaf at the median of its widest coordinate.
    pub(super) fn split_leaf(&mut self, n: u32) {
        let Node::Leaf { start, len, cap, .. } = self.nodes[n as usize] else { return };
        let mut ids = self.leaf(start, len, cap).0.to_vec();
        let (lo, hi) = self.bbox(&ids);
        let Some(axis) = self.split_axis(&lo, &hi) else {
            if let Node::Leaf { no_split_below, len, .. } = &mut self.nodes[n as usize] {
                *no_split_below = 2 * *len;
            }
            return;
        };
        let before = self.version;
        let split = self.median_split(&mut ids, axis);
        let mid = ids.len() / 2;
        let (l, r) = ids.split_at_mut(mid);
        // The lower half (a leaf: it holds at most half the leaf size) stays in the old
        // leaf's slots, so a split takes new room for one leaf, not two.
        let left = if l.len() <= self.leaf_size {
            let (lo, hi) = self.bbox(l);
            self.new_leaf(l, start, cap, &lo, &hi)
        } else {
            self.build(l)
        };
        let right = self.build(r);
        self.nodes[n as usize] = Node::Inner { axis: axis as u32, split, left, right };
        self.sweep.split(&self.nodes, &self.boxes, n, left, right, before, self.version);
    }

    /// Takes stored point `id` (removed from the store already) out of its leaf.
    pub(super) fn take_out(&mut self, id: usize) {
        let d = self.pts_dim;
        let n = self.leaf_of[id];
        if let Node::Leaf { start, len, cap, .. } = &mut self.nodes[n as usize] {
            let (s, l, c) = (*start as usize, *len as usize, *cap as usize);
            let pos = self.leaf_ids[s..s + l]
                .iter()
                .position(|&i| i as usize == id)
                .expect("leaf_of is kept in sync");
            let last = l - 1;
            if pos != last {
                self.leaf_ids[s + pos] = self.leaf_ids[s + last];
                for k in 0..d {
                    self.leaf_pts[s * d + k * c + pos] = self.leaf_pts[s * d + k * c + last];
                }
            }
            *len -= 1;
        }
        self.leaf_of[id] = NONE;
        self.removed_since_build += 1;
    }
}
