//! A kd-tree with bucket leaves and tight bounding boxes, for every cfree space.
//!
//! **Construction** ([`build`]) splits at the median of the coordinate along which the
//! node's cell (the root's box clipped at the splits above) is widest, weighted
//! (`select_nth_unstable` over gathered (key, id) pairs, O(n log n) in all, plus O(d n) for
//! the leaves), into one allocation laid out before it starts, the halves of large subtrees
//! on rayon's pool (the same tree whatever the number of threads). Every node keeps the tight box of its points
//! in *canonical* coordinates (angles wrapped, quaternions with w ≥ 0), computed bottom up
//! (a Euclidean tree keeps none: its search bounds by the split planes alone); a
//! query prunes a subtree when the lower bound of [`super::bound`] from the query to its box
//! exceeds the current best. Bounds come from the metric's [`Topology`], so the tree is exact
//! for SO(2) wrap-around (an arc bound, not a line), for q ≡ −q quaternions (both signs
//! bounded, as in Ichnowski & Alterovitz's SE(3) kd-tree), and for weighted compounds.
//! Distances themselves are always the metric's own, on the points as given, so results are
//! bit-identical to the linear scan.
//!
//! **Insertion** ([`insert`]) walks down by the split values, widens the boxes on the way
//! (O(d log n)) and splits a leaf at its median when it overflows, keeping the lower half in
//! place. As in a scapegoat tree (Galperin & Rivest), the lowest subtree on the path whose
//! height exceeds log_{1/α}(size / leaf) + 2 (α = 0.7; sizes counted only when the leaf is
//! that deep for the whole tree) is rebuilt,
//! so depth stays O(log n) even for sorted inserts (amortised O(log n) work a point). The
//! whole tree is rebuilt each time it doubles past 16k points. **Removal** takes the point
//! out of its leaf in O(leaf size); boxes stay valid (only looser) and the tree is rebuilt
//! once half of it has been removed.
//!
//! **Layout** ([`node`]): nodes are 24 bytes; leaves keep their points in one arena (ids by
//! slot, coordinates column by column within each leaf), laid out depth-first by each
//! rebuild, so a leaf is read without a pointer chase and its squared distances are computed
//! for all its points at once ([`leaf_scan`]); the metric's own distance is taken only for
//! the points that pass the current threshold.
//!
//! **Which search a query runs** is fixed when the tree is made, from the metric's topology
//! ([`Search`]) and the CPU:
//! - pure L2 (R^n): Arya & Mount's incremental walk on squared distances ([`walk_l2`]);
//! - a weighted-L2 product of L2 reals and angles (SE(2), R^n × SO(2)^k): the flat walk,
//!   depth first, near child first, on squared bounds written without data-dependent
//!   branches where it can be ([`walk_flat`], with its metric in [`flat`]); SE(2)'s axis
//!   layout and d = 3 are compiled in;
//! - anything else: best-first on the topology's bounds ([`walk`]).
//!
//! On x86-64 CPUs with AVX2 (detected once per tree) the flat and the Euclidean walks run
//! AVX2 builds ([`avx2`]: no FMA, so the same sums bit for bit), whose leaves have exactly
//! [`CHUNK`](leaf_scan::CHUNK) = 32 slots and fill them before they split
//! ([`KDTREE_FLAT_LEAF_SIZE`]). **The sweep** ([`sweep`]) is used for nearest queries on an
//! SE(2) tree on AVX2 while it has at most [`SWEEP_MAX`](sweep::SWEEP_MAX) = 128 leaves
//! (~3,500 points): the query scans the leaf it descends to, then bounds every leaf's box,
//! four a register, and scans only those within the threshold, trading the walk's ~10
//! data-dependent prune decisions for ~40 branch-free instructions per four leaves; past the
//! limit, and for every other query, the flat walk runs. Ties go by id, so every search gives
//! the same answers.
//!
//! **Cost of a query** (SE(2), 3k points): ~20 nodes reached, ~2 leaves scanned, ~9 inner
//! nodes expanded, ~7 box bounds, ~2,000 instructions, set as much by mispredicted branches
//! as by instructions. Measurements and the variants tried and dropped are in
//! `bench/results/nn-kdtree-notes.md`.
//!
//! **Where it falls back.** A metric with an [`Topology::Opaque`] part gives no bound, so the
//! tree keeps one leaf and scans it (use [`super::Gnat`] for such metrics). Like every
//! kd-tree it needs n ≫ 2^d to beat the scan (past ~16 dimensions of uniform data it visits
//! most leaves), and clustered data widens boxes less than it would a cell-based tree but
//! still costs more than uniform data.

