//! `auto`: the anytime planner a user runs without choosing one. A first legal plan in
//! milliseconds, then shorter plans and a rising lower bound until the budget runs out, the
//! caller cancels, or the plan is proved optimal.
//!
//! 1. **First plan**: `greedy-recover` (whose body path already falls back to less
//!    inflation), shortened by action elimination.
//! 2. **Heuristic**: the pattern tables of [`crate::exact::patterns`] (from the planner's
//!    [`TableCache`]) with the
//!    profile's tension rule (`Box` for `paper`, positive spanning for `strict`: the paper
//!    tables are not admissible under `strict`; see `docs/search.md`), two pairings of the
//!    feet, the first built alone so the weighted searches can start; the per-part bound
//!    where no table fits (above 256 offsets, reach 7; tables over their memory share) or
//!    its build does not finish in two thirds of the time left.
//! 3. **Restarting weighted A*** (as LAMA, Richter et al. 2010): one search per weight of a
//!    falling schedule, each from scratch, each pruned by the incumbent (`g + h >= best` is
//!    dropped), each plan shortened by action elimination. The last weight is 1: A* bounded
//!    by the incumbent, which finds a shorter plan, proves the incumbent optimal (its open
//!    list empties) or leaves its largest expanded `f` as a lower bound.
//! 4. **Windows**: with time left and no proof (or no tables), every window of the
//!    incumbent is re-planned exactly ([`super::window_improve`]).
//!
//! The lower bound is the largest of `h(start)`, `ceil(L / w)` for each weighted search that
//! found a plan of length `L`, `ceil(U / w)` for each that emptied its open list under the
//! incumbent `U` (`U` itself, a proof, when it never reached an expanded node more cheaply),
//! and the largest `f` a stopped A* expanded (arguments in `docs/search.md`).

//!
//! One file per phase: [`first_plan`] (step 1), [`restarts`] (steps 2 and 3), [`windows`]
//! (step 4), [`proof`] (the incumbent, the bound and what the outcome may claim) and
//! [`time`] and [`risk`] (the time and risk objectives after the action phases, sharing
//! the A* of [`cost_phase`]).

mod cost_phase;
mod first_plan;
mod proof;
mod restarts;
mod risk;
mod time;
mod windows;

use self::proof::Anytime;
use super::action_elimination::eliminate_actions;
use super::outcome::finish;
use super::search_setup::{with_defaults, SearchSetup};
use super::window_improve::WindowSettings;
use super::{Budget, Limit, Outcome, Planner, Problem, Stats, Status, Step, Termination};
use crate::exact::heuristic;
use crate::exact::TableCache;
use crate::rules::Profile;
use crate::search::DEAD_END;
use crate::Objective;
use std::ops::ControlFlow;

/// Seconds `auto` searches when the budget sets none.
pub const AUTO_DEFAULT_SECONDS: f64 = 1.0;

/// One improvement of the anytime loop (for tests and measurements; the listener reads the
/// clock itself if it wants the time: the solve reads it only to stop).
#[derive(Clone, Debug)]
pub struct AutoEvent {
    /// The incumbent plan (empty when there is none yet).
    pub plan: Vec<Step>,
    /// Whether there is an incumbent (a plan reaching the goal).
    pub has_plan: bool,
    /// The lower bound known then.
    pub lower_bound: u32,
    /// What produced it.
    pub source: String,
}

/// The anytime planner `auto` (see the module documentation and `docs/search.md`).
#[derive(Clone, Debug)]
pub struct Auto {
    /// Cells by which obstacles grow for greedy-recover's body path.
    pub inflate: u32,
    /// Weights of the restarting weighted A*, falling, ending with 1.
    pub weights: Vec<f64>,
    /// Most MiB the pattern tables may take (the per-part bound beyond; also at most a
    /// quarter of the memory budget).
    pub max_table_mb: u64,
    /// Threads building the pattern tables.
    pub threads: usize,
    /// The second pairing's tables are built before the first search whose weight is below
    /// this.
    pub full_below: f64,
    /// Windowed exact re-planning of the incumbent.
    pub windows: WindowSettings,
    /// Where the pattern shapes and tables come from (and stay for later solves).
    pub tables: TableCache,
}

impl Default for Auto {
    fn default() -> Self {
        Self {
            inflate: 2,
            // 1.2 on the first pairing reaches 48 on cluttered in about 0.4 s, where
            // stopping at 1.25 leaves 49 until the other pairing is built.
            weights: vec![3.0, 2.0, 1.5, 1.25, 1.2, 1.15, 1.1, 1.0],
            max_table_mb: 512,
            threads: 2,
            full_below: 1.2,
            windows: WindowSettings {
                k: 24,
                margin: 2,
                max_expansions: 20_000,
            },
            tables: TableCache::default(),
        }
    }
}

/// The two pairings of the feet the tables use (indices into `PAIRINGS`): top/bottom and
/// left/right pairs. The diagonal pairing adds almost nothing (A* expansions within 1% on
/// the measured maps) and is the largest, so it is left out.
const AUTO_PAIRINGS: [usize; 2] = [0, 1];

