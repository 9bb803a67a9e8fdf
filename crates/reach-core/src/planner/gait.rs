//! The fixed gait of the paper's greedy planner, shared by `greedy` and `greedy-recover`.
//!
//! Per subproblem the gait is fixed once: the two feet nearest the body's subgoal (front
//! feet), then the body, then the other two (hind feet). Each action moves its part to the
//! legal cell closest (L1) to that part's place in the subgoal configuration: a foot among
//! the cells within reach of the current body, the body among the cells within reach of
//! every foot; staying put is a candidate. A hind foot must also end strictly farther
//! from the body's subgoal than the body is, the paper's second tension approximation
//! ([`HindDistance`] says how that distance is measured). A whole gait cycle without a move
//! is "stuck" ([`GaitEnd::Stuck`]).
//!
//! Ties are broken by a documented total order, so plans are reproducible: smaller L1
//! distance to the part's goal, then smaller squared Euclidean distance to it, then staying
//! put, then smaller x, then smaller y. Front and hind feet are ordered by distance to the
//! body's subgoal, then by foot number.

use super::{Limit, Problem, Stats, Status, Step, Termination};
use crate::guide::{plan_guide, GivenGuide, Guide, SubgoalKind, SubgoalStance};
use crate::search::KeySet;
use crate::{Cell, Config, Limb};
use serde::{Deserialize, Serialize};

/// How the hind-foot rule measures "farther from the body's subgoal than the body".
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HindDistance {
    /// Cell coordinates to cell coordinates: the foot cell and the body cell against the
    /// subgoal's body cell (squared Euclidean, exact).
    #[default]
    Cells,
    /// As the paper's reference code measures it: the foot cell's centre `(x+1/2, y+1/2)`
    /// against the subgoal body's corner point `(x, y)`, the body by its corner point too
    /// (exact, on doubled coordinates). Half a cell up and right of [`Cells`]: from body
    /// (5,7) towards subgoal (5,14), foot cell (6,7) is 7.07 away by cells but 6.67 by this
    /// measure, against the body's 7.0.
    ///
    /// [`Cells`]: HindDistance::Cells
    CentreToCorner,
}

impl HindDistance {
    /// Whether a hind foot on `foot` ends strictly farther from `subgoal` than `body` is.
    pub fn farther(self, foot: Cell, body: Cell, subgoal: Cell) -> bool {
        let sq = |dx: i64, dy: i64| dx * dx + dy * dy;
        let d = |a: i32, b: i32| i64::from(a) - i64::from(b);
        match self {
            HindDistance::Cells => foot.dist_sq(subgoal) > body.dist_sq(subgoal),
            HindDistance::CentreToCorner => {
                // Doubled: the centre is (2x+1, 2y+1), corner points (2x, 2y).
                let f = sq(2 * d(foot.x, subgoal.x) + 1, 2 * d(foot.y, subgoal.y) + 1);
                let b = sq(2 * d(body.x, subgoal.x), 2 * d(body.y, subgoal.y));
                f > b
            }
        }
    }

    /// Whether this is the default (kept out of files when it is).
    pub fn is_default(&self) -> bool {
        *self == HindDistance::Cells
    }
}

/// The gait of one subproblem: front feet, body, hind feet.
pub(crate) fn gait(cur: &Config, goal_body: Cell) -> [Limb; 5] {
    let mut feet = [0usize, 1, 2, 3];
    feet.sort_by_key(|&i| (cur.feet[i].dist_sq(goal_body), i));
    [
        Limb::foot(feet[0]),
        Limb::foot(feet[1]),
        Limb::Body,
        Limb::foot(feet[2]),
        Limb::foot(feet[3]),
    ]
}

/// The candidate cells for `limb` from `cur`, before any rule is applied.
fn candidates(problem: &Problem, cur: &Config, limb: Limb, out: &mut Vec<Cell>) {
    out.clear();
    let env = &problem.env;
    match limb {
        Limb::Body => out.extend(
            env.cells_within_reach(cur.feet[0])
                .filter(|&c| cur.feet[1..].iter().all(|&f| env.within_reach(c, f))),
        ),
        _ => out.extend(env.cells_within_reach(cur.body)),
    }
}

/// The tie-break key of moving `limb` from `current` to `c` when aiming at `target`.
fn key(c: Cell, current: Cell, target: Cell) -> (i64, i64, bool, i32, i32) {
    (c.l1(target), c.dist_sq(target), c != current, c.x, c.y)
}

/// One greedy action: the best legal cell for `limb`, or `None` when nothing is legal.
/// `hind` is `Some` for a hind foot, which must also end farther from the subgoal than the
/// body (measured as it says).
#[allow(clippy::too_many_arguments)]
pub(crate) fn greedy_move(
    problem: &Problem,
    cur: &Config,
    limb: Limb,
    hind: Option<HindDistance>,
    goal: &Config,
    scratch: &mut Vec<Cell>,
    stats: &mut Stats,
) -> Option<Cell> {
    candidates(problem, cur, limb, scratch);
    let (current, target) = (cur.get(limb), goal.get(limb));
    scratch.sort_unstable_by_key(|&c| key(c, current, target));
    scratch.iter().copied().find(|&c| {
        stats.generated += 1;
        if hind.is_some_and(|h| !h.farther(c, cur.body, goal.body)) {
            return false;
        }
        problem
            .profile
            .check_move(&problem.env, cur, limb, c)
            .is_ok()
    })
}

