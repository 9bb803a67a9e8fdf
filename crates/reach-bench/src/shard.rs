//! Sharding: the scenario list split into `N` contiguous blocks, so a cluster runs block
//! `I` (1-based) per job. Only shard 1 writes the CSV header, so `cat shard1.csv
//! shard2.csv ...` is the full suite's CSV; [`crate::merge`] joins shards with their
//! summary and plot.
//!
//! A shard is given as `I/N`, or taken from a Slurm job array ([`ShardSpec::Slurm`], see
//! [`crate::slurm`]).

use crate::BenchError;
use std::str::FromStr;

/// A block of the suite: shard `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which block, from 1.
    pub index: usize,
    /// How many blocks.
    pub count: usize,
}

impl Shard {
    /// The whole suite.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parses `I/N`.
    pub fn parse(s: &str) -> Result<Self, BenchError> {
        let bad = || BenchError::BadShard(s.to_string());
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    /// The index range of this shard's scenarios among `n` (contiguous, sizes differing by
    /// at most one).
    pub fn range(&self, n: usize) -> std::ops::Range<usize> {
        let lo = n * (self.index - 1) / self.count;
        let hi = n * self.index / self.count;
        lo..hi
    }
}

impl FromStr for Shard {
    type Err = BenchError;

    fn from_str(s: &str) -> Result<Self, BenchError> {
        Self::parse(s)
    }
}

/// How a run says which shard it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShardSpec {
    /// `I/N`: this shard.
    Fixed(Shard),
    /// `slurm`: from the job array's variables; `slurm/N@B`: the study has `N` shards and
    /// array index `B` is shard 1, whatever this array's own range (to rerun some tasks of
    /// a study in a new, smaller array).
    Slurm {
        /// The study's shape, when given.
        study: Option<StudyShape>,
    },
}

/// A job-array study's shape: `shards` shards, array index `base` being shard 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StudyShape {
    /// How many shards the study has.
    pub shards: usize,
    /// The array index of shard 1.
    pub base: u64,
}

impl ShardSpec {
    /// Parses `I/N`, `slurm` or `slurm/N@B`.
    pub fn parse(s: &str) -> Result<Self, BenchError> {
        let bad = || BenchError::BadShard(s.to_string());
        let Some(rest) = s.strip_prefix("slurm") else {
            return Shard::parse(s).map(ShardSpec::Fixed);
        };
        if rest.is_empty() {
            return Ok(ShardSpec::Slurm { study: None });
        }
        let (n, b) = rest
            .strip_prefix('/')
            .and_then(|r| r.split_once('@'))
            .ok_or_else(bad)?;
        let shards: usize = n.parse().map_err(|_| bad())?;
        let base: u64 = b.parse().map_err(|_| bad())?;
        if shards == 0 {
            return Err(bad());
        }
        Ok(ShardSpec::Slurm {
            study: Some(StudyShape { shards, base }),
        })
    }
}

impl FromStr for ShardSpec {
    type Err = BenchError;

    fn from_str(s: &str) -> Result<Self, BenchError> {
        Self::parse(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_into_contiguous_blocks() {
        let ranges: Vec<_> = (1..=3)
            .map(|i| Shard { index: i, count: 3 }.range(10))
            .collect();
        assert_eq!(ranges, vec![0..3, 3..6, 6..10]);
        assert_eq!(Shard::parse("2/4"), Ok(Shard { index: 2, count: 4 }));
        for bad in ["0/4", "5/4", "1", "a/b", "1/0", ""] {
            assert_eq!(Shard::parse(bad), Err(BenchError::BadShard(bad.into())));
        }
    }

    #[test]
    fn specs_are_a_shard_slurm_or_slurm_with_the_study_shape() {
        assert_eq!(
            ShardSpec::parse("2/4"),
            Ok(ShardSpec::Fixed(Shard { index: 2, count: 4 }))
        );
        assert_eq!(
            ShardSpec::parse("slurm"),
            Ok(ShardSpec::Slurm { study: None })
        );
        assert_eq!(
            ShardSpec::parse("slurm/100@0"),
            Ok(ShardSpec::Slurm {
                study: Some(StudyShape {
                    shards: 100,
                    base: 0
                })
            })
        );
        for bad in [
            "slurm/4",
            "slurm/0@1",
            "slurm@1",
            "slurm/4@",
            "slurmy",
            "slurm/x@1",
        ] {
            assert_eq!(ShardSpec::parse(bad), Err(BenchError::BadShard(bad.into())));
        }
    }
}
