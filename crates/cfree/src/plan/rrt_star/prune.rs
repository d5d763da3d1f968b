//! Tree pruning for Informed RRT*, as OMPL's `RRTstar::pruneTree` (with
//! `setAdmissibleCostToCome(true)`, InformedRRTstar's setting): once the best cost has
//! improved by more than [`PRUNE_THRESHOLD`] (a fraction) since the last pruning, every node
//! whose solution heuristic — an admissible estimate of the best path through it, h(start, x)
//! combined with h(x, goal) — exceeds the best cost is removed, unless a descendant is kept
//! (OMPL keeps such chains: removing them would orphan their subtrees). The start and the
//! best goal node are always kept, so the best path survives. Kept nodes are renumbered in
//! their old order (the same seed still gives the same tree) into a fresh nearest-neighbour
//! structure. Cost: one heuristic a node and, when anything is removed, one rebuild of the
//! structure, O(n log n); at most log(c_first / c_best) / log(1 / (1 − threshold)) times.

use super::StarTree;
use crate::nn::{AnyNearestNeighbors, NearestNeighbors};
use crate::space::Space;
use crate::Result;

/// The fraction the best cost must improve by since the last pruning before the tree is
/// pruned again (OMPL's `pruneThreshold_`, 0.05).
pub(crate) const PRUNE_THRESHOLD: f64 = 0.05;

/// Whether a best cost of `best` prunes a tree last pruned at `pruned` (+∞: never).
pub(super) fn due(pruned: f64, best: f64) -> bool {
    !pruned.is_finite() || ((best - pruned) / pruned).abs() > PRUNE_THRESHOLD
}

/// Removes from `star` the nodes that `keep` rejects and that have no kept descendant, the
/// root (node 0) and `best_goal` always kept; the structure is rebuilt from `fresh`. Returns
/// how many nodes were removed.
pub(super) fn prune<S: Space + Clone>(
    star: &mut StarTree<S>,
    fresh: AnyNearestNeighbors<S>,
    best_goal: usize,
    keep: &dyn Fn(&[f64]) -> bool,
) -> Result<usize> {
    let n = star.tree.len();
    let mut kept = vec![false; n];
    kept[0] = true;
    for v in 0..n {
        if kept[v] || !(v == best_goal || keep(star.tree.point(v))) {
            continue;
        }
        // Keep v and its ancestors up to the first kept one.
        let mut u = v;
        while !kept[u] {
            kept[u] = true;
            u = star.tree.parent[u];
        }
    }
    let removed = kept.iter().filter(|&&k| !k).count();
    if removed == 0 {
        return Ok(0);
    }
    let mut new_id = vec![usize::MAX; n];
    let d = star.tree.nn.dim();
    let mut points = Vec::with_capacity((n - removed) * d);
    for v in (0..n).filter(|&v| kept[v]) {
        new_id[v] = points.len() / d.max(1);
        points.extend_from_slice(star.tree.point(v));
    }
    let mut nn = fresh;
    let ids = nn.add_many(&points)?;
    debug_assert!(ids.iter().enumerate().all(|(i, &id)| i == id));
    let keep_of = |v: &usize| kept[*v];
    let old: Vec<usize> = (0..n).filter(keep_of).collect();
    let parent = old.iter().map(|&v| new_id[star.tree.parent[v]]).collect();
    star.tree = super::Tree::from_parts((nn, parent));
    star.cost = old.iter().map(|&v| star.cost[v]).collect();
    star.edge = old.iter().map(|&v| star.edge[v]).collect();
    let mut children = vec![vec![]; old.len()];
    for (id, &p) in star.tree.parent.iter().enumerate() {
        if p != id {
            children[p].push(id);
        }
    }
    star.children = children;
    star.goals = star.goals.iter().filter(|g| kept[**g]).map(|&g| new_id[g]).collect();
    Ok(removed)
}
