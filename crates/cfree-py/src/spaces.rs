//! The configuration spaces from Python: `Space` (dimension, metric, geodesic interpolation,
//! sampling, bounds) and its constructors `RealVector`, `SO2`, `SO3`, `SE2`, `SE3`,
//! `Compound`. A call on rows of an (n, dim) array costs one pass over them in the core (the
//! GIL released while sampling) plus one copy in and out.

use crate::convert::{array1, array2, as_array, points, value_err, Points};
use cfree::sample::{AnySource, SourceOptions, SpaceSampler};
use cfree::space::{AnySpace, Compound, Metric, RealVector, Se2, Se3, So2, So3, Space};
use numpy::PyArrayDyn;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// A configuration space: dimension, metric, geodesic interpolation, sampling, bounds.
///
/// Made by `RealVector`, `SO2`, `SO3`, `SE2`, `SE3` or `Compound`. `distance`,
/// `interpolate` and `enforce_bounds` take one configuration (shape `(dim,)`) or rows of an
/// `(n, dim)` array.
#[pyclass(subclass, name = "Space", module = "cfree")]
#[derive(Clone)]
pub(crate) struct PySpace {
    pub(crate) inner: AnySpace,
}

#[pymethods]
impl PySpace {
    /// Refused: spaces are made by their constructors; a space of one's own is a plain class
    /// (see `user_space.rs`), and a subclass of `Space` would plan in no space at all.
    #[new]
    #[pyo3(signature = (*_args, **_kwargs))]
    fn new(
        _args: &Bound<'_, pyo3::types::PyTuple>,
        _kwargs: Option<&Bound<'_, pyo3::types::PyDict>>,
    ) -> PyResult<Self> {
        Err(pyo3::exceptions::PyTypeError::new_err(
            "cfree.Space: made by RealVector, SO2, SO3, SE2, SE3 or Compound; a space of one's own is a plain class (no cfree base class) with dim, distance(a, b), interpolate(a, b, t) and sample(u), passed as space= (see help(cfree.plan))",
        ))
    }

    /// Number of coordinates of a configuration.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// The largest distance between two configurations of the space.
    #[getter]
    fn max_extent(&self) -> f64 {
        self.inner.max_extent()
    }

    /// ρ(a, b): a float for two configurations, an array of n for (n, dim) rows (either side
    /// may be a single configuration, broadcast against the other's rows).
    fn distance(&self, py: Python<'_>, a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<PyObject> {
        let d = self.inner.dim();
        let (aa, bb) = (as_array(a, "a")?, as_array(b, "b")?);
        let (pa, pb) = (points(&aa, d, "a")?, points(&bb, d, "b")?);
        for (p, name) in [(&pa, "a"), (&pb, "b")] {
            for q in p.data.chunks_exact(d) {
                self.inner.check(q).map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
            }
        }
        if pa.single && pb.single {
            return Ok(self.inner.distance(&pa.data, &pb.data).into_pyobject(py)?.into_any().unbind());
        }
        let n = pa.rows.max(pb.rows);
        if !(pa.rows == n || pa.single) || !(pb.rows == n || pb.single) {
            return Err(PyValueError::new_err(format!("a and b: {} rows against {} rows", pa.rows, pb.rows)));
        }
        let row = |p: &Points, i: usize| -> std::ops::Range<usize> {
            let i = if p.single { 0 } else { i };
            i * d..(i + 1) * d
        };
        let out: Vec<f64> =
            (0..n).map(|i| self.inner.distance(&pa.data[row(&pa, i)], &pb.data[row(&pb, i)])).collect();
        Ok(array1(py, out).into_any().unbind())
    }

    /// The configuration a fraction t of the way along the geodesic from a to b.
    fn interpolate<'py>(
        &self,
        py: Python<'py>,
        a: &Bound<'py, PyAny>,
        b: &Bound<'py, PyAny>,
        t: f64,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        if !(0.0..=1.0).contains(&t) {
            return Err(PyValueError::new_err(format!("t: {t} is not in [0, 1]")));
        }
        let d = self.inner.dim();
        let (aa, bb) = (as_array(a, "a")?, as_array(b, "b")?);
        let (pa, pb) = (points(&aa, d, "a")?, points(&bb, d, "b")?);
        if !(pa.single && pb.single) {
            return Err(PyValueError::new_err("a and b: interpolate takes single configurations"));
        }
        self.inner.check(&pa.data).map_err(|e| PyValueError::new_err(format!("a: {e}")))?;
        self.inner.check(&pb.data).map_err(|e| PyValueError::new_err(format!("b: {e}")))?;
        let mut out = vec![0.0; d];
        self.inner.interpolate(&pa.data, &pb.data, t, &mut out);
        Ok(array1(py, out))
    }

    /// `n` configurations as an (n, dim) array, from `sampler` ('random', 'halton',
    /// 'hammersley', 'sobol'); `rng` names the engine of 'random' ('lcg', 'minstd',
    /// 'mt19937', 'pcg64', 'xoshiro256pp').
    #[pyo3(signature = (n, sampler = "random", rng = "pcg64", seed = 0))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        n: usize,
        sampler: &str,
        rng: &str,
        seed: u64,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let opts = SourceOptions { seed, n: n.max(1) as u64, ..Default::default() };
        let src = AnySource::new(sampler, rng, self.inner.unit_dim(), opts).map_err(value_err)?;
        let mut s = SpaceSampler::new(self.inner.clone(), src).map_err(value_err)?;
        let v = py.allow_threads(|| s.sample_n(n));
        array2(py, v, n, self.inner.dim())
    }

    /// A copy of `q` brought back into range (clamped, angles wrapped, quaternions normalised).
    fn enforce_bounds<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let d = self.inner.dim();
        let a = as_array(q, "q")?;
        let p = points(&a, d, "q")?;
        let mut v = p.data.into_owned();
        for c in v.chunks_exact_mut(d) {
            cfree::space::check_finite(d, c).map_err(|e| PyValueError::new_err(format!("q: {e}")))?;
            self.inner.enforce_bounds(c);
        }
        if p.single {
            Ok(array1(py, v))
        } else {
            array2(py, v, p.rows, d)
        }
    }

    /// Whether the configuration `q` lies within the bounds.
    fn satisfies_bounds(&self, q: &Bound<'_, PyAny>) -> PyResult<bool> {
        let a = as_array(q, "q")?;
        let p = points(&a, self.inner.dim(), "q")?;
        Ok(p.data.chunks_exact(self.inner.dim()).all(|c| self.inner.satisfies_bounds(c)))
    }

    pub(crate) fn __repr__(&self) -> String {
        format!("cfree.{}", self.inner.name())
    }
}

