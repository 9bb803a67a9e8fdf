//! Long work (a search, an animation) on a worker thread, interruptible with Ctrl-C.
//!
//! Python runs signal handlers only on the main thread and only while it holds the GIL, so
//! a search that ran on the calling thread with the GIL released would ignore Ctrl-C until it
//! ended. Instead the work runs on a worker thread; the calling thread waits with the GIL
//! released, and every [`POLL`] takes the GIL for a moment to run the signal handlers
//! (`PyErr_CheckSignals`). On `KeyboardInterrupt` (or any exception a handler raises) it
//! raises the [`Cancel`] flag, waits for the worker to stop, and re-raises the exception.
//!
//! The work watches the flag: a search through reach-core's `Termination::with_cancel`
//! (every budget check of every planner reads it), a drawing before each frame. So the
//! worker stops within one check of the flag, milliseconds; [`GRACE`] only bounds the wait
//! should some loop check rarely. A worker still running after it is left to end on its own
//! budget; its result is dropped, and it holds no Python object.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::Arc;
use std::time::Duration;

/// How often the waiting thread runs Python's signal handlers.
const POLL: Duration = Duration::from_millis(50);

/// Longest an interrupted call waits for its worker to notice the flag.
const GRACE: Duration = Duration::from_secs(5);

/// A cancel flag the caller owns and the work polls.
#[derive(Clone, Debug, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// Whether the caller asked to stop.
    pub fn is_set(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// The flag itself, for reach-core's `Termination::with_cancel`.
    pub fn flag(&self) -> Arc<AtomicBool> {
        Arc::clone(&self.0)
    }

    fn set(&self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

/// Runs `work` on a worker thread with the GIL released; returns its result, or the
/// exception a signal handler raised (`KeyboardInterrupt` on Ctrl-C) while it ran, once the
/// worker has stopped (or [`GRACE`] has passed).
pub fn run<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce(&Cancel) -> T + Send + 'static,
{
    let cancel = Cancel::default();
    let (tx, mut rx) = mpsc::sync_channel(1);
    let flag = cancel.clone();
    std::thread::Builder::new()
        .name("reachbot-worker".into())
        .spawn(move || {
            // The receiver is gone when the caller stopped waiting: nothing to deliver.
            let _ = tx.send(work(&flag));
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start a worker thread: {e}")))?;
    loop {
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        match got {
            Ok(value) => return Ok(value),
            Err(RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "internal error: the reachbot worker thread panicked",
                ))
            }
            Err(RecvTimeoutError::Timeout) => {
                if let Err(interrupt) = py.check_signals() {
                    cancel.set();
                    // The cancelled work's result (a partial plan, some frames) is dropped:
                    // the caller asked to stop, and gets the exception.
                    let _ = py.detach(move || rx.recv_timeout(GRACE));
                    return Err(interrupt);
                }
            }
        }
    }
}
