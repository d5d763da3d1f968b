//! Nearest-neighbour search over any cfree metric: linear scan, kd-tree and GNAT.
//!
//! One trait, [`NearestNeighbors`], three structures with one contract: the same answers
//! as the linear scan, exactly, with ties broken by id (smaller id first). Results are
//! sorted by (distance, id). Ids are stable integers handed out by `add` in insertion order;
//! `clear` empties the structure and starts ids at 0 again.
//!
//! | structure | build | `add` | `remove` | query | when |
//! |---|---|---|---|---|---|
//! | [`Linear`] | O(n) | O(1) | O(1) | O(n) | small n, or any metric at all |
//! | [`KdTree`] | O(n log n + d n) | O(log n) amortised | O(leaf) | ~O(log n) for n ≫ 2^d | R^n, SO(2), SO(3), SE(2), SE(3), compounds |
//! | [`Gnat`] | O(n m log_m n) | O(m log_m n) | O(1) + amortised rebuild | ~logarithmic in practice | any metric, high dimension, clustered data |
//!
//! ```
//! use cfree::nn::{KdTree, NearestNeighbors};
//! use cfree::space::Se3;
//! let mut tree = KdTree::new(Se3::new(&[0.0; 3], &[1.0; 3])?);
//! let a = tree.add(&[0.5, 0.5, 0.5, 0.0, 0.0, 0.0, 1.0])?; // ids are stable integers
//! let b = tree.add(&[0.9, 0.9, 0.9, 0.0, 0.0, 0.0, 1.0])?;
//! // −q is the same rotation as q.
//! let near = tree.nearest(&[0.4, 0.5, 0.5, 0.0, 0.0, 0.0, -1.0])?.unwrap();
//! assert_eq!(near.id, a);
//! let knn = tree.k_nearest(&[0.8, 0.9, 0.9, 0.0, 0.0, 0.0, 1.0], 10)?; // sorted by (distance, id)
//! assert_eq!(knn.iter().map(|n| n.id).collect::<Vec<_>>(), vec![b, a]);
//! assert!(tree.k_nearest(&[0.5; 7], 0).is_err()); // k = 0 (and the quaternion) is bad input
//! # Ok::<(), cfree::Error>(())
//! ```
//!
//! Every query checks its input first: a point of the wrong dimension, NaN or infinite
//! coordinates, an unnormalised quaternion, k = 0, a negative or NaN radius, or an unknown
//! id is a clear [`crate::Error`], and the structure is left as it was.

/// The query methods of [`NearestNeighbors`], written once for every structure, inside its
/// `impl NearestNeighbors`: each builds its collector (see [`nearest_by`] and the others) and
/// hands it to the structure's `collect(q, collector)`, which checks `q`, runs the search and
/// counts the distance evaluations.
macro_rules! queries_by_collect {
    () => {
        fn nearest(&self, q: &[f64]) -> $crate::Result<Option<$crate::nn::Neighbor>> {
            $crate::nn::nearest_by(|c| self.collect(q, c))
        }

        fn k_nearest(&self, q: &[f64], k: usize) -> $crate::Result<Vec<$crate::nn::Neighbor>> {
            $crate::nn::k_nearest_by(k, |c| self.collect(q, c))
        }

        fn within_radius(&self, q: &[f64], r: f64) -> $crate::Result<Vec<$crate::nn::Neighbor>> {
            $crate::nn::within_radius_by(r, |c| self.collect(q, c))
        }

        fn within_radius_into(
            &self,
            q: &[f64],
            r: f64,
            out: &mut Vec<$crate::nn::Neighbor>,
        ) -> $crate::Result<()> {
            $crate::nn::within_radius_into_by(r, out, |c| self.collect(q, c))
        }

        fn within_radius_unsorted(&self, q: &[f64], r: f64) -> $crate::Result<Vec<$crate::nn::Neighbor>> {
            $crate::nn::within_radius_unsorted_by(r, |c| self.collect(q, c))
        }

        fn within_radius_at_most(
            &self,
            q: &[f64],
            r: f64,
            max: usize,
        ) -> $crate::Result<Option<Vec<$crate::nn::Neighbor>>> {
            $crate::nn::within_radius_at_most_by(r, max, |c| self.collect(q, c))
        }
    };
}

