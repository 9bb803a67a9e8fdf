//! `reachbot.Scenario`: a scenario file (or dict), and planning it.

use crate::errors::{self, from_scenario, scenario_error};
use crate::interrupt::{self, Cancel};
use crate::library::Library;
use crate::plan::Plan;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use reach_core::Termination;
use reach_core::{
    Library as CoreLibrary, OverrideError, PlannerOverrides, Scenario as CoreScenario,
};
use std::path::PathBuf;

/// What a dict given to `from_dict` is called in error messages.
const DICT_ORIGIN: &str = "<dict>";

/// A planning scenario: world, robot, start, goal, rules, planner and render options.
#[pyclass(module = "reachbot", name = "Scenario", frozen)]
pub struct Scenario {
    inner: CoreScenario,
    /// What it was read from (a path or `<dict>`), for error messages.
    origin: String,
}

/// The scenario with `overrides` applied and validated again, by the function `reach
/// plan`'s flags go through (reach-core's messages, without the flag names).
fn apply(py: Python<'_>, s: &Scenario, overrides: &PlannerOverrides) -> PyResult<CoreScenario> {
    let mut scenario = s.inner.clone();
    match overrides.apply(&mut scenario, &s.origin) {
        Ok(()) => Ok(scenario),
        Err(OverrideError::Scenario(e)) => Err(from_scenario(py, e)),
        Err(e) => Err(scenario_error(py, e.to_string())),
    }
}

/// Plans a validated scenario (from `library` when given) and re-checks the plan, as
/// `reach plan` does (reach-core's front door); the search stops early when `cancel` is
/// raised.
fn solve(
    scenario: CoreScenario,
    library: Option<&CoreLibrary>,
    no_timing: bool,
    timed: bool,
    cancel: &Cancel,
) -> Result<Plan, Failed> {
    let mut solved = match library {
        Some(lib) => reach_core::solve_from_library(scenario, lib)?,
        None => {
            let term = Termination::start(scenario.planner.budget).with_cancel(cancel.flag());
            reach_core::solve(scenario, &term, no_timing)?
        }
    };
    if timed {
        solved.record_timing()?;
    }
    solved.record_success()?;
    let lower_bound = solved.lower_bound();
    Ok(Plan::new(solved.plan, lower_bound))
}

/// Why a solve gave no plan.
enum Failed {
    Solve(reach_core::SolveError),
    Timing(reach_core::PlanTimingError),
}

impl From<reach_core::SolveError> for Failed {
    fn from(e: reach_core::SolveError) -> Self {
        Self::Solve(e)
    }
}

impl From<reach_core::PlanTimingError> for Failed {
    fn from(e: reach_core::PlanTimingError) -> Self {
        Self::Timing(e)
    }
}

/// `reachbot.DEFAULT_PLANNER`, read when a plan is asked for: the package sets it in one
/// place (python/reachbot/__init__.py), and a user may change it.
fn default_planner(py: Python<'_>) -> PyResult<String> {
    py.import("reachbot")?.getattr("DEFAULT_PLANNER")?.extract()
}

impl Scenario {
    /// The validated scenario.
    pub fn core(&self) -> &CoreScenario {
        &self.inner
    }
}

