//! Subgoal stances: which feet an intermediate subgoal of a subgoal-driven planner fixes.
//!
//! The paper sets every intermediate subgoal to the default stance around its body cell and
//! names tailoring the feet to the next subproblem as future work (its "transition
//! configuration"). The final goal always keeps its full configuration.

use crate::model::STANCE_OFFSETS;
use crate::problem::Problem;
use crate::{Cell, Config, Env, Profile};
use serde::{Deserialize, Serialize};

/// How intermediate subgoals fix the feet.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SubgoalStance {
    /// The default stance around the subgoal body (the paper).
    #[default]
    Default,
    /// Only the body cell: the subproblem ends as soon as the body stands there, the feet
    /// wherever they legally are. The feet still aim at the default stance meanwhile.
    BodyOnly,
    /// Feet chosen for the next subproblem: the feet aim at a stance around the subgoal
    /// body whose two front feet of the next subproblem are stretched towards their places
    /// in the next subgoal as far as the rules allow (see [`TAILOR_STEPS`]); as with
    /// `body_only`, the subproblem ends when the body gets there. Where no stretched stance
    /// is legal, the nearest legal stance on graspable cells
    /// ([`stance_around`]), else the default stance.
    Tailored,
}

impl SubgoalStance {
    /// Whether this is the paper's choice (kept out of files when it is).
    pub fn is_default(&self) -> bool {
        *self == SubgoalStance::Default
    }
}

/// Steps along each foot's way from its default cell to its target that a tailored stance
/// considers: `k / TAILOR_STEPS` of the way for `k` in `0..=TAILOR_STEPS`.
pub const TAILOR_STEPS: i64 = 4;

/// How many candidate cells per foot [`stance_around`] tries.
pub(crate) const CANDIDATES_PER_FOOT: usize = 5;

/// A legal configuration with its body on `body`: the default stance when it is legal,
/// otherwise (typically because its cells are not anchors) the first legal combination of
/// each foot's nearest graspable cells on its own side of the body (foot1 up-left, foot2
/// up-right, foot3 down-left, foot4 down-right), the `CANDIDATES_PER_FOOT` (5) nearest to
/// its default cell per foot, tried in order (nearest first, ties by x then y).
pub fn stance_around(env: &Env, profile: &Profile, body: Cell) -> Option<Config> {
    let default = Config::default_stance(body);
    if profile.is_legal(env, &default) {
        return Some(default);
    }
    let side = |i: usize| -> Vec<Cell> {
        let (ox, oy) = STANCE_OFFSETS[i];
        let home = default.feet[i];
        let mut cells: Vec<Cell> = env
            .cells_within_reach(body)
            .filter(|&c| c != body && (c.x - body.x) * ox >= 0 && (c.y - body.y) * oy >= 0)
            .filter(|&c| env.graspable(c) && !env.blocked(c))
            .collect();
        cells.sort_by_key(|&c| (c.dist_sq(home), c.x, c.y));
        cells.truncate(CANDIDATES_PER_FOOT);
        cells
    };
    let sides = [side(0), side(1), side(2), side(3)];
    for &a in &sides[0] {
        for &b in &sides[1] {
            for &c in &sides[2] {
                for &d in &sides[3] {
                    let cfg = Config::new([a, b, c, d], body);
                    if profile.is_legal(env, &cfg) {
                        return Some(cfg);
                    }
                }
            }
        }
    }
    None
}

/// `a / b` rounded to the nearest integer, halves away from zero (`b > 0`).
fn round_div(a: i64, b: i64) -> i64 {
    if a >= 0 {
        (2 * a + b) / (2 * b)
    } else {
        -((-2 * a + b) / (2 * b))
    }
}

