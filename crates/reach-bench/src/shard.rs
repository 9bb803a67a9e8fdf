//! Sharding: the scenario list split into `N` contiguous blocks, so a cluster runs block
//! `I` (1-based) per job. Only shard 1 writes the CSV header, so `cat shard1.csv
//! shard2.csv ...` is the full suite's CSV.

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
}
