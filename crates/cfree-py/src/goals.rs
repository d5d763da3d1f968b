//! `goal=`, `goal_distance=`, `goal_sampler=`, `sampler=` and `valid_sampler=` of
//! `cfree.plan`: Python goal regions, goal states and state samplers as the planners' goal
//! and sampler hooks. Each hook takes the GIL per call (one Python call per goal test or
//! sample); the first exception a hook raises stops the planner and is raised after it.

use super::{as_array, value_err};
use crate::convert::strict_bool;
use cfree::plan::{GoalPredicate, GoalRegion, PlanOptions, StateSampler};
use cfree::space::{AnySpace, Metric, Space};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// The errors of the goal and sampler callables: the first is kept and the planner stopped
/// (they may run with the GIL released around the planner, so they take it themselves).
#[derive(Clone, Default)]
pub(crate) struct Hooks {
    err: std::sync::Arc<std::sync::Mutex<Option<PyErr>>>,
    pub(crate) interrupt: super::Interrupt,
}

impl Hooks {
    pub(crate) fn fail(&self, e: PyErr) {
        self.err.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
        self.interrupt.fail();
    }

    pub(crate) fn failed(&self) -> bool {
        self.err.lock().unwrap_or_else(|p| p.into_inner()).is_some()
    }

    pub(crate) fn raise(&self) -> PyResult<()> {
        match self.err.lock().unwrap_or_else(|p| p.into_inner()).take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// `sampler() -> state` as the planner's state sampler; a bad answer is kept as the
    /// error and the state left as it was.
    pub(crate) fn state_sampler(&self, f: PyObject, space: AnySpace) -> StateSampler {
        let me = self.clone();
        StateSampler::new(move |out| {
            if me.failed() {
                return;
            }
            Python::with_gil(|py| match f.bind(py).call0().and_then(|v| read_state(&v, &space, "sampler")) {
                Ok(q) => out.copy_from_slice(&q),
                Err(e) => me.fail(e),
            })
        })
    }
}

/// A callable's answer as a state of `space`: d finite floats in the bounds, else a
/// TypeError / ValueError naming `name`.
fn read_state(v: &Bound<'_, PyAny>, space: &AnySpace, name: &str) -> PyResult<Vec<f64>> {
    let d = space.dim();
    if v.is_none() {
        return Err(PyTypeError::new_err(format!("{name}: must return a state ({d} floats), got None")));
    }
    let a = as_array(v, name)?;
    let (data, shape) = crate::convert::flat(&a);
    if shape != [d] {
        return Err(PyValueError::new_err(format!("{name}: returned shape {shape:?}, expected ({d},)")));
    }
    let q = data.into_owned();
    if q.iter().any(|x| !x.is_finite()) {
        return Err(PyValueError::new_err(format!("{name}: returned {q:?}, which is not finite")));
    }
    if !space.satisfies_bounds(&q) {
        return Err(PyValueError::new_err(format!(
            "{name}: returned {q:?}, outside the bounds of {}",
            space.name()
        )));
    }
    Ok(q)
}

/// `goal=` as the problem's goal state and goal region: a state, an (n, d) array or list of
/// states, or a callable predicate (with its optional distance and sampler).
pub(crate) fn goal_arg(
    g: &Bound<'_, PyAny>,
    space: &AnySpace,
    distance: Option<PyObject>,
    sampler: Option<PyObject>,
    hooks: &Hooks,
) -> PyResult<(Vec<f64>, GoalRegion)> {
    if !g.is_callable() {
        if distance.is_some() || sampler.is_some() {
            return Err(PyValueError::new_err(
                "goal_distance / goal_sampler: give them with a callable goal=",
            ));
        }
        let a = as_array(g, "goal").map_err(|e| {
            PyValueError::new_err(format!(
                "goal: a state, a list of states of equal length, or a callable ({e})"
            ))
        })?;
        let (data, shape) = crate::convert::flat(&a);
        return match *shape {
            [_] => Ok((data.into_owned(), GoalRegion::Ball)),
            [n, d] if n > 0 => {
                let states: Vec<Vec<f64>> = data.chunks_exact(d.max(1)).map(|c| c.to_vec()).collect();
                Ok((states[0].clone(), GoalRegion::States(states)))
            }
            _ => Err(PyValueError::new_err(format!(
                "goal: shape {shape:?}; expected a state (d,) or states (n, d), n ≥ 1"
            ))),
        };
    }
    for (what, f) in [("goal_distance", &distance), ("goal_sampler", &sampler)] {
        if f.as_ref().is_some_and(|f| !f.bind(g.py()).is_callable()) {
            return Err(PyTypeError::new_err(format!("{what}: must be callable")));
        }
    }
    let (f, me) = (g.clone().unbind(), hooks.clone());
    let mut region = GoalPredicate::new(move |q| {
        if me.failed() {
            return false;
        }
        Python::with_gil(|py| {
            let answer =
                f.bind(py).call1((numpy::PyArray1::from_slice(py, q),)).and_then(|v| strict_bool(&v, "goal"));
            answer.unwrap_or_else(|e| {
                me.fail(e);
                false
            })
        })
    });
    if let Some(f) = distance {
        let me = hooks.clone();
        region = region.with_distance(move |q| {
            if me.failed() {
                return f64::INFINITY;
            }
            Python::with_gil(|py| {
                let answer = f.bind(py).call1((numpy::PyArray1::from_slice(py, q),)).and_then(|v| {
                    if v.is_instance_of::<pyo3::types::PyBool>() || v.is_none() {
                        return Err(PyTypeError::new_err(format!(
                            "goal_distance: must return a float, got {}",
                            v.repr().map(|r| r.to_string()).unwrap_or_default()
                        )));
                    }
                    let d: f64 = v
                        .extract()
                        .map_err(|_| PyTypeError::new_err("goal_distance: must return a float"))?;
                    if d.is_nan() {
                        return Err(PyValueError::new_err(format!("goal_distance: returned nan at {q:?}")));
                    }
                    Ok(d)
                });
                answer.unwrap_or_else(|e| {
                    me.fail(e);
                    f64::INFINITY
                })
            })
        });
    }
    if let Some(f) = sampler {
        let (me, space) = (hooks.clone(), space.clone());
        region = region.with_sampler(move |out| {
            if me.failed() {
                return false;
            }
            Python::with_gil(|py| {
                match f.bind(py).call0().and_then(|v| read_state(&v, &space, "goal_sampler")) {
                    Ok(q) => {
                        out.copy_from_slice(&q);
                        true
                    }
                    Err(e) => {
                        me.fail(e);
                        false
                    }
                }
            })
        });
    }
    Ok((vec![], GoalRegion::Predicate(region)))
}

/// `sampler=` (a name, or a callable kept for [`Hooks::state_sampler`]) and
/// `valid_sampler=` (a name) into the options.
pub(crate) fn sampler_arg(
    o: &mut PlanOptions,
    sampler: &Option<Bound<'_, PyAny>>,
    valid_sampler: Option<String>,
) -> PyResult<Option<PyObject>> {
    if let Some(v) = valid_sampler {
        o.valid_sampler = Some(v.parse().map_err(value_err)?);
    }
    let mut user_sampler = None;
    if let Some(s) = sampler {
        if s.is_callable() {
            user_sampler = Some(s.clone().unbind());
        } else {
            let name: String = s.extract().map_err(|_| {
                PyTypeError::new_err(
                    "sampler: a name ('random', 'halton', 'hammersley', 'sobol') or a callable () -> state",
                )
            })?;
            o.sampler = name.parse().map_err(value_err)?;
        }
    }
    Ok(user_sampler)
}
