//! Merging shards: the manifests ([`crate::manifest`]) of shards 1..N of one suite, found in
//! any number of folders, give back the suite's rows in suite order, from which
//! [`crate::report`] writes the files a single run of the whole suite would write.
//!
//! Refused, naming the file or the shard: a manifest that cannot be read or disagrees with
//! itself or with its CSV; shards of another suite or of other settings (naming the first
//! setting that differs); a shard there twice; shards missing (with the Slurm array indices
//! to resubmit, when the shards ran as array tasks).

use crate::manifest::{parse_manifest_name, ShardManifest, SuiteSettings, FORMAT};
use crate::shard::Shard;
use crate::suite::Row;
use crate::table::csv;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why shards cannot be merged.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum MergeError {
    /// A folder cannot be listed.
    #[error("{dir}: cannot read the folder")]
    ReadDir {
        /// The folder as given.
        dir: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A folder holds no shard manifest.
    #[error("{0}: no shard of a `reach bench` run here (no bench.shard-I-of-N.ron)")]
    NoShards(String),
    /// A file cannot be read.
    #[error("{path}: cannot read")]
    Read {
        /// The file.
        path: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A manifest is not one, or disagrees with itself or its CSV.
    #[error("{path}: {message}")]
    BadShard {
        /// The manifest or CSV.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A shard is of another suite, or ran with other settings.
    #[error("{path} is not of the same suite as {first}: {difference}")]
    OtherSuite {
        /// The shard's manifest.
        path: String,
        /// The manifest it was compared with.
        first: String,
        /// The first setting that differs.
        difference: String,
    },
    /// Two manifests are of the same shard.
    #[error("shard {shard} of {shards} is there twice: {first} and {second}")]
    Twice {
        /// The shard.
        shard: usize,
        /// Shards in the suite.
        shards: usize,
        /// One manifest.
        first: String,
        /// The other.
        second: String,
    },
    /// Shards are missing.
    #[error("{what} missing from {place}{hint}")]
    Missing {
        /// `shard 3 of 4 is` or `shards 2-3, 7 of 10 are`.
        what: String,
        /// The folder, or how many folders.
        place: String,
        /// The Slurm array indices to resubmit, when known.
        hint: String,
    },
}

/// The merged suite.
#[derive(Clone, Debug)]
pub struct Merged {
    /// The suite and its settings.
    pub suite: SuiteSettings,
    /// Shards merged.
    pub shards: usize,
    /// Every row, in suite order.
    pub rows: Vec<Row>,
    /// Each shard's wall time, in shard order.
    pub walls: Vec<f64>,
    /// Each shard's runs at once.
    pub jobs: Vec<usize>,
}

impl Merged {
    /// The summary's wall-time line: the shards' total and the longest.
    pub fn wall_line(&self) -> String {
        let total: f64 = self.walls.iter().sum();
        let longest = self.walls.iter().copied().fold(0.0, f64::max);
        let lo = self.jobs.iter().min().copied().unwrap_or(0);
        let hi = self.jobs.iter().max().copied().unwrap_or(0);
        let jobs = if lo == hi {
            format!("{lo} jobs each")
        } else {
            format!("{lo} to {hi} jobs")
        };
        format!(
            "Wall time {total:.2} s in all over {} shard{} (the longest {longest:.2} s) with {jobs}",
            self.shards,
            if self.shards == 1 { "" } else { "s" }
        )
    }
}

/// Numbers as ranges, `1-3, 7` (joined by `sep`).
fn ranges(numbers: &[u64], sep: &str) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < numbers.len() {
        let mut j = i;
        while j + 1 < numbers.len() && numbers[j + 1] == numbers[j] + 1 {
            j += 1;
        }
        parts.push(if j == i {
            numbers[i].to_string()
        } else {
            format!("{}-{}", numbers[i], numbers[j])
        });
        i = j + 1;
    }
    parts.join(sep)
}

fn read_manifest(path: &Path) -> Result<ShardManifest, MergeError> {
    let shown = path.display().to_string();
    let bad = |message: String| MergeError::BadShard {
        path: shown.clone(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|source| MergeError::Read {
        path: shown.clone(),
        source,
    })?;
    let m: ShardManifest = ron::from_str(&text)
        .map_err(|e| bad(format!("not a shard manifest of `reach bench` ({e})")))?;
    if m.format != FORMAT {
        return Err(bad(format!(
            "format `{}`, not `{FORMAT}` (written by another version of reach)",
            m.format
        )));
    }
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    if parse_manifest_name(name) != Some((m.shard, m.shards)) || m.shard == 0 || m.shard > m.shards
    {
        return Err(bad(format!(
            "says it is shard {} of {}, not what its name says",
            m.shard, m.shards
        )));
    }
    let block = Shard {
        index: m.shard,
        count: m.shards,
    }
    .range(m.suite.scenarios);
    if (m.first..m.end) != block {
        return Err(bad(format!(
            "covers scenarios {}..{}, but shard {} of {} of {} scenarios is {}..{}",
            m.first, m.end, m.shard, m.shards, m.suite.scenarios, block.start, block.end
        )));
    }
    let points = m.suite.points();
    let want = block.len() * points * m.suite.planners.len();
    if m.rows.len() != want {
        let of_points = if m.suite.vary.is_empty() {
            String::new()
        } else {
            format!(" x {points} points of the study")
        };
        return Err(bad(format!(
            "holds {} rows, not the {want} of its {} scenarios{of_points} x {} planners",
            m.rows.len(),
            block.len(),
            m.suite.planners.len()
        )));
    }
    let csv_path = path.with_extension("csv");
    let on_disk = std::fs::read(&csv_path).map_err(|source| MergeError::Read {
        path: csv_path.display().to_string(),
        source,
    })?;
    if on_disk != csv(&m.rows, &m.suite.varied(), m.shard == 1).as_bytes() {
        return Err(MergeError::BadShard {
            path: csv_path.display().to_string(),
            message: format!(
                "not the CSV of the rows in {name} (edited, truncated or written by another run)"
            ),
        });
    }
    Ok(m)
}

/// Merges the shards whose manifests lie in `dirs` (directly, not in subfolders).
pub fn merge(dirs: &[PathBuf]) -> Result<Merged, MergeError> {
    let mut found: Vec<(PathBuf, ShardManifest)> = Vec::new();
    for dir in dirs {
        let entries = std::fs::read_dir(dir).map_err(|source| MergeError::ReadDir {
            dir: dir.display().to_string(),
            source,
        })?;
        let mut paths: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .and_then(parse_manifest_name)
                    .is_some()
            })
            .collect();
        if paths.is_empty() {
            return Err(MergeError::NoShards(dir.display().to_string()));
        }
        paths.sort();
        for p in paths {
            let m = read_manifest(&p)?;
            found.push((p, m));
        }
    }
    found.sort_by(|(pa, a), (pb, b)| (a.shard, pa).cmp(&(b.shard, pb)));
    let (first_path, first) = &found[0];
    for (path, m) in &found[1..] {
        let difference = if m.shards != first.shards {
            Some(format!("shards `{}` vs `{}`", first.shards, m.shards))
        } else {
            first.suite.difference(&m.suite)
        };
        if let Some(difference) = difference {
            return Err(MergeError::OtherSuite {
                path: path.display().to_string(),
                first: first_path.display().to_string(),
                difference,
            });
        }
    }
    for pair in found.windows(2) {
        if pair[0].1.shard == pair[1].1.shard {
            return Err(MergeError::Twice {
                shard: pair[0].1.shard,
                shards: first.shards,
                first: pair[0].0.display().to_string(),
                second: pair[1].0.display().to_string(),
            });
        }
    }
    let shards = first.shards;
    if found.len() < shards {
        let have: Vec<usize> = found.iter().map(|(_, m)| m.shard).collect();
        let missing: Vec<u64> = (1..=shards)
            .filter(|s| !have.contains(s))
            .map(|s| s as u64)
            .collect();
        let what = if missing.len() == 1 {
            format!("shard {} of {shards} is", missing[0])
        } else {
            format!("shards {} of {shards} are", ranges(&missing, ", "))
        };
        let place = if dirs.len() == 1 {
            dirs[0].display().to_string()
        } else {
            format!("the {} folders given", dirs.len())
        };
        let hint = found
            .iter()
            .find_map(|(_, m)| m.array.as_ref())
            .map_or(String::new(), |a| {
                let indices: Vec<u64> = missing.iter().map(|s| s - 1 + a.base).collect();
                format!(
                    " (Slurm array ind{} {} to resubmit)",
                    if indices.len() == 1 { "ex" } else { "ices" },
                    ranges(&indices, ",")
                )
            });
        return Err(MergeError::Missing { what, place, hint });
    }
    let suite = first.suite.clone();
    let mut rows = Vec::new();
    let mut walls = Vec::new();
    let mut jobs = Vec::new();
    for (_, m) in found {
        rows.extend(m.rows);
        walls.push(m.wall_seconds);
        jobs.push(m.jobs);
    }
    Ok(Merged {
        suite,
        shards,
        rows,
        walls,
        jobs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_as_ranges() {
        assert_eq!(ranges(&[1, 2, 3, 7, 9, 10], ", "), "1-3, 7, 9-10");
        assert_eq!(ranges(&[4], ","), "4");
    }
}
