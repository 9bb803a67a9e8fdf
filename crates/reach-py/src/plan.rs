//! `reachbot.Plan`: a plan file in memory, its arrays, the checker, drawing it.

use crate::draw::{self, Drawn};
use crate::errors::{self, from_plan_file, from_render, from_violation};
use crate::interrupt;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use reach_core::planner::{Quality, Status};
use reach_render::output::write_file;
use std::path::PathBuf;

/// The fewest actions any plan needs, as far as the planner proved it: the plan's own
/// length when it is optimal, the search's bound when its budget ran out.
pub fn lower_bound(status: &Status, actions: usize) -> Option<u32> {
    match status {
        Status::Solved {
            quality: Quality::Optimal,
        } => u32::try_from(actions).ok(),
        Status::BudgetExhausted { lower_bound, .. } => *lower_bound,
        _ => None,
    }
}

/// A plan: the actions and configurations a planner found, with everything needed to
/// check or draw it without the scenario (the `reachbot-plan/1` file).
#[pyclass(module = "reachbot", name = "Plan", frozen)]
pub struct Plan {
    file: PlanFile,
    lower_bound: Option<u32>,
}

impl Plan {
    /// A plan and the lower bound its planner proved.
    pub fn new(file: PlanFile, lower_bound: Option<u32>) -> Self {
        Self { file, lower_bound }
    }

    /// The plan's frames in a worker thread (Ctrl-C stops it).
    fn draw<T: Send + 'static>(
        &self,
        py: Python<'_>,
        how: fn(&PlanFile, &interrupt::Cancel) -> Result<Drawn<T>, reach_render::RenderError>,
    ) -> PyResult<T> {
        let file = self.file.clone();
        match interrupt::run(py, interrupt::Watches::Flag, move |cancel| {
            how(&file, cancel)
        })? {
            Ok(Drawn::Done(v)) => Ok(v),
            // `interrupt::run` raises before a cancelled drawing gets here.
            Ok(Drawn::Cancelled) => Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(())),
            Err(e) => Err(from_render(py, e)),
        }
    }
}