mod bound;
mod gnat;
mod kdtree;
mod kind;
mod linear;

pub use gnat::{Gnat, GNAT_DEFAULT_DEGREE, GNAT_DEFAULT_LEAF_SIZE, GNAT_MAX_DEGREE, GNAT_MIN_DEGREE};
pub use kdtree::{KdTree, KDTREE_DEFAULT_LEAF_SIZE, KDTREE_FLAT_LEAF_SIZE};
pub use kind::NnKind;
pub use linear::Linear;

use crate::space::Metric;
use crate::{Error, Result};

/// A point found by a query: its id and its distance to the query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbor {
    /// The id `add` returned for the point.
    pub id: usize,
    /// Its distance to the query.
    pub distance: f64,
}

/// The names accepted by [`AnyNearestNeighbors::new`].
pub const NN_NAMES: [&str; 3] = ["linear", "kdtree", "gnat"];

/// A nearest-neighbour structure over a metric.
pub trait NearestNeighbors {
    /// Dimension of the points.
    fn dim(&self) -> usize;

    /// Inserts one point; returns its id.
    fn add(&mut self, q: &[f64]) -> Result<usize>;

    /// Inserts many points (flat, stride `dim`), building in bulk where the structure can;
    /// returns their ids in order. Nothing is inserted if any point is invalid.
    fn add_many(&mut self, points: &[f64]) -> Result<Vec<usize>>;

    /// Removes the point with id `id`.
    fn remove(&mut self, id: usize) -> Result<()>;

    /// Removes every point in `ids`, or none: every id is checked first (stored, and listed
    /// once), then they are removed, so an error leaves the structure as it was.
    /// O(n log n) for the checks plus n removals.
    fn remove_many(&mut self, ids: &[usize]) -> Result<()> {
        let mut sorted: Vec<(usize, usize)> =
            ids.iter().copied().enumerate().map(|(i, id)| (id, i)).collect();
        sorted.sort_unstable();
        for w in sorted.windows(2) {
            if w[0].0 == w[1].0 {
                return Err(Error::invalid(
                    format!("ids[{}]", w[1].1.max(w[0].1)),
                    w[1].0,
                    "this id is listed twice",
                ));
            }
        }
        for (i, &id) in ids.iter().enumerate() {
            if self.point(id).is_none() {
                return Err(Error::invalid(
                    format!("ids[{i}]"),
                    id,
                    "no stored point has this id (never added, or removed already)",
                ));
            }
        }
        for &id in ids {
            self.remove(id)?;
        }
        Ok(())
    }

    /// The nearest point to `q`, or `None` when the structure is empty.
    fn nearest(&self, q: &[f64]) -> Result<Option<Neighbor>>;

    /// The `k` ≥ 1 nearest points to `q`, sorted by (distance, id); fewer when `len() < k`.
    fn k_nearest(&self, q: &[f64], k: usize) -> Result<Vec<Neighbor>>;

    /// Every point within distance `r` ≥ 0 of `q` (inclusive), sorted by (distance, id).
    fn within_radius(&self, q: &[f64], r: f64) -> Result<Vec<Neighbor>>;

    /// Appends to `out` the points [`Self::within_radius`] returns, in its order: for batches
    /// of queries, whose answers then share one buffer (no allocation per query once `out`
    /// has grown; rows are told apart by the caller's offsets). On error `out` is unchanged.
    fn within_radius_into(&self, q: &[f64], r: f64, out: &mut Vec<Neighbor>) -> Result<()> {
        out.extend(self.within_radius(q, r)?);
        Ok(())
    }

    /// The same points as [`Self::within_radius`] in no particular order (no sort: for
    /// callers that count the neighbours or visit each, like EST's density).
    fn within_radius_unsorted(&self, q: &[f64], r: f64) -> Result<Vec<Neighbor>> {
        self.within_radius(q, r)
    }

