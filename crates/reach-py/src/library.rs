//! `reachbot.Library`: a plan library of a world's stations (`reach library build`), built,
//! read and written by the same reach-core code as the command line.

use crate::errors::from_library;
use crate::scenario::Scenario;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use reach_core::{Library as CoreLibrary, TableCache};
use std::path::PathBuf;

/// The proven-optimal plan between every ordered pair of a world's stations, for one
/// world, robot and profile (the `reachbot-library/1` file); `Scenario.plan(library=...)`
/// answers from it.
#[pyclass(module = "reachbot", name = "Library", frozen)]
pub struct Library {
    pub(crate) inner: CoreLibrary,
}

#[pymethods]
impl Library {
    /// Plans the optimal plan between every ordered pair of the scenario's stations (astar
    /// under the scenario's budget, each plan re-checked), as `reach library build` does.
    #[staticmethod]
    fn build(py: Python<'_>, scenario: PyRef<'_, Scenario>) -> PyResult<Self> {
        let sc = scenario.core().clone();
        let built =
            py.detach(move || CoreLibrary::build(&sc, sc.planner.budget, &TableCache::new()));
        let (inner, _work) = built.map_err(|e| from_library(py, e))?;
        Ok(Self { inner })
    }

    /// Reads a library file (refused when damaged or truncated: `LibraryError`).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let inner = py
            .detach(|| CoreLibrary::load(&path))
            .map_err(|e| from_library(py, e))?;
        Ok(Self { inner })
    }

    /// Writes the library file atomically (the same bytes as `reach library build -o`).
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        py.detach(|| self.inner.save(&path))
            .map_err(|e| from_library(py, e))
    }

    /// The library file's bytes (what `save` writes).
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &self.inner.to_bytes())
    }

    /// Name of the scenario it was built from.
    #[getter]
    fn scenario(&self) -> &str {
        &self.inner.scenario
    }

    /// The stations' names, in the world's order.
    #[getter]
    fn stations(&self) -> Vec<String> {
        self.inner
            .world
            .stations
            .iter()
            .map(|s| s.name.clone())
            .collect()
    }

    /// Number of stored plans (one per ordered pair of distinct stations).
    fn __len__(&self) -> usize {
        self.inner.entries.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<reachbot.Library {:?}: {} stations, {} plans>",
            self.inner.scenario,
            self.inner.world.stations.len(),
            self.inner.entries.len()
        )
    }
}
