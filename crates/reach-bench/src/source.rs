//! Where a suite's scenarios come from: generated from consecutive seeds, or a folder's
//! `*.ron` files in file-name order. A shard loads (or generates) only its own block.

use crate::generate::{generate, GenError, GenSettings};
use crate::manifest::{names_digest, Source};
use reach_core::Scenario;
use reach_core::ScenarioError;
use std::ops::Range;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Most scenarios one suite runs.
pub const MAX_SCENARIOS: usize = 100_000;

/// Why a suite's scenarios cannot be had.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SourceError {
    /// The folder cannot be listed.
    #[error("{dir}: cannot read the folder")]
    ReadDir {
        /// The folder as given.
        dir: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The folder holds no `*.ron` file.
    #[error("{0}: no .ron scenario files")]
    NoScenarios(String),
    /// The folder holds more than [`MAX_SCENARIOS`] of them.
    #[error("{0}: more than {MAX_SCENARIOS} scenarios")]
    TooMany(String),
    /// A scenario file is bad.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A scenario cannot be generated.
    #[error(transparent)]
    Generate(#[from] GenError),
}

/// A suite's scenarios, not yet loaded.
// One value per suite, never in a collection: the size difference costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
pub enum SuiteSource {
    /// Scenario `k` is `generate(settings, first_seed + k)`, for `k < count`.
    Generated {
        /// Generator settings.
        settings: GenSettings,
        /// The seed of scenario 0.
        first_seed: u64,
        /// How many.
        count: usize,
    },
    /// These files, in this order.
    Folder {
        /// Paths, sorted.
        paths: Vec<PathBuf>,
    },
}

impl SuiteSource {
    /// The `*.ron` files of `dir`, in file-name order (listed, not read).
    pub fn folder(dir: &Path) -> Result<Self, SourceError> {
        let shown = || dir.display().to_string();
        let entries = std::fs::read_dir(dir).map_err(|source| SourceError::ReadDir {
            dir: shown(),
            source,
        })?;
        let mut paths: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "ron") && p.is_file())
            .collect();
        paths.sort();
        if paths.is_empty() {
            return Err(SourceError::NoScenarios(shown()));
        }
        if paths.len() > MAX_SCENARIOS {
            return Err(SourceError::TooMany(shown()));
        }
        Ok(SuiteSource::Folder { paths })
    }

    /// Scenarios in the suite.
    pub fn len(&self) -> usize {
        match self {
            SuiteSource::Generated { count, .. } => *count,
            SuiteSource::Folder { paths } => paths.len(),
        }
    }

    /// Whether the suite is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Scenarios `range` of the suite (only those are read or generated).
    pub fn load(&self, range: Range<usize>) -> Result<Vec<Scenario>, SourceError> {
        match self {
            SuiteSource::Generated {
                settings,
                first_seed,
                ..
            } => range
                .map(|k| Ok(generate(settings, first_seed + k as u64)?))
                .collect(),
            SuiteSource::Folder { paths } => paths[range]
                .iter()
                .map(|p| Ok(Scenario::load(p)?))
                .collect(),
        }
    }

    /// What identifies the suite in a shard's manifest.
    pub fn id(&self) -> Source {
        match self {
            SuiteSource::Generated {
                settings,
                first_seed,
                ..
            } => Source::Generated {
                first_seed: *first_seed,
                anchor_density: settings.anchor_density,
            },
            SuiteSource::Folder { paths } => Source::Folder {
                names_digest: names_digest(
                    paths
                        .iter()
                        .map(|p| p.file_name().and_then(|n| n.to_str()).unwrap_or("")),
                ),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_block_generates_only_its_own_seeds() {
        let source = SuiteSource::Generated {
            settings: GenSettings::default(),
            first_seed: 10,
            count: 100,
        };
        let block = source.load(40..43).unwrap();
        let names: Vec<&str> = block.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["rand-50", "rand-51", "rand-52"]);
        let one = generate(&GenSettings::default(), 51).unwrap();
        assert_eq!(block[1].name, one.name);
        assert_eq!(block[1].start, one.start);
    }
}
