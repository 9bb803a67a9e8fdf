//! `reachbot.Plan`: a plan file in memory, its arrays, its trajectory, the checker, drawing
//! it.

use crate::draw::{self, DrawError, Drawn, Sink, Style};
use crate::errors::{self, from_plan_file, from_render, from_violation};
use crate::interrupt;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};
use reach_core::check_plan;
use reach_core::{PlanFile, TrajectoryFormat};
use reach_render::output::write_file;
use reach_render::smooth::{SmoothOptions, DEFAULT_FPS, DEFAULT_SPEED};
use reach_render::view;
use std::path::PathBuf;

/// A plan: the actions and configurations a planner found, with everything needed to
/// check or draw it without the scenario (the `reachbot-plan/1` file).
#[pyclass(module = "reachbot", name = "Plan", frozen)]
pub struct Plan {
    file: PlanFile,
    lower_bound: Option<u32>,
}

impl Plan {
    /// A plan file, with the lower bound the solve that made it proved
    /// ([`reach_core::Solved::lower_bound`]).
    pub fn new(file: PlanFile, lower_bound: Option<u32>) -> Self {
        Self { file, lower_bound }
    }

    /// The plan's animation drawn into `sink` in a worker thread (Ctrl-C stops it).
    fn draw<S>(&self, py: Python<'_>, style: Style, sink: S) -> PyResult<S::Out>
    where
        S: Sink + Send + 'static,
        S::Out: Send + 'static,
    {
        let file = self.file.clone();
        match interrupt::run(py, move |cancel| draw::draw(&file, style, sink, cancel))? {
            Ok(Drawn::Done(v)) => Ok(v),
            // `interrupt::run` raises before a cancelled drawing gets here.
            Ok(Drawn::Cancelled) => Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(())),
            Err(DrawError::Render(e)) => Err(from_render(py, e)),
            Err(DrawError::Motion(e)) => Err(errors::from_timing(py, e)),
        }
    }
}

/// The animation `smooth`, `fps` and `speed` ask for (`fps` and `speed` only with `smooth`).
fn style(smooth: bool, fps: Option<u32>, speed: Option<f64>) -> PyResult<Style> {
    if !smooth {
        if fps.is_some() || speed.is_some() {
            return Err(PyValueError::new_err(
                "fps and speed set the smooth animation's timing: pass smooth=True with them",
            ));
        }
        return Ok(Style::Stepwise);
    }
    Ok(Style::Smooth(SmoothOptions {
        fps: fps.unwrap_or(DEFAULT_FPS),
        speed: speed.unwrap_or(DEFAULT_SPEED),
    }))
}

#[pymethods]
impl Plan {
    /// Reads a plan file (`.json` or `.ron`, the `reach plan -o` format).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let file = py
            .detach(|| PlanFile::load(&path))
            .map_err(|e| from_plan_file(py, e))?;
        let lower_bound = reach_core::proved_lower_bound(&file, None);
        Ok(Self::new(file, lower_bound))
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

    /// The fewest actions any plan needs, as far as the planner proved it, or None: an
    /// optimal plan's own length; a `bounded` plan's (or a kept seed's) length over its
    /// factor, rounded up; the bound of a search that ran out. A loaded plan file gives
    /// only an optimal plan's length.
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

