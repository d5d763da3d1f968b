//! Building: a subtree over a set of points splits at the median of the coordinate with the
//! largest weighted spread until a leaf's worth is left (O(d n log n) for n points); the
//! whole tree is rebuilt as it doubles past [`FULL_REBUILD_FROM`] points, after half of it
//! has been removed, or when partial rebuilds have left half its nodes unused.

use super::node::{Node, NONE};
use super::KdTree;
use crate::space::Metric;

/// Trees grown point by point are rebuilt whole each time they double past this size. Below
/// it the leaf-by-leaf splits give as good a tree; past it, splits chosen from a leaf's
/// points each drift (see `bench/results/nn-kdtree-notes.md`).
const FULL_REBUILD_FROM: usize = 16_384;

impl<M: Metric> KdTree<M> {
    /// The coordinate of largest weighted spread, or None when all points coincide.
    pub(super) fn split_axis(&self, lo: &[f64], hi: &[f64]) -> Option<usize> {
        let mut best = (0.0, None);
        for k in 0..self.dim() {
            let s = (hi[k] - lo[k]) * self.bounder.scale[k];
            if s > best.0 {
                best = (s, Some(k));
            }
        }
        best.1
    }

    /// Builds a subtree over `ids`.
    pub(super) fn build(&mut self, ids: &mut [u32]) -> u32 {
        let (lo, hi) = self.bbox(ids);
        let axis = if ids.len() > self.leaf_size { self.split_axis(&lo, &hi) } else { None };
        let Some(axis) = axis else {
            let (start, cap) = self.alloc(ids.len());
            return self.new_leaf(ids, start, cap, &lo, &hi);
        };
        let split = self.median_split(ids, axis);
        let n = self.new_node(
            Node::Inner { axis: axis as u32, split, left: NONE, right: NONE },
            &lo,
            &hi,
            ids.len(),
        );
        let mid = ids.len() / 2;
        let (l, r) = ids.split_at_mut(mid);
        let left = self.build(l);
        let right = self.build(r);
        self.nodes[n as usize] = Node::Inner { axis: axis as u32, split, left, right };
        n
    }

    /// A leaf node of `ids` (box `lo`, `hi`) in the arena slots at `start` (room `cap`).
    pub(super) fn new_leaf(&mut self, ids: &[u32], start: u32, cap: u32, lo: &[f64], hi: &[f64]) -> u32 {
        for (k, &i) in ids.iter().enumerate() {
            self.put(start, cap, k, i);
        }
        let leaf = Node::Leaf { start, len: ids.len() as u32, cap, no_split_below: 2 * ids.len() as u32 };
        let n = self.new_node(leaf, lo, hi, ids.len());
        for &i in ids {
            self.leaf_of[i as usize] = n;
        }
        n
    }

    /// Puts the lower half (by coordinate `axis`) of `ids` first; returns the median value.
    pub(super) fn median_split(&self, ids: &mut [u32], axis: usize) -> f64 {
        let d = self.dim();
        let canon = &self.canon;
        let mid = ids.len() / 2;
        ids.select_nth_unstable_by(mid, |a, b| {
            canon[*a as usize * d + axis].total_cmp(&canon[*b as usize * d + axis])
        });
        canon[ids[mid] as usize * d + axis]
    }

    /// Rebuilds the whole tree from the live points.
    pub(super) fn rebuild(&mut self) {
        self.version += 1;
        let mut ids: Vec<u32> =
            (0..self.store.alive.len() as u32).filter(|&i| self.store.alive[i as usize]).collect();
        self.nodes.clear();
        self.sizes.clear();
        self.garbage = 0;
        self.boxes.clear();
        self.leaf_ids.clear();
        self.leaf_pts.clear();
        self.leaf_of.resize(self.store.alive.len(), NONE);
        self.root = if ids.is_empty() { NONE } else { self.build(&mut ids) };
        self.built = ids.len();
        self.removed_since_build = 0;
    }

    /// Rebuilds the whole tree if it doubled, lost half its points or half its nodes.
    pub(super) fn maybe_rebuild(&mut self) {
        if self.store.live > 2 * self.built.max(FULL_REBUILD_FROM / 2)
            || self.removed_since_build > self.built / 2 + 16
            || self.garbage > self.nodes.len() / 2 + 16
        {
            self.rebuild();
        }
    }
}
