//! The SE(2) leaf sweep: how a small SE(2) tree answers nearest queries on AVX2 (the rule is
//! in the kd-tree's module doc). The tree's leaves are kept as columns of their boxes; a
//! query scans the leaf it descends to, bounds every leaf's box at once, four in the lanes of
//! a register ([`super::avx2::sweep_within`]), and scans only the leaves within the
//! threshold. Cost: O(leaves / 4) branch-free bounds a query where the walk made ~10
//! data-dependent prune decisions, most of them mispredicted; O(1) per inserted point and
//! per leaf split to keep the columns current, a traversal after any other change.

use super::flat::{Flat, SE2_MASK};
use super::node::{Node, NONE};
use super::KdTree;
use crate::nn::Collect;
use crate::space::Metric;

pub(super) use super::sizes::{SWEEP_MAX, WITHIN_WORDS};

/// The leaves of a small SE(2) tree as columns of their boxes — lower x, y, θ, then upper —
/// padded to a multiple of 4 with empty boxes (+∞ below, −∞ above: an infinite bound).
/// Current while `version` equals the tree's (every new node bumps it): a leaf split updates
/// it in place, other changes rebuild it (a traversal); insertion widens a leaf's columns
/// with its box (`slot`).
#[derive(Debug, Clone)]
pub(super) struct Sweep {
    /// Whether this tree sweeps at all (SE(2), on a CPU with AVX2); if not, every method is a
    /// no-op and the sweep is never current.
    pub enabled: bool,
    version: u64,
    /// Whether the tree had at most [`SWEEP_MAX`] leaves at `version`.
    valid: bool,
    /// Leaf node ids by ordinal.
    leaves: Vec<u32>,
    cols: [Vec<f64>; 6],
    /// Per node: its ordinal, or NONE.
    slot: Vec<u32>,
}

/// A column's padding: an empty box (+∞ below, −∞ above).
#[inline]
fn empty(k: usize) -> f64 {
    if k < 3 {
        f64::INFINITY
    } else {
        f64::NEG_INFINITY
    }
}

impl Sweep {
    #[inline]
    pub fn new(enabled: bool) -> Self {
        Sweep {
            enabled,
            version: u64::MAX,
            valid: false,
            leaves: vec![],
            cols: Default::default(),
            slot: vec![],
        }
    }

    /// Whether nearest queries sweep a tree at `version`.
    #[inline(always)]
    pub fn is_current(&self, version: u64) -> bool {
        self.valid && self.version == version
    }

    /// After node `n`'s box widened to `b` (lower then upper): a leaf of the sweep's columns
    /// follow.
    #[inline(always)]
    pub fn widen(&mut self, n: u32, b: &[f64]) {
        if let Some(&o) = self.slot.get(n as usize).filter(|&&o| o != NONE) {
            for (k, col) in self.cols.iter_mut().enumerate() {
                col[o as usize] = b[k];
            }
        }
    }

    /// Rebuilds the sweep after the tree (`nodes`, `boxes`, `root`) changed shape, unless it
    /// is current at `version` already; leaves it invalid past [`SWEEP_MAX`] leaves.
    #[inline]
    pub fn refresh(&mut self, nodes: &[Node], boxes: &[f64], root: u32, version: u64) {
        if self.version == version || !self.enabled {
            return;
        }
        (self.version, self.valid) = (version, false);
        self.leaves.clear();
        self.slot.clear();
        if root != NONE {
            let mut stack = vec![root];
            while let Some(n) = stack.pop() {
                match nodes[n as usize] {
                    Node::Inner { left, right, .. } => stack.extend([right, left]),
                    Node::Leaf { .. } => self.leaves.push(n),
                }
                if self.leaves.len() > SWEEP_MAX {
                    return;
                }
            }
        }
        let padded = self.leaves.len().div_ceil(4) * 4;
        self.slot.resize(nodes.len(), NONE);
        for (k, col) in self.cols.iter_mut().enumerate() {
            col.clear();
            col.resize(padded, empty(k));
        }
        for (o, &n) in self.leaves.iter().enumerate() {
            self.slot[n as usize] = o as u32;
            let b = &boxes[n as usize * 6..n as usize * 6 + 6];
            for (k, col) in self.cols.iter_mut().enumerate() {
                col[o] = b[k];
            }
        }
        self.valid = true;
    }