#[cfg(target_arch = "x86_64")]
mod avx2;
mod build;
mod flat;
mod insert;
mod leaf_scan;
mod node;
mod sizes;
mod sweep;
mod walk;
mod walk_flat;
mod walk_l2;

use super::bound::Bounder;
use super::{check_batch, Collect, NearestNeighbors, Store};
use crate::space::{Metric, Topology};
use crate::Result;
use flat::{Flat, DYNAMIC};
use node::{LeafRoom, Node, NONE};
use std::sync::atomic::{AtomicU64, Ordering};
use sweep::Sweep;

/// Default bucket size of a leaf.
pub const KDTREE_DEFAULT_LEAF_SIZE: usize = 24;

/// Default bucket size of a leaf of a flat weighted-L2 metric (SE(2), R^n × SO(2)^k) or of a
/// Euclidean one on a CPU with AVX2: a leaf then fills its 32 slots before it splits, since
/// the scan computes all 32 anyway.
pub const KDTREE_FLAT_LEAF_SIZE: usize = leaf_scan::CHUNK - 1;

/// The search a tree runs, chosen once from its metric's topology (see the module doc).
#[derive(Debug, Clone)]
enum Search {
    /// Pure L2: [`walk_l2`].
    Euclidean,
    /// SE(2)'s axes (x, y real, θ an angle): [`walk_flat`] with that layout compiled in, or
    /// [`sweep`] for nearest queries on a small tree on AVX2.
    Se2(Box<Flat>),
    /// Another weighted-L2 product of L2 reals and angles: [`walk_flat`].
    Flat(Box<Flat>),
    /// Any other topology: [`walk`].
    General,
}

impl Search {
    fn of(bounder: &Bounder) -> Self {
        match bounder.flat_weights() {
            _ if bounder.is_euclidean() => Search::Euclidean,
            Some((w, angle)) if angle == [false, false, true] => Search::Se2(Box::new(Flat::new(w, angle))),
            Some((w, angle)) => Search::Flat(Box::new(Flat::new(w, angle))),
            None => Search::General,
        }
    }

    /// The flat metric, for the flat walks.
    fn flat(&self) -> Option<&Flat> {
        match self {
            Search::Se2(f) | Search::Flat(f) => Some(f),
            _ => None,
        }
    }
}

/// A dynamic kd-tree over a metric with a known [`Topology`].
pub struct KdTree<M> {
    metric: M,
    bounder: Bounder,
    search: Search,
    /// Unit weights, no angles: the leaf scan of the Euclidean path.
    ones: Box<Flat>,
    store: Store,
    /// Canonical coordinates by id.
    canon: Vec<f64>,
    nodes: Vec<Node>,
    /// Per node: `box_dim` lower then `box_dim` upper canonical coordinates.
    boxes: Vec<f64>,
    /// Coordinates of a node's box: `dim` where a search reads boxes, 0 for the Euclidean
    /// search, which bounds by the split planes alone (boxes would only cost their upkeep).
    box_dim: usize,
    /// The leaves' arena: ids and coordinates by slot (`pts_dim` per slot). Slots of leaves
    /// that split or moved stay unused until the next rebuild, which lays leaves out afresh
    /// in depth-first order (the tree rebuilds as it doubles, so the arena stays O(n)).
    leaf_ids: Vec<u32>,
    leaf_pts: Vec<f64>,
    /// Coordinates per arena slot: `dim` where the leaf scan reads them (flat and Euclidean
    /// metrics), 0 otherwise (the general search reads the points from the store).
    pts_dim: usize,
    /// How much room a new leaf gets.
    room: LeafRoom,
    leaf_of: Vec<u32>,
    /// Nodes left unreachable by partial rebuilds (dropped by the next full rebuild).
    garbage: usize,
    /// Scratch: the node path of the insertion in progress.
    path: Vec<u32>,
    root: u32,
    leaf_size: usize,
    built: usize,
    removed_since_build: usize,
    evals: AtomicU64,
    /// Whether the CPU has AVX2 (the flat search then runs its AVX2 build).
    avx2: bool,
    /// Bumped by every new node and every rebuild (see [`Sweep`]).
    version: u64,
    sweep: Sweep,
}

