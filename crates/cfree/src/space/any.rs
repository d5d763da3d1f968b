//! [`AnySpace`]: every cfree space behind one enum, for spaces chosen at run time (scene
//! files, the command line, Python) without a virtual call per distance: each method is one
//! `match` whose arms inline the concrete space's code. A space defined outside the crate (a
//! Python class, through the bindings) joins as [`AnySpace::Custom`]: one virtual call per
//! method, and an opaque topology unless it says more, so the kd-tree scans one leaf (exact,
//! as the linear scan; GNAT prunes by the triangle inequality), informed planners reject
//! samples by the metric's heuristic and KPIECE projects on the first two coordinates, as for
//! the car spaces.

use super::{Compound, Metric, RealVector, Se2, Se3, So2, So3, Space, Topology};
use crate::Result;

/// Any of cfree's spaces.
#[derive(Debug, Clone)]
pub enum AnySpace {
    /// R^n with an Lp norm.
    Real(RealVector),
    /// SO(2).
    So2(So2),
    /// SO(3).
    So3(So3),
    /// SE(2).
    Se2(Se2),
    /// SE(3).
    Se3(Se3),
    /// A weighted compound.
    Compound(Compound),
    /// Dubins car poses.
    Dubins(super::DubinsSpace),
    /// Reeds–Shepp car poses.
    ReedsShepp(super::ReedsSheppSpace),
    /// A space defined outside cfree (the Python bindings' user spaces): it must satisfy
    /// [`Space`]'s contract (a metric, constant-speed geodesics, `map_unit` uniform).
    Custom(Box<dyn Space>),
}

macro_rules! each {
    ($self:ident, $s:ident => $e:expr) => {
        match $self {
            AnySpace::Real($s) => $e,
            AnySpace::So2($s) => $e,
            AnySpace::So3($s) => $e,
            AnySpace::Se2($s) => $e,
            AnySpace::Se3($s) => $e,
            AnySpace::Compound($s) => $e,
            AnySpace::Dubins($s) => $e,
            AnySpace::ReedsShepp($s) => $e,
            AnySpace::Custom($s) => $e,
        }
    };
}

impl Metric for AnySpace {
    #[inline]
    fn dim(&self) -> usize {
        each!(self, s => s.dim())
    }
    #[inline]
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        each!(self, s => s.distance(a, b))
    }
    #[inline]
    fn distance_within(&self, a: &[f64], b: &[f64], limit: f64) -> Option<f64> {
        each!(self, s => s.distance_within(a, b, limit))
    }
    fn check(&self, q: &[f64]) -> Result<()> {
        each!(self, s => s.check(q))
    }
    fn topology(&self) -> Topology {
        each!(self, s => s.topology())
    }
    fn is_symmetric(&self) -> bool {
        each!(self, s => s.is_symmetric())
    }
}

impl Space for AnySpace {
    fn unit_dim(&self) -> usize {
        each!(self, s => s.unit_dim())
    }
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        each!(self, s => s.interpolate(a, b, t, out))
    }
    fn map_unit(&self, u: &[f64], out: &mut [f64]) {
        each!(self, s => s.map_unit(u, out))
    }
    fn enforce_bounds(&self, q: &mut [f64]) {
        each!(self, s => s.enforce_bounds(q))
    }
    fn satisfies_bounds(&self, q: &[f64]) -> bool {
        each!(self, s => s.satisfies_bounds(q))
    }
    fn max_extent(&self) -> f64 {
        each!(self, s => s.max_extent())
    }
    fn extent_fraction(&self, a: &[f64], b: &[f64]) -> f64 {
        each!(self, s => s.extent_fraction(a, b))
    }
    fn name(&self) -> String {
        each!(self, s => s.name())
    }
    fn boxed_clone(&self) -> Box<dyn Space> {
        Box::new(self.clone())
    }
}

macro_rules! from {
    ($t:ty, $v:ident) => {
        impl From<$t> for AnySpace {
            fn from(s: $t) -> Self {
                AnySpace::$v(s)
            }
        }
    };
}
from!(RealVector, Real);
from!(So2, So2);
from!(So3, So3);
from!(Se2, Se2);
from!(Se3, Se3);
from!(Compound, Compound);
