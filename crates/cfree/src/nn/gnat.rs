//! GNAT, Brin's geometric near-neighbour access tree (VLDB 1995), for any metric.
//!
//! Each inner node holds m pivots c_1 … c_m (data points) and one child per pivot; a point
//! belongs to the cluster of its nearest pivot. For every pair (i, j) the node keeps the range
//! table R_ij = [min, max] of ρ(c_i, x) over x in cluster j ∪ {c_j}. A query with current
//! radius r (the k-th best distance, or the search radius) computes e_i = ρ(q, c_i) and
//! discards cluster j whenever [e_i − r, e_i + r] ∩ R_ij = ∅ — the triangle inequality says
//! no point of cluster j can then lie within r. Surviving clusters are searched nearest pivot
//! first. Leaves are buckets of up to `leaf_size` points scanned linearly.
//!
//! Parameters, as in the lecture and OMPL: degree m (default 8, 4 … 12) and leaf size
//! (default 50). As in OMPL (following Brin), the root has m pivots and each child gets a
//! degree proportional to its share of its parent's points, clamped to 4 … 12. Pivots are chosen by farthest-first traversal (greedy k-centres), starting
//! from the first point of the bucket, so a build is deterministic.
//! - Build: O(n m log_m n) distance evaluations on average.
//! - Insert: m evaluations per level to find the nearest pivot, widening R_·j on the way;
//!   an overflowing leaf is split into m clusters. As OMPL does, the tree is rebuilt from
//!   scratch each time it doubles, which keeps pivots well spread (amortised O(m log n)).
//! - Remove: the point leaves its bucket, or, if it is a pivot, stays as a routing point that
//!   is never reported; ranges stay valid (they bound a superset). Rebuilt once half of the
//!   tree has been removed.
//!
//! Exactness needs only the metric axioms, so any [`Metric`] works, including a
//! user-supplied [`crate::space::FnMetric`]. It does not need n ≫ 2^d, which is why GNAT is
//! the structure of choice in high dimension and on clustered (RRT-shaped) data.

use super::{check_batch, slack, Collect, NearestNeighbors, Store};
use crate::space::Metric;
use crate::{Error, Result};
use std::sync::atomic::{AtomicU64, Ordering};

/// Default number of pivots per node.
pub const GNAT_DEFAULT_DEGREE: usize = 8;
/// Smallest accepted degree.
pub const GNAT_MIN_DEGREE: usize = 4;
/// Largest accepted degree.
pub const GNAT_MAX_DEGREE: usize = 12;
/// Default bucket size of a leaf.
pub const GNAT_DEFAULT_LEAF_SIZE: usize = 50;

const NONE: u32 = u32::MAX;

#[derive(Debug, Clone, Default)]
struct GNode {
    pivots: Vec<u32>,
    children: Vec<u32>,
    /// `ranges[i * m + j]` = [min, max] of ρ(c_i, x), x ∈ cluster j ∪ {c_j}.
    ranges: Vec<[f64; 2]>,
    bucket: Vec<u32>,
    /// Do not try to split the bucket again below this size (all points coincide).
    no_split_below: usize,
    /// Number of pivots this node gets when its bucket is split.
    degree: u8,
}

/// Brin's GNAT over any metric.
pub struct Gnat<M> {
    metric: M,
    store: Store,
    degree: usize,
    leaf_size: usize,
    nodes: Vec<GNode>,
    /// Node whose bucket holds each id (NONE for pivots and removed points).
    bucket_of: Vec<u32>,
    built: usize,
    removed_since_build: usize,
    evals: AtomicU64,
}

impl<M: Metric> Gnat<M> {
    /// An empty GNAT with degree 8 and leaves of 50 points.
    pub fn new(metric: M) -> Self {
        Self::with_params(metric, GNAT_DEFAULT_DEGREE, GNAT_DEFAULT_LEAF_SIZE).expect("defaults are valid")
    }

    /// An empty GNAT with `degree` pivots per node (4 … 12) and leaves of `leaf_size` ≥ 1.
    pub fn with_params(metric: M, degree: usize, leaf_size: usize) -> Result<Self> {
        if !(GNAT_MIN_DEGREE..=GNAT_MAX_DEGREE).contains(&degree) {
            return Err(Error::invalid(
                "degree",
                degree,
                format!("must be {GNAT_MIN_DEGREE} to {GNAT_MAX_DEGREE}"),
            ));
        }
        if leaf_size == 0 {
            return Err(Error::invalid("leaf_size", leaf_size, "must be at least 1"));
        }
        let d = metric.dim();
        Ok(Gnat {
            metric,
            store: Store::new(d),
            degree,
            leaf_size,
            nodes: vec![GNode { degree: degree as u8, ..Default::default() }],
            bucket_of: vec![],
            built: 0,
            removed_since_build: 0,
            evals: AtomicU64::new(0),
        })
    }

    #[inline]
    fn dist_q(&self, q: &[f64], id: u32) -> f64 {
        self.metric.distance(q, self.store.get(id as usize))
    }

