//! Ctrl-C during a plan: a stop hook the planners poll between iterations that runs Python's
//! signal handlers (at most every 20 ms, re-taking the GIL when planning released it) and
//! keeps the exception a handler raises until the planner has returned.

use pyo3::prelude::*;

/// Ctrl-C for a plan: a stop hook (polled by the planner between iterations) that runs
/// Python's signal handlers — re-taking the GIL when planning had released it — and keeps
/// the exception a handler raises (KeyboardInterrupt) to be raised once the planner has
/// stopped. The handlers run at most every [`SIGNAL_POLL`], so a plan never waits on the GIL
/// more than a few times a second when other Python threads hold it. `fail()` also stops
/// the planner: a Python checker raised.
#[derive(Clone)]
pub(crate) struct Interrupt {
    err: std::sync::Arc<std::sync::Mutex<Option<PyErr>>>,
    failed: std::sync::Arc<std::sync::atomic::AtomicBool>,
    last_poll: std::sync::Arc<std::sync::Mutex<std::time::Instant>>,
}

/// Shortest time between two runs of the signal handlers during a plan.
const SIGNAL_POLL: std::time::Duration = std::time::Duration::from_millis(20);

impl Default for Interrupt {
    fn default() -> Self {
        Interrupt {
            err: Default::default(),
            failed: Default::default(),
            last_poll: std::sync::Arc::new(std::sync::Mutex::new(std::time::Instant::now())),
        }
    }
}

impl Interrupt {
    pub(crate) fn hook(&self) -> cfree::plan::StopHook {
        let me = self.clone();
        cfree::plan::StopHook::new(move || {
            if me.failed.load(std::sync::atomic::Ordering::Relaxed) {
                return true;
            }
            {
                let mut last = me.last_poll.lock().unwrap_or_else(|p| p.into_inner());
                if last.elapsed() < SIGNAL_POLL {
                    return false;
                }
                *last = std::time::Instant::now();
            }
            Python::with_gil(|py| match py.check_signals() {
                Ok(()) => false,
                Err(e) => {
                    *me.err.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                    true
                }
            })
        })
    }

    /// Stops the planner at its next poll (the checker's own error is kept by the caller).
    pub(crate) fn fail(&self) {
        self.failed.store(true, std::sync::atomic::Ordering::Relaxed);
    }

    /// The exception a signal handler raised while planning, if any.
    pub(crate) fn raise(&self) -> PyResult<()> {
        match self.err.lock().unwrap_or_else(|p| p.into_inner()).take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}
