//! Splitting a body path into subgoals at line of sight (the paper's Figure 9), and what a
//! subgoal asks of the robot.

use crate::{Cell, Config};
use serde::{Deserialize, Serialize};

/// What reaching a subgoal means.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SubgoalKind {
    /// The body stands on the subgoal's body cell; the feet may be anywhere (legal). The
    /// subgoal's feet are only where the gait aims them.
    Body,
    /// Every part stands on its cell of the subgoal configuration.
    Configuration,
}

impl SubgoalKind {
    /// Whether configuration `c` reaches `subgoal` in this sense.
    pub fn reached(self, c: &Config, subgoal: &Config) -> bool {
        match self {
            SubgoalKind::Body => c.body == subgoal.body,
            SubgoalKind::Configuration => c == subgoal,
        }
    }

    /// The kind of subgoal `k` of `n` when a plan file does not say: the goal (last) is a
    /// whole configuration, every other a body cell.
    pub fn unstated(k: usize, n: usize) -> Self {
        if k + 1 == n {
            SubgoalKind::Configuration
        } else {
            SubgoalKind::Body
        }
    }
}

/// The subgoal body cells along `path`: from the current subgoal (the start first), walk
/// along the path; the last point that is `visible` from it becomes the next subgoal. The
/// path's end is always the last subgoal. The start itself is not a subgoal.
pub(crate) fn line_of_sight_subgoals(
    path: &[Cell],
    visible: impl Fn(Cell, Cell) -> bool,
) -> Vec<Cell> {
    let mut subgoals = Vec::new();
    let mut from = 0;
    while from + 1 < path.len() {
        let origin = path[from];
        // First point after `from` that cannot be seen; the one before it is the subgoal.
        let blocked = (from + 1..path.len()).find(|&i| !visible(origin, path[i]));
        match blocked {
            // A neighbour on the path is always visible from a free cell, but a start inside
            // the inflated region (or a jump over blocked cells) may see nothing: advance
            // one point rather than loop.
            Some(i) if i - 1 == from => {
                from += 1;
                subgoals.push(path[from]);
            }
            Some(i) => {
                from = i - 1;
                subgoals.push(path[from]);
            }
            None => break,
        }
    }
    if let Some(&end) = path.last() {
        if subgoals.last() != Some(&end) {
            subgoals.push(end);
        }
    }
    subgoals
}