#[pymethods]
impl Scenario {
    /// Reads and validates a scenario file (`.ron`, as `reach plan` reads it).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let origin = path.display().to_string();
        let inner = py
            .detach(|| CoreScenario::load(&path))
            .map_err(|e| from_scenario(py, e))?;
        Ok(Self { inner, origin })
    }

    /// Parses and validates scenario text in RON.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_ron(py: Python<'_>, text: &str, origin: &str) -> PyResult<Self> {
        let inner = CoreScenario::from_ron(text, origin).map_err(|e| from_scenario(py, e))?;
        Ok(Self {
            inner,
            origin: origin.to_string(),
        })
    }

    /// A scenario from a dict of the scenario file's fields (as `to_dict` gives).
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let text: String = py.import("json")?.call_method1("dumps", (d,))?.extract()?;
        let inner: CoreScenario = serde_json::from_str(&text).map_err(|e| {
            // serde_json appends " at line L column C" of the JSON we made: not the user's.
            let full = e.to_string();
            let suffix = format!(" at line {} column {}", e.line(), e.column());
            let message = full.strip_suffix(&suffix).unwrap_or(&full);
            scenario_error(py, format!("{DICT_ORIGIN}: {message}"))
        })?;
        inner
            .validate(DICT_ORIGIN)
            .map_err(|e| from_scenario(py, e))?;
        Ok(Self {
            inner,
            origin: DICT_ORIGIN.to_string(),
        })
    }

    /// The scenario as a dict of plain values (lists for cells), as `from_dict` takes it.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.inner)
            .map_err(|e| errors::reach_error(py, format!("internal error: {e}")))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The scenario's name (it names output files).
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// The planner the scenario names (used when `plan` is given none).
    #[getter]
    fn planner(&self) -> &str {
        &self.inner.planner.name
    }

    /// The scenario's constraint profile (`paper`, `strict`).
    #[getter]
    fn constraints(&self) -> &'static str {
        self.inner.constraints.as_str()
    }

    /// Plans the scenario and re-checks the plan with the independent checker.
    ///
    /// `planner` None is `reachbot.DEFAULT_PLANNER` (`planner=scenario.planner` takes the
    /// scenario's own); every other option left `None` keeps the scenario's value. The
    /// options are `reach plan`'s flags (`objective` is `actions`, `time` or `risk`;
    /// `min_success` is `--min-success`), applied by the same reach-core function;
    /// `no_timing` writes 0 for the wall-clock figure (as `--no-timing`), `timed` records
    /// each step's start and duration (as `--timed`), and `library` answers from a plan
    /// library (as `--library`). The search runs on a worker thread with the GIL released;
    /// Ctrl-C stops it and raises
    /// `KeyboardInterrupt` (the plan found so far is dropped).
    #[pyo3(signature = (
        planner = None, constraints = None, max_seconds = None, *, objective = None,
        max_expansions = None, max_memory_mb = None, inflate = None, weight = None,
        max_depth = None, min_success = None, no_timing = false, timed = false,
        library = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &self,
        py: Python<'_>,
        planner: Option<String>,
        constraints: Option<String>,
        max_seconds: Option<f64>,
        objective: Option<String>,
        max_expansions: Option<u64>,
        max_memory_mb: Option<u64>,
        inflate: Option<u32>,
        weight: Option<f64>,
        max_depth: Option<u32>,
        min_success: Option<f64>,
        no_timing: bool,
        timed: bool,
        library: Option<PyRef<'_, Library>>,
    ) -> PyResult<Plan> {
        let planner = match planner {
            Some(p) => p,
            None => default_planner(py)?,
        };
        let overrides = PlannerOverrides {
            planner: Some(planner),
            constraints,
            inflate,
            max_expansions,
            max_seconds,
            max_memory_mb,
            weight,
            max_depth,
            objective,
            min_success,
        };
        let scenario = apply(py, self, &overrides)?;
        let library = library.map(|l| l.inner.clone());
        let solved = interrupt::run(py, move |cancel| {
            solve(scenario, library.as_ref(), no_timing, timed, cancel)
        })?;
        solved.map_err(|e| match e {
            Failed::Solve(e) => errors::from_solve(py, e),
            Failed::Timing(e) => errors::from_timing(py, e),
        })
    }

    /// One row of `reach bench`'s bench.csv (no header, no line break) for this scenario
    /// and `planner` (a column of `--planners`: `NAME` or `NAME:STANCE`), made by the
    /// functions `reach bench` runs: the scenario's budget replaced by bench's (its
    /// defaults: 10 s, 1024 MiB, no expansion limit), `constraints` the profile instead of
    /// the scenario's, the plan re-checked, and `no_timing` writing 0 for the seconds
    /// (`--no-timing`). Bad options raise `ValueError` with the CLI's messages.
    #[pyo3(signature = (
        planner, constraints = None, max_seconds = 10.0, *, max_expansions = None,
        max_memory_mb = 1024, no_timing = false
    ))]
    #[allow(clippy::too_many_arguments)]
    fn bench_row(
        &self,
        py: Python<'_>,
        planner: String,
        constraints: Option<String>,
        max_seconds: f64,
        max_expansions: Option<u64>,
        max_memory_mb: u64,
        no_timing: bool,
    ) -> PyResult<String> {
        use pyo3::exceptions::PyValueError;
        let bad = |m: String| PyValueError::new_err(m);
        let constraints = constraints
            .map(|c| c.parse::<reach_core::ProfileName>())
            .transpose()
            .map_err(|e| bad(format!("constraints: {e}")))?;
        let spec = reach_bench::suite::SuiteSpec {
            planners: vec![planner.clone()],
            budget: reach_core::Budget {
                max_expansions,
                max_seconds: Some(max_seconds),
                max_memory_mb: Some(max_memory_mb),
            },
            constraints,
            tables: reach_core::TableCache::new(),
            success: false,
        };
        spec.validate().map_err(|e| bad(format!("planner: {e}")))?;
        if !(max_seconds.is_finite() && max_seconds > 0.0) {
            return Err(bad(format!(
                "max_seconds {max_seconds} must be a positive number"
            )));
        }
        if max_expansions == Some(0) || max_memory_mb == 0 {
            return Err(bad(
                "max_expansions and max_memory_mb must be at least 1".into()
            ));
        }
        let scenario = self.inner.clone();
        let mut row = interrupt::run(py, move |_| {
            reach_bench::suite::run_one(&scenario, &planner, &spec)
        })?;
        if no_timing {
            row.seconds = 0.0;
        }
        Ok(reach_bench::table::csv(&[row], &[], false)
            .trim_end()
            .to_string())
    }

    fn __repr__(&self) -> String {
        format!(
            "<reachbot.Scenario {:?}: {}x{} grid, {} obstacles, planner {:?}, constraints {:?}>",
            self.inner.name,
            self.inner.world.width,
            self.inner.world.height,
            self.inner.world.obstacles.len(),
            self.inner.planner.name,
            self.inner.constraints.as_str()
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Scenario>()
            .is_ok_and(|o| o.get().inner == self.inner)
    }
}
