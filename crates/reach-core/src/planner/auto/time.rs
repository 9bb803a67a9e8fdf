//! `auto` under the time objective: restarting weighted A* on execution time after the
//! action phases, each search pruned by the fastest plan so far.

use super::cost_phase::CostEnd;
use super::proof::div_ceil_weight_u64;
use super::restarts::share_of;
use super::Auto;
use crate::exact::heuristic::HeuristicKind;
use crate::exact::packing::Node;
use crate::exact::patterns::{PatternGoal, ASTAR_PAIRINGS};
use crate::exact::time::TimeHeuristic;
use crate::motion::Limits;
use crate::planner::best_first::{time_tables, BestFirstSearch, Estimate};
use crate::planner::outcome::{finish, plan_micros, quality_of};
use crate::planner::search_setup::{whole_grid, SearchSetup};
use crate::planner::{Limit, Outcome, Problem, Stats, Status, Step, Termination};
use crate::search::{BestFirstOptions, SearchEnd};

/// Weights of the time searches, falling, ending with 1 (A*: a plan it finds is
/// time-optimal, and stopped it leaves its largest `f` as the bound). On cluttered, once
/// the time tables are built, a single search at 1.2 finds a 950.3 s plan in 118
/// expansions, at 1.1 942.1 s in 407 and at 1.05 921.5 s in 2,510, where A* bounded by
/// the action plan (976.3 s) found nothing faster in the 10 s budget.
const TIME_WEIGHTS: [f64; 4] = [1.2, 1.1, 1.05, 1.0];

/// The share of the time left that one weighted (`w > 1`) time search may take, so that A*
/// keeps time to raise the bound.
const WEIGHTED_SHARE: f64 = 0.5;

/// The fastest plan so far and the bound on every plan's time, in microseconds.
struct Fastest {
    steps: Vec<Step>,
    us: u64,
    lb: u64,
}

impl Fastest {
    fn raise(&mut self, lb: u64) {
        self.lb = self.lb.max(lb);
    }

    fn proved(&self) -> bool {
        self.lb >= self.us
    }
}

impl Auto {
    /// Under the time objective, after the action phases left `seed` (the plan with the
    /// fewest actions they found): restarting weighted A* on execution time
    /// ([`TIME_WEIGHTS`]), each search pruned by the fastest plan so far, so that every plan
    /// it takes is faster than the seed. The bound (`lower_bound_us`; `lower_bound`, which
    /// counts actions, is left out) is the largest of `h(start)`, `ceil(T / w)` for a plan
    /// of time `T` found at weight `w`, `ceil(U / w)` for a search that emptied its open
    /// list under the incumbent `U` (`U` itself when no expanded node was reached more
    /// cheaply later: a proof), and the largest `f` a stopped A* expanded. Without a seed,
    /// or where the problem cannot be set up for search, one A* as [`Auto::beat_seed`].
    pub(super) fn fastest(
        &self,
        problem: &Problem,
        lim: Limits,
        term: &Termination,
        seed: Option<Vec<Step>>,
        stats: Stats,
    ) -> Outcome {
        let Some(steps) = seed else {
            return self.beat_seed_on_time(problem, lim, term, None, stats);
        };
        let us = plan_micros(&lim, problem.start, &steps);
        let setup = match SearchSetup::new(problem, term) {
            Ok(s) => s,
            Err(_) => return self.beat_seed_on_time(problem, lim, term, Some(steps), stats),
        };
        let mut best = Fastest { steps, us, lb: 0 };
        let mut stats = stats;
        let stopped = self.time_restarts(problem, &setup, lim, term, &mut best, &mut stats);
        let lb = best.lb.min(best.us);
        let mut o = Outcome::failed(
            Status::Solved {
                quality: quality_of(best.us, lb),
            },
            stats,
        );
        o.steps = best.steps;
        o.lower_bound_us = Some(lb).filter(|&b| b > 0);
        o.stopped = if lb >= best.us { None } else { stopped };
        finish(o, term)
    }

