//! Building: a subtree over a set of points splits at the median of one coordinate until a
//! leaf's worth (at most the leaf size) is left, so its shape — how many nodes and arena
//! slots it takes, where each of its subtrees lies — depends only on how many points it has
//! ([`shape`]), and a build lays the whole tree out in one allocation before it starts.
//!
//! The coordinate split is the widest (weighted) side of the node's *cell*: the root's tight
//! box clipped at the splits above it, as in pykdtree and ANN, O(d) a node. The tight boxes
//! the searches prune with are computed bottom up: a leaf's from its points as they are
//! written to the arena, an inner node's as the union of its children's, O(d) a node. A
//! build of n points is then O(n log n) for the median selections and O(d n) for the
//! leaves. A selection runs over a contiguous array of (key, id) pairs, the keys — the split
//! coordinate in `total_cmp`'s order, as an integer — gathered first, one read of the points
//! a pair a level (selecting the ids through comparisons that read both points, ~3 reads a
//! point a level, is slower). Subtrees of at least [`PARALLEL_FROM`] points
//! build their two halves on rayon's pool, each into its own part of the layout, so the tree
//! is the same, bit for bit, whatever the number of threads.
//!
//! The whole tree is rebuilt as it doubles past [`FULL_REBUILD_FROM`] points, after half of
//! it has been removed, or when partial rebuilds have left half its nodes unused.

use super::node::{Node, NONE};
use super::KdTree;
use crate::space::Metric;

/// Trees grown point by point are rebuilt whole each time they double past this size. Below
/// it the leaf-by-leaf splits give as good a tree; past it, splits chosen from a leaf's
/// points each drift (see `bench/results/nn-kdtree-notes.md`).
const FULL_REBUILD_FROM: usize = 16_384;

/// Subtrees of at least this many points build their halves in parallel (below it a join
/// costs more than it saves: ~1.5 ms of work in R^3).
pub(super) const PARALLEL_FROM: usize = 16_384;

/// An inner node's or a leaf's slot before the build writes it.
const UNSET: Node = Node::Leaf { start: 0, len: 0, cap: 0, no_split_below: 0 };

/// What a build reads.
struct Src<'a> {
    /// Canonical coordinates by id (also what a leaf stores: for a Euclidean metric they are
    /// the points as given).
    canon: &'a [f64],
    d: usize,
    /// Coordinates a leaf slot stores (`d` or 0).
    pts_dim: usize,
    /// Coordinates of a node's box (`d` or 0).
    bd: usize,
    /// Weight of each coordinate's spread.
    scale: &'a [f64],
    leaf_size: usize,
    /// Slots of a leaf of up to `room` points (more points: as many slots).
    room: usize,
}

/// Where a build writes: its nodes in depth-first order, their boxes, its leaves'
/// slots; `node0` and `slot0` are the tree's indices of the first of each.
struct Dst<'a> {
    nodes: &'a mut [Node],
    boxes: &'a mut [f64],
    ids: &'a mut [u32],
    pts: &'a mut [f64],
    node0: u32,
    slot0: u32,
}

impl Dst<'_> {
    /// A shorter-lived view of the same parts.
    fn re(&mut self) -> Dst<'_> {
        Dst {
            nodes: &mut *self.nodes,
            boxes: &mut *self.boxes,
            ids: &mut *self.ids,
            pts: &mut *self.pts,
            node0: self.node0,
            slot0: self.slot0,
        }
    }

    /// The first `nodes` nodes and `slots` slots apart from the rest.
    fn split(self, nodes: usize, slots: usize, bd: usize, pd: usize) -> (Self, Self) {
        let (n1, n2) = self.nodes.split_at_mut(nodes);
        let (b1, b2) = self.boxes.split_at_mut(nodes * 2 * bd);
        let (i1, i2) = self.ids.split_at_mut(slots);
        let (p1, p2) = self.pts.split_at_mut(slots * pd);
        let (node0, slot0) = (self.node0, self.slot0);
        (
            Dst { nodes: n1, boxes: b1, ids: i1, pts: p1, node0, slot0 },
            Dst {
                nodes: n2,
                boxes: b2,
                ids: i2,
                pts: p2,
                node0: node0 + nodes as u32,
                slot0: slot0 + slots as u32,
            },
        )
    }
}

/// Nodes and arena slots of a subtree of `m` points (leaves of at most `leaf` points, each
/// `room` slots or as many as its points), O(log m).
pub(super) fn shape(m: usize, leaf: usize, room: usize) -> (usize, usize) {
    shape_pair(m, leaf, room)[0]
}

