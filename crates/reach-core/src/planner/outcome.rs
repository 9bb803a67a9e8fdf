//! What a planner returns.

use super::{IllegalEnd, Limit, Stats};
use crate::exact::time::action_cost;
use crate::guide::{BodyRoute, Guide, NoGuide, SubgoalKind};
use crate::motion::Limits;
use crate::{Cell, Config, Limb, Violation};
use serde::{Deserialize, Serialize};
use std::fmt;

/// One action of a plan: `limb` moves to `to`, giving configuration `state`; with its
/// timing when a plan file records it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// The part that moves.
    pub limb: Limb,
    /// Where it moves to.
    pub to: Cell,
    /// The configuration after the move.
    pub state: Config,
    /// When the action starts in the plan's trajectory (s from the start of the plan):
    /// planners leave it unset; a timed plan file records it
    /// ([`PlanFile::set_timing`](crate::PlanFile::set_timing)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<f64>,
    /// How long the action takes (s), likewise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
}

impl Step {
    /// The untimed step moving `limb` to `to`, giving `state`.
    pub fn new(limb: Limb, to: Cell, state: Config) -> Self {
        Self {
            limb,
            to,
            state,
            start: None,
            duration: None,
        }
    }
}

/// How good a found plan is known to be.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Quality {
    /// Fewest actions possible.
    Optimal,
    /// At most `factor` times the fewest actions possible.
    Bounded {
        /// The suboptimality bound.
        factor: f64,
    },
    /// Reaches the goal; no bound on its length.
    Feasible,
}

/// How a solve ended. Kept apart as OMPL's planner status and Fast Downward's exit codes are:
/// an invalid problem, a proof that no plan exists, a search that ran out, a plan.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Status {
    /// The plan reaches the goal.
    Solved {
        /// What is known about its length.
        quality: Quality,
    },
    /// The greedy gait made no progress in a full cycle.
    Stuck {
        /// Index of the subproblem (0-based) it was solving.
        subproblem: usize,
        /// Where the robot was.
        state: Config,
    },
    /// The start configuration breaks a rule.
    InvalidStart(Violation),
    /// The goal configuration breaks a rule.
    InvalidGoal(Violation),
    /// No body path joins start and goal at any level of
    /// [`route_body`](crate::guide::route_body): no plan exists.
    NoBodyPath,
    /// The search proved that no plan exists (within `max_depth` actions when set).
    Infeasible {
        /// The depth limit of the proof, if any.
        max_depth: Option<u32>,
    },
    /// Proved before any search: under a load, a foot that must move leaves three booms
    /// that cannot carry it ([`crate::rules::unholdable`]). Code `infeasible`.
    Unholdable(crate::rules::Unholdable),
    /// The world is too large for the planner's packed configurations (an exact search
    /// packs each configuration in 61 bits, which a large grid with a long reach exceeds):
    /// the planner cannot take this problem, though another may.
    TooLarge {
        /// Columns of the grid.
        width: i32,
        /// Rows of the grid.
        height: i32,
        /// Whole cells of boom reach.
        reach_cells: i32,
    },
    /// A budget limit stopped the search before it found a plan or a proof.
    BudgetExhausted {
        /// The limit that was hit.
        limit: Limit,
        /// A lower bound on the plan length known when it stopped.
        lower_bound: Option<u32>,
    },
    /// A budget limit stopped a search seeded with another planner's plan before it found
    /// a better one: the plan returned is that seed (`wastar`'s greedy plan). It reaches the
    /// goal; its code is `budget_exhausted` all the same.
    SeedKept {
        /// The limit that was hit.
        limit: Limit,
        /// The planner that made the seed.
        seed: &'static str,
        /// The seed is at most `factor` times the fewest actions (its length over a lower
        /// bound), when a lower bound is known.
        factor: Option<f64>,
    },
    /// `--min-success`: no plan found succeeds with probability at least `min_success`.
    /// Code `infeasible` when the search was exhaustive (no `limit`: no such plan exists),
    /// else `budget_exhausted`.
    TooRisky {
        /// The least success probability asked for.
        min_success: f64,
        /// The success probability of the most likely plan found, if any.
        best: Option<f64>,
        /// The limit that stopped the search before it was exhaustive.
        limit: Option<Limit>,
    },
}