/// Whether this CPU has AVX2 (false off x86-64).
fn has_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        avx2::detected()
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

impl<M: Metric> KdTree<M> {
    /// An empty tree over `metric` with the default leaf size ([`KDTREE_DEFAULT_LEAF_SIZE`];
    /// [`KDTREE_FLAT_LEAF_SIZE`] for Euclidean metrics and weighted-L2 products of reals and
    /// angles on a CPU with AVX2, whose leaves are scanned a chunk of slots at a time).
    pub fn new(metric: M) -> Self {
        let mut t = Self::with_leaf_size(metric, KDTREE_DEFAULT_LEAF_SIZE);
        t.leaf_size = t.room.default_leaf_size(t.leaf_size);
        t
    }

    /// An empty tree with leaves of up to `leaf_size` (≥ 1) points.
    pub fn with_leaf_size(metric: M, leaf_size: usize) -> Self {
        let topo = metric.topology();
        let d = metric.dim();
        let bounder =
            if topo.len() == d { Bounder::new(&topo) } else { Bounder::new(&Topology::Opaque { len: d }) };
        let leaf_size = if bounder.prunes() { leaf_size.max(1) } else { usize::MAX };
        let search = Search::of(&bounder);
        let flat = search.flat().is_some();
        let pts_dim = if flat || bounder.is_euclidean() { d } else { 0 };
        let euclidean = bounder.is_euclidean();
        let box_dim = if euclidean { 0 } else { d };
        let avx2 = has_avx2();
        KdTree {
            metric,
            bounder,
            ones: Box::new(Flat::new(vec![1.0; d], vec![false; d])),
            store: Store::new(d),
            canon: vec![],
            nodes: vec![],
            boxes: vec![],
            box_dim,
            leaf_ids: vec![],
            leaf_pts: vec![],
            pts_dim,
            room: LeafRoom { whole_chunk: (flat || euclidean) && avx2 },
            leaf_of: vec![],
            garbage: 0,
            path: vec![],
            root: NONE,
            leaf_size,
            built: 0,
            removed_since_build: 0,
            evals: AtomicU64::new(0),
            avx2,
            version: 0,
            sweep: Sweep::new(matches!(search, Search::Se2(_)) && avx2),
            search,
        }
    }

    /// Whether the metric's topology lets the tree prune (false: it scans one leaf).
    pub fn prunes(&self) -> bool {
        self.bounder.prunes()
    }