/// The shapes of subtrees of `k` and `k + 1` points: the halves of either have ⌊k/2⌋ or
/// ⌊k/2⌋ + 1 points, so one recursion serves both.
fn shape_pair(k: usize, leaf: usize, room: usize) -> [(usize, usize); 2] {
    let leaf_of = |m: usize| (1, room.max(m));
    if k < leaf {
        return [leaf_of(k), leaf_of(k + 1)];
    }
    let h = k / 2;
    let half = shape_pair(h, leaf, room);
    let of_half = |m: usize| if m == h { half[0] } else { half[1] };
    let one = |m: usize| {
        if m <= leaf {
            leaf_of(m)
        } else {
            let (a, b) = (of_half(m / 2), of_half(m - m / 2));
            (1 + a.0 + b.0, a.1 + b.1)
        }
    };
    [one(k), one(k + 1)]
}

/// The coordinate of the cell's widest weighted side (the first if the cell is a point).
fn widest(cell: &[f64], scale: &[f64]) -> usize {
    let d = scale.len();
    let mut best = (0.0, 0);
    for k in 0..d {
        let s = (cell[d + k] - cell[k]) * scale[k];
        if s > best.0 {
            best = (s, k);
        }
    }
    best.1
}

/// A coordinate as an integer in `f64::total_cmp`'s order (what a selection compares).
#[inline(always)]
fn ord_key(x: f64) -> i64 {
    let b = x.to_bits() as i64;
    b ^ (((b >> 63) as u64) >> 1) as i64
}

/// Puts the lower half (by coordinate `axis`) of `ids` first; returns the median value.
fn median_split(canon: &[f64], d: usize, ids: &mut [u32], axis: usize) -> f64 {
    let mid = ids.len() / 2;
    ids.select_nth_unstable_by(mid, |a, b| {
        canon[*a as usize * d + axis].total_cmp(&canon[*b as usize * d + axis])
    });
    canon[ids[mid] as usize * d + axis]
}

/// A build's working item: a point's id and the key of the coordinate being split.
type Pair = (i64, u32);

/// Puts the lower half (by coordinate `axis`) of `work` first; returns the median value.
/// The keys are gathered first (one read of the coordinates a point), so the selection
/// compares a contiguous array instead of reading two points through their ids a comparison.
fn median_split_pairs(canon: &[f64], d: usize, work: &mut [Pair], axis: usize) -> f64 {
    for p in work.iter_mut() {
        p.0 = ord_key(canon[p.1 as usize * d + axis]);
    }
    let mid = work.len() / 2;
    work.select_nth_unstable_by_key(mid, |p| p.0);
    canon[work[mid].1 as usize * d + axis]
}

/// Writes the leaf of `ids` at the start of `dst` (`cap` slots): ids, coordinate columns
/// and the tight box.
fn write_leaf(s: &Src, ids: &[Pair], cap: usize, dst: Dst) {
    let (d, pd, bd) = (s.d, s.pts_dim, s.bd);
    let (lo, hi) = dst.boxes[..2 * bd].split_at_mut(bd);
    lo.fill(f64::INFINITY);
    hi.fill(f64::NEG_INFINITY);
    for (i, &(_, id)) in ids.iter().enumerate() {
        dst.ids[i] = id;
        let c = &s.canon[id as usize * d..(id as usize + 1) * d];
        // Plain comparisons (no NaN: every point is checked on the way in).
        for ((l, h), &x) in lo.iter_mut().zip(hi.iter_mut()).zip(c) {
            *l = if x < *l { x } else { *l };
            *h = if x > *h { x } else { *h };
        }
        for (k, &x) in c[..pd].iter().enumerate() {
            dst.pts[k * cap + i] = x;
        }
    }
    dst.ids[ids.len()..cap].fill(NONE);
    let len = ids.len() as u32;
    dst.nodes[0] = Node::Leaf { start: dst.slot0, len, cap: cap as u32, no_split_below: 2 * len };
}