    /// The points within `r` of `q`, unsorted, when there are at most `max` of them; `None`
    /// when there are more (the kd-tree stops searching as soon as it has found `max + 1`:
    /// EST's density rejection needs the count only up to its threshold).
    fn within_radius_at_most(&self, q: &[f64], r: f64, max: usize) -> Result<Option<Vec<Neighbor>>> {
        let v = self.within_radius_unsorted(q, r)?;
        Ok((v.len() <= max).then_some(v))
    }

    /// Number of points stored.
    fn len(&self) -> usize;

    /// Whether no point is stored.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Removes every point; ids start at 0 again.
    fn clear(&mut self);

    /// The coordinates of point `id`, if it is stored.
    fn point(&self, id: usize) -> Option<&[f64]>;

    /// Distance evaluations made by queries and insertions so far (a cost counter).
    fn distance_evaluations(&self) -> u64;
}

/// Shared point storage: coordinates by id and which ids are alive.
#[derive(Debug, Clone, Default)]
pub(crate) struct Store {
    pub dim: usize,
    pub coords: Vec<f64>,
    pub alive: Vec<bool>,
    pub live: usize,
}

impl Store {
    pub fn new(dim: usize) -> Self {
        Store { dim, coords: vec![], alive: vec![], live: 0 }
    }

    pub fn push(&mut self, q: &[f64]) -> usize {
        self.coords.extend_from_slice(q);
        self.alive.push(true);
        self.live += 1;
        self.alive.len() - 1
    }

    #[inline]
    pub fn get(&self, id: usize) -> &[f64] {
        &self.coords[id * self.dim..(id + 1) * self.dim]
    }

    pub fn point(&self, id: usize) -> Option<&[f64]> {
        (id < self.alive.len() && self.alive[id]).then(|| self.get(id))
    }

    pub fn kill(&mut self, id: usize) -> Result<()> {
        if id >= self.alive.len() || !self.alive[id] {
            return Err(Error::invalid(
                "id",
                id,
                if id >= self.alive.len() {
                    "no point was added with this id"
                } else {
                    "this point was removed already"
                },
            ));
        }
        self.alive[id] = false;
        self.live -= 1;
        Ok(())
    }

    pub fn clear(&mut self) {
        self.coords.clear();
        self.alive.clear();
        self.live = 0;
    }
}

/// Validates a batch of points before anything is inserted.
pub(crate) fn check_batch<M: Metric + ?Sized>(metric: &M, points: &[f64]) -> Result<()> {
    let d = metric.dim();
    if !points.len().is_multiple_of(d) {
        return Err(Error::invalid(
            "points",
            points.len(),
            format!("length must be a multiple of dim = {d}"),
        ));
    }
    for (i, q) in points.chunks_exact(d).enumerate() {
        metric.check(q).map_err(|e| match e {
            Error::Invalid { what, value, why } => {
                Error::Invalid { what: format!("point {i}: {what}"), value, why }
            }
            other => other,
        })?;
    }
    Ok(())
}

pub(crate) fn check_k(k: usize) -> Result<()> {
    if k == 0 {
        return Err(Error::invalid("k", k, "k must be at least 1"));
    }
    Ok(())
}

pub(crate) fn check_radius(r: f64) -> Result<()> {
    if r.is_nan() || r < 0.0 {
        return Err(Error::invalid("radius", r, "the radius must be ≥ 0 (and not NaN)"));
    }
    Ok(())
}

/// Lexicographic (distance, id) order: the tie-break every structure uses.
#[inline]
pub(crate) fn better(d: f64, id: usize, than_d: f64, than_id: usize) -> bool {
    d < than_d || (d == than_d && id < than_id)
}

/// Adds `n` to a structure's distance-evaluation counter: a load and a store, not a locked
/// add (~20 cycles a query on x86-64). The count is a statistic: queries made from several
/// threads at once may lose some of each other's counts, never corrupt one.
#[inline(always)]
pub(crate) fn count(c: &std::sync::atomic::AtomicU64, n: u64) {
    use std::sync::atomic::Ordering::Relaxed;
    c.store(c.load(Relaxed).wrapping_add(n), Relaxed);
}

