//! The linear scan: the reference every other structure is tested against, and the fastest
//! choice below a few hundred points. Points live densely in one flat array (removal swaps
//! the last point into the hole), so a query is one pass over contiguous memory that the
//! compiler vectorises for the Lp metrics. O(n) per query, O(1) per insert and remove.

use super::{check_batch, Collect, NearestNeighbors, Store};
use crate::space::Metric;
use crate::Result;
use std::sync::atomic::{AtomicU64, Ordering};

/// Exhaustive search.
pub struct Linear<M> {
    metric: M,
    store: Store,
    /// Dense copies of the live points, and their ids.
    dense: Vec<f64>,
    ids: Vec<usize>,
    /// Position of each id in `ids` (usize::MAX when removed).
    slot: Vec<usize>,
    evals: AtomicU64,
}

impl<M: Metric> Linear<M> {
    /// An empty linear scan over `metric`.
    pub fn new(metric: M) -> Self {
        let d = metric.dim();
        Linear {
            metric,
            store: Store::new(d),
            dense: vec![],
            ids: vec![],
            slot: vec![],
            evals: AtomicU64::new(0),
        }
    }

    /// The metric.
    pub fn metric(&self) -> &M {
        &self.metric
    }

    fn push(&mut self, q: &[f64]) -> usize {
        let id = self.store.push(q);
        self.dense.extend_from_slice(q);
        self.slot.push(self.ids.len());
        self.ids.push(id);
        id
    }

    /// Checks `q` and offers every live point (the reference: plain distances, no pruning).
    #[inline]
    fn collect<C: Collect>(&self, q: &[f64], c: &C) -> Result<()> {
        self.metric.check(q)?;
        let d = self.store.dim;
        for (p, &id) in self.dense.chunks_exact(d).zip(&self.ids) {
            c.offer(id, self.metric.distance(p, q));
        }
        super::count(&self.evals, self.ids.len() as u64);
        Ok(())
    }
}

impl<M: Metric> NearestNeighbors for Linear<M> {
    fn dim(&self) -> usize {
        self.store.dim
    }

    fn add(&mut self, q: &[f64]) -> Result<usize> {
        self.metric.check(q)?;
        Ok(self.push(q))
    }

    fn add_many(&mut self, points: &[f64]) -> Result<Vec<usize>> {
        check_batch(&self.metric, points)?;
        Ok(points.chunks_exact(self.store.dim).map(|q| self.push(q)).collect())
    }

    fn remove(&mut self, id: usize) -> Result<()> {
        self.store.kill(id)?;
        let d = self.store.dim;
        let s = self.slot[id];
        let last = self.ids.len() - 1;
        if s != last {
            let moved = self.ids[last];
            self.dense.copy_within(last * d..(last + 1) * d, s * d);
            self.ids[s] = moved;
            self.slot[moved] = s;
        }
        self.ids.pop();
        self.dense.truncate(last * d);
        self.slot[id] = usize::MAX;
        Ok(())
    }

    queries_by_collect!();

    fn len(&self) -> usize {
        self.store.live
    }

    fn clear(&mut self) {
        self.store.clear();
        self.dense.clear();
        self.ids.clear();
        self.slot.clear();
    }

    fn point(&self, id: usize) -> Option<&[f64]> {
        self.store.point(id)
    }

    fn distance_evaluations(&self) -> u64 {
        self.evals.load(Ordering::Relaxed)
    }
}