impl From<IllegalEnd> for Status {
    fn from(e: IllegalEnd) -> Self {
        match e {
            IllegalEnd::Start(v) => Status::InvalidStart(v),
            IllegalEnd::Goal(v) => Status::InvalidGoal(v),
            IllegalEnd::Unholdable(u) => Status::Unholdable(u),
        }
    }
}

impl From<NoGuide> for Status {
    fn from(e: NoGuide) -> Self {
        match e {
            NoGuide::NoBodyPath => Status::NoBodyPath,
            NoGuide::OutOfTime => Status::BudgetExhausted {
                limit: Limit::Seconds,
                lower_bound: None,
            },
        }
    }
}

impl Status {
    /// Whether the plan reaches the goal.
    pub fn is_solved(&self) -> bool {
        matches!(self, Status::Solved { .. })
    }

    /// Whether the outcome's plan reaches the goal: solved, or a kept seed.
    pub fn reaches_goal(&self) -> bool {
        matches!(self, Status::Solved { .. } | Status::SeedKept { .. })
    }

    /// A stable one-word code for files and scripts.
    pub fn code(&self) -> &'static str {
        match self {
            Status::Solved {
                quality: Quality::Optimal,
            } => "optimal",
            Status::Solved {
                quality: Quality::Bounded { .. },
            } => "bounded",
            Status::Solved {
                quality: Quality::Feasible,
            } => "feasible",
            Status::Stuck { .. } => "stuck",
            Status::InvalidStart(_) => "invalid_start",
            Status::InvalidGoal(_) => "invalid_goal",
            Status::NoBodyPath => "no_body_path",
            Status::Infeasible { .. }
            | Status::Unholdable(_)
            | Status::TooRisky { limit: None, .. } => "infeasible",
            Status::TooLarge { .. } => "too_large",
            Status::BudgetExhausted { .. }
            | Status::SeedKept { .. }
            | Status::TooRisky { limit: Some(_), .. } => "budget_exhausted",
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Status::Solved {
                quality: Quality::Optimal,
            } => write!(f, "reached the goal (optimal)"),
            Status::Solved {
                quality: Quality::Bounded { factor },
            } => {
                write!(f, "reached the goal (within {factor} x optimal)")
            }
            Status::Solved {
                quality: Quality::Feasible,
            } => write!(f, "reached the goal"),
            Status::Stuck { subproblem, state } => {
                write!(f, "stuck in subproblem {} at {state}", subproblem + 1)
            }
            Status::InvalidStart(v) => write!(f, "invalid start: {v}"),
            Status::InvalidGoal(v) => write!(f, "invalid goal: {v}"),
            Status::NoBodyPath => write!(
                f,
                "no body path from start to goal at any inflation, nor over the cells the body can stand on or jump to: no plan exists"
            ),
            Status::Infeasible { max_depth: Some(d) } => {
                write!(f, "no plan of at most {d} actions exists")
            }
            Status::Infeasible { max_depth: None } => write!(f, "no plan exists"),
            Status::Unholdable(u) => write!(f, "{u}: no plan exists"),
            Status::TooLarge {
                width,
                height,
                reach_cells,
            } => write!(
                f,
                "a {width}x{height} grid with a reach of {reach_cells} cells is too large for the exact searches: its configurations do not fit their 61-bit packing (greedy has no such limit)"
            ),
            Status::BudgetExhausted { limit, lower_bound } => {
                write!(f, "budget exhausted ({})", limit.as_str())?;
                if let Some(b) = lower_bound {
                    write!(f, "; any plan has at least {b} actions")?;
                }
                Ok(())
            }
            Status::SeedKept {
                limit,
                seed,
                factor,
            } => {
                write!(
                    f,
                    "budget exhausted ({}) before the search improved on its seed: the plan is the {seed} seed",
                    limit.as_str()
                )?;
                match factor {
                    Some(x) => write!(f, ", at most {x} x optimal"),
                    None => write!(f, ", with no bound on its length"),
                }
            }
            Status::TooRisky {
                min_success,
                best,
                limit,
            } => {
                match limit {
                    Some(l) => write!(
                        f,
                        "budget exhausted ({}) before a plan of success probability at least {min_success} was found",
                        l.as_str()
                    )?,
                    None => write!(
                        f,
                        "no plan succeeds with probability at least {min_success} (the search was exhaustive)"
                    )?,
                }
                match best {
                    Some(b) => write!(f, "; the most likely plan found succeeds with probability {b:.6}"),
                    None => write!(f, "; no plan was found"),
                }
            }
        }
    }
}