/// What a run of the gait aims at: a subgoal and what reaching it means.
#[derive(Clone, Copy, Debug)]
pub(crate) struct GaitTarget {
    /// The subgoal configuration (every part aims at its cell in it).
    pub goal: Config,
    /// Whether the body alone or the whole configuration must get there.
    pub kind: SubgoalKind,
}

impl GaitTarget {
    /// Whether `c` reaches the target.
    pub fn done(&self, c: &Config) -> bool {
        self.kind.reached(c, &self.goal)
    }
}

/// How a run of the gait watches for cycles that change nothing for good.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Cycles {
    /// Stuck only when a whole cycle moves nothing (the paper's rule).
    Unchanged,
    /// Also stuck when a cycle ends on a configuration an earlier cycle of this run ended
    /// on (the gait would loop).
    Repeated,
}

/// The one gait loop: runs the gait from `cur` toward `target` until it is reached,
/// appending moves to `steps`; how it ended is a [`GaitEnd`], with `cur` where the robot
/// is. The budget is checked before every action.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_gait(
    problem: &Problem,
    cur: &mut Config,
    target: &GaitTarget,
    hind: HindDistance,
    cycles: Cycles,
    steps: &mut Vec<Step>,
    stats: &mut Stats,
    term: &Termination,
) -> GaitEnd {
    let goal = &target.goal;
    let order = gait(cur, goal.body);
    let mut scratch = Vec::with_capacity(128);
    let mut ends: KeySet<Config> = KeySet::default();
    while !target.done(cur) {
        let before = *cur;
        for (pos, &limb) in order.iter().enumerate() {
            if let Some(limit) = term.exceeded(stats.expanded, 0) {
                return GaitEnd::OutOfBudget(limit);
            }
            stats.expanded += 1;
            let rule = (pos >= 3).then_some(hind);
            let next = greedy_move(problem, cur, limb, rule, goal, &mut scratch, stats);
            if let Some(to) = next.filter(|&to| to != cur.get(limb)) {
                *cur = cur.with(limb, to);
                steps.push(Step::new(limb, to, *cur));
                if target.done(cur) {
                    return GaitEnd::Reached;
                }
            }
        }
        if *cur == before || (cycles == Cycles::Repeated && !ends.insert(*cur)) {
            return GaitEnd::Stuck;
        }
    }
    GaitEnd::Reached
}

/// How a run of the gait ended; `cur` holds where the robot is in every case.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum GaitEnd {
    /// `done` holds.
    Reached,
    /// A whole gait cycle moved nothing (or, watching for [`Cycles::Repeated`], ended where
    /// an earlier one did).
    Stuck,
    /// The solve's budget ran out (checked before each action).
    OutOfBudget(Limit),
}

/// The start of every gait-driven solve: the problem checked, the guide planned (or taken
/// from the scenario) and its stances applied; `Err` with the status that ends the solve.
pub(crate) fn prepare(
    problem: &Problem,
    inflate: u32,
    given: &GivenGuide,
    stance: SubgoalStance,
    term: &Termination,
) -> Result<Guide, Status> {
    problem.validate()?;
    Ok(plan_guide(problem, inflate, given, stance, term)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::Budget;
    use crate::{Env, Profile, Rect, Robot, World};

    fn problem(world: World, reach: f64, start: Cell, goal: Cell) -> Problem {
        Problem::new(
            Env::new(world, Robot::new(reach)),
            Profile::paper(),
            Config::default_stance(start),
            Config::default_stance(goal),
        )
    }

    /// Runs the gait to the problem's goal; the end, where the robot is, and the moves.
    fn run(p: &Problem, budget: Budget) -> (GaitEnd, Config, Vec<Step>) {
        let term = Termination::start(budget);
        let (mut cur, mut steps, mut stats) = (p.start, Vec::new(), Stats::default());
        let goal = p.goal;
        let target = GaitTarget {
            goal,
            kind: SubgoalKind::Configuration,
        };
        let end = run_gait(
            p,
            &mut cur,
            &target,
            HindDistance::Cells,
            Cycles::Unchanged,
            &mut steps,
            &mut stats,
            &term,
        );
        (end, cur, steps)
    }

    #[test]
    fn each_end_of_the_gait_leaves_cur_where_the_robot_is() {
        let open = problem(World::empty(10, 10), 5.0, Cell::new(1, 1), Cell::new(8, 8));
        let (end, cur, steps) = run(&open, Budget::default());
        assert_eq!((end, cur), (GaitEnd::Reached, open.goal));
        assert_eq!(steps.last().map(|s| s.state), Some(cur));

        // A gap too narrow for the feet: a whole cycle moves nothing.
        let mut walled = World::empty(20, 12);
        walled.obstacles = vec![
            Rect::new(Cell::new(9, 0), Cell::new(11, 4)),
            Rect::new(Cell::new(9, 6), Cell::new(11, 12)),
        ];
        let p = problem(walled, 3.0, Cell::new(3, 5), Cell::new(16, 5));
        let (end, cur, steps) = run(&p, Budget::default());
        assert_eq!(end, GaitEnd::Stuck);
        assert_eq!(steps.last().map_or(p.start, |s| s.state), cur);
        assert_ne!(cur, p.goal);

        let tight = Budget {
            max_expansions: Some(3),
            ..Budget::default()
        };
        let (end, cur, steps) = run(&open, tight);
        assert_eq!(end, GaitEnd::OutOfBudget(crate::planner::Limit::Expansions));
        assert!(steps.len() <= 3);
        assert_eq!(steps.last().map_or(open.start, |s| s.state), cur);
    }
}
