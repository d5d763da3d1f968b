//! Sampling from Python: the quasi-random sequences (`halton`, `hammersley`, `sobol`) as
//! (n, dim) arrays, the random engines (`Rng`), and the quality measures of a point set
//! (`dispersion`, `largest_empty_ball`, `discrepancy`). Drawing costs a few ns a coordinate
//! with the GIL released; the measures cost what their core functions do.

use crate::convert::{array1, array2, as_array, flat, value_err};
use cfree::sample::{AnyEngine, Engine, Halton, Hammersley, PointSource};
use cfree::space::Norm;
use numpy::{PyArrayDyn, PyReadonlyArrayDyn};
use pyo3::exceptions::{PyMemoryError, PyValueError};
use pyo3::prelude::*;
use rand_core::RngCore;
use std::borrow::Cow;

fn check_n_dim(n: usize, dim: usize) -> PyResult<()> {
    if dim == 0 {
        return Err(PyValueError::new_err("dim: 0 is out of range (need at least 1)"));
    }
    if n > 100_000_000 {
        return Err(PyValueError::new_err(format!("n: {n} is too large (at most 100000000)")));
    }
    cfree::sample::batch_len(n, dim, "n").map_err(value_err)?;
    Ok(())
}

/// A zeroed buffer of `len` floats, or MemoryError naming `what` (sizes are capped by
/// [`cfree::sample::batch_len`] first).
pub(crate) fn try_zeroed(len: usize, what: &str) -> PyResult<Vec<f64>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| PyMemoryError::new_err(format!("{what}: cannot allocate {len} floats")))?;
    v.resize(len, 0.0);
    Ok(v)
}

fn draw<'py, P: PointSource + Send>(
    py: Python<'py>,
    mut src: P,
    n: usize,
    dim: usize,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let mut v = try_zeroed(cfree::sample::batch_len(n, dim, "n").map_err(value_err)?, "n")?;
    let v = py.allow_threads(|| {
        for p in v.chunks_exact_mut(dim) {
            src.next_point(p);
        }
        v
    });
    array2(py, v, n, dim)
}

/// The Halton sequence: an (n, dim) array; bases are the first dim primes; point i is
/// (φ_2(i), φ_3(i), …) from index `start` (0 is the origin); `scramble` applies random
/// digit permutations drawn from `seed`.
#[pyfunction]
#[pyo3(signature = (n, dim, start = 0, scramble = false, seed = 0))]
fn halton<'py>(
    py: Python<'py>,
    n: usize,
    dim: usize,
    start: u64,
    scramble: bool,
    seed: u64,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    check_n_dim(n, dim)?;
    let h = Halton::new(dim).map_err(value_err)?.with_start(start);
    draw(py, if scramble { h.scrambled(seed) } else { h }, n, dim)
}

/// The Hammersley set of n points: point i is (i/n, φ_2(i), φ_3(i), …).
#[pyfunction]
fn hammersley<'py>(py: Python<'py>, n: usize, dim: usize) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    check_n_dim(n, dim)?;
    draw(py, Hammersley::new(n as u64, dim).map_err(value_err)?, n, dim)
}

/// The Sobol sequence (Joe–Kuo directions, up to 40 dimensions); with a seed, a linear
/// matrix scramble and digital shift.
#[pyfunction]
#[pyo3(signature = (n, dim, seed = None))]
fn sobol<'py>(
    py: Python<'py>,
    n: usize,
    dim: usize,
    seed: Option<u64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    check_n_dim(n, dim)?;
    let s = cfree::sample::Sobol::new(dim).map_err(value_err)?;
    draw(
        py,
        match seed {
            Some(seed) => s.scrambled(seed),
            None => s,
        },
        n,
        dim,
    )
}

/// A seeded random engine: 'lcg' (C rand()), 'minstd', 'mt19937', 'pcg64', 'xoshiro256pp'.
#[pyclass(name = "Rng", module = "cfree")]
struct PyRng {
    inner: AnyEngine,
}

#[pymethods]
impl PyRng {
    #[new]
    #[pyo3(signature = (engine = "pcg64", seed = 0))]
    fn new(engine: &str, seed: u64) -> PyResult<Self> {
        Ok(PyRng { inner: AnyEngine::new(engine, seed).map_err(value_err)? })
    }

    /// The engine's own next output, as C or C++ code would see it: `rand()`'s 31-bit value
    /// for 'lcg' (x ← 1103515245 x + 12345 mod 2^31), x ← 16807 x mod (2^31 − 1) for 'minstd'
    /// (C++ `minstd_rand0`), the 32-bit word of 'mt19937' (C++ `std::mt19937`), the 64-bit
    /// word of 'pcg64' and 'xoshiro256pp'. (`next_u32` of the two 31-bit engines joins the
    /// high 16 bits of two outputs instead.)
    fn next_raw(&mut self) -> u64 {
        match &mut self.inner {
            AnyEngine::Lcg(e) => e.next_raw() as u64,
            AnyEngine::MinStd(e) => e.next_raw() as u64,
            AnyEngine::Mt19937(e) => e.next_u32() as u64,
            AnyEngine::Pcg64(e) => e.next_u64(),
            AnyEngine::Xoshiro256pp(e) => e.next_u64(),
        }
    }