/// Slack added to pruning thresholds so that rounding in a lower bound never prunes a point
/// whose computed distance ties the current best.
#[inline]
pub(crate) fn slack(t: f64) -> f64 {
    t + 1e-12 * (1.0 + t)
}

/// The k best (distance, id) pairs seen so far, kept sorted.
#[derive(Debug, Clone)]
pub(crate) struct KBest {
    k: usize,
    items: Vec<Neighbor>,
}

impl KBest {
    pub fn new(k: usize) -> Self {
        KBest { k, items: Vec::with_capacity(k.min(1024) + 1) }
    }

    /// The pruning threshold: the k-th best distance, or ∞ while fewer than k are known.
    #[inline]
    pub fn threshold(&self) -> f64 {
        if self.items.len() < self.k {
            f64::INFINITY
        } else {
            self.items[self.k - 1].distance
        }
    }

    #[inline]
    pub fn offer(&mut self, id: usize, d: f64) {
        if self.items.len() == self.k {
            let w = self.items[self.k - 1];
            if !better(d, id, w.distance, w.id) {
                return;
            }
            self.items.pop();
        }
        // Insertion from the back: k is small, and most offers land near the end.
        self.items.push(Neighbor { id, distance: d });
        let mut i = self.items.len() - 1;
        while i > 0 && better(d, id, self.items[i - 1].distance, self.items[i - 1].id) {
            self.items.swap(i, i - 1);
            i -= 1;
        }
    }

    pub fn into_vec(self) -> Vec<Neighbor> {
        self.items
    }
}

/// Sorts radius results by (distance, id).
pub(crate) fn sort_neighbors(v: &mut [Neighbor]) {
    v.sort_unstable_by(|a, b| a.distance.total_cmp(&b.distance).then(a.id.cmp(&b.id)));
}

/// What a search does with its candidates — keep the nearest, the k nearest, or all within
/// r — and the radius beyond which it may prune. Interior mutability lets the search read
/// the threshold while it offers candidates.
pub(crate) trait Collect {
    /// Offers the point `id` at distance `d`.
    fn offer(&self, id: usize, d: f64);

    /// The current pruning radius (∞ until k candidates are known).
    fn threshold(&self) -> f64;

    /// Whether the collector keeps the one nearest point only (a leaf scan may then offer its
    /// closest candidate first: the threshold falls before the rest are compared).
    const NEAREST: bool = false;

    /// Whether the search may stop now (the collector has what it needs).
    #[inline(always)]
    fn done(&self) -> bool {
        false
    }

    /// Offers a candidate by its squared Euclidean distance; the square root is taken only
    /// when the candidate can matter.
    #[inline]
    fn offer_squared(&self, id: usize, s: f64) {
        let t = self.threshold();
        if s <= slack(t * t) {
            self.offer(id, s.sqrt());
        }
    }
}

/// Keeps the nearest candidate, ties by id.
pub(crate) struct BestOne(std::cell::Cell<(f64, usize)>);

impl Collect for BestOne {
    const NEAREST: bool = true;

    #[inline]
    fn offer(&self, id: usize, d: f64) {
        let (bd, bi) = self.0.get();
        if better(d, id, bd, bi) {
            self.0.set((d, id));
        }
    }

    #[inline]
    fn threshold(&self) -> f64 {
        self.0.get().0
    }
}

/// Keeps the k nearest candidates.
/// The list, and its threshold copied out after every change.
pub(crate) struct BestK(std::cell::RefCell<KBest>, std::cell::Cell<f64>);

impl Collect for BestK {
    #[inline(always)]
    fn offer(&self, id: usize, d: f64) {
        if d <= self.1.get() {
            let mut b = self.0.borrow_mut();
            b.offer(id, d);
            self.1.set(b.threshold());
        }
    }

