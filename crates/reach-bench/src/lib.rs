//! `reach-bench`: seeded random scenarios and the benchmark suite of `reach`.
//!
//! - [`generate`]: scenario `seed` of a [`GenSettings`](generate::GenSettings), drawn from
//!   the documented [`SplitMix64`](rng::SplitMix64) stream (with sparse [`anchors`] when
//!   asked), the same on every machine.
//! - [`suite`]: every planner on every scenario, every plan re-checked, one
//!   [`Row`](suite::Row) per run, over the scenarios of a [`source`]; [`shard`] splits a
//!   suite into blocks for a cluster ([`slurm`]: the block of a Slurm job-array task);
//!   [`table`] writes the rows as CSV; [`summary`] summarises them as a markdown table and
//!   a figure (drawn by `reach-render` from plain numbers); [`report`] writes a run's
//!   files.
//! - [`vary`]: a design study, the suite at every combination of values of some robot or
//!   world fields; [`study`] summarises it against the first field, in a table and a
//!   figure.
//! - [`manifest`]: what a shard records of itself; [`merge`] joins shards into the files a
//!   single run of the whole suite writes.
//!
//! The library names no command-line flag: its errors name the setting (`size`,
//! `anchor_density`, a shard `I/N`, the planner list), and the `reach` binary says which
//! flag gave it. See `docs/bench.md`.
#![deny(missing_docs)]

pub mod anchors;
pub mod generate;
pub mod manifest;
pub mod merge;
pub mod report;
pub mod rng;
pub mod shard;
pub mod slurm;
pub mod source;
pub mod study;
pub mod suite;
pub mod summary;
pub mod table;
pub mod vary;

use thiserror::Error;

/// Why a suite cannot run.
#[derive(Debug, Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum BenchError {
    /// A shard is not `I/N` with `1 <= I <= N`, `slurm` or `slurm/N@B` (the text given
    /// follows).
    #[error(
        "`{0}` must be I/N with 1 <= I <= N (for example 1/4), slurm (the shard of this Slurm \
         job-array task), or slurm/N@B (of a study of N shards whose array index B is shard 1)"
    )]
    BadShard(String),
    /// A Slurm job-array task's variables give no shard (what is wrong follows).
    #[error("{0}")]
    Slurm(String),
    /// The planner list names no planner, an unknown one, or one twice.
    #[error("{0}")]
    BadPlanners(String),
    /// The suite holds no scenario.
    #[error("no scenarios to run")]
    Empty,
}
