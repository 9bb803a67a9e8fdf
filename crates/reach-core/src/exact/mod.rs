//! Building blocks of the exact planners (`bfs-tree`, `bfs`, `iddfs`, `astar`, `wastar`,
//! `hybrid`, and `greedy-recover`'s recovery): a configuration packed in one `u64`
//! (`packing`), the paper profile's rules as tables over foot offsets (`offset_tables`),
//! the successor generator (`moves`), and the admissible heuristics (`heuristic`, with the
//! pattern tables of `patterns` and their [`TableCache`]), and execution time as a search
//! cost with its heuristic (`time`), and risk, `-ln` of the success probability, as
//! another (`risk`). These modules are public only with the `testing` feature.
//!
//! The planners set a problem up for search with these in `planner/search_setup.rs`.

/// Modules public only with the `testing` feature (this crate's tests, examples and
/// benches cross-check and measure them directly); the planners are the API. Without it,
/// what only the tests use is unused: allowed, as it was while these modules were public.
macro_rules! internal {
    ($($m:ident;)*) => {$(
        #[cfg(feature = "testing")]
        pub mod $m;
        #[cfg(not(feature = "testing"))]
        #[allow(dead_code, unused_imports)]
        pub(crate) mod $m;
    )*};
}

mod cache;
mod foot_masks;
internal! {
    heuristic;
    moves;
    offset_tables;
    packing;
    patterns;
    risk;
    time;
}
pub(crate) mod strict_moves;

pub use cache::{HeldTables, TableCache};
pub use heuristic::HeuristicKind;