    /// Read from a copy kept beside the list (no borrow per leaf point).
    #[inline]
    fn threshold(&self) -> f64 {
        self.1.get()
    }
}

/// Keeps every candidate within a radius.
pub(crate) struct WithinRadius {
    r: f64,
    /// Stop once more than this many are found.
    max: usize,
    out: std::cell::RefCell<Vec<Neighbor>>,
}

impl Collect for WithinRadius {
    #[inline]
    fn offer(&self, id: usize, d: f64) {
        if d <= self.r {
            self.out.borrow_mut().push(Neighbor { id, distance: d });
        }
    }

    #[inline]
    fn threshold(&self) -> f64 {
        self.r
    }

    #[inline]
    fn done(&self) -> bool {
        self.out.borrow().len() > self.max
    }
}

/// The three queries of [`NearestNeighbors`] from one `collect(q, collector)` that checks
/// `q`, runs the structure's search and counts its distance evaluations.
pub(crate) fn nearest_by(collect: impl FnOnce(&BestOne) -> Result<()>) -> Result<Option<Neighbor>> {
    let c = BestOne(std::cell::Cell::new((f64::INFINITY, usize::MAX)));
    collect(&c)?;
    let (d, id) = c.0.get();
    Ok((id != usize::MAX).then_some(Neighbor { id, distance: d }))
}

/// See [`nearest_by`].
pub(crate) fn k_nearest_by(k: usize, collect: impl FnOnce(&BestK) -> Result<()>) -> Result<Vec<Neighbor>> {
    check_k(k)?;
    let kb = KBest::new(k);
    let t = kb.threshold();
    let c = BestK(std::cell::RefCell::new(kb), std::cell::Cell::new(t));
    collect(&c)?;
    Ok(c.0.into_inner().into_vec())
}

/// See [`nearest_by`].
pub(crate) fn within_radius_by(
    r: f64,
    collect: impl FnOnce(&WithinRadius) -> Result<()>,
) -> Result<Vec<Neighbor>> {
    let mut out = within_radius_unsorted_by(r, collect)?;
    sort_neighbors(&mut out);
    Ok(out)
}

/// See [`NearestNeighbors::within_radius_into`]: the search collects straight into `out`.
pub(crate) fn within_radius_into_by(
    r: f64,
    out: &mut Vec<Neighbor>,
    collect: impl FnOnce(&WithinRadius) -> Result<()>,
) -> Result<()> {
    check_radius(r)?;
    let start = out.len();
    let c = WithinRadius { r, max: usize::MAX, out: std::cell::RefCell::new(std::mem::take(out)) };
    let found = collect(&c);
    *out = c.out.into_inner();
    if found.is_err() {
        out.truncate(start);
    }
    found?;
    sort_neighbors(&mut out[start..]);
    Ok(())
}

/// See [`nearest_by`]: the points within `r` in the order the search found them.
pub(crate) fn within_radius_unsorted_by(
    r: f64,
    collect: impl FnOnce(&WithinRadius) -> Result<()>,
) -> Result<Vec<Neighbor>> {
    Ok(within_radius_at_most_by(r, usize::MAX, collect)?.expect("no limit"))
}

/// See [`NearestNeighbors::within_radius_at_most`].
pub(crate) fn within_radius_at_most_by(
    r: f64,
    max: usize,
    collect: impl FnOnce(&WithinRadius) -> Result<()>,
) -> Result<Option<Vec<Neighbor>>> {
    check_radius(r)?;
    let c = WithinRadius { r, max, out: std::cell::RefCell::new(vec![]) };
    collect(&c)?;
    let out = c.out.into_inner();
    Ok((out.len() <= max).then_some(out))
}

/// Any of the three structures, chosen by name (one of [`NN_NAMES`]).
// One value per planner tree or roadmap: its size does not matter, an indirection on every
// query (boxing the kd-tree) would.
#[allow(clippy::large_enum_variant)]
pub enum AnyNearestNeighbors<M: Metric + Clone> {
    /// `linear`
    Linear(Linear<M>),
    /// `kdtree`
    KdTree(KdTree<M>),
    /// `gnat`
    Gnat(Gnat<M>),
}

