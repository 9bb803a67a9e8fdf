//! The plan viewer: one self-contained HTML page (`reach view`, Python's `Plan.view`) that
//! draws the plan's world as the frames do ([`crate::draw`]: same colours from
//! [`crate::style`], same layout, grid, ghosts and labels), animates the robot along its
//! trajectory with play/pause, a scrubber and arrow-key steps, and plots the boom lengths
//! and tensions under it as [`crate::timeline`] does, with a cursor linked to the scrubber;
//! violations of the physical model and, when the trajectory file has them, the success
//! probability and per-sample hold probabilities are marked.
//!
//! Nothing is fetched: the script, the styles and the data are inline, and the text uses
//! the reader's local sans-serif fonts. The page is built from `page.html`, `view.css` and
//! `view.js` (included at compile time) and a JSON data block (`view/data.rs`); the same plan and
//! trajectory give the same bytes.

mod data;

pub use data::{Probabilities, MAX_SAMPLES, SAMPLING_RULE};

use crate::{RenderError, Scene};
use reach_core::PlanFile;
use reach_core::TrajectoryFile;

/// Samples per second of the trajectory computed for a plan given alone
/// ([`trajectory_of`]): the default of `reach trajectory`.
pub const RATE_HZ: f64 = 10.0;

const PAGE: &str = include_str!("page.html");
const CSS: &str = include_str!("view.css");
const JS: &str = include_str!("view.js");

/// The viewer page of `plan` moving along `trajectory` (which must be the plan's: same
/// start, one step per plan step ending in the plan's configuration), with the
/// probabilities read beside it ([`Probabilities::from_json`]; default: none).
pub fn page(
    plan: &PlanFile,
    trajectory: &TrajectoryFile,
    probabilities: &Probabilities,
) -> Result<String, RenderError> {
    let scene = Scene::from_plan(plan);
    if scene.configs.first() != Some(&trajectory.start)
        || scene.configs.len() != trajectory.steps.len() + 1
    {
        return Err(RenderError::TrajectoryMismatch { step: 0 });
    }
    if let Some(s) = trajectory
        .steps
        .iter()
        .zip(&scene.configs[1..])
        .find_map(|(s, c)| (s.state != *c).then_some(s))
    {
        return Err(RenderError::TrajectoryMismatch { step: s.step });
    }
    let json = data::encode(plan, &scene, trajectory, probabilities);
    // Inside <script> only `</` (a closing tag) and `<!--` could end or change the block:
    // JSON allows `<` to be written `\u003c` in strings, and no `<` occurs outside them.
    let json = json.replace('<', "\\u003c");
    let title = html_escape(scene.title());
    Ok(PAGE
        .replace("{{TITLE}}", &title)
        .replace("{{CSS}}", CSS)
        .replace("{{JS}}", JS)
        .replace("{{DATA}}", &json))
}

/// The trajectory a page of `plan` alone shows: the plan timed under its own physical
/// model ([`PlanFile::trajectory`]) and sampled at [`RATE_HZ`], as `reach trajectory`
/// writes it.
pub fn trajectory_of(plan: &PlanFile) -> Result<TrajectoryFile, RenderError> {
    Ok(plan.trajectory()?.to_file(RATE_HZ)?)
}

/// `s` with `&`, `<`, `>` and `"` escaped for HTML text and attributes.
fn html_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn titles_are_escaped() {
        assert_eq!(html_escape("a<b>&\"c\""), "a&lt;b&gt;&amp;&quot;c&quot;");
    }

    #[test]
    fn the_template_has_each_slot_once() {
        for slot in ["{{CSS}}", "{{JS}}", "{{DATA}}"] {
            assert_eq!(PAGE.matches(slot).count(), 1, "{slot}");
        }
        // The script and styles must not contain a slot of a later replacement.
        assert!(!CSS.contains("{{") && !JS.contains("{{DATA}}"));
    }
}
