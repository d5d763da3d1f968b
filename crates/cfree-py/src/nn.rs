//! Nearest neighbours from Python: `Linear`, `KDTree` and `GNAT`, all subclasses of one base
//! class holding the structure behind a trait object, over a cfree space or a Python callable
//! metric (`Linear`, `GNAT`: one Python call per distance). Batch queries release the GIL; a
//! single query on a contiguous float64 vector is read in place (no copy, no borrow tracking).
//! Over a cfree space, batches of at least [`PAR_MIN_ROWS`] rows are answered on every core
//! (rayon's pool: `RAYON_NUM_THREADS` sets its size), in order, so the answers — errors
//! included — are the sequential loop's; a Python metric answers one row at a time.

use crate::convert::{array1, array2, as_array, points, value_err, vector, Points};
use crate::spaces::PySpace;
use cfree::nn::{Gnat, KdTree, Linear, NearestNeighbors, Neighbor};
use cfree::space::Metric;
use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyList;
use rayon::prelude::*;
use std::sync::{Arc, Mutex};

/// The smallest batch answered in parallel: below it the threads' start-up costs more than
/// the queries (a kd-tree query is 1–10 µs).
const PAR_MIN_ROWS: usize = 512;

/// Rows handed to one thread at a time.
const PAR_BLOCK_ROWS: usize = 128;

/// `f` of every row of `data` (stride `d`), in order: in parallel when `par` and the batch is
/// large, else one after the other. On an error the sequential loop runs again up to it, so
/// the error reported is the first row's, as without threads.
fn map_rows<T: Send>(
    par: bool,
    data: &[f64],
    d: usize,
    f: impl Fn(&[f64]) -> cfree::Result<T> + Sync,
) -> cfree::Result<Vec<T>> {
    let d = d.max(1);
    if !par || data.len() / d < PAR_MIN_ROWS {
        return data.chunks_exact(d).map(&f).collect();
    }
    let out: cfree::Result<Vec<T>> = data.par_chunks_exact(d).with_min_len(PAR_BLOCK_ROWS).map(&f).collect();
    out.or_else(|_| data.chunks_exact(d).map(&f).collect())
}

fn ids_of(obj: &Bound<'_, PyAny>) -> PyResult<Vec<usize>> {
    if let Ok(i) = obj.extract::<i64>() {
        return usize::try_from(i)
            .map(|i| vec![i])
            .map_err(|_| PyValueError::new_err(format!("ids: {i} is negative")));
    }
    let v: Vec<i64> =
        obj.extract().map_err(|_| PyTypeError::new_err("ids: expected an int or a sequence of ints"))?;
    v.into_iter()
        .map(|i| usize::try_from(i).map_err(|_| PyValueError::new_err(format!("ids: {i} is negative"))))
        .collect()
}

/// A distance computed by a Python callable `metric(a, b) -> float` (numpy arrays in).
/// The first exception it raises is kept in `error` and re-raised when the call returns;
/// until then every distance is NaN, which no query reports.
struct PyMetric {
    dim: usize,
    func: Py<PyAny>,
    error: Arc<Mutex<Option<PyErr>>>,
}

impl Metric for PyMetric {
    fn dim(&self) -> usize {
        self.dim
    }

    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        Python::with_gil(|py| {
            if self.error.lock().expect("metric error slot").is_some() {
                return f64::NAN;
            }
            let call = || -> PyResult<f64> {
                let (aa, bb) = (numpy::PyArray1::from_slice(py, a), numpy::PyArray1::from_slice(py, b));
                let d: f64 = self.func.call1(py, (aa, bb))?.extract(py)?;
                if d.is_nan() || d < 0.0 {
                    return Err(PyValueError::new_err(format!(
                        "metric: returned {d}; a distance must be ≥ 0"
                    )));
                }
                Ok(d)
            };
            match call() {
                Ok(d) => d,
                Err(e) => {
                    *self.error.lock().expect("metric error slot") = Some(e);
                    f64::NAN
                }
            }
        })
    }
}

enum SpaceOrMetric {
    Space(PySpace),
    Metric(PyMetric, Arc<Mutex<Option<PyErr>>>),
}