pub(crate) fn space_of(inner: AnySpace) -> PySpace {
    PySpace { inner }
}

/// R^n inside the box [lower, upper] with the Lp metric (p ≥ 1; p = inf for L∞).
#[pyclass(extends = PySpace, name = "RealVector", module = "cfree")]
struct PyRealVector;

#[pymethods]
impl PyRealVector {
    #[new]
    #[pyo3(signature = (lower, upper, p = 2.0))]
    fn new(lower: Vec<f64>, upper: Vec<f64>, p: f64) -> PyResult<(Self, PySpace)> {
        Ok((PyRealVector, space_of(RealVector::new(&lower, &upper, p).map_err(value_err)?.into())))
    }
}

/// Planar rotations, one angle in [−π, π); ρ = min(|Δ|, 2π − |Δ|).
#[pyclass(extends = PySpace, name = "SO2", module = "cfree")]
struct PySo2;

#[pymethods]
impl PySo2 {
    #[new]
    fn new() -> (Self, PySpace) {
        (PySo2, space_of(So2.into()))
    }
}

/// 3D rotations as unit quaternions [x, y, z, w]; ρ = rotation angle in [0, π], q ≡ −q.
#[pyclass(extends = PySpace, name = "SO3", module = "cfree")]
struct PySo3;

#[pymethods]
impl PySo3 {
    #[new]
    fn new() -> (Self, PySpace) {
        (PySo3, space_of(So3.into()))
    }
}

/// Planar poses [x, y, θ]; ρ = √(w_t·|Δp|² + w_r·Δθ²), default weights (1, 0.25).
#[pyclass(extends = PySpace, name = "SE2", module = "cfree")]
struct PySe2;

#[pymethods]
impl PySe2 {
    #[new]
    #[pyo3(signature = (lower, upper, weights = [1.0, 0.25]))]
    fn new(lower: Vec<f64>, upper: Vec<f64>, weights: [f64; 2]) -> PyResult<(Self, PySpace)> {
        let s = Se2::with_weights(&lower, &upper, weights[0], weights[1]).map_err(value_err)?;
        Ok((PySe2, space_of(s.into())))
    }
}

/// Spatial poses [x, y, z, qx, qy, qz, qw]; ρ = √(w_t·|Δp|² + w_r·angle²), default (1, 0.25).
#[pyclass(extends = PySpace, name = "SE3", module = "cfree")]
struct PySe3;

#[pymethods]
impl PySe3 {
    #[new]
    #[pyo3(signature = (lower, upper, weights = [1.0, 0.25]))]
    fn new(lower: Vec<f64>, upper: Vec<f64>, weights: [f64; 2]) -> PyResult<(Self, PySpace)> {
        let s = Se3::with_weights(&lower, &upper, weights[0], weights[1]).map_err(value_err)?;
        Ok((PySe3, space_of(s.into())))
    }
}

/// The weighted product of spaces: ρ = (Σ c_i ρ_i^p)^(1/p), parts given as (space, weight).
#[pyclass(extends = PySpace, name = "Compound", module = "cfree")]
struct PyCompound;

#[pymethods]
impl PyCompound {
    #[new]
    #[pyo3(signature = (parts, p = 2.0))]
    fn new(parts: Vec<(PyRef<'_, PySpace>, f64)>, p: f64) -> PyResult<(Self, PySpace)> {
        let parts: Vec<(Box<dyn Space>, f64)> =
            parts.iter().map(|(s, w)| (s.inner.boxed_clone(), *w)).collect();
        Ok((PyCompound, space_of(Compound::new(parts, p).map_err(value_err)?.into())))
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySpace>()?;
    m.add_class::<PyRealVector>()?;
    m.add_class::<PySo2>()?;
    m.add_class::<PySo3>()?;
    m.add_class::<PySe2>()?;
    m.add_class::<PySe3>()?;
    m.add_class::<PyCompound>()?;
    Ok(())
}
