//! `reachbot._native`: the Rust half of the `reachbot` Python package (see
//! `python/reachbot/__init__.py`): scenarios, planning, plan files, the checker and the
//! renderer of `reach-core` and `reach-render` as Python classes.

mod draw;
mod errors;
mod interrupt;
mod library;
mod plan;
mod scenario;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scenario::Scenario>()?;
    m.add_class::<plan::Plan>()?;
    m.add_class::<library::Library>()?;
    m.add("PLANNERS", reach_core::PLANNER_NAMES.to_vec())?;
    let profiles: Vec<&str> = reach_core::ProfileName::ALL
        .iter()
        .map(|p| p.as_str())
        .collect();
    m.add("PROFILES", profiles)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
