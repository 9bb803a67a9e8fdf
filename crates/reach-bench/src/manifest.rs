//! A shard's manifest, `bench.shard-I-of-N.ron`, written beside its CSV, summary and plot
//! once they are written (so a shard without one did not finish): which shard of which
//! suite it is, with which settings, and its rows, so that [`crate::merge`] can check that
//! shards belong together and rebuild the whole suite's summary and plot from them.
//!
//! The rows are kept in RON, which writes every `f64` so that it reads back exactly; the CSV
//! beside the manifest must be the CSV of these rows (checked when merging).

use crate::report::ReportError;
use crate::slurm::ArrayTask;
use crate::suite::Row;
use crate::vary::Vary;
use reach_core::write_atomic;
use reach_core::Budget;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};

/// The manifest format's name and version.
pub const FORMAT: &str = "reach-bench-shard/1";

/// Where a suite's scenarios come from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Source {
    /// Generated: scenario `k` from seed `first_seed + k` (the generator's defaults, with
    /// this anchor density and the suite's profile).
    Generated {
        /// The seed of scenario 0.
        first_seed: u64,
        /// The anchor density asked for, if any.
        anchor_density: Option<f64>,
    },
    /// A folder's `*.ron` files in file-name order; the digest (FNV-1a, 64 bits, in hex) is
    /// of their names, one a line, so shards of the same folder agree wherever it is mounted.
    Folder {
        /// The digest of the sorted file names.
        names_digest: String,
    },
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Source::Generated {
                first_seed,
                anchor_density,
            } => {
                write!(f, "maps generated from seed {first_seed}")?;
                if let Some(d) = anchor_density {
                    write!(f, " with anchor density {d}")?;
                }
                Ok(())
            }
            Source::Folder { names_digest } => {
                write!(
                    f,
                    "a folder of scenario files (names digest {names_digest})"
                )
            }
        }
    }
}

/// What makes two runs parts of the same suite: their rows depend on nothing else (but the
/// machine's speed, under a time budget).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SuiteSettings {
    /// Scenarios in the whole suite.
    pub scenarios: usize,
    /// Where they come from.
    pub source: Source,
    /// Planner columns, in order.
    pub planners: Vec<String>,
    /// The profile every scenario ran under, when not its own.
    pub constraints: Option<String>,
    /// The per-run budget.
    pub budget: Budget,
    /// Whether the seconds column was written as 0.
    pub no_timing: bool,
    /// A design study's varied fields and their values, in order (none without one).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub vary: Vec<Vary>,
}

fn opt<T: fmt::Display>(v: &Option<T>, none: &str) -> String {
    v.as_ref().map_or(none.to_string(), |v| v.to_string())
}

impl SuiteSettings {
    /// The names of the varied fields, in order (the study's CSV columns).
    pub fn varied(&self) -> Vec<String> {
        self.vary.iter().map(|v| v.field.clone()).collect()
    }

    /// Points of the study (combinations of values), 1 without one.
    pub fn points(&self) -> usize {
        self.vary.iter().map(|v| v.values.len()).product()
    }

    /// The first setting in which `other` differs, as `what a vs b`; `None` when they agree.
    pub fn difference(&self, other: &SuiteSettings) -> Option<String> {
        let budget = |b: &Budget| {
            format!(
                "{} s, {} MiB, {} expansions",
                opt(&b.max_seconds, "no limit"),
                opt(&b.max_memory_mb, "no limit"),
                opt(&b.max_expansions, "no limit")
            )
        };
        let pairs = [
            (
                "scenarios",
                self.scenarios.to_string(),
                other.scenarios.to_string(),
            ),
            (
                "scenarios from",
                self.source.to_string(),
                other.source.to_string(),
            ),
            (
                "planners",
                self.planners.join(","),
                other.planners.join(","),
            ),
            (
                "constraints",
                opt(&self.constraints, "the scenarios' own"),
                opt(&other.constraints, "the scenarios' own"),
            ),
            (
                "per-run budget",
                budget(&self.budget),
                budget(&other.budget),
            ),
            (
                "varied fields",
                vary_text(&self.vary),
                vary_text(&other.vary),
            ),
            (
                "seconds column",
                (if self.no_timing { "0" } else { "timed" }).to_string(),
                (if other.no_timing { "0" } else { "timed" }).to_string(),
            ),
        ];
        pairs
            .into_iter()
            .find(|(_, a, b)| a != b)
            .map(|(what, a, b)| format!("{what} `{a}` vs `{b}`"))
    }
}

