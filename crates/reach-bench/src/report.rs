//! The files of a run: `bench.csv` ([`crate::table`]), `summary.md` (the summary table, a
//! design study's table and sentences, how many plans the checker passed, the wall time and
//! the budget), `bench.png` (the summary's figure) and, for a design study, `study.png`
//! ([`crate::study`]), each written atomically. A shard's run and a merge of shards write
//! them with the same code, so a merge gives the files a single run of the whole suite would
//! give, but for the wall-time line (and the seconds, which differ from run to run).

use crate::manifest::{Source, SuiteSettings};
use crate::study::study;
use crate::suite::Row;
use crate::summary::summarize;
use crate::table::csv;
use reach_core::write_atomic;
use reach_render::RenderError;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a run's files cannot be written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The output folder cannot be made.
    #[error("{path}: cannot create the folder")]
    CreateDir {
        /// The folder.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A file cannot be written.
    #[error("{path}: cannot write")]
    Write {
        /// The file.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The figure cannot be drawn or written.
    #[error(transparent)]
    Plot(#[from] RenderError),
}

/// What was written.
#[derive(Clone, Debug)]
pub struct Report {
    /// The text of `summary.md` (the command line prints it).
    pub markdown: String,
    /// Runs whose plan failed the checker.
    pub unchecked: usize,
    /// Runs.
    pub runs: usize,
    /// The CSV's path.
    pub csv_path: PathBuf,
}

/// The figure's title: the number of scenarios, the profile and anchor density when set.
pub fn title(suite: &SuiteSettings, scenarios: usize) -> String {
    let anchors = match &suite.source {
        Source::Generated {
            anchor_density: Some(d),
            ..
        } => format!(", anchor density {d}"),
        _ => String::new(),
    };
    format!(
        "reach bench: {scenarios} scenarios{}{anchors}",
        suite
            .constraints
            .as_ref()
            .map_or(String::new(), |c| format!(", {c} profile"))
    )
}

fn budget_line(suite: &SuiteSettings) -> String {
    let b = &suite.budget;
    format!(
        "per-run budget {} s, {} MiB{}",
        b.max_seconds
            .map_or("unlimited".to_string(), |s| s.to_string()),
        b.max_memory_mb
            .map_or("unlimited".to_string(), |m| m.to_string()),
        b.max_expansions
            .map_or(String::new(), |e| format!(", {e} expansions"))
    )
}

/// Writes `bench{suffix}.csv` (with the header when `header`), `summary{suffix}.md`,
/// `bench{suffix}.png` and, for a design study, `study{suffix}.png` for `rows` into `dir`
/// (created if missing). `scenarios` is how many
/// the rows cover (for the title); `wall` is the summary's wall-time line, without its
/// budget part.
pub fn write_report(
    dir: &Path,
    suffix: &str,
    rows: &[Row],
    suite: &SuiteSettings,
    header: bool,
    scenarios: usize,
    wall: &str,
) -> Result<Report, ReportError> {
    let summary = summarize(rows, &suite.planners);
    std::fs::create_dir_all(dir).map_err(|source| ReportError::CreateDir {
        path: dir.display().to_string(),
        source,
    })?;
    let write = |path: &Path, bytes: &[u8]| {
        write_atomic(path, bytes).map_err(|source| ReportError::Write {
            path: path.display().to_string(),
            source,
        })
    };
    let csv_path = dir.join(format!("bench{suffix}.csv"));
    write(&csv_path, csv(rows, &suite.varied(), header).as_bytes())?;
    let unchecked = summary.unchecked();
    let study = study(rows, suite);
    let markdown = format!(
        "{}{}\n{} of {} plans (partial ones included) pass `reach check`.\n{wall}; {}.\n",
        summary.markdown(),
        study
            .as_ref()
            .map_or(String::new(), |s| format!("\n{}", s.markdown())),
        rows.len() - unchecked,
        rows.len(),
        budget_line(suite)
    );
    write(
        &dir.join(format!("summary{suffix}.md")),
        markdown.as_bytes(),
    )?;
    summary.write_plot(
        &dir.join(format!("bench{suffix}.png")),
        &title(suite, scenarios),
    )?;
    if let Some(s) = &study {
        s.write_plot(
            &dir.join(format!("study{suffix}.png")),
            &title(suite, scenarios),
        )?;
    }
    Ok(Report {
        markdown,
        unchecked,
        runs: rows.len(),
        csv_path,
    })
}