    #[inline]
    fn dist(&self, a: u32, b: u32) -> f64 {
        self.metric.distance(self.store.get(a as usize), self.store.get(b as usize))
    }

    /// Splits node `n`'s bucket into clusters around up to `degree` pivots.
    fn split(&mut self, n: usize, evals: &mut u64) {
        let ids = std::mem::take(&mut self.nodes[n].bucket);
        let len = ids.len();
        let degree = self.nodes[n].degree as usize;
        // Farthest-first pivots; dm[x * degree + i] = ρ(c_i, ids[x]) (point-major, so that
        // assigning a point reads one contiguous row).
        // The bucket's points gathered once, so the m passes below read memory in order.
        let dim = self.store.dim;
        let mut local = Vec::with_capacity(len * dim);
        for &id in &ids {
            local.extend_from_slice(self.store.get(id as usize));
        }
        let mut pivots: Vec<usize> = vec![0];
        let mut dm = vec![0.0f64; len * degree];
        let mut nearest = vec![f64::INFINITY; len];
        loop {
            let k = pivots.len() - 1;
            let c = &local[pivots[k] * dim..(pivots[k] + 1) * dim];
            let mut far = (0usize, -1.0f64);
            for (x, p) in local.chunks_exact(dim).enumerate() {
                let v = self.metric.distance(c, p);
                dm[x * degree + k] = v;
                let m = nearest[x].min(v);
                nearest[x] = m;
                if m > far.1 {
                    far = (x, m);
                }
            }
            *evals += len as u64;
            if pivots.len() == degree || far.1 <= 0.0 {
                break;
            }
            pivots.push(far.0);
        }
        if pivots.len() < 2 {
            // Every point coincides with the first: nothing to split.
            let node = &mut self.nodes[n];
            node.bucket = ids;
            node.no_split_below = 2 * len;
            return;
        }
        let m = pivots.len();
        let mut pivot_of = vec![usize::MAX; len];
        for (j, &p) in pivots.iter().enumerate() {
            pivot_of[p] = j;
        }
        let mut clusters: Vec<Vec<u32>> = vec![vec![]; m];
        let mut ranges = vec![[f64::INFINITY, f64::NEG_INFINITY]; m * m];
        for x in 0..len {
            let row = &dm[x * degree..x * degree + m];
            let j = if pivot_of[x] != usize::MAX {
                pivot_of[x]
            } else {
                let j = (0..m).fold(0, |b, i| if row[i] < row[b] { i } else { b });
                clusters[j].push(ids[x]);
                j
            };
            for i in 0..m {
                let r = &mut ranges[i * m + j];
                r[0] = r[0].min(row[i]);
                r[1] = r[1].max(row[i]);
            }
        }
        let first_child = self.nodes.len() as u32;
        for (j, cl) in clusters.into_iter().enumerate() {
            for &x in &cl {
                self.bucket_of[x as usize] = first_child + j as u32;
            }
            // As OMPL (after Brin): a child's degree grows with its share of the points.
            let child_degree = (degree * (cl.len() + 1) / len).clamp(GNAT_MIN_DEGREE, GNAT_MAX_DEGREE);
            self.nodes.push(GNode { bucket: cl, degree: child_degree as u8, ..Default::default() });
        }
        for &p in &pivots {
            self.bucket_of[ids[p] as usize] = NONE;
        }
        let node = &mut self.nodes[n];
        node.pivots = pivots.iter().map(|&p| ids[p]).collect();
        node.children = (0..m as u32).map(|j| first_child + j).collect();
        node.ranges = ranges;
        for j in 0..m {
            let c = (first_child + j as u32) as usize;
            if self.nodes[c].bucket.len() > self.leaf_size {
                self.split(c, evals);
            }
        }
    }

    /// Inserts stored point `id`.
    fn insert(&mut self, id: u32, evals: &mut u64) {
        let mut n = 0usize;
        loop {
            let m = self.nodes[n].pivots.len();
            if m == 0 {
                let node = &mut self.nodes[n];
                node.bucket.push(id);
                self.bucket_of[id as usize] = n as u32;
                if node.bucket.len() > self.leaf_size && node.bucket.len() >= node.no_split_below {
                    self.split(n, evals);
                }
                return;
            }
            let mut e = [0.0f64; GNAT_MAX_DEGREE];
            let mut best = 0;
            for i in 0..m {
                e[i] = self.dist(self.nodes[n].pivots[i], id);
                if e[i] < e[best] {
                    best = i;
                }
            }
            *evals += m as u64;
            let node = &mut self.nodes[n];
            for i in 0..m {
                let r = &mut node.ranges[i * m + best];
                r[0] = r[0].min(e[i]);
                r[1] = r[1].max(e[i]);
            }
            n = node.children[best] as usize;
        }
    }