/// A study's fields as given, `robot.mass=5,10.4 world.grasp.mean=20` (`none`).
fn vary_text(vary: &[Vary]) -> String {
    if vary.is_empty() {
        return "none".into();
    }
    vary.iter()
        .map(|v| format!("{}={}", v.field, v.values.join(",")))
        .collect::<Vec<_>>()
        .join(" ")
}

/// One shard's record of itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShardManifest {
    /// [`FORMAT`].
    pub format: String,
    /// This shard, from 1.
    pub shard: usize,
    /// Shards in the suite.
    pub shards: usize,
    /// The suite's scenarios this shard ran: indices `first..end`.
    pub first: usize,
    /// One past the last.
    pub end: usize,
    /// The suite and its settings.
    pub suite: SuiteSettings,
    /// The Slurm array task it ran as, if it took its shard from one.
    pub array: Option<ArrayTask>,
    /// Wall time of the shard's run, in seconds.
    pub wall_seconds: f64,
    /// Runs at once.
    pub jobs: usize,
    /// Its rows, in suite order.
    pub rows: Vec<Row>,
}

/// The file names of shard `index` of `count`: `bench.shard-I-of-N` and an extension.
pub fn shard_stem(index: usize, count: usize) -> String {
    format!("bench.shard-{index}-of-{count}")
}

/// Reads the shard number pair of a manifest's file name, `bench.shard-I-of-N.ron`.
pub fn parse_manifest_name(name: &str) -> Option<(usize, usize)> {
    let (i, n) = name
        .strip_prefix("bench.shard-")?
        .strip_suffix(".ron")?
        .split_once("-of-")?;
    Some((i.parse().ok()?, n.parse().ok()?))
}

impl ShardManifest {
    /// The manifest's path in `dir`.
    pub fn path_in(&self, dir: &Path) -> PathBuf {
        dir.join(format!("{}.ron", shard_stem(self.shard, self.shards)))
    }

    /// Writes the manifest into `dir` (atomically).
    pub fn write(&self, dir: &Path) -> Result<PathBuf, ReportError> {
        let path = self.path_in(dir);
        let mut text = ron::ser::to_string_pretty(
            self,
            ron::ser::PrettyConfig::new()
                .depth_limit(2)
                .new_line("\n".into()),
        )
        .expect("a manifest serialises");
        text.push('\n');
        write_atomic(&path, text.as_bytes()).map_err(|source| ReportError::Write {
            path: path.display().to_string(),
            source,
        })?;
        Ok(path)
    }
}

/// FNV-1a, 64 bits, of the names, each followed by a line break, as 16 hex digits.
pub fn names_digest<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for name in names {
        for b in name.bytes().chain([b'\n']) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_digests() {
        assert_eq!(
            parse_manifest_name("bench.shard-3-of-40.ron"),
            Some((3, 40))
        );
        assert_eq!(parse_manifest_name("bench.shard-3-of-40.csv"), None);
        assert_eq!(parse_manifest_name("bench.ron"), None);
        // FNV-1a of the empty input is its offset basis; a line break separates names.
        assert_eq!(names_digest([]), "cbf29ce484222325");
        assert_ne!(names_digest(["a", "b"]), names_digest(["ab"]));
    }

    #[test]
    fn a_difference_names_the_setting() {
        let a = SuiteSettings {
            scenarios: 8,
            source: Source::Generated {
                first_seed: 0,
                anchor_density: None,
            },
            planners: vec!["greedy".into()],
            constraints: None,
            budget: Budget::default(),
            no_timing: false,
            vary: Vec::new(),
        };
        let mut b = a.clone();
        assert_eq!(a.difference(&b), None);
        b.planners.push("astar".into());
        assert_eq!(
            a.difference(&b).as_deref(),
            Some("planners `greedy` vs `greedy,astar`")
        );
        let mut c = a.clone();
        c.vary = vec![crate::vary::parse_vary("robot.mass=5,10.4").unwrap()];
        assert_eq!(
            a.difference(&c).as_deref(),
            Some("varied fields `none` vs `robot.mass=5,10.4`")
        );
    }
}
