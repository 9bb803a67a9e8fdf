//! Building blocks of the exact planners: the packed configuration, the successor
//! generator and the admissible heuristics.

pub mod heuristic;
pub mod moves;
pub mod packing;
pub mod patterns;
