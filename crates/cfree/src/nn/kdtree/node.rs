//! The tree's storage: 24-byte nodes, a box per node, and the leaves' arena (ids, and
//! coordinates column by column within each leaf). Every accessor here is O(1) but the box
//! and leaf writes, which are O(d) a point.

use super::leaf_scan::CHUNK;
use super::{KdTree, KDTREE_FLAT_LEAF_SIZE};
use crate::space::Metric;

pub(super) const NONE: u32 = u32::MAX;

#[derive(Debug, Clone, PartialEq)]
pub(super) enum Node {
    Inner {
        axis: u32,
        split: f64,
        left: u32,
        right: u32,
    },
    /// Points in arena slots `start .. start + len` (room for `cap`) of `leaf_ids` and
    /// `leaf_pts`, so a leaf is read without a pointer chase and neighbouring leaves of a
    /// (re)built tree lie next to each other. Coordinates are stored by column: coordinate
    /// `k` of the leaf's `i`-th point is `leaf_pts[start·d + k·cap + i]`, so a leaf's
    /// distances are computed a coordinate at a time over all its points (vectorised).
    Leaf {
        start: u32,
        len: u32,
        cap: u32,
        no_split_below: u32,
    },
}

/// How much room a new leaf gets. Where the AVX2 flat leaf scan runs (`whole_chunk`), it
/// computes a whole [`CHUNK`] of slots at once, so leaves of the usual sizes get exactly a
/// chunk's room and, by default, fill it before they split; elsewhere the scan's width is
/// the room.
#[derive(Debug, Clone, Copy)]
pub(super) struct LeafRoom {
    pub whole_chunk: bool,
}

impl LeafRoom {
    /// The default leaf size, given the one for other trees.
    #[inline]
    pub fn default_leaf_size(self, other: usize) -> usize {
        if self.whole_chunk {
            KDTREE_FLAT_LEAF_SIZE
        } else {
            other
        }
    }

    /// The room for a leaf that would otherwise get `base` slots.
    #[inline]
    pub fn of(self, base: usize) -> usize {
        if self.whole_chunk && (CHUNK / 2..=CHUNK).contains(&base) {
            CHUNK
        } else {
            base
        }
    }
}

/// Widens box `b` (lo then hi, `D` coordinates each; `D = 0`: `b.len() / 2`) to take `c`.
/// Selections, not branches (whether a point widens a box is a coin toss near the leaves).
#[inline(always)]
fn widen_box<const D: usize>(b: &mut [f64], c: &[f64]) {
    let d = if D == 0 { b.len() / 2 } else { D };
    let (lo, hi) = b[..2 * d].split_at_mut(d);
    for k in 0..d {
        let x = c[k];
        lo[k] = if x < lo[k] { x } else { lo[k] };
        hi[k] = if x > hi[k] { x } else { hi[k] };
    }
}

impl<M: Metric> KdTree<M> {
    pub(super) fn new_node(&mut self, node: Node, lo: &[f64], hi: &[f64]) -> u32 {
        self.version += 1;
        self.nodes.push(node);
        self.boxes.extend_from_slice(&lo[..self.box_dim]);
        self.boxes.extend_from_slice(&hi[..self.box_dim]);
        (self.nodes.len() - 1) as u32
    }

    pub(super) fn node_box(&self, n: u32) -> (&[f64], &[f64]) {
        self.node_box_d::<0>(n)
    }

    /// [`Self::node_box`] for a dimension known at compile time (`D = 0`: the tree's).
    #[inline(always)]
    pub(super) fn node_box_d<const D: usize>(&self, n: u32) -> (&[f64], &[f64]) {
        let d = if D == 0 { self.dim() } else { D };
        let b = &self.boxes[n as usize * 2 * d..(n as usize + 1) * 2 * d];
        b.split_at(d)
    }

    /// Widens the box of node `n` (if the tree keeps boxes) to take canonical `c`.
    #[inline]
    pub(super) fn widen(&mut self, n: u32, c: &[f64]) {
        let d = self.box_dim;
        if d == 0 {
            return;
        }
        let b = &mut self.boxes[n as usize * 2 * d..(n as usize + 1) * 2 * d];
        // SE(2)'s three coordinates unrolled.
        match d {
            3 => widen_box::<3>(b, c),
            _ => widen_box::<0>(b, c),
        }
        self.sweep.widen(n, b);
    }

    /// Room for a leaf of `len` points (and a little growth) at the end of the arena.
    pub(super) fn alloc(&mut self, len: usize) -> (u32, u32) {
        let base = if self.leaf_size == usize::MAX { 16 } else { self.leaf_size + 1 };
        let cap = self.room.of(base).max(len);
        let start = self.leaf_ids.len();
        self.leaf_ids.resize(start + cap, NONE);
        self.leaf_pts.resize((start + cap) * self.pts_dim, 0.0);
        (start as u32, cap as u32)
    }

    /// A leaf's ids and its block of coordinate columns (stride `cap`).
    #[inline(always)]
    pub(super) fn leaf(&self, start: u32, len: u32, cap: u32) -> (&[u32], &[f64]) {
        self.leaf_d::<0>(start, len, cap)
    }

    /// [`Self::leaf`] for a flat tree of a dimension known at compile time (`D = 0`: the
    /// tree's `pts_dim`; a flat tree stores all `D` coordinates).
    #[inline(always)]
    pub(super) fn leaf_d<const D: usize>(&self, start: u32, len: u32, cap: u32) -> (&[u32], &[f64]) {
        let d = if D == 0 { self.pts_dim } else { D };
        let (s, l, c) = (start as usize, len as usize, cap as usize);
        (&self.leaf_ids[s..s + l], &self.leaf_pts[s * d..(s + c) * d])
    }

    /// Writes point `id` as the `i`-th point of the leaf at `start` (room `cap`): canonical
    /// coordinates for a flat metric, as given for a Euclidean one, none otherwise.
    pub(super) fn put(&mut self, start: u32, cap: u32, i: usize, id: u32) {
        let (d, s, c) = (self.pts_dim, start as usize, cap as usize);
        self.leaf_ids[s + i] = id;
        let src = if self.search.flat().is_some() {
            &self.canon[id as usize * d..(id as usize + 1) * d]
        } else {
            &self.store.get(id as usize)[..d]
        };
        for (k, &x) in src.iter().enumerate() {
            self.leaf_pts[s * d + k * c + i] = x;
        }
    }

    /// Tight box of the canonical points with the given ids.
    pub(super) fn bbox(&self, ids: &[u32]) -> (Vec<f64>, Vec<f64>) {
        let canon = &self.canon;
        let d = self.dim();
        let mut lo = vec![f64::INFINITY; d];
        let mut hi = vec![f64::NEG_INFINITY; d];
        for &i in ids {
            let c = &canon[i as usize * d..(i as usize + 1) * d];
            // Plain comparisons, not f64::min/max (coordinates are never NaN: every point
            // is checked on the way in), so the loop is a compare and a select per bound.
            for ((l, h), &x) in lo.iter_mut().zip(hi.iter_mut()).zip(c) {
                *l = if x < *l { x } else { *l };
                *h = if x > *h { x } else { *h };
            }
        }
        (lo, hi)
    }
}
