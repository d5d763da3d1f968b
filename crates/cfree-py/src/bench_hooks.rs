//! Benchmark hooks, kept off the public classes: `cfree._cfree._bench.time_radius`,
//! `time_knn` and `time_nearest` give the seconds the Rust core takes for the queries a
//! `Linear`, `KDTree` or `GNAT` call would make on the rows of `q` (the same searches and
//! sorted results, without building Python objects), so that a script (bench/nn/py_radius.py)
//! sets a Python call against the Rust figure in one process. They cost the queries
//! themselves, the GIL released; errors are those of the public calls.

use crate::convert::as_array;
use crate::nn::{points_of, PyNearestNeighbors};
use cfree::nn::NearestNeighbors;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Seconds `query(inner, rows)` takes on the rows of `q`, the GIL released; errors name `what`.
fn time_rows(
    py: Python<'_>,
    nn: &PyNearestNeighbors,
    q: &Bound<'_, PyAny>,
    what: &str,
    query: impl Fn(
            &(dyn NearestNeighbors + Send + Sync),
            std::slice::ChunksExact<'_, f64>,
        ) -> Result<(), cfree::Error>
        + Send
        + Sync,
) -> PyResult<f64> {
    let d = nn.inner.dim();
    let a = as_array(q, "q")?;
    let p = points_of(&a, d)?;
    let (inner, data) = (&*nn.inner, &p.data);
    let t = py.allow_threads(|| {
        let t0 = std::time::Instant::now();
        query(inner, data.chunks_exact(d))?;
        Ok::<_, cfree::Error>(t0.elapsed().as_secs_f64())
    });
    let t = t.map_err(|e| PyValueError::new_err(format!("{what}: {e}")))?;
    nn.raise_metric_error()?;
    Ok(t)
}

/// Seconds the Rust core takes for `nn.radius(q, r)` on the rows of `q`. `into=True` times
/// `within_radius_into` (every row's answer appended to one buffer, as `radius(..., flat=True)`
/// does) instead of one `Vec` per row.
#[pyfunction]
#[pyo3(signature = (nn, q, r, into=false))]
fn time_radius(
    py: Python<'_>,
    nn: PyRef<'_, PyNearestNeighbors>,
    q: &Bound<'_, PyAny>,
    r: f64,
    into: bool,
) -> PyResult<f64> {
    time_rows(py, &nn, q, "q/r", |inner, rows| {
        if into {
            let mut all = Vec::new();
            for q in rows {
                inner.within_radius_into(q, r, &mut all)?;
            }
            std::hint::black_box(all);
        } else {
            for q in rows {
                std::hint::black_box(inner.within_radius(q, r))?;
            }
        }
        Ok(())
    })
}

/// Seconds the Rust core takes for `nn.knn(q, k)` on the rows of `q`.
#[pyfunction]
fn time_knn(
    py: Python<'_>,
    nn: PyRef<'_, PyNearestNeighbors>,
    q: &Bound<'_, PyAny>,
    k: usize,
) -> PyResult<f64> {
    time_rows(py, &nn, q, "q/k", |inner, rows| {
        for q in rows {
            std::hint::black_box(inner.k_nearest(q, k))?;
        }
        Ok(())
    })
}

/// Seconds the Rust core takes for `nn.nearest(q)` on the rows of `q`.
#[pyfunction]
fn time_nearest(py: Python<'_>, nn: PyRef<'_, PyNearestNeighbors>, q: &Bound<'_, PyAny>) -> PyResult<f64> {
    time_rows(py, &nn, q, "q", |inner, rows| {
        for q in rows {
            std::hint::black_box(inner.nearest(q))?;
        }
        Ok(())
    })
}

/// Adds the private submodule `_bench` to `m`.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let b = PyModule::new(m.py(), "_bench")?;
    b.add_function(wrap_pyfunction!(time_radius, &b)?)?;
    b.add_function(wrap_pyfunction!(time_knn, &b)?)?;
    b.add_function(wrap_pyfunction!(time_nearest, &b)?)?;
    m.add_submodule(&b)
}
