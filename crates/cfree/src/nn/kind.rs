//! [`NnKind`]: which nearest-neighbour structure, the typed choice behind the names
//! [`super::NN_NAMES`] (parsed with `FromStr` at the edges, error `nn`), and
//! [`AnyNearestNeighbors::from_kind`], which builds it. Costs nothing at query time.

use super::{AnyNearestNeighbors, Gnat, KdTree, Linear};
use crate::space::Metric;

named_choice! {
    /// Which nearest-neighbour structure.
    pub enum NnKind("nn") {
        /// [`Linear`]: the scan.
        Linear = "linear",
        /// [`KdTree`]
        KdTree = "kdtree",
        /// [`Gnat`]
        Gnat = "gnat",
    }
}

impl<M: Metric + Clone> AnyNearestNeighbors<M> {
    /// The structure `kind` over `metric`, with default parameters. For a metric that is not
    /// symmetric ([`Metric::is_symmetric`], Dubins) the kd-tree and GNAT would not be exact,
    /// so every kind gives the linear scan (see [`AnyNearestNeighbors::name`]).
    pub fn from_kind(kind: NnKind, metric: M) -> Self {
        if !metric.is_symmetric() {
            return AnyNearestNeighbors::Linear(Linear::new(metric));
        }
        match kind {
            NnKind::Linear => AnyNearestNeighbors::Linear(Linear::new(metric)),
            NnKind::KdTree => AnyNearestNeighbors::KdTree(KdTree::new(metric)),
            NnKind::Gnat => AnyNearestNeighbors::Gnat(Gnat::new(metric)),
        }
    }

    /// Which structure is in use.
    pub fn kind(&self) -> NnKind {
        match self {
            AnyNearestNeighbors::Linear(_) => NnKind::Linear,
            AnyNearestNeighbors::KdTree(_) => NnKind::KdTree,
            AnyNearestNeighbors::Gnat(_) => NnKind::Gnat,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::NnKind;

    #[test]
    fn kinds_are_the_names_any_nearest_neighbors_takes() {
        assert_eq!(NnKind::NAMES, super::super::NN_NAMES);
        for k in NnKind::ALL {
            assert_eq!(k.name().parse::<NnKind>(), Ok(k));
        }
        let e = "octree".parse::<NnKind>().unwrap_err().to_string();
        assert_eq!(e, "unknown nn 'octree' (expected one of: linear, kdtree, gnat)");
    }
}
