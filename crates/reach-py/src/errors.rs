//! Rust errors as Python exceptions, with the `reach` command line's messages.
//!
//! The exception classes live in `reachbot/_errors.py` (plain Python, so that they can
//! inherit from `ValueError` too and carry attributes); they are looked up once.

use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyPermissionError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyType;
use pyo3::PyErrArguments;
use reach_core::LibraryError;
use reach_core::PlanFileError;
use reach_core::PlanViolation;
use reach_core::ScenarioError;
use reach_render::RenderError;

const ERRORS_MODULE: &str = "reachbot._errors";

/// An exception of `reachbot._errors` by class name, with `args`.
fn raise<A>(py: Python<'_>, cell: &'static PyOnceLock<Py<PyType>>, name: &str, args: A) -> PyErr
where
    A: PyErrArguments + Send + Sync + 'static,
{
    match cell.import(py, ERRORS_MODULE, name) {
        Ok(ty) => PyErr::from_type(ty.clone(), args),
        Err(e) => e,
    }
}

static SCENARIO_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static PLAN_FILE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static PLAN_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static RENDER_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static REACH_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static LIBRARY_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// `reachbot.ScenarioError(message)`.
pub fn scenario_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, &SCENARIO_ERROR, "ScenarioError", (message,))
}

/// `reachbot.ReachError(message)`: an internal error (a planner bug the checker caught).
pub fn reach_error(py: Python<'_>, message: String) -> PyErr {
    raise(py, &REACH_ERROR, "ReachError", (message,))
}

/// The `OSError` kind for an I/O failure, with the whole message.
fn os_error(kind: std::io::ErrorKind, message: String) -> PyErr {
    match kind {
        std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(message),
        std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err(message),
        _ => PyOSError::new_err(message),
    }
}

/// A scenario that could not be read (`OSError`) or is invalid (`ScenarioError`).
pub fn from_scenario(py: Python<'_>, e: ScenarioError) -> PyErr {
    match &e {
        ScenarioError::Io { cause, .. } => os_error(cause.kind(), e.to_string()),
        _ => scenario_error(py, e.to_string()),
    }
}

/// A plan file that could not be read or written (`OSError`) or is invalid
/// (`PlanFileError`).
pub fn from_plan_file(py: Python<'_>, e: PlanFileError) -> PyErr {
    match &e {
        PlanFileError::Io { cause, .. } => os_error(cause.kind(), e.to_string()),
        _ => raise(py, &PLAN_FILE_ERROR, "PlanFileError", (e.to_string(),)),
    }
}

/// A library that could not be read or written (`OSError`), is damaged, or does not fit
/// the scenario (`LibraryError`).
pub fn from_library(py: Python<'_>, e: LibraryError) -> PyErr {
    match &e {
        LibraryError::Io { cause, .. } => os_error(cause.kind(), e.to_string()),
        _ => raise(py, &LIBRARY_ERROR, "LibraryError", (e.to_string(),)),
    }
}

/// A solve that gave no plan file: a scenario naming no planner (`ScenarioError`), a
/// library that cannot answer it (`LibraryError`), a plan the checker rejects (a bug,
/// `ReachError`).
pub fn from_solve(py: Python<'_>, e: reach_core::SolveError) -> PyErr {
    match e {
        reach_core::SolveError::Library(e) => from_library(py, e),
        e if e.is_bug() => reach_error(py, format!("internal error: {e}")),
        e => scenario_error(py, e.to_string()),
    }
}

/// A drawing that failed (`RenderError`) or a file that could not be written (`OSError`).
pub fn from_render(py: Python<'_>, e: RenderError) -> PyErr {
    match &e {
        RenderError::Io { cause, .. } => os_error(cause.kind(), e.to_string()),
        _ => raise(py, &RENDER_ERROR, "RenderError", (e.to_string(),)),
    }
}

/// `reachbot.PlanError(message, step, part, rule)`: the checker's first violation.
pub fn from_violation(py: Python<'_>, v: PlanViolation) -> PyErr {
    let part = v.limb.map(|l| l.name());
    raise(
        py,
        &PLAN_ERROR,
        "PlanError",
        (v.to_string(), v.step, part, v.rule),
    )
}

/// `reachbot.PlanError(message, step, None, "plan")`: a plan file whose step moves other
/// than one part, so it has no trajectory (the checker says the same under rule `plan`).
pub fn not_one_move(py: Python<'_>, e: reach_core::NotOneMove) -> PyErr {
    let none: Option<&str> = None;
    raise(
        py,
        &PLAN_ERROR,
        "PlanError",
        (e.to_string(), e.step, none, "plan"),
    )
}

/// A plan without a trajectory: `reachbot.PlanError(message, step, None, "plan")` for a step
/// moving other than one part, or `step` 0 for a plan with no actions (`reach trajectory`'s
/// message); `ValueError` for a physical model that does not fit the robot.
pub fn from_timing(py: Python<'_>, e: reach_core::PlanTimingError) -> PyErr {
    use reach_core::PlanTimingError as E;
    match e {
        E::NotOneMove(m) => not_one_move(py, m),
        e @ E::NoActions { .. } => {
            let none: Option<&str> = None;
            raise(
                py,
                &PLAN_ERROR,
                "PlanError",
                (e.to_string(), 0usize, none, "plan"),
            )
        }
        e => pyo3::exceptions::PyValueError::new_err(e.to_string()),
    }
}