    /// The next 32-bit output.
    fn next_u32(&mut self) -> u32 {
        self.inner.next_u32()
    }

    /// The next 64-bit output.
    fn next_u64(&mut self) -> u64 {
        self.inner.next_u64()
    }

    /// `n` uniform floats in [0, 1) (the engine's own map; `lcg` divides rand() by 2^31).
    fn random<'py>(&mut self, py: Python<'py>, n: usize) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let mut v = try_zeroed(cfree::sample::batch_len(n, 1, "n").map_err(value_err)?, "n")?;
        for x in &mut v {
            *x = self.inner.next_unit();
        }
        Ok(array1(py, v))
    }

    fn __repr__(&self) -> String {
        format!("cfree.Rng('{}')", self.inner.name())
    }
}

fn bounds(lower: Option<Vec<f64>>, upper: Option<Vec<f64>>, dim: usize) -> (Vec<f64>, Vec<f64>) {
    (lower.unwrap_or_else(|| vec![0.0; dim]), upper.unwrap_or_else(|| vec![1.0; dim]))
}

fn point_set<'a>(a: &'a PyReadonlyArrayDyn<'_, f64>) -> PyResult<(Cow<'a, [f64]>, usize)> {
    let (data, shape) = flat(a);
    match *shape {
        [_, d] if d > 0 => Ok((data, d)),
        _ => Err(PyValueError::new_err(format!("points: shape {shape:?} is not (n, dim)"))),
    }
}

fn norm_of(metric: &str) -> PyResult<Norm> {
    let p = match metric {
        "l1" => 1.0,
        "l2" => 2.0,
        "linf" => f64::INFINITY,
        other => other.trim_start_matches('l').parse::<f64>().map_err(|_| {
            PyValueError::new_err(format!("metric: '{other}' is not 'l1', 'l2', 'linf' or 'lP'"))
        })?,
    };
    Norm::from_p(p).map_err(value_err)
}

/// The largest empty ball of the point set in the box (default the unit cube): returns
/// (center, radius, exact). Exact in 2D with metric 'l2' (Voronoi), a lower-bound estimate
/// otherwise.
#[pyfunction]
#[pyo3(signature = (points, lower = None, upper = None, metric = "l2"))]
fn largest_empty_ball<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    lower: Option<Vec<f64>>,
    upper: Option<Vec<f64>>,
    metric: &str,
) -> PyResult<(Bound<'py, PyArrayDyn<f64>>, f64, bool)> {
    let a = as_array(points, "points")?;
    let (data, d) = point_set(&a)?;
    let (lo, hi) = bounds(lower, upper, d);
    let norm = norm_of(metric)?;
    let r = py.allow_threads(|| cfree::sample::dispersion(&data, d, &lo, &hi, norm)).map_err(value_err)?;
    Ok((array1(py, r.center), r.radius, r.exact))
}

/// The dispersion of an (n, dim) point set: radius of its largest empty ball in the box.
#[pyfunction]
#[pyo3(signature = (points, lower = None, upper = None, metric = "l2"))]
fn dispersion<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    lower: Option<Vec<f64>>,
    upper: Option<Vec<f64>>,
    metric: &str,
) -> PyResult<f64> {
    Ok(largest_empty_ball(py, points, lower, upper, metric)?.1)
}

/// The L2-star discrepancy (Warnock's formula) of an (n, dim) point set scaled from the box.
#[pyfunction]
#[pyo3(signature = (points, lower = None, upper = None))]
fn discrepancy<'py>(
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    lower: Option<Vec<f64>>,
    upper: Option<Vec<f64>>,
) -> PyResult<f64> {
    let a = as_array(points, "points")?;
    let (data, d) = point_set(&a)?;
    let (lo, hi) = bounds(lower, upper, d);
    py.allow_threads(|| cfree::sample::discrepancy_l2_star(&data, d, &lo, &hi)).map_err(value_err)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRng>()?;
    m.add_function(wrap_pyfunction!(halton, m)?)?;
    m.add_function(wrap_pyfunction!(hammersley, m)?)?;
    m.add_function(wrap_pyfunction!(sobol, m)?)?;
    m.add_function(wrap_pyfunction!(dispersion, m)?)?;
    m.add_function(wrap_pyfunction!(largest_empty_ball, m)?)?;
    m.add_function(wrap_pyfunction!(discrepancy, m)?)?;
    Ok(())
}
