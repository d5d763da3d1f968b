//! `objective=`, `state_cost=` and `cost_threshold=` of `cfree.plan`: OMPL's optimisation
//! objectives by name, a Python state cost (one Python call per state costed, with the GIL),
//! weighted sums. The first exception a Python cost raises stops the planner and is raised
//! after it.

use super::value_err;
use cfree::plan::{Objective, PlanOptions, StateCost};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// The first exception a Python state cost raised during a plan.
pub(crate) type CostError = std::sync::Arc<std::sync::Mutex<Option<PyErr>>>;

/// A Python `f(q) -> float` as a [`StateCost`]: called with the GIL (taken again when the
/// plan released it); an exception or a non-float answer stops the plan and is raised after
/// it (the state then costs +inf).
fn py_state_cost(
    py: Python<'_>,
    f: PyObject,
    what: &'static str,
    error: &CostError,
    interrupt: &super::Interrupt,
) -> PyResult<StateCost> {
    if !f.bind(py).is_callable() {
        return Err(PyTypeError::new_err(format!("{what}: must be callable (q: numpy array) -> float")));
    }
    let (error, interrupt) = (error.clone(), interrupt.clone());
    Ok(StateCost::new(move |q| {
        Python::with_gil(|py| {
            let fail = |e: PyErr| {
                error.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
                interrupt.fail();
                f64::INFINITY
            };
            if error.lock().unwrap_or_else(|p| p.into_inner()).is_some() {
                return f64::INFINITY;
            }
            let arr = numpy::PyArray1::from_slice(py, q);
            match f.bind(py).call1((arr,)).and_then(|v| {
                if v.is_instance_of::<pyo3::types::PyBool>() {
                    return Err(PyTypeError::new_err(format!("{what}: must return a float, not a bool")));
                }
                v.extract::<f64>().map_err(|_| PyTypeError::new_err(format!("{what}: must return a float")))
            }) {
                Ok(c) if !c.is_nan() => c,
                Ok(_) => fail(PyValueError::new_err(format!("{what}: returned nan at {q:?}"))),
                Err(e) => fail(e),
            }
        })
    }))
}

/// An objective from Python: a name, a callable (a state-cost integral), or a list of
/// (objective, weight) pairs (a weighted sum).
fn objective_of(
    py: Python<'_>,
    obj: &Bound<'_, PyAny>,
    state_cost: &Option<StateCost>,
    error: &CostError,
    interrupt: &super::Interrupt,
) -> PyResult<Objective> {
    if let Ok(name) = obj.extract::<String>() {
        let key: String = name.to_lowercase().chars().filter(|c| c.is_alphanumeric()).collect();
        return match (key.as_str(), state_cost) {
            ("statecost" | "statecostintegral", Some(c)) => Ok(Objective::StateCost(c.clone())),
            ("statecost" | "statecostintegral", None) => Err(PyValueError::new_err(
                "objective: \"statecost\" needs state_cost= (a callable q -> float)",
            )),
            ("work" | "mechanicalwork", Some(c)) => Ok(Objective::MechanicalWork {
                potential: Some(c.clone()),
                length_weight: cfree::plan::objective::WORK_LENGTH_WEIGHT,
            }),
            _ => name.parse::<Objective>().map_err(value_err),
        };
    }
    if obj.is_callable() {
        return Ok(Objective::StateCost(py_state_cost(
            py,
            obj.clone().unbind(),
            "objective",
            error,
            interrupt,
        )?));
    }
    if let Ok(list) = obj.extract::<Vec<Bound<'_, PyAny>>>() {
        let mut parts = vec![];
        for item in list {
            let (o, w): (Bound<'_, PyAny>, f64) = item.extract().map_err(|_| {
                PyTypeError::new_err("objective: a weighted sum is a list of (objective, weight) pairs")
            })?;
            parts.push((objective_of(py, &o, state_cost, error, interrupt)?, w));
        }
        return Ok(Objective::Weighted(parts));
    }
    Err(PyTypeError::new_err(format!(
        "objective: a name ({}), a callable state cost, or a list of (objective, weight) pairs; got {}",
        cfree::plan::objective::OBJECTIVE_NAMES.join(", "),
        obj.get_type().name().map(|n| n.to_string()).unwrap_or_default()
    )))
}

/// `objective=`, `state_cost=` and `cost_threshold=` into the options; the returned slot
/// keeps the first exception a Python state cost raises.
pub(crate) fn objective_arg(
    py: Python<'_>,
    o: &mut PlanOptions,
    objective: Option<PyObject>,
    state_cost: Option<PyObject>,
    cost_threshold: Option<f64>,
    interrupt: &super::Interrupt,
) -> PyResult<CostError> {
    let cost_error: CostError = Default::default();
    let state_cost = match state_cost {
        Some(f) => Some(py_state_cost(py, f, "state_cost", &cost_error, interrupt)?),
        None => None,
    };
    if let Some(obj) = objective {
        o.objective = objective_of(py, obj.bind(py), &state_cost, &cost_error, interrupt)?;
    } else if state_cost.is_some() {
        return Err(PyValueError::new_err(
            "state_cost: give it with objective=\"statecost\" or \"work\" (or pass the callable as objective=)",
        ));
    }
    if let Some(t) = cost_threshold {
        o.cost_threshold = Some(t);
    }
    Ok(cost_error)
}
