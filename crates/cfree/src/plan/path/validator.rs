//! What the path operations ask of the world: whether a state is valid and whether a motion
//! is ([`PathValidator`]), with the two implementations of `crate::local`: discrete
//! (states at a resolution, OMPL's contract) and certified (every state proven free by
//! clearance queries). Cost: that of the underlying validator per call.

use crate::local::{CertifiedValidator, Clearance, Known, MotionValidator};
use crate::space::Space;

/// State and motion validity for the path operations.
pub trait PathValidator {
    /// Whether state `q` is valid.
    fn state(&mut self, q: &[f64]) -> bool;

    /// Whether the motion a → b (along the space's interpolation) is valid; the endpoints
    /// `known` names are taken as valid.
    fn motion(&mut self, a: &[f64], b: &[f64], known: Known) -> bool;
}

impl<P: PathValidator + ?Sized> PathValidator for &mut P {
    fn state(&mut self, q: &[f64]) -> bool {
        (**self).state(q)
    }

    fn motion(&mut self, a: &[f64], b: &[f64], known: Known) -> bool {
        (**self).motion(a, b, known)
    }
}

/// Discrete validation: a [`MotionValidator`] and a state checker.
#[derive(Debug)]
pub struct DiscretePathValidator<S, V> {
    /// The motion validator (its resolution, its check count).
    pub validator: MotionValidator<S>,
    /// The state checker.
    pub is_valid: V,
}

impl<S: Space, V: FnMut(&[f64]) -> bool> DiscretePathValidator<S, V> {
    /// Validates at `resolution` (a fraction of the space's extent, OMPL's default 0.01;
    /// errors as [`MotionValidator::new`]).
    pub fn new(space: S, resolution: f64, is_valid: V) -> crate::Result<Self> {
        Ok(DiscretePathValidator { validator: MotionValidator::new(space, resolution)?, is_valid })
    }
}

impl<S: Space, V: FnMut(&[f64]) -> bool> PathValidator for DiscretePathValidator<S, V> {
    fn state(&mut self, q: &[f64]) -> bool {
        (self.is_valid)(q)
    }

    fn motion(&mut self, a: &[f64], b: &[f64], known: Known) -> bool {
        self.validator.check_known(a, b, known, &mut self.is_valid)
    }
}

/// Certified validation: a [`CertifiedValidator`] and a [`Clearance`]; a state is valid when
/// its clearance exceeds the validator's minimum.
#[derive(Debug)]
pub struct CertifiedPathValidator<S, C> {
    /// The certified validator (its tolerance, minimum clearance, query budget).
    pub validator: CertifiedValidator<S>,
    /// The clearance query.
    pub clearance: C,
}

impl<S: Space, C: Clearance> CertifiedPathValidator<S, C> {
    /// Certifies with the validator's defaults ([`CertifiedValidator::new`]).
    pub fn new(space: S, clearance: C) -> Self {
        CertifiedPathValidator { validator: CertifiedValidator::new(space), clearance }
    }
}

impl<S: Space, C: Clearance> PathValidator for CertifiedPathValidator<S, C> {
    fn state(&mut self, q: &[f64]) -> bool {
        let need = self.validator.min_clearance + self.validator.tolerance;
        let d = self.clearance.clearance(q, 2.0 * need);
        d > need
    }

    fn motion(&mut self, a: &[f64], b: &[f64], known: Known) -> bool {
        self.validator.check_known(a, b, known, &mut self.clearance)
    }
}
