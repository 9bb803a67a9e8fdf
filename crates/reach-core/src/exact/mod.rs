//! Building blocks of the exact planners (`bfs-tree`, `bfs`, `iddfs`, `astar`, `wastar`,
//! `hybrid`, and `greedy-recover`'s recovery): a configuration packed in one `u64`
//! ([`packing`]), the paper profile's rules as tables over foot offsets
//! ([`offset_tables`]), the successor generator ([`moves`]), and the admissible heuristics
//! ([`heuristic`], with the pattern tables of [`patterns`] and their [`TableCache`]), and
//! execution time as a search cost with its heuristic ([`time`]), and risk, `-ln` of the
//! success probability, as another ([`risk`]).
//!
//! The planners set a problem up for search with these in `planner/search_setup.rs`.

mod cache;
pub mod heuristic;
pub mod moves;
pub mod offset_tables;
pub mod packing;
pub mod patterns;
pub mod risk;
pub(crate) mod strict_moves;
pub mod time;

pub use cache::{HeldTables, TableCache};
pub use heuristic::HeuristicKind;