    /// Which search the tree runs (for tests): "euclidean", "se2" (the flat search with
    /// SE(2)'s layout compiled in), "flat3", "flat" or "general".
    #[cfg(test)]
    pub(crate) fn search_kind(&self) -> &'static str {
        match &self.search {
            Search::Euclidean => "euclidean",
            Search::Se2(_) => "se2",
            Search::Flat(f) if f.angle.len() == 3 => "flat3",
            Search::Flat(_) => "flat",
            Search::General => "general",
        }
    }

    /// Whether nearest queries sweep the leaves now (`None`: this tree never does; for tests).
    #[cfg(test)]
    pub(crate) fn sweeping(&self) -> Option<bool> {
        self.sweep.enabled.then_some(self.sweep.is_current(self.version))
    }

    /// Leaves reachable from the root (for tests).
    #[cfg(test)]
    pub(crate) fn leaf_count(&self) -> usize {
        let (mut stack, mut leaves) = (vec![self.root], 0);
        while let Some(n) = stack.pop().filter(|&n| n != NONE) {
            match self.nodes[n as usize] {
                Node::Inner { left, right, .. } => stack.extend([left, right]),
                Node::Leaf { .. } => leaves += 1,
            }
        }
        leaves
    }

    /// Turns the AVX2 build of the flat search off, and with it the sweep (for tests: the
    /// default build must give the same answers bit for bit).
    #[cfg(test)]
    pub(crate) fn without_avx2(mut self) -> Self {
        self.avx2 = false;
        self.sweep.enabled = false;
        self
    }

    /// Depth of the deepest leaf (0 for a single leaf).
    pub fn depth(&self) -> usize {
        fn rec(t: &[Node], n: u32) -> usize {
            match &t[n as usize] {
                Node::Leaf { .. } => 0,
                Node::Inner { left, right, .. } => 1 + rec(t, *left).max(rec(t, *right)),
            }
        }
        if self.root == NONE {
            0
        } else {
            rec(&self.nodes, self.root)
        }
    }

    fn dim(&self) -> usize {
        self.store.dim
    }

    /// Checks `q`, runs the tree's search (see [`Search`]) and counts.
    fn collect<C: Collect>(&self, q: &[f64], col: &C) -> Result<()> {
        self.metric.check(q)?;
        let evals = match &self.search {
            Search::Euclidean => self.search_l2(q, col, self.avx2),
            Search::Se2(f) => {
                // Its layout is (x, y, θ), the one `canonical` writes out.
                let c = Bounder::canonical_xy_theta(q);
                self.search_se2(f, q, &c, col)
            }
            search => {
                let d = q.len();
                let mut buf = [0.0f64; 16];
                let mut heap;
                let c: &mut [f64] = if d <= 16 {
                    &mut buf[..d]
                } else {
                    heap = vec![0.0; d];
                    &mut heap
                };
                self.bounder.canonical(q, c);
                match search.flat() {
                    Some(f) if d == 3 => self.search_flat_best::<C, 3, DYNAMIC>(f, q, c, col),
                    Some(f) => self.search_flat_best::<C, 0, DYNAMIC>(f, q, c, col),
                    None => self.search(q, c, col),
                }
            }
        };
        super::count(&self.evals, evals);
        Ok(())
    }
}

impl<M: Metric> NearestNeighbors for KdTree<M> {
    fn dim(&self) -> usize {
        self.store.dim
    }

    fn add(&mut self, q: &[f64]) -> Result<usize> {
        self.metric.check(q)?;
        let id = self.push(q);
        self.insert(id);
        self.maybe_rebuild();
        self.sweep.refresh(&self.nodes, &self.boxes, self.root, self.version);
        Ok(id)
    }

    fn add_many(&mut self, points: &[f64]) -> Result<Vec<usize>> {
        check_batch(&self.metric, points)?;
        let first = self.push_many(points);
        let ids: Vec<usize> = (first..first + points.len() / self.store.dim).collect();
        if ids.len() > 16 || self.root == NONE {
            self.rebuild();
        } else {
            for &id in &ids {
                self.insert(id);
            }
            self.maybe_rebuild();
        }
        self.sweep.refresh(&self.nodes, &self.boxes, self.root, self.version);
        Ok(ids)
    }

    fn remove(&mut self, id: usize) -> Result<()> {
        self.store.kill(id)?;
        self.take_out(id);
        self.maybe_rebuild();
        self.sweep.refresh(&self.nodes, &self.boxes, self.root, self.version);
        Ok(())
    }

    queries_by_collect!();

    fn len(&self) -> usize {
        self.store.live
    }

    fn clear(&mut self) {
        self.store.clear();
        self.canon.clear();
        self.nodes.clear();
        self.garbage = 0;
        self.boxes.clear();
        self.leaf_ids.clear();
        self.leaf_pts.clear();
        self.leaf_of.clear();
        self.root = NONE;
        self.built = 0;
        self.removed_since_build = 0;
        self.version += 1;
    }

    fn point(&self, id: usize) -> Option<&[f64]> {
        self.store.point(id)
    }

    fn distance_evaluations(&self) -> u64 {
        self.evals.load(Ordering::Relaxed)
    }
}