/// The result of a solve: status, the actions found (a partial plan when stuck), the body
/// path and subgoals where the planner uses them, and statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// How the solve ended.
    pub status: Status,
    /// The actions, in order (real moves only).
    pub steps: Vec<Step>,
    /// The body path the planner followed, if any.
    pub body_path: Vec<Cell>,
    /// How the body path was found (`None` for planners without one).
    pub body_route: Option<BodyRoute>,
    /// The subgoal configurations, the goal last, if the planner splits the problem.
    pub subgoals: Vec<Config>,
    /// What reaching each subgoal means (one per subgoal).
    pub subgoal_kinds: Vec<SubgoalKind>,
    /// What the search did.
    pub stats: Stats,
    /// The largest lower bound on the fewest actions of any plan that the planner proved
    /// (`None` when it proved none; equal to the plan's length when the plan is optimal).
    pub lower_bound: Option<u32>,
    /// Under the time objective: the largest lower bound on the execution time of any plan
    /// (whole microseconds, each action's duration rounded up as the time searches cost it)
    /// that the planner proved (`auto`; equal to the plan's time when it is time-optimal).
    pub lower_bound_us: Option<u64>,
    /// The limit that ended an anytime search that holds a plan before it proved the plan
    /// optimal (`auto`: the time budget, or the cancel flag on Ctrl-C); `None` otherwise.
    pub stopped: Option<Limit>,
}

impl Outcome {
    /// An outcome with no plan.
    pub fn failed(status: Status, stats: Stats) -> Self {
        Self {
            status,
            steps: Vec::new(),
            body_path: Vec::new(),
            body_route: None,
            subgoals: Vec::new(),
            subgoal_kinds: Vec::new(),
            stats,
            lower_bound: None,
            lower_bound_us: None,
            stopped: None,
        }
    }

    /// The status in words, with what ended an anytime search early (the plan file's
    /// `message`).
    pub fn message(&self) -> String {
        match self.stopped {
            Some(Limit::Cancelled) => format!(
                "{}; interrupted (cancelled) before a proof of optimality",
                self.status
            ),
            Some(limit) => format!(
                "{}; stopped by the budget ({}) before a proof of optimality",
                self.status,
                limit.as_str()
            ),
            None => self.status.to_string(),
        }
    }
}

impl Outcome {
    /// A solve's outcome with the body path and subgoals of the guide it followed (the plan
    /// may be partial: `status` says).
    pub(crate) fn with_guide(status: Status, steps: Vec<Step>, guide: Guide, stats: Stats) -> Self {
        Self {
            status,
            steps,
            body_path: guide.body_path,
            body_route: Some(guide.route),
            subgoals: guide.subgoals,
            subgoal_kinds: guide.kinds,
            stats,
            lower_bound: None,
            lower_bound_us: None,
            stopped: None,
        }
    }
}

/// Fills the statistics every outcome carries (actions, subgoals, wall time): the last step
/// of every planner's solve.
pub(crate) fn finish(mut o: Outcome, term: &super::Termination) -> Outcome {
    o.stats.actions = o.steps.len();
    o.stats.subgoals = o.subgoals.len();
    o.stats.seconds = term.elapsed();
    o
}

/// A plan's execution time in whole microseconds: its actions' costs as the time searches
/// add them (`exact::risk::action_cost`).
pub fn plan_micros(lim: &Limits, start: Config, steps: &[Step]) -> u64 {
    let mut cur = start;
    let mut total = 0u64;
    for s in steps {
        total = total.saturating_add(action_cost(lim, &cur, s.limb, s.to));
        cur = s.state;
    }
    total
}

/// The configuration after each step.
pub(crate) fn states(steps: &[Step]) -> Vec<Config> {
    steps.iter().map(|s| s.state).collect()
}

/// `x` rounded up to 1/1000, so a bound stays true and prints short.
pub(crate) fn round_up(x: f64) -> f64 {
    (x * 1000.0).ceil() / 1000.0
}

/// What a plan of cost `cost` is known to be given a proven lower bound `lb` on every
/// plan's cost (`lb <= cost`): optimal when they meet, bounded by their ratio when the
/// bound is positive.
pub(crate) fn quality_of(cost: u64, lb: u64) -> Quality {
    if lb >= cost {
        Quality::Optimal
    } else if lb > 0 {
        Quality::Bounded {
            factor: round_up(cost as f64 / lb as f64),
        }
    } else {
        Quality::Feasible
    }
}