/// The tailored stance around `body` for a next subgoal configuration `next`, or `None`.
///
/// The next subproblem's front feet (the two whose default cells around `body` are nearest
/// `next.body`, ties to the lower foot number) may stand at `k / TAILOR_STEPS` of the way
/// from their default cell towards their cell in `next` (rounded to cells; off-grid,
/// blocked, non-anchor and out-of-reach cells dropped); the hind feet keep their default
/// cells. Of all combinations, the legal one with the smallest summed L1 distance to
/// `next`'s feet wins. `k = 0` for both is the default stance, so tailoring falls back to
/// it when nothing stretched is legal. Ties go to the first combination in order (foot1's
/// steps outermost, each foot's steps from the default cell outwards).
///
/// (Stretching all four feet was tried and measured worse: on the first 200 default random
/// maps, greedy solved 188 against 199 with the front feet only and 200 with the default
/// stance; stretched hind feet leave the next gait badly placed.)
pub(crate) fn tailored_stance(problem: &Problem, body: Cell, next: &Config) -> Option<Config> {
    let env = &problem.env;
    let home = Config::default_stance(body);
    // Only the next subproblem's front feet (the two nearest its body) stretch.
    let mut order = [0usize, 1, 2, 3];
    order.sort_by_key(|&i| (home.feet[i].dist_sq(next.body), i));
    let steps = |i: usize| -> Vec<Cell> {
        let from = home.feet[i];
        let to = if order[..2].contains(&i) {
            next.feet[i]
        } else {
            from
        };
        let (dx, dy) = (i64::from(to.x - from.x), i64::from(to.y - from.y));
        let mut cells: Vec<Cell> = Vec::new();
        for k in 0..=TAILOR_STEPS {
            let c = from.offset(
                round_div(dx * k, TAILOR_STEPS) as i32,
                round_div(dy * k, TAILOR_STEPS) as i32,
            );
            let usable = env.inside(c)
                && env.within_reach(c, body)
                && c != body
                && env.graspable(c)
                && !env.blocked(c);
            if usable && !cells.contains(&c) {
                cells.push(c);
            }
        }
        cells
    };
    let lists = [steps(0), steps(1), steps(2), steps(3)];
    let mut best: Option<(i64, Config)> = None;
    for &a in &lists[0] {
        for &b in &lists[1] {
            for &c in &lists[2] {
                for &d in &lists[3] {
                    let cfg = Config::new([a, b, c, d], body);
                    let cost: i64 = (0..4).map(|i| cfg.feet[i].l1(next.feet[i])).sum();
                    if best.is_some_and(|(bc, _)| bc <= cost) {
                        continue;
                    }
                    if problem.profile.is_legal(env, &cfg) {
                        best = Some((cost, cfg));
                    }
                }
            }
        }
    }
    best.map(|(_, cfg)| cfg)
}

/// The subgoal configurations for `stance`: `nominal` holds the default stances with the
/// problem's goal last (as the guide makes them); `fixed[k]` marks a
/// subgoal whose feet are given and stay as they are. Tailoring goes backwards from the
/// goal so each subgoal suits the (already tailored, or fixed) next one.
pub(crate) fn apply_stance(
    problem: &Problem,
    stance: SubgoalStance,
    nominal: &mut [Config],
    fixed: &[bool],
) {
    if stance != SubgoalStance::Tailored {
        return;
    }
    for k in (0..nominal.len().saturating_sub(1)).rev() {
        if fixed.get(k).copied().unwrap_or(false) {
            continue;
        }
        let next = nominal[k + 1];
        let body = nominal[k].body;
        let tailored = tailored_stance(problem, body, &next)
            .or_else(|| stance_around(&problem.env, &problem.profile, body));
        if let Some(cfg) = tailored {
            nominal[k] = cfg;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{ProfileName, Robot, World};

    #[test]
    fn stances_stand_on_anchors() {
        let profile = Profile::new(ProfileName::Strict);
        let body = Cell::new(10, 10);
        let mut w = World::empty(20, 20);
        // No default-stance cell is an anchor; one cell per side further out is.
        w.anchors = Some(vec![
            Cell::new(8, 12),
            Cell::new(12, 13),
            Cell::new(7, 8),
            Cell::new(12, 8),
        ]);
        let env = Env::new(w, Robot::new(5.0));
        let cfg = stance_around(&env, &profile, body).expect("a stance");
        assert_eq!(
            cfg.feet,
            [
                Cell::new(8, 12),
                Cell::new(12, 13),
                Cell::new(7, 8),
                Cell::new(12, 8)
            ]
        );
        assert!(profile.is_legal(&env, &cfg));
        // Without an anchor down-right there is none.
        let mut w = env.world().clone();
        w.anchors.as_mut().expect("anchors").pop();
        let env = Env::new(w, Robot::new(5.0));
        assert_eq!(stance_around(&env, &profile, body), None);
    }
}
