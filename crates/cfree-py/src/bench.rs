//! The benchmark runner for `cfree.bench.run` (python/cfree/bench.py): `BenchConfig` loads a
//! `cfree bench` config once per process, lists the runs a database lacks (`prepare`) and
//! runs one (`run`, the GIL released) into a dict of the run's columns; `bench_record`
//! writes such rows, each in its own transaction. The runner itself is the crate
//! `cfree-bench`, the same code `cfree bench` runs, so every backend gives the same rows.
//! Cost: the runs; a record is one SQLite transaction (the database opened once per call).

use cfree_bench::db::{Db, RunRow};
use cfree_bench::{BenchError, Config};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A job as Python sees it: (problem, planner, seed, experiment id, planner id).
type PyJob = (usize, usize, u64, i64, i64);

fn err(e: BenchError) -> PyErr {
    PyValueError::new_err(e.0)
}

/// A benchmark config, loaded (its scenes read) once.
#[pyclass(name = "BenchConfig", module = "cfree._cfree", frozen)]
pub struct PyBenchConfig {
    cfg: Config,
}

#[pymethods]
impl PyBenchConfig {
    #[new]
    fn new(path: &str) -> PyResult<Self> {
        Ok(PyBenchConfig { cfg: cfree_bench::load(path).map_err(err)? })
    }

    /// The benchmark's name.
    #[getter]
    fn name(&self) -> String {
        self.cfg.name.clone()
    }

    /// The problems' names, in order.
    #[getter]
    fn problems(&self) -> Vec<String> {
        self.cfg.problems.iter().map(|p| p.name.clone()).collect()
    }

    /// The planner configs' names, in order.
    #[getter]
    fn planners(&self) -> Vec<String> {
        self.cfg.planners.iter().map(|p| p.name.clone()).collect()
    }

    /// What the loader chose for the user (a `.cfg`'s defaulted keys, skipped planners).
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.cfg.notes.clone()
    }

    /// The seeds, in order.
    #[getter]
    fn seeds(&self) -> Vec<u64> {
        self.cfg.seeds.clone()
    }

    /// Registers the experiments and planner configs in `db` (saying that `workers` run at
    /// once) and returns `(jobs, skipped)`: the runs the database lacks, each
    /// `(problem, planner, seed, experiment_id, planner_id)`, and the count already there.
    #[pyo3(signature = (db, workers = 1))]
    fn prepare(&self, db: &str, workers: usize) -> PyResult<(Vec<PyJob>, usize)> {
        let d = Db::open(db).map_err(err)?;
        let p = cfree_bench::prepare(&self.cfg, &d, workers).map_err(err)?;
        let jobs =
            p.jobs.iter().map(|j| (j.problem, j.planner, j.seed, j.experiment, j.planner_id)).collect();
        Ok((jobs, p.skipped))
    }

    /// Runs problem `problem` with planner config `planner` and `seed` (indices into
    /// `problems` and `planners`), the GIL released; returns the run's columns as a dict
    /// (`cfree_bench::db::RUN_COLUMNS`), with `error` the message of a failed run (None).
    fn run<'py>(
        &self,
        py: Python<'py>,
        problem: usize,
        planner: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (np, nc) = (self.cfg.problems.len(), self.cfg.planners.len());
        if problem >= np {
            return Err(PyValueError::new_err(format!("problem: {problem}: the config has {np} problems")));
        }
        if planner >= nc {
            return Err(PyValueError::new_err(format!(
                "planner: {planner}: the config has {nc} planner configs"
            )));
        }
        let cfg = &self.cfg;
        let (row, e) = py.allow_threads(|| {
            cfree_bench::run_one(&cfg.problems[problem], &cfg.planners[planner], cfg, seed)
        });
        let d = row_to_dict(py, &row)?;
        d.set_item("error", e)?;
        Ok(d)
    }
}

fn row_to_dict<'py>(py: Python<'py>, r: &RunRow) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time", r.time)?;
    d.set_item("memory", r.memory)?;
    d.set_item("status", r.status)?;
    d.set_item("solved", r.solved)?;
    d.set_item("solution_length", r.solution_length)?;
    d.set_item("solution_clearance", r.solution_clearance)?;
    d.set_item("solution_segments", r.solution_segments)?;
    d.set_item("simplified_solution_length", r.simplified_solution_length)?;
    d.set_item("simplified_solution_clearance", r.simplified_solution_clearance)?;
    d.set_item("simplified_solution_segments", r.simplified_solution_segments)?;
    d.set_item("graph_states", r.graph_states)?;
    d.set_item("graph_motions", r.graph_motions)?;
    d.set_item("iterations", r.iterations)?;
    d.set_item("collision_checks", r.collision_checks)?;
    d.set_item("nn_queries", r.nn_queries)?;
    d.set_item("seed", r.seed)?;
    d.set_item("sampler", &r.sampler)?;
    d.set_item("engine", &r.engine)?;
    d.set_item("validation", &r.validation)?;
    Ok(d)
}

fn get<'py, T: FromPyObject<'py>>(d: &Bound<'py, PyDict>, k: &str) -> PyResult<T> {
    match d.get_item(k)? {
        Some(v) => v.extract().map_err(|e| PyValueError::new_err(format!("row: {k}: {e}"))),
        None => Err(PyValueError::new_err(format!("row: missing the column '{k}'"))),
    }
}

fn row_from_dict(d: &Bound<'_, PyDict>) -> PyResult<RunRow> {
    Ok(RunRow {
        time: get(d, "time")?,
        memory: get(d, "memory")?,
        status: get(d, "status")?,
        solved: get(d, "solved")?,
        solution_length: get(d, "solution_length")?,
        solution_clearance: get(d, "solution_clearance")?,
        solution_segments: get(d, "solution_segments")?,
        simplified_solution_length: get(d, "simplified_solution_length")?,
        simplified_solution_clearance: get(d, "simplified_solution_clearance")?,
        simplified_solution_segments: get(d, "simplified_solution_segments")?,
        graph_states: get(d, "graph_states")?,
        graph_motions: get(d, "graph_motions")?,
        iterations: get(d, "iterations")?,
        collision_checks: get(d, "collision_checks")?,
        nn_queries: get(d, "nn_queries")?,
        seed: get(d, "seed")?,
        sampler: get(d, "sampler")?,
        engine: get(d, "engine")?,
        validation: get(d, "validation")?,
    })
}

/// Records rows `(experiment_id, planner_id, row, elapsed)` in `db`, one transaction each;
/// returns how many were new (a row whose run is recorded already is left as it is).
#[pyfunction]
pub fn bench_record(db: &str, rows: Vec<(i64, i64, Bound<'_, PyDict>, f64)>) -> PyResult<usize> {
    let mut d = Db::open(db).map_err(err)?;
    let mut n = 0;
    for (e, p, row, elapsed) in &rows {
        let r = row_from_dict(row)?;
        if d.record(*e, *p, &r, *elapsed).map_err(err)? {
            n += 1;
        }
    }
    Ok(n)
}