fn space_or_metric(obj: &Bound<'_, PyAny>, dim: Option<usize>) -> PyResult<SpaceOrMetric> {
    if let Ok(s) = obj.extract::<PyRef<'_, PySpace>>() {
        return Ok(SpaceOrMetric::Space(s.clone()));
    }
    if !obj.is_callable() {
        return Err(PyTypeError::new_err(
            "space: expected a cfree space or a callable metric(a, b) -> float",
        ));
    }
    let dim = match dim {
        Some(d) if d > 0 => d,
        _ => return Err(PyValueError::new_err("dim: a Python metric needs dim=<number of coordinates ≥ 1>")),
    };
    let slot = Arc::new(Mutex::new(None));
    Ok(SpaceOrMetric::Metric(PyMetric { dim, func: obj.clone().unbind(), error: slot.clone() }, slot))
}

/// The structure behind `Linear`, `KDTree` and `GNAT` (their common methods), over a space or a
/// Python metric.
#[pyclass(subclass, name = "_NearestNeighbors", module = "cfree")]
pub(crate) struct PyNearestNeighbors {
    pub(crate) inner: Box<dyn NearestNeighbors + Send + Sync>,
    /// The Python class name, for `repr`.
    kind: &'static str,
    space: Option<PySpace>,
    /// The first exception raised by a Python metric during the current call.
    metric_error: Option<Arc<Mutex<Option<PyErr>>>>,
}

impl PyNearestNeighbors {
    /// Whether batches may be answered on several threads: over a cfree space (a Python
    /// metric needs the interpreter for every distance).
    fn parallel(&self) -> bool {
        self.metric_error.is_none()
    }

    /// Raises the Python metric's exception, if one was raised during the call.
    pub(crate) fn raise_metric_error(&self) -> PyResult<()> {
        match &self.metric_error {
            Some(slot) => match slot.lock().expect("metric error slot").take() {
                Some(e) => Err(e),
                None => Ok(()),
            },
            None => Ok(()),
        }
    }
}

#[pymethods]
impl PyNearestNeighbors {
    /// Inserts one configuration (returns its id) or the rows of an (n, dim) array
    /// (returns an array of ids; a bulk build when the structure is empty).
    fn add(&mut self, py: Python<'_>, points: &Bound<'_, PyAny>) -> PyResult<PyObject> {
        let d = self.inner.dim();
        let a = as_array(points, "points")?;
        let p = points_of(&a, d)?;
        if p.single {
            let id = self.inner.add(&p.data).map_err(|e| PyValueError::new_err(format!("points: {e}")))?;
            if let Err(e) = self.raise_metric_error() {
                let _ = self.inner.remove(id);
                let _ = self.raise_metric_error();
                return Err(e);
            }
            return Ok(id.into_pyobject(py)?.into_any().unbind());
        }
        // Over a cfree space the bulk build runs without the GIL (its large subtrees on
        // rayon's pool); a Python metric needs the interpreter for every distance.
        let ids = if self.parallel() {
            let (inner, data) = (&mut self.inner, &p.data);
            py.allow_threads(|| inner.add_many(data))
        } else {
            self.inner.add_many(&p.data)
        };
        let ids = ids.map_err(|e| PyValueError::new_err(format!("points: {e}")))?;
        if let Err(e) = self.raise_metric_error() {
            for &id in &ids {
                let _ = self.inner.remove(id);
            }
            let _ = self.raise_metric_error();
            return Err(e);
        }
        let ids: Vec<i64> = ids.into_iter().map(|i| i as i64).collect();
        Ok(vector(py, ids).into_any().unbind())
    }

    /// Removes the point(s) with the given id(s): all of them or, on an error, none.
    fn remove(&mut self, ids: &Bound<'_, PyAny>) -> PyResult<()> {
        self.inner.remove_many(&ids_of(ids)?).map_err(value_err)
    }

