//! The paper's fixed-gait greedy planner, guided by an A* body path cut into line-of-sight
//! subgoals.
//!
//! Per subproblem the gait is fixed once: the two feet nearest the body's subgoal (front
//! feet), then the body, then the other two (hind feet). Each action moves its part to the
//! legal cell closest (L1) to that part's place in the subgoal configuration: a foot among
//! the cells within reach of the current body, the body among the cells within reach of
//! every foot; staying put is a candidate. A hind foot must also end strictly farther
//! from the body's subgoal than the body is, the paper's second tension approximation
//! ([`HindDistance`] says how that distance is measured). A whole gait cycle without a move
//! is "stuck", and the planner stops there and says where: it never carries on from a
//! subgoal it did not reach.
//!
//! With the default settings this is the paper's planner as written. The `stance` option
//! ([`SubgoalStance`]) changes only what an intermediate subgoal demands of the feet; a
//! [`GivenGuide`] replaces the planned body path or subgoals.
//!
//! Ties are broken by a documented total order, so plans are reproducible: smaller L1
//! distance to the part's goal, then smaller squared Euclidean distance to it, then staying
//! put, then smaller x, then smaller y. Front and hind feet are ordered by distance to the
//! body's subgoal, then by foot number.

use super::outcome::finish;
use super::{Outcome, Planner, Problem, Quality, Stats, Status, Step, Termination};
use crate::guide::SubgoalStance;
use crate::guide::{plan_guide, GivenGuide, Guide};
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

/// The fixed-gait greedy planner.
#[derive(Clone, Debug)]
pub struct Greedy {
    /// Cells by which obstacles and the border are grown for the body path.
    pub inflate: u32,
    /// Which feet intermediate subgoals fix (the paper: the default stance).
    pub stance: SubgoalStance,
    /// How the hind-foot rule measures distance.
    pub hind: HindDistance,
    /// A body path or subgoals to follow instead of the planned ones.
    pub guide: GivenGuide,
}

impl Default for Greedy {
    fn default() -> Self {
        Self {
            inflate: 2,
            stance: SubgoalStance::Default,
            hind: HindDistance::Cells,
            guide: GivenGuide::default(),
        }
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

/// Runs the gait from `cur` aiming at `goal` until `done` holds, appending moves to
/// `steps`; how it ended is a [`GaitEnd`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_gait(
    problem: &Problem,
    cur: &mut Config,
    goal: &Config,
    done: &dyn Fn(&Config) -> bool,
    hind: HindDistance,
    steps: &mut Vec<Step>,
    stats: &mut Stats,
    term: &Termination,
) -> GaitEnd {
    let order = gait(cur, goal.body);
    let mut scratch = Vec::with_capacity(128);
    while !done(cur) {
        let before = *cur;
        for (pos, &limb) in order.iter().enumerate() {
            if let Some(limit) = term.exceeded(stats.expanded, 0) {
                return GaitEnd::OutOfBudget(limit);
            }
            stats.expanded += 1;
            let rule = (pos >= 3).then_some(hind);
            if let Some(to) = greedy_move(problem, cur, limb, rule, goal, &mut scratch, stats) {
                if to != cur.get(limb) {
                    *cur = cur.with(limb, to);
                    steps.push(Step {
                        limb,
                        to,
                        state: *cur,
                    });
                    if done(cur) {
                        return GaitEnd::Reached;
                    }
                }
            }
        }
        if *cur == before {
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
    /// A whole gait cycle moved nothing.
    Stuck,
    /// The solve's budget ran out (checked before each action).
    OutOfBudget(super::Limit),
}

/// The start of every subgoal-driven solve: the problem checked, the guide planned (or
/// taken from the scenario) and its stances applied; `Err` with the status that ends the
/// solve.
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

/// A failed solve's outcome that still shows the guide it had.
pub(crate) fn outcome_with_guide(
    status: Status,
    steps: Vec<Step>,
    guide: Guide,
    stats: Stats,
) -> Outcome {
    Outcome {
        status,
        steps,
        body_path: guide.body_path,
        body_route: Some(guide.route),
        subgoals: guide.subgoals,
        subgoal_kinds: guide.kinds,
        stats,
    }
}

impl Planner for Greedy {
    fn name(&self) -> &'static str {
        "greedy"
    }

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        let mut stats = Stats::default();
        let guide = match prepare(problem, self.inflate, &self.guide, self.stance, term) {
            Ok(g) => g,
            Err(status) => return finish(Outcome::failed(status, stats), term),
        };
        let mut cur = problem.start;
        let mut steps = Vec::new();
        let mut status = Status::Solved {
            quality: Quality::Feasible,
        };
        for (k, (goal, kind)) in guide.subgoals.iter().zip(&guide.kinds).enumerate() {
            let done = |c: &Config| kind.reached(c, goal);
            let end = run_gait(
                problem, &mut cur, goal, &done, self.hind, &mut steps, &mut stats, term,
            );
            match end {
                GaitEnd::Reached => {}
                GaitEnd::Stuck => {
                    status = Status::Stuck {
                        subproblem: k,
                        state: cur,
                    };
                    break;
                }
                GaitEnd::OutOfBudget(limit) => {
                    status = Status::BudgetExhausted {
                        limit,
                        lower_bound: None,
                    };
                    break;
                }
            }
        }
        finish(outcome_with_guide(status, steps, guide, stats), term)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::Budget;
    use crate::{Env, Profile, Rect, Robot, World};

    fn problem(world: World, reach: f64, start: Cell, goal: Cell) -> Problem {
        Problem::new(
            Env::new(world, Robot { max_reach: reach }),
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
        let end = run_gait(
            p,
            &mut cur,
            &goal,
            &|c| *c == goal,
            HindDistance::Cells,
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