    fn rebuild(&mut self) {
        let live: Vec<u32> =
            (0..self.store.alive.len() as u32).filter(|&i| self.store.alive[i as usize]).collect();
        self.nodes = vec![GNode { degree: self.degree as u8, ..Default::default() }];
        self.bucket_of = vec![NONE; self.store.alive.len()];
        for &i in &live {
            self.bucket_of[i as usize] = 0;
        }
        self.nodes[0].bucket = live;
        let mut evals = 0;
        if self.nodes[0].bucket.len() > self.leaf_size {
            self.split(0, &mut evals);
        }
        super::count(&self.evals, evals);
        self.built = self.store.live;
        self.removed_since_build = 0;
    }

    fn maybe_rebuild(&mut self) {
        let floor = self.leaf_size * self.degree;
        if self.store.live > 2 * self.built.max(floor)
            || self.removed_since_build > self.built / 2 + self.leaf_size
        {
            self.rebuild();
        }
    }

    /// Exact search: `offer(id, d)` for candidates, pruning clusters beyond `threshold()`.
    fn search<C: Collect>(&self, q: &[f64], col: &C) -> u64 {
        let mut evals = 0u64;
        let mut stack: Vec<u32> = vec![0];
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n as usize];
            let m = node.pivots.len();
            if m == 0 {
                for &x in &node.bucket {
                    if let Some(d) =
                        self.metric.distance_within(q, self.store.get(x as usize), slack(col.threshold()))
                    {
                        col.offer(x as usize, d);
                    }
                }
                evals += node.bucket.len() as u64;
                continue;
            }
            let mut e = [f64::NAN; GNAT_MAX_DEGREE];
            let mut active = [false; GNAT_MAX_DEGREE];
            active[..m].fill(true);
            for i in 0..m {
                if !active[i] {
                    continue;
                }
                let c = node.pivots[i];
                e[i] = self.dist_q(q, c);
                evals += 1;
                if self.store.alive[c as usize] {
                    col.offer(c as usize, e[i]);
                }
                let r = slack(col.threshold());
                for j in 0..m {
                    if active[j] {
                        let [lo, hi] = node.ranges[i * m + j];
                        if e[i] - r > hi || e[i] + r < lo {
                            active[j] = false;
                        }
                    }
                }
            }
            // Lower bound of each surviving cluster from every pivot distance computed.
            let mut order = [(0.0f64, 0.0f64, 0usize); GNAT_MAX_DEGREE];
            let mut len = 0;
            for j in 0..m {
                if !active[j] {
                    continue;
                }
                let mut lb: f64 = 0.0;
                for i in 0..m {
                    if !e[i].is_nan() {
                        let [lo, hi] = node.ranges[i * m + j];
                        lb = lb.max(lo - e[i]).max(e[i] - hi);
                    }
                }
                order[len] = (lb, e[j], j);
                len += 1;
            }
            // Nearest pivot last on the stack, so it is searched first.
            order[..len].sort_unstable_by(|a, b| b.1.total_cmp(&a.1));
            let r = slack(col.threshold());
            for &(lb, _, j) in &order[..len] {
                if lb <= r {
                    stack.push(node.children[j]);
                }
            }
        }
        evals
    }
}

impl<M: Metric> Gnat<M> {
    /// Checks `q`, searches and counts.
    fn collect<C: Collect>(&self, q: &[f64], col: &C) -> Result<()> {
        self.metric.check(q)?;
        let evals = self.search(q, col);
        super::count(&self.evals, evals);
        Ok(())
    }
}

impl<M: Metric> NearestNeighbors for Gnat<M> {
    fn dim(&self) -> usize {
        self.store.dim
    }

    fn add(&mut self, q: &[f64]) -> Result<usize> {
        self.metric.check(q)?;
        let id = self.store.push(q);
        self.bucket_of.push(NONE);
        let mut evals = 0;
        self.insert(id as u32, &mut evals);
        super::count(&self.evals, evals);
        self.maybe_rebuild();
        Ok(id)
    }

    fn add_many(&mut self, points: &[f64]) -> Result<Vec<usize>> {
        check_batch(&self.metric, points)?;
        let ids: Vec<usize> = points.chunks_exact(self.store.dim).map(|q| self.store.push(q)).collect();
        self.bucket_of.resize(self.store.alive.len(), NONE);
        self.rebuild();
        Ok(ids)
    }

    fn remove(&mut self, id: usize) -> Result<()> {
        self.store.kill(id)?;
        let b = self.bucket_of[id];
        if b != NONE {
            let bucket = &mut self.nodes[b as usize].bucket;
            let pos = bucket.iter().position(|&x| x as usize == id).expect("bucket_of is kept in sync");
            bucket.swap_remove(pos);
            self.bucket_of[id] = NONE;
        }
        self.removed_since_build += 1;
        self.maybe_rebuild();
        Ok(())
    }

    queries_by_collect!();

    fn len(&self) -> usize {
        self.store.live
    }

    fn clear(&mut self) {
        self.store.clear();
        self.nodes = vec![GNode { degree: self.degree as u8, ..Default::default() }];
        self.bucket_of.clear();
        self.built = 0;
        self.removed_since_build = 0;
    }

    fn point(&self, id: usize) -> Option<&[f64]> {
        self.store.point(id)
    }

    fn distance_evaluations(&self) -> u64 {
        self.evals.load(Ordering::Relaxed)
    }
}