    /// (distance, id) of the nearest point to one configuration, or arrays
    /// (distances, ids) for the rows of an (m, dim) array. Raises on an empty structure.
    fn nearest(&self, py: Python<'_>, q: &Bound<'_, PyAny>) -> PyResult<PyObject> {
        let d = self.inner.dim();
        // Fast path for the one-query call: a contiguous float64 vector is read in
        // place, without rust-numpy's borrow tracking (a third of the call's cost).
        if let Ok(arr) = q.downcast::<numpy::PyArray1<f64>>() {
            if arr.len() == d && arr.is_c_contiguous() && !self.inner.is_empty() {
                // SAFETY: the GIL is held for the whole call and cfree never holds a
                // mutable view of a Python array, so nothing can write to it meanwhile.
                let v = unsafe { arr.as_slice() }.map_err(|e| PyValueError::new_err(format!("q: {e}")))?;
                let n = self.inner.nearest(v).map_err(|e| PyValueError::new_err(format!("q: {e}")))?;
                self.raise_metric_error()?;
                let n = n.ok_or_else(no_nearest)?;
                return Ok((n.distance, n.id as i64).into_pyobject(py)?.into_any().unbind());
            }
        }
        let a = as_array(q, "q")?;
        let p = points_of(&a, d)?;
        if self.inner.is_empty() {
            return Err(PyValueError::new_err("nearest: the structure is empty"));
        }
        if p.single {
            let n = self.inner.nearest(&p.data).map_err(|e| PyValueError::new_err(format!("q: {e}")))?;
            self.raise_metric_error()?;
            let n = n.ok_or_else(no_nearest)?;
            return Ok((n.distance, n.id as i64).into_pyobject(py)?.into_any().unbind());
        }
        let inner = &self.inner;
        let data = &p.data;
        // Answers written straight into the two output columns (one pass, no
        // intermediate Vec of neighbours).
        let par = self.parallel();
        let res = py.allow_threads(|| {
            let found = map_rows(par, data, d, |q| inner.nearest(q))?;
            let (mut dists, mut ids) = (Vec::with_capacity(p.rows), Vec::with_capacity(p.rows));
            for n in found {
                let Some(n) = n else { return Ok(None) };
                dists.push(n.distance);
                ids.push(n.id as i64);
            }
            Ok::<_, cfree::Error>(Some((dists, ids)))
        });
        let res = res.map_err(|e| PyValueError::new_err(format!("q: {e}")))?;
        self.raise_metric_error()?;
        let (dists, ids) = res.ok_or_else(no_nearest)?;
        Ok((array1(py, dists), vector(py, ids)).into_pyobject(py)?.into_any().unbind())
    }

    /// The k nearest points: (distances, ids) arrays of length ≤ k for one
    /// configuration; (m, k) arrays for m rows, padded with inf and -1 when fewer than
    /// k points are stored. Sorted by (distance, id).
    fn knn(&self, py: Python<'_>, q: &Bound<'_, PyAny>, k: usize) -> PyResult<PyObject> {
        let d = self.inner.dim();
        let a = as_array(q, "q")?;
        let p = points_of(&a, d)?;
        let inner = &self.inner;
        let data = &p.data;
        let par = self.parallel();
        let res: Result<Vec<Vec<Neighbor>>, cfree::Error> =
            py.allow_threads(|| map_rows(par, data, d, |q| inner.k_nearest(q, k)));
        let res = res.map_err(|e| PyValueError::new_err(format!("q/k: {e}")))?;
        self.raise_metric_error()?;
        if p.single {
            let r = &res[0];
            let dists: Vec<f64> = r.iter().map(|n| n.distance).collect();
            let ids: Vec<i64> = r.iter().map(|n| n.id as i64).collect();
            return Ok((array1(py, dists), vector(py, ids)).into_pyobject(py)?.into_any().unbind());
        }
        // The padded (m, k) arrays: sized by k, checked first (k = 2^40 is an error).
        let len = cfree::sample::batch_len(p.rows, k, "k").map_err(value_err)?;
        let mut dists = vec![f64::INFINITY; len];
        let mut ids = vec![-1i64; len];
        for (i, r) in res.iter().enumerate() {
            for (j, n) in r.iter().enumerate() {
                dists[i * k + j] = n.distance;
                ids[i * k + j] = n.id as i64;
            }
        }
        Ok((array2(py, dists, p.rows, k)?, array2(py, ids, p.rows, k)?)
            .into_pyobject(py)?
            .into_any()
            .unbind())
    }