    /// The searches of [`Auto::fastest`]: the limit that stopped them before a proof, if
    /// any.
    fn time_restarts(
        &self,
        problem: &Problem,
        setup: &SearchSetup<'_>,
        lim: Limits,
        term: &Termination,
        best: &mut Fastest,
        stats: &mut Stats,
    ) -> Option<Limit> {
        let goal = PatternGoal::Config(problem.goal);
        // The action tables are in the caller's cache from the action phases.
        let h = match setup.heuristic(
            HeuristicKind::Patterns,
            &self.tables,
            goal,
            whole_grid(problem),
            ASTAR_PAIRINGS,
            term,
        ) {
            Ok(h) => h,
            Err(limit) => return Some(limit),
        };
        // The time estimate of `SearchSetup::estimate`, with the time-weighted tables.
        let timed = time_tables(setup, &self.tables, goal, lim, term);
        let th = TimeHeuristic::new(h, goal, lim, &problem.env).with_tables(timed);
        let h_start = th.h(&problem.env, &setup.pk, setup.start);
        let est: Estimate = Estimate::Time(Box::new((th, lim)));
        if h_start == u64::MAX {
            // The seed reaches the goal, so the heuristic cannot call the start a dead end;
            // claim nothing rather than a false bound.
            return term.exceeded(stats.expanded, 0);
        }
        best.raise(h_start);
        let mut k = 0;
        while k < TIME_WEIGHTS.len() {
            let wt = TIME_WEIGHTS[k];
            k += 1;
            if best.proved() {
                return None;
            }
            if let Some(limit) = term.exceeded(stats.expanded, 0) {
                return Some(limit);
            }
            // A weighted search gets a share of the time left; stopped there, A* follows.
            let share = (wt > 1.0).then(|| share_of(term, WEIGHTED_SHARE));
            let run_term = share.as_ref().unwrap_or(term);
            let before = stats.expanded;
            let mut s = Stats {
                expanded: before,
                ..Stats::default()
            };
            let run = BestFirstSearch {
                moves: None,
                from: setup.start,
                success: |n: &Node| setup.is_goal(n),
                opts: BestFirstOptions {
                    weight: wt,
                    upper_bound: None,
                },
                time_upper_bound: Some(best.us),
            };
            let searched = setup.best_first(&est, run, run_term, &mut s);
            s.expanded -= before;
            stats.absorb(&s);
            match searched.end {
                SearchEnd::Found(path) => {
                    let steps = setup.steps(&path);
                    let us = plan_micros(&lim, problem.start, &steps);
                    best.raise(div_ceil_weight_u64(us, wt));
                    if us < best.us {
                        best.steps = steps;
                        best.us = us;
                    }
                }
                // Nothing faster than the incumbent exists.
                SearchEnd::Exhausted { .. } if searched.proves_bound => {
                    best.raise(best.us);
                    return None;
                }
                SearchEnd::Exhausted { .. } => {
                    if wt > 1.0 {
                        best.raise(div_ceil_weight_u64(best.us, wt));
                        // The weights in between would cost nearly as much as A*.
                        k = TIME_WEIGHTS.len() - 1;
                    }
                }
                SearchEnd::Stopped { limit, .. } => {
                    if wt <= 1.0 {
                        if let Some(b) = searched.time_bound {
                            best.raise(b);
                        }
                    }
                    match term.exceeded(stats.expanded, 0) {
                        // The solve's own budget (or a memory stop): the end.
                        Some(l) => return Some(l),
                        None if wt <= 1.0 || limit == Limit::Memory => return Some(limit),
                        // The weighted search's share: straight to A*.
                        None => k = TIME_WEIGHTS.len() - 1,
                    }
                }
            }
        }
        None
    }

    /// One A* on time after the seed, as under the risk objective ([`Auto::beat_seed`]).
    fn beat_seed_on_time(
        &self,
        problem: &Problem,
        lim: Limits,
        term: &Termination,
        seed: Option<Vec<Step>>,
        stats: Stats,
    ) -> Outcome {
        let seed = seed.map(|s| {
            let us = plan_micros(&lim, problem.start, &s);
            (s, us)
        });
        let o = match self.beat_seed(problem, term, seed, stats) {
            CostEnd::Found(mut best) => {
                best.lower_bound_us = Some(plan_micros(&lim, problem.start, &best.steps));
                best
            }
            CostEnd::Kept(mut o, lb) => {
                o.lower_bound_us = Some(lb).filter(|&b| b > 0);
                o
            }
            CostEnd::Unseeded(best) => best,
        };
        finish(o, term)
    }
}
