//! Reading an input file once and within the file cap: a scenario, a plan (a `.ron` file is
//! told from a scenario by parsing it, not by searching its text) or a trajectory.

use crate::motion::{TrajectoryFile, TrajectoryFileError};
use crate::plan::{PlanEncoding, PlanFile, PlanFileError};
use crate::scenario::files::read_capped;
use crate::scenario::limits::MAX_FILE_BYTES;
use crate::scenario::{ron_options, Scenario, ScenarioError};
use std::path::Path;
use thiserror::Error;

/// Why an input could not be read.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum InputError {
    /// The file could not be read (or is over the cap).
    #[error("{path}: cannot read: {cause}")]
    Read {
        /// The file.
        path: String,
        /// The cause (part of the message, not a chained source).
        cause: std::io::Error,
    },
    /// The file is not UTF-8 text.
    #[error("{path}: not UTF-8 text (byte {byte})")]
    NotUtf8 {
        /// The file.
        path: String,
        /// Where the first bad byte is.
        byte: usize,
    },
    /// The extension names neither a plan nor a scenario.
    #[error("{path}: expected a plan (.json, .ron) or a scenario (.ron)")]
    Extension {
        /// The file.
        path: String,
    },
    /// A plan file that is not a valid plan.
    #[error(transparent)]
    Plan(PlanFileError),
    /// A scenario that is not a valid scenario.
    #[error(transparent)]
    Scenario(ScenarioError),
    /// A trajectory file that is not a valid trajectory.
    #[error(transparent)]
    Trajectory(TrajectoryFileError),
}

/// What an input file held.
#[derive(Debug)]
pub enum Input {
    /// A scenario (to plan).
    Scenario(Box<Scenario>),
    /// A plan file.
    Plan(Box<PlanFile>),
}

/// The text of a file, read once (it may be a pipe) and within the file cap.
pub fn read_text(path: &Path) -> Result<String, InputError> {
    let shown = path.display().to_string();
    let bytes = read_capped(path, MAX_FILE_BYTES).map_err(|cause| InputError::Read {
        path: shown.clone(),
        cause,
    })?;
    String::from_utf8(bytes).map_err(|e| InputError::NotUtf8 {
        path: shown,
        byte: e.utf8_error().valid_up_to(),
    })
}

/// Whether RON text is a plan file: a structure with a `format` key (a scenario has none),
/// found by parsing. Text that does not parse is not a plan: the scenario's parser then
/// says where it breaks.
pub fn is_plan_ron(text: &str) -> bool {
    let Ok(ron::Value::Map(map)) = ron_options().from_str::<ron::Value>(text) else {
        return false;
    };
    let has_format = map
        .keys()
        .any(|k| matches!(k, ron::Value::String(s) if s == "format"));
    has_format
}

/// Reads a plan file (`.json`, `.ron`) or a scenario (`.ron`): a `.ron` file is read once
/// and is a plan when it parses as one ([`is_plan_ron`]); a scenario's relative paths (a
/// `world.map`) resolve against its folder. The plan's own parser then checks its format
/// is [`PLAN_FORMAT`](crate::plan::PLAN_FORMAT).
pub fn read_input(path: &Path) -> Result<Input, InputError> {
    let shown = path.display().to_string();
    match PlanEncoding::from_path(path) {
        Some(PlanEncoding::Json) => PlanFile::load(path)
            .map(|p| Input::Plan(Box::new(p)))
            .map_err(InputError::Plan),
        Some(PlanEncoding::Ron) => {
            let text = read_text(path)?;
            if is_plan_ron(&text) {
                // The plan's own parser checks the format is PLAN_FORMAT.
                return PlanFile::parse(&text, PlanEncoding::Ron, &shown)
                    .map(|p| Input::Plan(Box::new(p)))
                    .map_err(InputError::Plan);
            }
            let base = path.parent().unwrap_or(Path::new(""));
            Scenario::from_ron_in(&text, &shown, base)
                .map(|s| Input::Scenario(Box::new(s)))
                .map_err(InputError::Scenario)
        }
        None => Err(InputError::Extension { path: shown }),
    }
}

/// A trajectory file as read: its text (it may carry more than [`TrajectoryFile`] holds,
/// e.g. hold probabilities) and the parsed file.
#[derive(Debug)]
pub struct TrajectoryInput {
    /// The file's text.
    pub text: String,
    /// The parsed trajectory.
    pub file: TrajectoryFile,
}

/// Reads a JSON trajectory file (`reach trajectory`) once and within the file cap.
pub fn read_trajectory(path: &Path) -> Result<TrajectoryInput, InputError> {
    let text = read_text(path)?;
    let file = TrajectoryFile::parse(&text, &path.display().to_string())
        .map_err(InputError::Trajectory)?;
    Ok(TrajectoryInput { text, file })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plans_are_told_from_scenarios_by_their_format_key() {
        assert!(is_plan_ron(r#"(format: "reachbot-plan/1", steps: [])"#));
        assert!(is_plan_ron(r#"(format: "reachbot-plan/9")"#));
        // A scenario naming the format in a string is still a scenario.
        assert!(!is_plan_ron(
            r#"Scenario(name: "reachbot-plan/1", world: (width: 10, height: 10))"#
        ));
        assert!(!is_plan_ron("(oops"));
    }
}