    /// Every point within distance r (inclusive): (distances, ids) arrays sorted by
    /// (distance, id) for one configuration; lists of such arrays for m rows.
    /// `flat=True` returns three arrays instead, (distances, ids, offsets), row i's
    /// neighbours at `offsets[i]:offsets[i + 1]` (CSR form: three Python objects in
    /// all instead of two per row, for batches where the per-row arrays cost more
    /// than the search).
    #[pyo3(signature = (q, r, flat=false))]
    fn radius(&self, py: Python<'_>, q: &Bound<'_, PyAny>, r: f64, flat: bool) -> PyResult<PyObject> {
        let d = self.inner.dim();
        let a = as_array(q, "q")?;
        let p = points_of(&a, d)?;
        let inner = &self.inner;
        let data = &p.data;
        let par = self.parallel();
        if flat {
            // One buffer per block of rows (no allocation per query), joined in order.
            let res = py.allow_threads(|| {
                let block = |rows: &[f64]| {
                    let mut all = Vec::new();
                    let mut ends = Vec::with_capacity(rows.len() / d.max(1));
                    for q in rows.chunks_exact(d.max(1)) {
                        inner.within_radius_into(q, r, &mut all)?;
                        ends.push(all.len());
                    }
                    Ok::<_, cfree::Error>((all, ends))
                };
                let step = d.max(1);
                let blocks: Vec<(Vec<Neighbor>, Vec<usize>)> = if par && data.len() / step >= PAR_MIN_ROWS {
                    let out: cfree::Result<Vec<_>> =
                        data.par_chunks(step * PAR_BLOCK_ROWS).map(block).collect();
                    // On an error, the sequential loop finds the first row's.
                    out.or_else(|_| block(data).map(|b| vec![b]))?
                } else {
                    vec![block(data)?]
                };
                let mut all = Vec::new();
                let mut offsets = Vec::with_capacity(data.len() / step + 1);
                offsets.push(0i64);
                for (part, ends) in blocks {
                    let base = all.len();
                    offsets.extend(ends.iter().map(|&e| (base + e) as i64));
                    all.extend(part);
                }
                Ok::<_, cfree::Error>((all, offsets))
            });
            let (all, offsets) = res.map_err(|e| PyValueError::new_err(format!("q/r: {e}")))?;
            self.raise_metric_error()?;
            let ds = all.iter().map(|n| n.distance).collect();
            let is = all.iter().map(|n| n.id as i64).collect();
            return Ok((array1(py, ds), vector(py, is), vector(py, offsets))
                .into_pyobject(py)?
                .into_any()
                .unbind());
        }
        let res: Result<Vec<Vec<Neighbor>>, cfree::Error> =
            py.allow_threads(|| map_rows(par, data, d, |q| inner.within_radius(q, r)));
        let res = res.map_err(|e| PyValueError::new_err(format!("q/r: {e}")))?;
        self.raise_metric_error()?;
        let mut ds = vec![];
        let mut is = vec![];
        for r in &res {
            ds.push(array1(py, r.iter().map(|n| n.distance).collect()));
            is.push(vector(py, r.iter().map(|n| n.id as i64).collect()));
        }
        if p.single {
            return Ok((ds.pop().expect("one row"), is.pop().expect("one row"))
                .into_pyobject(py)?
                .into_any()
                .unbind());
        }
        Ok((PyList::new(py, ds)?, PyList::new(py, is)?).into_pyobject(py)?.into_any().unbind())
    }

    /// The coordinates of point `id`.
    fn point<'py>(&self, py: Python<'py>, id: usize) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        match self.inner.point(id) {
            Some(p) => Ok(array1(py, p.to_vec())),
            None => Err(PyValueError::new_err(format!("id: {id} is not stored"))),
        }
    }

    /// Number of points stored.
    fn len(&self) -> usize {
        self.inner.len()
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    /// Removes every point; ids start at 0 again.
    fn clear(&mut self) {
        self.inner.clear()
    }

    /// Distance evaluations made so far (a cost counter).
    #[getter]
    fn distance_evaluations(&self) -> u64 {
        self.inner.distance_evaluations()
    }

    /// The space the points live in (None for a Python metric).
    #[getter]
    fn space(&self) -> Option<PySpace> {
        self.space.clone()
    }

    fn __repr__(&self) -> String {
        let what = self.space.as_ref().map_or("python metric".to_string(), |s| s.__repr__());
        format!("cfree.{}({}, {} points)", self.kind, what, self.inner.len())
    }
}

fn no_nearest() -> PyErr {
    PyValueError::new_err("nearest: no point has a finite distance to the query")
}

pub(crate) fn points_of<'a>(a: &'a PyReadonlyArrayDyn<'_, f64>, dim: usize) -> PyResult<Points<'a>> {
    points(a, dim, "points")
}

