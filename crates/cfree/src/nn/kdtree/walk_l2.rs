//! The Euclidean search (pure L2): Arya & Mount's incremental distance — squared distances,
//! and the bound of a far child updated in O(1) from its parent's along the split coordinate.
//! Leaves are scanned by the flat leaf scan with unit weights. On a CPU with AVX2 the whole
//! recursion has a second build compiled for AVX2 (`rec_l2_avx2`), whose leaves of exactly a
//! chunk of slots are scanned in eight registers ([`super::avx2`]); no FMA, so the same sums,
//! the same offers and the same answers as the portable build. Cost: O(d) a node reached and
//! O(d · room) a leaf scanned.

use super::super::{slack, Collect};
use super::leaf_scan::scan_leaf;
use super::node::{Node, NONE};
use super::KdTree;
use crate::space::Metric;

/// The recursion of [`KdTree::search_l2`], written once for both builds: `$avx` is whether
/// the leaf scan takes the AVX2 kernel (only in the build compiled for AVX2).
macro_rules! rec_l2 {
    ($(#[$attr:meta])* $name:ident, $avx:literal) => {
        $(#[$attr])*
        pub(super) fn $name<C: Collect>(
            &self,
            n: u32,
            rd: f64,
            off: &mut [f64],
            q: &[f64],
            col: &C,
            evals: &mut u64,
        ) {
            if col.done() {
                return;
            }
            match &self.nodes[n as usize] {
                Node::Leaf { start, len, cap, .. } => {
                    let (ids, block) = self.leaf(*start, *len, *cap);
                    let f = &self.ones;
                    let offer = |id: u32, s: f64| col.offer_squared(id as usize, s);
                    let cap = *cap as usize;
                    match q.len() {
                        2 => scan_leaf::<2, 0, $avx, _, _>(f, q, block, cap, ids, col, 1.0, offer),
                        3 => scan_leaf::<3, 0, $avx, _, _>(f, q, block, cap, ids, col, 1.0, offer),
                        _ => scan_leaf::<0, 0, $avx, _, _>(f, q, block, cap, ids, col, 1.0, offer),
                    }
                    *evals += ids.len() as u64;
                }
                Node::Inner { axis, split, left, right } => {
                    let a = *axis as usize;
                    let diff = q[a] - split;
                    let (near, far) = if diff < 0.0 { (*left, *right) } else { (*right, *left) };
                    self.$name(near, rd, off, q, col, evals);
                    let old = off[a];
                    let nrd = rd - old * old + diff * diff;
                    // Rounding of the incremental update, bounded by the magnitudes involved.
                    let err = 1e-13 * (rd + old * old + diff * diff);
                    let t = col.threshold();
                    if nrd <= slack(t * t) + err {
                        off[a] = diff.abs();
                        self.$name(far, nrd, off, q, col, evals);
                        off[a] = old;
                    }
                }
            }
        }
    };
}

impl<M: Metric> KdTree<M> {
    /// Euclidean fast path (Arya & Mount's incremental distance): squared distances, and the
    /// bound of a far child updated in O(1) from its parent's along the split coordinate.
    /// `visit(id, squared distance)`; `threshold()` is in squared units too. The squared sum
    /// is accumulated in the same order as [`crate::space::Norm::distance`], so its square
    /// root is bit-identical to the metric's distance. `avx`: run the AVX2 build (the caller
    /// has checked that the CPU has AVX2).
    pub(super) fn search_l2<C: Collect>(&self, q: &[f64], col: &C, avx: bool) -> u64 {
        if self.root == NONE {
            return 0;
        }
        let mut off = [0.0f64; 32];
        let mut off_vec;
        let off: &mut [f64] = if q.len() <= 32 {
            &mut off[..q.len()]
        } else {
            off_vec = vec![0.0; q.len()];
            &mut off_vec
        };
        let mut evals = 0;
        #[cfg(target_arch = "x86_64")]
        if avx {
            // SAFETY: `avx` is set only where the CPU has AVX2.
            unsafe { self.rec_l2_avx2(self.root, 0.0, off, q, col, &mut evals) };
            return evals;
        }
        let _ = avx;
        self.rec_l2(self.root, 0.0, off, q, col, &mut evals);
        evals
    }

    rec_l2!(rec_l2, false);

    rec_l2!(
        /// [`Self::rec_l2`] compiled for AVX2.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        rec_l2_avx2,
        true
    );
}
