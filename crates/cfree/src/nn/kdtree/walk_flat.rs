//! The flat search (weighted-L2 products of L2 reals and angles: SE(2), R^n × SO(2)^k): a
//! walk depth first, near child first, on squared bounds ([`super::flat`]); it goes straight
//! on into the near child and stacks only the far one with an O(1) plane bound, bounds a
//! popped node's own box only when a best is known, re-reads the threshold only after a leaf,
//! and scans leaves with [`super::leaf_scan`]. The metric's own distance (on the points as
//! given) is taken only for candidates that pass, so answers equal the linear scan's. Cost:
//! O(d) a bound, a few bounds and ~2 leaves a query on small SE(2) trees.

use super::super::{slack, Collect};
use super::flat::Flat;
use super::leaf_scan::{scan_leaf, threshold_sq, ROUND};
use super::node::{Node, NONE};
use super::KdTree;
use crate::space::Metric;

/// A LIFO stack of search entries on the machine stack, spilling to the heap past 64.
/// The array is left uninitialised (a query that visits two leaves touches a few entries;
/// filling all 64 cost more than the rest of a small query).
struct Stack<T: Copy> {
    arr: [std::mem::MaybeUninit<T>; 64],
    len: usize,
    spill: Vec<T>,
}

impl<T: Copy> Stack<T> {
    #[inline(always)]
    fn new() -> Self {
        Stack { arr: [const { std::mem::MaybeUninit::uninit() }; 64], len: 0, spill: Vec::new() }
    }

    #[inline(always)]
    fn push(&mut self, x: T) {
        if self.len < 64 {
            self.arr[self.len].write(x);
            self.len += 1;
        } else {
            self.spill.push(x);
        }
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<T> {
        if let Some(x) = self.spill.pop() {
            return Some(x);
        }
        (self.len > 0).then(|| {
            self.len -= 1;
            // SAFETY: entries below `len` were written by `push` and `T: Copy`.
            unsafe { self.arr[self.len].assume_init() }
        })
    }
}

impl<M: Metric> KdTree<M> {
    /// The flat walk (see the module doc) from query `q`, canonical `c`; `D` is the
    /// dimension when known at compile time (0: `c.len()`), `A` the angle axes, `AVX` whether
    /// this is the AVX2 build ([`Self::search_flat_avx2`]). Returns the points offered.
    #[inline(always)]
    pub(super) fn search_flat<C: Collect, const D: usize, const A: u64, const AVX: bool>(
        &self,
        f: &Flat,
        q: &[f64],
        c: &[f64],
        col: &C,
    ) -> u64 {
        if self.root == NONE {
            return 0;
        }
        let mut evals = 0u64;
        let bound = |n: u32| {
            let (lo, hi) = self.node_box_d::<D>(n);
            #[cfg(target_arch = "x86_64")]
            if AVX && D == 3 {
                // SAFETY: `AVX` is set only in the AVX2 build (`search_flat_avx2`), which runs
                // only where the CPU has AVX2.
                return unsafe { super::avx2::bound3::<A>(f, c, lo, hi) };
            }
            f.bound_sq::<D, A>(c, lo, hi)
        };
        // Depth first, near child first: the walk goes straight on into the near child and
        // stacks the far one (node, a lower bound on its ρ²); every stacked bound is inherited
        // or a plane's, so a popped node's own box is bounded too when a best is known.
        let mut stack = Stack::<(u32, f64)>::new();
        let (mut n, mut lb, mut own) = (self.root, bound(self.root), true);
        // The threshold (squared, with its slack) changes only in a leaf scan.
        let threshold = || {
            let t2 = threshold_sq(col);
            (t2, t2.is_finite())
        };
        let (mut t2, mut finite) = threshold();
        loop {
            if col.done() {
                break;
            }
            let pruned = lb > t2 || (!own && finite && bound(n) > t2);
            if !pruned {
                match &self.nodes[n as usize] {
                    Node::Leaf { start, len, cap, .. } => {
                        let (ids, block) = self.leaf_d::<D>(*start, *len, *cap);
                        let offer = |id: u32, _s: f64| {
                            let t = slack(col.threshold());
                            if let Some(dist) = self.metric.distance_within(q, self.store.get(id as usize), t)
                            {
                                col.offer(id as usize, dist);
                            }
                        };
                        let cap = *cap as usize;
                        scan_leaf::<D, A, AVX, _, _>(f, c, block, cap, ids, col, ROUND, offer);
                        evals += ids.len() as u64;
                        (t2, finite) = threshold();
                    }
                    Node::Inner { axis, split, left, right } => {
                        let a = *axis as usize;
                        let diff = c[a] - *split;
                        let (near, far) = if diff < 0.0 { (*left, *right) } else { (*right, *left) };
                        // The far child starts from an O(1) bound: its points lie across the
                        // split plane (left ≤ split ≤ right), so w·gap² along a real axis
                        // bounds ρ² from below, as does the parent's bound. Its box bound is
                        // computed only if it is popped with that bound still under the
                        // threshold.
                        let plane = f.plane_w[a] * diff * diff * (1.0 - 1e-12);
                        stack.push((far, if plane > lb { plane } else { lb }));
                        (n, own) = (near, false);
                        continue;
                    }
                }
            }
            match stack.pop() {
                Some((m, b)) => (n, lb, own) = (m, b, false),
                None => break,
            }
        }
        evals
    }

    /// What a flat leaf scan offers a point to: the metric's own distance from `q` (on the
    /// points as given), within the collector's threshold.
    #[inline(always)]
    pub(super) fn offer<'a, C: Collect>(&'a self, q: &'a [f64], col: &'a C) -> impl Fn(u32, f64) + 'a {
        move |id: u32, _s: f64| {
            let t = slack(col.threshold());
            if let Some(dist) = self.metric.distance_within(q, self.store.get(id as usize), t) {
                col.offer(id as usize, dist);
            }
        }
    }

    /// The flat search, on AVX2 where the CPU has it (detected once per tree).
    #[inline(always)]
    pub(super) fn search_flat_best<C: Collect, const D: usize, const A: u64>(
        &self,
        f: &Flat,
        q: &[f64],
        c: &[f64],
        col: &C,
    ) -> u64 {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only where the CPU reports AVX2.
            return unsafe { self.search_flat_avx2::<C, D, A>(f, q, c, col) };
        }
        self.search_flat::<C, D, A, false>(f, q, c, col)
    }
}
