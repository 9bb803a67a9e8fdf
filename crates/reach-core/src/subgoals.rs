//! Splitting a body path into line-of-sight subgoals (the paper's Figure 9).

use crate::body_path::Inflated;
use crate::Cell;

/// The subgoal body cells along `path`: from the current subgoal (the start first), walk
/// along the path; the last point whose Bresenham line to it is clear of the inflated
/// obstacles becomes the next subgoal. The path's end is always the last subgoal. The
/// start itself is not a subgoal.
pub fn line_of_sight_subgoals(inflated: &Inflated<'_>, path: &[Cell]) -> Vec<Cell> {
    let mut subgoals = Vec::new();
    let mut from = 0;
    while from + 1 < path.len() {
        let origin = path[from];
        // First point after `from` that cannot be seen; the one before it is the subgoal.
        let blocked = (from + 1..path.len()).find(|&i| !inflated.line_of_sight(origin, path[i]));
        match blocked {
            // A neighbour on the path is always visible from a free cell, but a start inside
            // the inflated region may see nothing: advance one point rather than loop.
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