    /// After leaf `n` split into `left` and `right` (the tree at version `before` until then,
    /// at `version` now): `left` takes `n`'s ordinal, `right` a new one — the sweep stays
    /// current without a traversal. Otherwise (a split into more than two leaves, a sweep
    /// already stale) [`Self::refresh`] rebuilds it.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub fn split(
        &mut self,
        nodes: &[Node],
        boxes: &[f64],
        n: u32,
        left: u32,
        right: u32,
        before: u64,
        version: u64,
    ) {
        let leaf = |m: u32| matches!(nodes[m as usize], Node::Leaf { .. });
        if !(self.valid && self.version == before && leaf(left) && leaf(right)) {
            return;
        }
        let o = self.slot[n as usize];
        self.slot[n as usize] = NONE;
        self.slot.resize(nodes.len(), NONE);
        if self.leaves.len() == SWEEP_MAX {
            (self.valid, self.version) = (false, version);
            self.slot.clear();
            return;
        }
        self.leaves[o as usize] = left;
        self.slot[left as usize] = o;
        let r = self.leaves.len() as u32;
        self.leaves.push(right);
        self.slot[right as usize] = r;
        if self.cols[0].len() < self.leaves.len() {
            for (k, col) in self.cols.iter_mut().enumerate() {
                col.extend([empty(k); 4]);
            }
        }
        for (m, at) in [(left, o as usize), (right, r as usize)] {
            let b = &boxes[m as usize * 6..m as usize * 6 + 6];
            for (k, col) in self.cols.iter_mut().enumerate() {
                col[at] = b[k];
            }
        }
        self.version = version;
    }
}

impl<M: Metric> KdTree<M> {
    /// SE(2): a nearest query on a small tree sweeps its leaves; the rest walk.
    #[inline(always)]
    pub(super) fn search_se2<C: Collect>(&self, f: &Flat, q: &[f64], c: &[f64; 3], col: &C) -> u64 {
        #[cfg(target_arch = "x86_64")]
        if C::NEAREST && self.sweep.is_current(self.version) && self.root != NONE {
            // SAFETY: the sweep is enabled (so can be current) only where the CPU has AVX2.
            return unsafe { self.search_sweep_avx2(f, q, c, col) };
        }
        self.search_flat_best::<C, 3, SE2_MASK>(f, q, c, col)
    }

    /// The sweep's nearest query: the leaf the descent reaches, then every leaf whose box
    /// bound (squared, with the flat search's slack) is within the threshold. Any order
    /// gives the same answer (ties go by id).
    ///
    /// # Safety
    ///
    /// The CPU must have AVX2 (this is inlined into [`Self::search_sweep_avx2`]).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(super) unsafe fn search_sweep<C: Collect>(&self, f: &Flat, q: &[f64], c: &[f64; 3], col: &C) -> u64 {
        use super::avx2;
        use super::leaf_scan::threshold_sq;
        let mut n = self.root;
        while let Node::Inner { axis, split, left, right } = &self.nodes[n as usize] {
            n = if c[*axis as usize] < *split { *left } else { *right };
        }
        // SAFETY: the caller guarantees AVX2.
        let mut evals = unsafe { self.sweep_scan_avx2(f, q, c, col, n) };
        let sw = &self.sweep;
        let first = sw.slot[n as usize] as usize;
        let mut within = [0u64; WITHIN_WORDS];
        // SAFETY: the caller guarantees AVX2.
        unsafe { avx2::sweep_within(f, &sw.cols, c, threshold_sq(col), &mut within) };
        // (Every reachable leaf has an ordinal while the sweep is current.)
        if let Some(w) = within.get_mut(first / 64) {
            *w &= !(1u64 << (first % 64));
        }
        let live = sw.leaves.len();
        for (wi, &word) in within.iter().enumerate() {
            let mut m = word;
            while m != 0 {
                let i = wi * 64 + m.trailing_zeros() as usize;
                m &= m - 1;
                if i >= live {
                    break;
                }
                // The threshold may have fallen since the mask was taken.
                let n = sw.leaves[i];
                let (lo, hi) = self.node_box_d::<3>(n);
                // SAFETY: the caller guarantees AVX2.
                if unsafe { avx2::bound3::<SE2_MASK>(f, c, lo, hi) } <= threshold_sq(col) {
                    // SAFETY: the caller guarantees AVX2.
                    evals += unsafe { self.sweep_scan_avx2(f, q, c, col, n) };
                }
            }
        }
        evals
    }

    /// Scans leaf `n` for the sweep with the AVX2 leaf scan (inlined into
    /// [`Self::sweep_scan_avx2`]); returns the points offered.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    pub(super) fn sweep_scan<C: Collect>(&self, f: &Flat, q: &[f64], c: &[f64; 3], col: &C, n: u32) -> u64 {
        use super::leaf_scan::{scan_leaf, ROUND};
        if let Node::Leaf { start, len, cap, .. } = &self.nodes[n as usize] {
            let (ids, block) = self.leaf_d::<3>(*start, *len, *cap);
            let cap = *cap as usize;
            scan_leaf::<3, SE2_MASK, true, _, _>(f, c, block, cap, ids, col, ROUND, self.offer(q, col));
            ids.len() as u64
        } else {
            0
        }
    }
}
