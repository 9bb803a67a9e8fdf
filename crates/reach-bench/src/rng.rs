//! The seeded generator of random scenarios: reach-core's [`SplitMix64`], which the simulator
//! uses too (one generator, one place: `reach_core::rng`).

pub use reach_core::SplitMix64;
