//! The general search, for any topology that bounds: best-first over the nodes on the
//! topology's box bounds ([`super::super::bound`]), the metric's own distance for every point
//! of a leaf reached. O(d) a bound, one bound per far child.

use super::super::{slack, Collect};
use super::node::{Node, NONE};
use super::KdTree;
use crate::space::Metric;

impl<M: Metric> KdTree<M> {
    /// Visits leaves in best-first order while their bound is within `threshold()`.
    #[inline]
    pub(super) fn search<C: Collect>(&self, q: &[f64], c: &[f64], col: &C) -> u64 {
        if self.root == NONE {
            return 0;
        }
        let mut evals = 0u64;
        // (node, lower bound, whether the bound is the node's own or inherited from its parent)
        let mut stack: Vec<(u32, f64, bool)> = Vec::with_capacity(64);
        let (lo, hi) = self.node_box(self.root);
        stack.push((self.root, self.bounder.lower_bound(c, lo, hi), true));
        while let Some((n, lb, own)) = stack.pop() {
            if col.done() {
                break;
            }
            let t = slack(col.threshold());
            if lb > t {
                continue;
            }
            if !own && t.is_finite() {
                let (lo, hi) = self.node_box(n);
                if self.bounder.lower_bound(c, lo, hi) > t {
                    continue;
                }
            }
            match &self.nodes[n as usize] {
                Node::Leaf { start, len, cap, .. } => {
                    let (ids, _) = self.leaf(*start, *len, *cap);
                    for &id in ids {
                        let p = self.store.get(id as usize);
                        if let Some(dist) = self.metric.distance_within(q, p, slack(col.threshold())) {
                            col.offer(id as usize, dist);
                        }
                    }
                    evals += ids.len() as u64;
                }
                Node::Inner { axis, split, left, right } => {
                    // The near child inherits the parent's bound (its box is inside the
                    // parent's); only the far child's box bound is computed.
                    let (near, far) =
                        if c[*axis as usize] < *split { (*left, *right) } else { (*right, *left) };
                    let (l1, h1) = self.node_box(far);
                    let bf = self.bounder.lower_bound(c, l1, h1);
                    stack.push((far, bf, true));
                    stack.push((near, lb, false));
                }
            }
        }
        evals
    }
}