    /// Every frame of the animation as one uint8 array of shape (frames, height, width, 3),
    /// RGB, rows top to bottom. Stepwise (the default), one frame per configuration:
    /// `frames()[i]` is the PNG `reach render --frames` writes as frame i. With
    /// `smooth=True`, the frames sampled in time from the trajectory (`fps` frames per
    /// second of animation, `speed` seconds of motion per second). All at once take
    /// frames x height x width x 3 bytes; `frame(i)` draws one stepwise frame.
    #[pyo3(signature = (smooth = false, *, fps = None, speed = None))]
    fn frames<'py>(
        &self,
        py: Python<'py>,
        smooth: bool,
        fps: Option<u32>,
        speed: Option<f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray4<u8>>> {
        let (rgb, w, h) = self.draw(py, style(smooth, fps, speed)?, draw::Pixels::default())?;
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

    /// Writes the animated GIF (the same bytes as `reach render PLAN -o FILE.gif`):
    /// stepwise, or with `smooth=True` the smooth animation (`fps`, `speed` as `frames`).
    #[pyo3(signature = (path, smooth = false, *, fps = None, speed = None))]
    fn render_gif(
        &self,
        py: Python<'_>,
        path: PathBuf,
        smooth: bool,
        fps: Option<u32>,
        speed: Option<f64>,
    ) -> PyResult<()> {
        let bytes = self.draw(py, style(smooth, fps, speed)?, draw::Gif::default())?;
        py.detach(|| write_file(&path, &bytes))
            .map_err(|e| from_render(py, e))
    }

    /// Writes the viewer page (the same bytes as `reach view PLAN -o FILE.html`): one
    /// self-contained HTML file with the plan animated along its trajectory under the
    /// plan's own physical model, a scrubber, arrow-key steps, and the boom lengths and
    /// tensions. Raises `PlanError` for an invalid plan.
    fn view(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        if let Err(v) = py.detach(|| check_plan(&self.file)) {
            return Err(from_violation(py, v));
        }
        py.detach(|| {
            let traj = view::trajectory_of(&self.file)?;
            let html = view::page(&self.file, &traj, &view::Probabilities::of_file(&traj))?;
            write_file(&path, html.as_bytes())
        })
        .map_err(|e| from_render(py, e))
    }

    /// The animated GIF's bytes (what `render_gif` writes).
    #[pyo3(signature = (smooth = false, *, fps = None, speed = None))]
    fn gif_bytes<'py>(
        &self,
        py: Python<'py>,
        smooth: bool,
        fps: Option<u32>,
        speed: Option<f64>,
    ) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = self.draw(py, style(smooth, fps, speed)?, draw::Gif::default())?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// The plan's timed trajectory under its robot's physical model (the scenario's
    /// `robot:` fields, which plan files carry), exactly as `reach trajectory` times it; a
    /// plan with no actions has none (`PlanError`). Sampled at `rate_hz`
    /// (each action's start, the multiples of 1 / rate_hz inside it, and its end; values
    /// rounded to 1e-6 as trajectory files are). A dict: `t` (s), `action` (1-based),
    /// `phase`, `held` of shape (samples,); `body`, `body_rate` (samples, 2); `length`,
    /// `angle`, `rate`, `swivel_rate`, `tension`, `contact` (samples, 4), one column per
    /// boom; `p_hold` (samples,), the probability the gripping grasps hold; `total_s`,
    /// `success` (the probability every grasp holds through the plan), and `violations`
    /// (where the plan breaks the model, in words).
    #[pyo3(signature = (rate_hz = 10.0))]
    fn trajectory<'py>(&self, py: Python<'py>, rate_hz: f64) -> PyResult<Bound<'py, PyDict>> {
        let sampled = py.detach(|| reach_core::time_plan(&self.file).map(|t| t.to_file(rate_hz)));
        let file = sampled
            .map_err(|e| errors::from_timing(py, e))?
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let s = &file.samples;
        let n = s.len();
        let d = PyDict::new(py);
        let col = |f: fn(&reach_core::Sample) -> f64| -> Vec<f64> { s.iter().map(f).collect() };
        d.set_item("t", PyArray1::from_vec(py, col(|x| x.t)))?;
        let action: Vec<i64> = s.iter().map(|x| x.action as i64).collect();
        d.set_item("action", PyArray1::from_vec(py, action))?;
        let phases: Vec<&str> = s.iter().map(|x| x.phase.name()).collect();
        d.set_item(
            "phase",
            py.import("numpy")?.call_method1("array", (phases,))?,
        )?;
        let held: Vec<bool> = s.iter().map(|x| x.held).collect();
        d.set_item("held", PyArray1::from_vec(py, held))?;
        d.set_item("p_hold", PyArray1::from_vec(py, col(|x| x.p_hold)))?;
        let pairs = |f: fn(&reach_core::Sample) -> [f64; 2]| {
            let v: Vec<f64> = s.iter().flat_map(f).collect();
            PyArray1::from_vec(py, v).reshape([n, 2])
        };
        d.set_item("body", pairs(|x| x.body)?)?;
        d.set_item("body_rate", pairs(|x| x.body_rate)?)?;
        let booms = |f: fn(&reach_core::BoomSample) -> f64| {
            let v: Vec<f64> = s.iter().flat_map(|x| x.booms.iter().map(f)).collect();
            PyArray1::from_vec(py, v).reshape([n, 4])
        };
        d.set_item("length", booms(|b| b.length)?)?;
        d.set_item("angle", booms(|b| b.angle)?)?;
        d.set_item("rate", booms(|b| b.rate)?)?;
        d.set_item("swivel_rate", booms(|b| b.swivel_rate)?)?;
        d.set_item("tension", booms(|b| b.tension)?)?;
        let contact: Vec<bool> = s.iter().flat_map(|x| x.booms.map(|b| b.contact)).collect();
        d.set_item("contact", PyArray1::from_vec(py, contact).reshape([n, 4])?)?;
        d.set_item("total_s", file.total_s)?;
        d.set_item("success", file.success.unwrap_or(0.0))?;
        let violations: Vec<&str> = file.violations.iter().map(|v| v.message.as_str()).collect();
        d.set_item("violations", violations)?;
        Ok(d)
    }

    /// Writes the trajectory file `reach trajectory PLAN -o FILE` writes (the same bytes):
    /// `.json` (`reachbot-trajectory/1`) or `.csv` by extension, sampled at `rate_hz`, the
    /// plan timed under its robot's own motion model. A plan with no actions has none
    /// (`PlanError`).
    #[pyo3(signature = (path, rate_hz = 10.0))]
    fn write_trajectory(&self, py: Python<'_>, path: PathBuf, rate_hz: f64) -> PyResult<()> {
        let format = TrajectoryFormat::from_path(&path).ok_or_else(|| {
            PyValueError::new_err(format!(
                "{}: trajectory files end in .json or .csv",
                path.display()
            ))
        })?;
        let traj = py
            .detach(|| reach_core::time_plan(&self.file))
            .map_err(|e| errors::from_timing(py, e))?;
        let (text, _) = py
            .detach(|| reach_core::encode_trajectory(&traj, rate_hz, format))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        py.detach(|| write_file(&path, text.as_bytes()))
            .map_err(|e| from_render(py, e))
    }

    /// Jupyter's rich display: the animation inline, with a one-line caption.
    fn _repr_html_(&self, py: Python<'_>) -> PyResult<String> {
        let bytes = self.draw(py, Style::Stepwise, draw::Gif::default())?;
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
