//! Conversions between Python values and the core's slices: array-likes read as float64 in
//! row-major order (borrowed in place only when already C-contiguous float64, else copied by
//! shape and strides), configurations as one row or an (n, dim) array, results as numpy
//! arrays, and the core's errors as `ValueError`. Each call costs at most one copy of its
//! input and one of its output.

use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use std::borrow::Cow;

/// A callback's answer as a bool: a Python `bool` or a numpy bool scalar (`numpy.bool_`, or a
/// 0-d bool array), else `TypeError` naming the callback and the type it returned. Truthiness
/// is not accepted: `None`, `""`, `"yes"`, `0` and NaN are mistakes, not answers.
pub(crate) fn strict_bool(v: &Bound<'_, PyAny>, name: &str) -> PyResult<bool> {
    if let Ok(b) = v.downcast::<pyo3::types::PyBool>() {
        return Ok(b.is_true());
    }
    let np = v.py().import("numpy")?;
    let is_np_bool = v.is_instance(&np.getattr("bool_")?)?
        || (v.is_instance(&np.getattr("ndarray")?)?
            && v.getattr("ndim")?.extract::<usize>()? == 0
            && v.getattr("dtype")?.eq(np.getattr("bool_")?)?);
    if is_np_bool {
        return v.is_truthy();
    }
    Err(PyTypeError::new_err(format!(
        "{name}: must return a bool (or a numpy bool), got {} {}",
        v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into()),
        v.repr().map(|r| r.to_string()).unwrap_or_default()
    )))
}

/// A batch callback's answers as bools: an array-like whose numpy dtype is bool (a list of
/// bools, a bool array), else `TypeError`; flattened in row-major order.
pub(crate) fn strict_bools(v: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<bool>> {
    let np = v.py().import("numpy")?;
    let a = np.call_method1("asarray", (v,))?;
    let dtype = a.getattr("dtype")?;
    if !dtype.eq(np.getattr("bool_")?)? {
        return Err(PyTypeError::new_err(format!(
            "{name}: must return bools (a bool array or a list of bools), got dtype {}",
            dtype.str().map(|s| s.to_string()).unwrap_or_default()
        )));
    }
    a.call_method0("ravel")?.extract::<Vec<bool>>()
}

/// The core's error as a Python `ValueError` (its message names the argument and value).
pub(crate) fn value_err(e: cfree::Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A float64 view of any array-like, without a copy when it already is one.
pub(crate) fn as_array<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    if let Ok(a) = obj.extract::<PyReadonlyArrayDyn<'py, f64>>() {
        return Ok(a);
    }
    // numpy casts a complex array to float64 by dropping the imaginary part (a warning, not
    // an error): a silently different value, so complex input is refused here.
    let complex = obj
        .getattr("dtype")
        .and_then(|dt| dt.getattr("kind"))
        .and_then(|k| k.extract::<String>())
        .is_ok_and(|k| k == "c");
    if complex {
        return Err(PyTypeError::new_err(format!(
            "{name}: complex values cannot be read as real coordinates (pass the real part explicitly)"
        )));
    }
    let np = obj.py().import("numpy")?;
    let conv = np
        .call_method1("asarray", (obj, "float64"))
        .map_err(|e| PyTypeError::new_err(format!("{name}: cannot be read as an array of floats ({e})")))?;
    conv.extract::<PyReadonlyArrayDyn<'py, f64>>()
        .map_err(|_| PyTypeError::new_err(format!("{name}: cannot be read as an array of floats")))
}

/// The array's values in row-major (C) order, whatever its memory layout, and its shape.
///
/// Only a C-contiguous array is borrowed in place: rust-numpy's `as_slice` also accepts a
/// Fortran-ordered one, whose memory order is not row-major, so that layout (and any strided
/// view) is copied through `as_array`, which walks the array by shape and strides.
pub(crate) fn flat<'a>(a: &'a PyReadonlyArrayDyn<'_, f64>) -> (Cow<'a, [f64]>, &'a [usize]) {
    let shape = a.shape();
    if a.is_c_contiguous() {
        if let Ok(s) = a.as_slice() {
            return (Cow::Borrowed(s), shape);
        }
    }
    (Cow::Owned(a.as_array().iter().copied().collect()), shape)
}

/// Points given as one configuration (1-D) or rows of an (n, dim) array.
pub(crate) struct Points<'a> {
    pub(crate) data: Cow<'a, [f64]>,
    pub(crate) rows: usize,
    pub(crate) single: bool,
}

pub(crate) fn points<'a>(a: &'a PyReadonlyArrayDyn<'_, f64>, dim: usize, name: &str) -> PyResult<Points<'a>> {
    let (data, shape) = flat(a);
    match *shape {
        [d] if d == dim => Ok(Points { data, rows: 1, single: true }),
        [n, d] if d == dim => Ok(Points { data, rows: n, single: false }),
        _ => Err(PyValueError::new_err(format!(
            "{name}: shape {shape:?} does not fit dimension {dim} (expected ({dim},) or (n, {dim}))"
        ))),
    }
}

pub(crate) fn array1<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArrayDyn<f64>> {
    vector(py, v)
}

/// A 1-D array of `v`: copied into numpy's own memory when short (one Python object),
/// else taken over without a copy (the array then also holds a small owner object).
pub(crate) fn vector<T: numpy::Element>(py: Python<'_>, v: Vec<T>) -> Bound<'_, PyArrayDyn<T>> {
    if v.len() <= 4096 {
        numpy::PyArray1::from_slice(py, &v).to_dyn().clone()
    } else {
        v.into_pyarray(py).to_dyn().clone()
    }
}

pub(crate) fn array2<T: numpy::Element>(
    py: Python<'_>,
    v: Vec<T>,
    rows: usize,
    cols: usize,
) -> PyResult<Bound<'_, PyArrayDyn<T>>> {
    Ok(v.into_pyarray(py).reshape(vec![rows, cols])?.to_dyn().clone())
}
