//! Statistics shared by every planner.

use serde::{Deserialize, Serialize};

/// What a planner did. Every planner fills the fields that apply to it and leaves the rest 0.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Stats {
    /// Actions in the plan (real moves only).
    pub actions: usize,
    /// Subgoals the plan was split into (0 for planners that do not split).
    pub subgoals: usize,
    /// Search nodes expanded, each expansion counted (a node that best-first search expands
    /// partially, then again at a larger `f`, counts each time; for greedy: gait actions
    /// evaluated).
    pub expanded: u64,
    /// Successors generated (for greedy: candidate cells checked against the rules).
    pub generated: u64,
    /// Successors dropped as already seen (under partial expansion only those looked up:
    /// successors left out above the level are not).
    pub duplicates: u64,
    /// Deepest search depth reached.
    pub depth: u32,
    /// Largest number of configurations held in the visited set at once.
    pub peak_visited: u64,
    /// How often stuck recovery ran.
    pub recoveries: u32,
    /// Wall time of the solve, in seconds.
    pub seconds: f64,
}

impl Stats {
    /// Adds what a sub-search did (its own count from zero, under its own caps) to these
    /// statistics: counts add up, the deepest depth and the largest visited set are kept.
    /// The one way a solve merges the statistics of the searches it runs.
    pub fn absorb(&mut self, sub: &Stats) {
        self.expanded += sub.expanded;
        self.generated += sub.generated;
        self.duplicates += sub.duplicates;
        self.depth = self.depth.max(sub.depth);
        self.peak_visited = self.peak_visited.max(sub.peak_visited);
        self.recoveries += sub.recoveries;
    }
}