/// Builds the subtree of `ids` (cell `cell`: lower then upper, restored on return) at the
/// start of `dst`; returns the nodes and slots it took.
fn build_into(s: &Src, ids: &mut [Pair], cell: &mut [f64], dst: Dst) -> (usize, usize) {
    let (d, m) = (s.d, ids.len());
    if m <= s.leaf_size {
        let cap = s.room.max(m);
        write_leaf(s, ids, cap, dst);
        return (1, cap);
    }
    let axis = widest(cell, s.scale);
    let split = median_split_pairs(s.canon, d, ids, axis);
    let (l, r) = ids.split_at_mut(m / 2);
    let (head, mut rest) = dst.split(1, 0, s.bd, s.pts_dim);
    let (lo_was, hi_was) = (cell[axis], cell[d + axis]);
    let ((ln, ls), (rn, rs)) = if m >= PARALLEL_FROM {
        let (ln, ls) = shape(l.len(), s.leaf_size, s.room);
        let (left_dst, right_dst) = rest.re().split(ln, ls, s.bd, s.pts_dim);
        let mut right_cell = cell.to_vec();
        right_cell[axis] = split;
        cell[d + axis] = split;
        rayon::join(|| build_into(s, l, cell, left_dst), || build_into(s, r, &mut right_cell, right_dst))
    } else {
        cell[d + axis] = split;
        let (ln, ls) = build_into(s, l, cell, rest.re());
        cell[d + axis] = hi_was;
        cell[axis] = split;
        let right = build_into(s, r, cell, rest.re().split(ln, ls, s.bd, s.pts_dim).1);
        ((ln, ls), right)
    };
    (cell[axis], cell[d + axis]) = (lo_was, hi_was);
    // The node's box: the union of its children's.
    let bd = s.bd;
    let (a, b) = (&rest.boxes[..2 * bd], &rest.boxes[ln * 2 * bd..(ln + 1) * 2 * bd]);
    for k in 0..bd {
        head.boxes[k] = if a[k] < b[k] { a[k] } else { b[k] };
        head.boxes[bd + k] = if a[bd + k] > b[bd + k] { a[bd + k] } else { b[bd + k] };
    }
    let (left, right) = (rest.node0, rest.node0 + ln as u32);
    head.nodes[0] = Node::Inner { axis: axis as u32, split, left, right };
    (1 + ln + rn, ls + rs)
}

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

    /// Slots of a leaf built in bulk (of up to that many points; see [`KdTree::alloc`]).
    fn bulk_room(&self) -> usize {
        let base = if self.leaf_size == usize::MAX { 16 } else { self.leaf_size + 1 };
        self.room.of(base)
    }

    /// Builds a subtree over `ids` (not empty) after the tree's nodes and arena; returns
    /// its root.
    pub(super) fn build(&mut self, ids: &mut [u32]) -> u32 {
        self.version += 1;
        let (d, pd, bd) = (self.dim(), self.pts_dim, self.box_dim);
        let room = self.bulk_room();
        let (nodes, slots) = shape(ids.len(), self.leaf_size, room);
        let (n0, s0) = (self.nodes.len(), self.leaf_ids.len());
        self.nodes.resize(n0 + nodes, UNSET);
        self.boxes.resize((n0 + nodes) * 2 * bd, 0.0);
        self.leaf_ids.resize(s0 + slots, NONE);
        self.leaf_pts.resize((s0 + slots) * pd, 0.0);
        let (lo, hi) = self.bbox(ids);
        let mut cell = [lo, hi].concat();
        let src = Src {
            canon: &self.canon,
            d,
            pts_dim: pd,
            bd,
            scale: &self.bounder.scale,
            leaf_size: self.leaf_size,
            room,
        };
        let dst = Dst {
            nodes: &mut self.nodes[n0..],
            boxes: &mut self.boxes[n0 * 2 * bd..],
            ids: &mut self.leaf_ids[s0..],
            pts: &mut self.leaf_pts[s0 * pd..],
            node0: n0 as u32,
            slot0: s0 as u32,
        };
        let mut work: Vec<Pair> = ids.iter().map(|&i| (0, i)).collect();
        let used = build_into(&src, &mut work, &mut cell, dst);
        debug_assert_eq!(used, (nodes, slots));
        for n in n0..n0 + nodes {
            if let Node::Leaf { start, len, .. } = self.nodes[n] {
                for &i in &self.leaf_ids[start as usize..(start + len) as usize] {
                    self.leaf_of[i as usize] = n as u32;
                }
            }
        }
        n0 as u32
    }

    /// A leaf node of `ids` (box `lo`, `hi`) in the arena slots at `start` (room `cap`).
    pub(super) fn new_leaf(&mut self, ids: &[u32], start: u32, cap: u32, lo: &[f64], hi: &[f64]) -> u32 {
        for (k, &i) in ids.iter().enumerate() {
            self.put(start, cap, k, i);
        }
        let leaf = Node::Leaf { start, len: ids.len() as u32, cap, no_split_below: 2 * ids.len() as u32 };
        let n = self.new_node(leaf, lo, hi);
        for &i in ids {
            self.leaf_of[i as usize] = n;
        }
        n
    }

    /// Puts the lower half (by coordinate `axis`) of `ids` first; returns the median value.
    pub(super) fn median_split(&self, ids: &mut [u32], axis: usize) -> f64 {
        median_split(&self.canon, self.dim(), ids, axis)
    }

    /// Rebuilds the whole tree from the live points.
    pub(super) fn rebuild(&mut self) {
        self.version += 1;
        let mut ids: Vec<u32> =
            (0..self.store.alive.len() as u32).filter(|&i| self.store.alive[i as usize]).collect();
        self.nodes.clear();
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

#[cfg(test)]
mod tests {
    use super::super::KdTree;
    use super::{shape, PARALLEL_FROM};
    use crate::nn::{Linear, NearestNeighbors};
    use crate::sample::{AnyEngine, SpaceSampler};
    use crate::space::{Metric, RealVector, Se2, Space};

    /// The shape by the plain recursion, against which the O(log m) one is checked.
    fn shape_naive(m: usize, leaf: usize, room: usize) -> (usize, usize) {
        if m <= leaf {
            return (1, room.max(m));
        }
        let (a, b) = (shape_naive(m / 2, leaf, room), shape_naive(m - m / 2, leaf, room));
        (1 + a.0 + b.0, a.1 + b.1)
    }

    #[test]
    fn shape_is_the_recursion() {
        for leaf in [1, 2, 3, 12, 24, 31] {
            for m in (1..3000).chain([65_535, 100_000]) {
                assert_eq!(
                    shape(m, leaf, leaf + 1),
                    shape_naive(m, leaf, leaf + 1),
                    "m = {m}, leaf = {leaf}"
                );
            }
        }
        assert_eq!(shape(100, usize::MAX, 16), (1, 100));
    }

    /// What a build wrote, bit for bit: nodes, then boxes and coordinates, then slot ids and
    /// leaves by id.
    fn layout<M: Metric>(t: &KdTree<M>) -> (Vec<super::Node>, Vec<u64>, Vec<u32>) {
        let bits = t.boxes.iter().chain(&t.leaf_pts).map(|x| x.to_bits()).collect();
        (t.nodes.clone(), bits, [&t.leaf_ids[..], &t.leaf_of[..]].concat())
    }

    /// Past [`PARALLEL_FROM`] points the build forks: the tree is the same on 1 and on 3
    /// threads, every box holds its points, and the answers are the linear scan's.
    fn parallel_case<S: Space + Clone + Send + Sync + 'static>(space: S) {
        let d = space.dim();
        let n = 2 * PARALLEL_FROM + 777;
        let draw = |k, seed| {
            SpaceSampler::new(space.boxed_clone(), AnyEngine::new("pcg64", seed).unwrap())
                .unwrap()
                .sample_n(k)
        };
        let (pts, qs) = (draw(n, 5), draw(60, 6));
        let built = |threads| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut t = KdTree::new(space.clone());
                t.add_many(&pts).unwrap();
                t
            })
        };
        let (one, three) = (built(1), built(3));
        assert!(layout(&one) == layout(&three), "the tree depends on the number of threads");
        assert!(one.depth() >= 2);
        for (id, c) in one.canon.chunks_exact(d).enumerate().filter(|_| one.box_dim > 0) {
            let (lo, hi) = one.node_box(one.leaf_of[id]);
            assert!((0..d).all(|k| lo[k] <= c[k] && c[k] <= hi[k]), "point {id} outside its leaf's box");
        }
        let mut lin = Linear::new(space.clone());
        lin.add_many(&pts).unwrap();
        for q in qs.chunks_exact(d) {
            assert_eq!(one.nearest(q).unwrap(), lin.nearest(q).unwrap());
            assert_eq!(one.k_nearest(q, 7).unwrap(), lin.k_nearest(q, 7).unwrap());
        }
    }

    #[test]
    fn a_parallel_build_is_one_tree_whatever_the_threads() {
        parallel_case(RealVector::unit_cube(3).unwrap());
        parallel_case(Se2::new(&[0.0; 2], &[1.0; 2]).unwrap());
    }
}