/// Exhaustive nearest-neighbour search: the reference, fastest for small n.
///
/// Linear(space) or Linear(metric, dim=d) with a Python callable metric(a, b) -> float (slow: one Python call per distance).
#[pyclass(extends = PyNearestNeighbors, name = "Linear", module = "cfree")]
struct PyLinear;

#[pymethods]
impl PyLinear {
    #[new]
    #[pyo3(signature = (space, dim = None))]
    fn new(space: &Bound<'_, PyAny>, dim: Option<usize>) -> PyResult<(Self, PyNearestNeighbors)> {
        let nn = match space_or_metric(space, dim)? {
            SpaceOrMetric::Space(s) => PyNearestNeighbors {
                inner: Box::new(Linear::new(s.inner.clone())),
                kind: "Linear",
                space: Some(s),
                metric_error: None,
            },
            SpaceOrMetric::Metric(m, slot) => PyNearestNeighbors {
                inner: Box::new(Linear::new(m)),
                kind: "Linear",
                space: None,
                metric_error: Some(slot),
            },
        };
        Ok((PyLinear, nn))
    }
}

/// The largest kd-tree leaf accepted from Python (leaves are scanned linearly; beyond this
/// the tree is a linear scan and buffers sized by the leaf would be enormous).
const MAX_LEAF_SIZE: usize = 1 << 20;

/// A dynamic kd-tree, exact on every cfree space (SO(2) wrap-around, q ≡ −q quaternions, weights).
///
/// KDTree(space, leaf_size=None): leaves of up to leaf_size points (default None: the tree picks the size that suits the space and the CPU). Methods take one configuration or an (m, dim) array.
#[pyclass(extends = PyNearestNeighbors, name = "KDTree", module = "cfree")]
struct PyKdTree;

#[pymethods]
impl PyKdTree {
    #[new]
    #[pyo3(signature = (space, leaf_size = None))]
    fn new(space: &Bound<'_, PyAny>, leaf_size: Option<usize>) -> PyResult<(Self, PyNearestNeighbors)> {
        let space: PyRef<'_, PySpace> = space.extract().map_err(|_| {
            PyTypeError::new_err("space: KDTree needs a cfree space (a Python metric has no coordinates to split on; use GNAT or Linear)")
        })?;
        let inner = match leaf_size {
            None => KdTree::new(space.inner.clone()),
            Some(0) => return Err(PyValueError::new_err("leaf_size: 0 is out of range (need at least 1)")),
            Some(l) if l > MAX_LEAF_SIZE => {
                return Err(PyValueError::new_err(format!(
                    "leaf_size: {l} is out of range (at most {MAX_LEAF_SIZE})"
                )))
            }
            Some(l) => KdTree::with_leaf_size(space.inner.clone(), l),
        };
        let nn = PyNearestNeighbors {
            inner: Box::new(inner),
            kind: "KDTree",
            space: Some(space.clone()),
            metric_error: None,
        };
        Ok((PyKdTree, nn))
    }
}

/// Brin's geometric near-neighbour access tree, for any metric.
///
/// GNAT(space, degree=8, leaf_size=50), degree in 4..12; or GNAT(metric, dim=d) with a Python callable metric(a, b) -> float (slow: one Python call per distance; it must be a metric for results to be exact).
#[pyclass(extends = PyNearestNeighbors, name = "GNAT", module = "cfree")]
struct PyGnat;

#[pymethods]
impl PyGnat {
    #[new]
    #[pyo3(signature = (space, degree = 8, leaf_size = 50, dim = None))]
    fn new(
        space: &Bound<'_, PyAny>,
        degree: usize,
        leaf_size: usize,
        dim: Option<usize>,
    ) -> PyResult<(Self, PyNearestNeighbors)> {
        let nn = match space_or_metric(space, dim)? {
            SpaceOrMetric::Space(s) => PyNearestNeighbors {
                inner: Box::new(Gnat::with_params(s.inner.clone(), degree, leaf_size).map_err(value_err)?),
                kind: "GNAT",
                space: Some(s),
                metric_error: None,
            },
            SpaceOrMetric::Metric(m, slot) => PyNearestNeighbors {
                inner: Box::new(Gnat::with_params(m, degree, leaf_size).map_err(value_err)?),
                kind: "GNAT",
                space: None,
                metric_error: Some(slot),
            },
        };
        Ok((PyGnat, nn))
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyLinear>()?;
    m.add_class::<PyKdTree>()?;
    m.add_class::<PyGnat>()?;
    Ok(())
}