impl<M: Metric + Clone> AnyNearestNeighbors<M> {
    /// The structure called `name` over `metric`, with default parameters. For a metric that
    /// is not symmetric ([`Metric::is_symmetric`], Dubins) the kd-tree and GNAT would not be
    /// exact, so every name gives the linear scan (see [`AnyNearestNeighbors::name`]).
    pub fn new(name: &str, metric: M) -> Result<Self> {
        if !metric.is_symmetric() && NN_NAMES.contains(&name) {
            return Ok(AnyNearestNeighbors::Linear(Linear::new(metric)));
        }
        Ok(match name {
            "linear" => AnyNearestNeighbors::Linear(Linear::new(metric)),
            "kdtree" => AnyNearestNeighbors::KdTree(KdTree::new(metric)),
            "gnat" => AnyNearestNeighbors::Gnat(Gnat::new(metric)),
            _ => {
                return Err(Error::UnknownName {
                    what: "nn".into(),
                    name: name.into(),
                    expected: NN_NAMES.join(", "),
                })
            }
        })
    }
}

impl<M: Metric + Clone> AnyNearestNeighbors<M> {
    /// The name of the structure in use (one of [`NN_NAMES`]).
    pub fn name(&self) -> &'static str {
        match self {
            AnyNearestNeighbors::Linear(_) => "linear",
            AnyNearestNeighbors::KdTree(_) => "kdtree",
            AnyNearestNeighbors::Gnat(_) => "gnat",
        }
    }
}

/// Each listed method of [`NearestNeighbors`], forwarded to the structure in use (one
/// invocation for the `&self` methods, one for the `&mut self` ones).
macro_rules! forward_to_any {
    (@match $self:ident, $name:ident($($arg:ident),*)) => {
        match $self {
            AnyNearestNeighbors::Linear(s) => s.$name($($arg),*),
            AnyNearestNeighbors::KdTree(s) => s.$name($($arg),*),
            AnyNearestNeighbors::Gnat(s) => s.$name($($arg),*),
        }
    };
    ($(fn $name:ident(&self $(, $arg:ident: $ty:ty)*) $(-> $ret:ty)?;)*) => {
        $(fn $name(&self $(, $arg: $ty)*) $(-> $ret)? {
            forward_to_any!(@match self, $name($($arg),*))
        })*
    };
    ($(fn $name:ident(&mut self $(, $arg:ident: $ty:ty)*) $(-> $ret:ty)?;)*) => {
        $(fn $name(&mut self $(, $arg: $ty)*) $(-> $ret)? {
            forward_to_any!(@match self, $name($($arg),*))
        })*
    };
}

impl<M: Metric + Clone> NearestNeighbors for AnyNearestNeighbors<M> {
    forward_to_any! {
        fn dim(&self) -> usize;
        fn nearest(&self, q: &[f64]) -> Result<Option<Neighbor>>;
        fn k_nearest(&self, q: &[f64], k: usize) -> Result<Vec<Neighbor>>;
        fn within_radius(&self, q: &[f64], r: f64) -> Result<Vec<Neighbor>>;
        fn within_radius_unsorted(&self, q: &[f64], r: f64) -> Result<Vec<Neighbor>>;
        fn within_radius_into(&self, q: &[f64], r: f64, out: &mut Vec<Neighbor>) -> Result<()>;
        fn within_radius_at_most(&self, q: &[f64], r: f64, max: usize) -> Result<Option<Vec<Neighbor>>>;
        fn len(&self) -> usize;
        fn point(&self, id: usize) -> Option<&[f64]>;
        fn distance_evaluations(&self) -> u64;
    }
    forward_to_any! {
        fn add(&mut self, q: &[f64]) -> Result<usize>;
        fn add_many(&mut self, points: &[f64]) -> Result<Vec<usize>>;
        fn remove(&mut self, id: usize) -> Result<()>;
        fn clear(&mut self);
    }
}

#[cfg(test)]
mod tests;