/// Most expansions of one weighted search on the first pairing's tables alone.
const STAGED_EXPANSIONS: u64 = 10_000;

impl Auto {
    /// Solves within `term`, calling `on_event` at every new incumbent or bound.
    pub fn solve_anytime(
        &self,
        problem: &Problem,
        term: &Termination,
        on_event: &mut dyn FnMut(&AutoEvent),
    ) -> Outcome {
        let seconds = term.budget().max_seconds.unwrap_or(AUTO_DEFAULT_SECONDS);
        let outer = term.narrowed(with_defaults(&Budget {
            max_seconds: Some(seconds),
            ..*term.budget()
        }));
        // Stop a little early to leave time for checking and writing the plan.
        let term = outer.narrowed(Budget {
            max_seconds: Some(seconds * 0.95),
            ..*outer.budget()
        });
        let mut any = Anytime {
            best: None,
            lb: 0,
            on_event,
        };
        let (lim, risk) = match problem.objective {
            Objective::Time(lim) => (lim, false),
            Objective::Risk(lim) => (lim, true),
            Objective::Actions => {
                return match self.fewest_actions(problem, &outer, &term, &mut any) {
                    Ok((stopped, stats)) => self.outcome(any, stopped, stats, &term),
                    Err(o) => *o,
                };
            }
        };
        // Under the time (risk) objective the action phases run first, with half the budget
        // (the first plan with all of it if it needs it): their plan, timed (costed), is the
        // incumbent the cost search must beat, so `auto` never returns a plan slower (less
        // likely to succeed) than its own action-objective plan. Under `--min-success` only
        // a plan that meets it is an incumbent.
        let actions = Problem::new(
            problem.env.clone(),
            Profile::new(problem.profile.name()),
            problem.start,
            problem.goal,
        );
        let half = term.narrowed(Budget {
            max_seconds: Some(seconds * 0.5),
            ..*term.budget()
        });
        match self.fewest_actions(&actions, &outer, &half, &mut any) {
            Ok((_, stats)) if any.lb == DEAD_END => self.outcome(any, None, stats, &term),
            Ok((_, stats)) if risk => self.safest(problem, lim, &term, any.best, stats),
            Ok((_, stats)) => self.fastest(problem, lim, &term, any.best, stats),
            Err(o) => *o,
        }
    }

    /// Steps 1 to 4 under the action objective: the limit that stopped them before a
    /// proof, if any, and the statistics; `Err` with the whole outcome when the problem is
    /// invalid or has no body path.
    fn fewest_actions(
        &self,
        problem: &Problem,
        outer: &Termination,
        term: &Termination,
        any: &mut Anytime<'_>,
    ) -> Result<(Option<Limit>, Stats), Box<Outcome>> {
        let mut stats = Stats::default();
        if let Err(e) = problem.validate() {
            return Err(Box::new(finish(Outcome::failed(e.into(), stats), term)));
        }
        // 1. The first plan, with the whole budget if it needs it: a fixed share lost plans
        // that greedy-recover alone finds in the budget (under `strict` its recovery
        // searches can take most of it), and on a loaded machine the weighted searches
        // rarely get to a first plan in the rest either.
        let o = self.first_plan(problem, outer);
        stats.absorb(&o.stats);
        match o.status {
            Status::Solved { .. } => {
                let steps = eliminate_actions(problem, &o.steps);
                any.offer(steps, term, "greedy-recover and action elimination");
            }
            // A proof that no plan exists.
            Status::NoBodyPath => return Err(Box::new(finish(o, term))),
            _ => {}
        }
        let parts = heuristic::parts(&problem.env, &problem.start, &problem.goal);
        any.raise(parts, term, "per-part bound");
        if let Some(limit) = term.exceeded(stats.expanded, 0) {
            return Ok((Some(limit), stats));
        }
        let end = match SearchSetup::new(problem, term) {
            Ok(setup) => self.search(problem, &setup, term, &mut stats, any),
            // Too large for the packing, or the move tables over the memory budget: the
            // first plan and the per-part bound are what there is.
            Err(_) => term.exceeded(0, 0),
        };
        Ok((end, stats))
    }

    /// Steps 2 to 4 on a problem set up for search; returns the limit that stopped them
    /// before a proof, if any. An infeasibility proof leaves no incumbent and a bound of
    /// [`DEAD_END`].
    fn search(
        &self,
        problem: &Problem,
        setup: &SearchSetup<'_>,
        term: &Termination,
        stats: &mut Stats,
        any: &mut Anytime<'_>,
    ) -> Option<Limit> {
        match self.restarts(problem, setup, term, stats, any) {
            ControlFlow::Break(end) => end,
            ControlFlow::Continue(stopped) => {
                self.windows(problem, setup, term, stats, any, stopped)
            }
        }
    }
}

impl Planner for Auto {
    fn name(&self) -> &'static str {
        "auto"
    }

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        self.solve_anytime(problem, term, &mut |_| {})
    }
}