#[pymethods]
impl Plan {
    /// Reads a plan file (`.json` or `.ron`, the `reach plan -o` format).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let file = py
            .detach(|| PlanFile::load(&path))
            .map_err(|e| from_plan_file(py, e))?;
        // A plan file records how the plan ended, not the search's bound.
        let lower_bound = (file.status == "optimal")
            .then(|| u32::try_from(file.steps.len()).ok())
            .flatten();
        Ok(Self { file, lower_bound })
    }

    /// Writes the plan file atomically, `.json` or `.ron` by extension (the same bytes as
    /// `reach plan -o`, the wall-clock figure aside).
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        py.detach(|| self.file.save(&path))
            .map_err(|e| from_plan_file(py, e))
    }

    /// The plan file as a dict of plain values.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.file)
            .map_err(|e| errors::reach_error(py, format!("internal error: {e}")))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// Replays the plan with the independent checker: returns None when every configuration
    /// and action is legal; raises `reachbot.PlanError` (step, part, rule) otherwise.
    fn check(&self, py: Python<'_>) -> PyResult<()> {
        match py.detach(|| check_plan(&self.file)) {
            Ok(_) => Ok(()),
            Err(v) => Err(from_violation(py, v)),
        }
    }

    /// Name of the scenario it was planned for.
    #[getter]
    fn scenario(&self) -> &str {
        &self.file.scenario
    }

    /// The planner that made it.
    #[getter]
    fn planner(&self) -> &str {
        &self.file.planner
    }

    /// How the search ended: `optimal`, `bounded`, `feasible`, `stuck`, `infeasible`,
    /// `budget_exhausted`, ... (the plan file's `status`).
    #[getter]
    fn status(&self) -> &str {
        &self.file.status
    }

    /// The status in words, as `reach plan` prints it.
    #[getter]
    fn message(&self) -> &str {
        &self.file.message
    }

    /// Whether the last configuration is the goal.
    #[getter]
    fn reached_goal(&self) -> bool {
        self.file.reached_goal
    }

    /// Number of actions.
    #[getter]
    fn actions(&self) -> usize {
        self.file.steps.len()
    }

    /// The fewest actions any plan needs, as far as the planner proved it (the plan's own
    /// length when optimal, the search's bound when its budget ran out), or None.
    #[getter]
    fn lower_bound(&self) -> Option<u32> {
        self.lower_bound
    }

    /// The configurations, start first: int32 array of shape (actions + 1, 5, 2), the
    /// parts in the order foot1, foot2, foot3, foot4, body, each an (x, y) cell.
    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray3<i32>>> {
        let flat: Vec<i32> = self
            .file
            .configurations()
            .flat_map(|c| c.cells())
            .flat_map(|cell| [cell.x, cell.y])
            .collect();
        let rows = flat.len() / 10;
        PyArray1::from_vec(py, flat).reshape([rows, 5, 2])
    }

    /// The actions: a list of (part, (x, y)), the part one of `foot1` .. `foot4`, `body`.
    #[getter]
    fn steps(&self) -> Vec<(&'static str, (i32, i32))> {
        self.file
            .steps
            .iter()
            .map(|s| (s.limb.name(), (s.to.x, s.to.y)))
            .collect()
    }

    /// What the planner did (actions, subgoals, expanded, generated, ..., seconds).
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.file.stats)
            .map_err(|e| errors::reach_error(py, format!("internal error: {e}")))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// Every frame of the animation as one uint8 array of shape (actions + 1, height, width,
    /// 3), RGB, rows top to bottom: `frames()[i]` is the PNG `reach render --frames` writes
    /// as frame i. All at once take (actions + 1) x height x width x 3 bytes; `frame(i)`
    /// draws one.
    fn frames<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray4<u8>>> {
        let (rgb, w, h) = self.draw(py, draw::frames)?;
        let (w, h) = (w as usize, h as usize);
        let count = rgb.len() / (w * h * 3);
        PyArray1::from_vec(py, rgb).reshape([count, h, w, 3])
    }

    /// Frame `index` alone (0 is the start): a uint8 array of shape (height, width, 3).
    fn frame<'py>(
        &self,
        py: Python<'py>,
        index: usize,
    ) -> PyResult<Bound<'py, numpy::PyArray3<u8>>> {
        let frame = py
            .detach(|| draw::one_frame(&self.file, index))
            .map_err(|e| from_render(py, e))?;
        let (w, h) = (frame.width as usize, frame.height as usize);
        PyArray1::from_vec(py, frame.rgb).reshape([h, w, 3])
    }

    /// Writes the animated GIF (the same bytes as `reach render PLAN -o FILE.gif`).
    fn render_gif(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let bytes = self.draw(py, draw::gif)?;
        py.detach(|| write_file(&path, &bytes))
            .map_err(|e| from_render(py, e))
    }

    /// The animated GIF's bytes (what `render_gif` writes).
    fn gif_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = self.draw(py, draw::gif)?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Jupyter's rich display: the animation inline, with a one-line caption.
    fn _repr_html_(&self, py: Python<'_>) -> PyResult<String> {
        let bytes = self.draw(py, draw::gif)?;
        let b64: String = py
            .import("base64")?
            .call_method1("b64encode", (PyBytes::new(py, &bytes),))?
            .call_method1("decode", ("ascii",))?
            .extract()?;
        let caption = html_escape(&self.summary());
        Ok(format!(
            "<figure style=\"margin:0\"><img src=\"data:image/gif;base64,{b64}\" alt=\"{caption}\"/>\
             <figcaption><code>{caption}</code></figcaption></figure>"
        ))
    }

    fn __repr__(&self) -> String {
        format!("<reachbot.Plan {}>", self.summary())
    }
}

impl Plan {
    /// `cluttered: greedy reached the goal (solved), 96 actions`.
    fn summary(&self) -> String {
        format!(
            "{}: {} {} ({}), {} actions",
            self.file.scenario,
            self.file.planner,
            self.file.message,
            self.file.status,
            self.file.steps.len()
        )
    }
}

/// Text made safe inside HTML (element text and attribute values).
fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
