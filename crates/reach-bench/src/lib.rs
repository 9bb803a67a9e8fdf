//! `reach-bench`: seeded random scenarios and the benchmark suite of `reach`.
//!
//! - [`generate`]: scenario `seed` of a [`GenSettings`](generate::GenSettings), drawn from
//!   the documented [`SplitMix64`](rng::SplitMix64) stream (with sparse [`anchors`] when
//!   asked), the same on every machine.
//! - [`suite`]: every planner on every scenario, every plan re-checked, one
//!   [`Row`](suite::Row) per run; [`shard`] splits a suite into blocks for a cluster;
//!   [`table`] writes the rows as CSV; [`summary`] summarises them as a markdown table and
//!   a figure (drawn by `reach-render` from plain numbers).
//!
//! The library names no command-line flag: its errors name the setting (`size`,
//! `anchor_density`, a shard `I/N`, the planner list), and the `reach` binary says which
//! flag gave it. See `docs/bench.md`.
#![deny(missing_docs)]

pub mod anchors;
pub mod generate;
pub mod rng;
pub mod shard;
pub mod suite;
pub mod summary;
pub mod table;

use thiserror::Error;

/// Why a suite cannot run.
#[derive(Debug, Error, PartialEq, Eq)]
#[non_exhaustive]
pub enum BenchError {
    /// A shard is not `I/N` with `1 <= I <= N` (the text given follows).
    #[error("`{0}` must be I/N with 1 <= I <= N (for example 1/4)")]
    BadShard(String),
    /// The planner list names no planner, an unknown one, or one twice.
    #[error("{0}")]
    BadPlanners(String),
    /// The suite holds no scenario.
    #[error("no scenarios to run")]
    Empty,
}
