//! The one best-first search of the informed planners: astar, wastar, hybrid's segments,
//! auto's restarts, time and risk phases, and the windows. The objective branch (fewest
//! actions, least execution time with its edge costs and time heuristic, or least risk with
//! the costs and heuristic of [`crate::exact::risk`]) is taken here and nowhere else.

use super::outcome::finish;
use super::search_setup::{outcome, whole_grid, SearchSetup};
use super::{Outcome, Problem, Quality, Stats, Status, Termination};
use crate::exact::heuristic::{self, Heuristic, HeuristicKind, Recalls};
use crate::exact::moves::MoveGen;
use crate::exact::packing::{FootFibers, Node};
use crate::exact::patterns::{PatternGoal, TableCost, TableSpec, TIME_PAIRINGS};
use crate::exact::risk::RiskCosts;
use crate::exact::time::{TimeCosts, TimeHeuristic, TimeRecalls};
use crate::exact::{HeldTables, TableCache};
use crate::motion::Limits;
use crate::search::astar::{BestFirst, Lazy};
use crate::search::{drive, BestFirstOptions, SearchEnd, DEAD_END};
use crate::Objective;
use std::borrow::Borrow;

/// What a best-first search orders its nodes by: an action heuristic (owned, or borrowed
/// by a caller that adds tables between searches), or under the time (risk) objective the
/// time (risk) heuristic built on one.
pub(crate) enum Estimate<H: Borrow<Heuristic> = Heuristic> {
    /// Fewest actions: every edge costs 1.
    Actions(H),
    /// Least execution time: edges cost their durations in microseconds under the limits
    /// (boxed: far larger than a borrowed action heuristic).
    Time(Box<(TimeHeuristic, Limits)>),
    /// Least risk: edges cost their `-ln` success in units of [`crate::exact::risk`], the
    /// heuristic the action heuristic times the least action cost (boxed likewise).
    Risk(Box<(Heuristic, RiskCosts)>),
}

/// One best-first search of a set-up problem.
pub(crate) struct BestFirstSearch<'m, 'p, G> {
    /// The successor generator (`None`: the setup's own).
    pub moves: Option<&'m MoveGen<'p>>,
    /// The key searched from.
    pub from: u64,
    /// Whether a node ends the search.
    pub success: G,
    /// Weight, and upper bound on actions (under the time objective only the weight).
    pub opts: BestFirstOptions,
    /// Under the time (risk) objective: nodes with `g + h` at least this many microseconds
    /// (risk units) are dropped (an incumbent's cost).
    pub time_upper_bound: Option<u64>,
}

/// How a [`BestFirstSearch`] ended.
pub(crate) struct Searched {
    /// The search's end.
    pub end: SearchEnd<Node>,
    /// Under the time objective, a search that stopped: a lower bound on the execution
    /// time of any plan (us), from the largest `f` expanded.
    pub time_bound: Option<u64>,
    /// Whether an exhaustion proves that no plan is shorter (cheaper) than the upper bound,
    /// whatever the weight (see `exhaustion_proves_bound` in `search/astar.rs`).
    pub proves_bound: bool,
}

/// The edge costs and heuristic of a costed [`Estimate`].
enum Costed<'e> {
    /// Execution time.
    Time(&'e TimeCosts, &'e TimeHeuristic),
    /// Risk, the heuristic the action heuristic's.
    Risk(&'e RiskCosts, &'e Heuristic),
}

impl Costed<'_> {
    fn estimate(&self, a: u64, b: u64) -> (u64, bool) {
        match self {
            Costed::Time(c, _) => c.estimate(a, b),
            Costed::Risk(c, _) => c.estimate(a, b),
        }
    }

    fn cost(&self, a: u64, b: u64) -> u64 {
        match self {
            Costed::Time(c, _) => c.cost(a, b),
            Costed::Risk(c, _) => c.cost(a, b),
        }
    }

    fn h(&self, setup: &SearchSetup<'_>, key: u64, recalls: &mut TimeRecalls) -> u64 {
        match self {
            Costed::Time(_, th) => th.h_near(&setup.problem.env, &setup.pk, key, recalls),
            Costed::Risk(c, h) => c.h(setup.h(h, key)),
        }
    }
}

impl SearchSetup<'_> {
    /// The estimate of the problem's objective toward `goal`, from the action heuristic `h`
    /// built toward it.
    pub fn estimate(&self, h: Heuristic, goal: PatternGoal) -> Estimate {
        match self.problem.objective {
            Objective::Time(lim) => {
                let th = TimeHeuristic::new(h, goal, lim, &self.problem.env);
                Estimate::Time(Box::new((th, lim)))
            }
            Objective::Risk(lim) => {
                let costs = RiskCosts::new(lim, &self.problem.env, self.pk);
                Estimate::Risk(Box::new((h, costs)))
            }
            Objective::Actions => Estimate::Actions(h),
        }
    }

    /// Runs one best-first search ordered by `est`, its counts added to `stats` (which the
    /// budget's expansion cap reads: a caller that wants a count of its own passes fresh
    /// statistics).
    pub fn best_first<H: Borrow<Heuristic>, G: Fn(&Node) -> bool>(
        &self,
        est: &Estimate<H>,
        run: BestFirstSearch<'_, '_, G>,
        term: &Termination,
        stats: &mut Stats,
    ) -> Searched {
        let BestFirstSearch {
            moves,
            from,
            success,
            opts,
            time_upper_bound,
        } = run;
        let moves = moves.unwrap_or(&self.moves);
        // `fibers`: the feet (bit `i` foot `i`) the kernel found all duplicates.
        let successors = |n: &Node, fibers: u8| {
            let mut out = Vec::with_capacity(128);
            moves.successors_skipping(n.key(), self.skip_bits(n) | fibers, &mut out);
            out
        };
        let env = &self.problem.env;
        let costed = match est {
            Estimate::Actions(h) => {
                let h = h.borrow();
                let mut recalls = Recalls::default();
                let mut search = BestFirst::new(
                    Node::new(from, None),
                    successors,
                    |n: &Node| h.h_near(env, &self.pk, n.key(), &mut recalls),
                    success,
                    opts,
                    FootFibers::new(self.pk, self.foot_fibers),
                );
                let end = drive(&mut search, term, stats);
                return Searched {
                    end,
                    time_bound: None,
                    proves_bound: search.exhaustion_proves_bound(),
                };
            }
            Estimate::Time(time) => Costed::Time(self.time_costs(time.1), &time.0),
            Estimate::Risk(risk) => Costed::Risk(&risk.1, &risk.0),
        };
        // The same kernel with costs; the bound is on the cost, so the upper bound on
        // actions does not apply.
        let mut recalls = TimeRecalls::default();
        let mut search = BestFirst::with_costs(
            Node::new(from, None),
            successors,
            Lazy {
                estimate: |a: &Node, b: &Node| costed.estimate(a.key(), b.key()),
                exact: |a: &Node, b: &Node| costed.cost(a.key(), b.key()),
            },
            |n: &Node| costed.h(self, n.key(), &mut recalls),
            success,
            opts.weight,
            time_upper_bound,
            self.pk,
        );
        let end = drive(&mut search, term, stats);
        let time_bound = match end {
            SearchEnd::Stopped { .. } => search.cost_lower_bound(),
            _ => None,
        };
        Searched {
            end,
            time_bound,
            proves_bound: search.exhaustion_proves_bound(),
        }
    }
}

/// What one best-first search over the whole problem is run with.
pub(crate) struct BestFirstRun<'a> {
    /// The heuristic.
    pub kind: HeuristicKind,
    /// Where the pattern shapes come from.
    pub tables: &'a TableCache,
    /// Which foot pairings the pattern tables use.
    pub pairings: &'a [usize],
    /// Weight and upper bound of the search.
    pub opts: BestFirstOptions,
    /// What a plan found may claim.
    pub quality: Quality,
    /// Deepest plan looked for.
    pub max_depth: Option<u32>,
    /// Under the time (risk) objective: nodes with `g + h` at least this many microseconds
    /// (risk units) are dropped (an incumbent's cost).
    pub time_upper_bound: Option<u64>,
}

/// How [`solve_best_first`] ended.
pub(crate) struct BestFirstEnd {
    /// The outcome.
    pub outcome: Outcome,
    /// `h(start)`, a lower bound on the plan length, when the problem could be set up (from
    /// the heuristic searched with, or the per-part bound when the budget stopped the
    /// heuristic's build) and finite; `None` under the time objective.
    pub h_start: Option<u32>,
    /// Under the time objective, a search that stopped: a lower bound on the execution
    /// time of any plan (us), from the largest `f` expanded.
    pub time_bound: Option<u64>,
}

/// One best-first search over the whole problem (astar, wastar, auto's time phase): builds
/// the heuristic, searches, reports (with the bounds of [`BestFirstEnd`]).
pub(crate) fn solve_best_first(
    problem: &Problem,
    term: &Termination,
    run: BestFirstRun<'_>,
) -> BestFirstEnd {
    let BestFirstRun {
        kind,
        tables,
        pairings,
        opts,
        quality,
        max_depth,
        time_upper_bound,
    } = run;
    let ended = |outcome, h_start| BestFirstEnd {
        outcome,
        h_start,
        time_bound: None,
    };
    let mut stats = Stats::default();
    let setup = match SearchSetup::new(problem, term) {
        Ok(s) => s,
        Err(status) => return ended(finish(Outcome::failed(status, stats), term), None),
    };
    let goal = PatternGoal::Config(problem.goal);
    let h = match setup.heuristic(kind, tables, goal, whole_grid(problem), pairings, term) {
        Ok(h) => h,
        Err(limit) => {
            let parts = heuristic::parts(&problem.env, &problem.start, &problem.goal);
            let status = Status::BudgetExhausted {
                limit,
                lower_bound: Some(parts).filter(|&b| b > 0),
            };
            return ended(finish(Outcome::failed(status, stats), term), Some(parts));
        }
    };
    // Under time, the whole-grid problem also gets pattern tables weighted by durations.
    let est = match setup.estimate(h, goal) {
        Estimate::Time(t) if kind == HeuristicKind::Patterns => {
            let (th, lim) = *t;
            let timed = time_tables(&setup, tables, goal, lim, term);
            Estimate::Time(Box::new((th.with_tables(timed), lim)))
        }
        est => est,
    };
    let (h_start, max_depth) = match &est {
        Estimate::Actions(h) => (
            Some(setup.h(h, setup.start)).filter(|&v| v != DEAD_END),
            max_depth,
        ),
        // A depth limit bounds actions, not time or risk.
        Estimate::Time(_) | Estimate::Risk(_) => (None, None),
    };
    // Under `--min-success` no plan costs more than the least success allows (a bound from
    // the problem's start, so only here, not in windows).
    let time_upper_bound = match (&est, problem.min_success) {
        (Estimate::Risk(risk), Some(p)) => {
            match (time_upper_bound, risk.1.bound_for(p, &problem.start)) {
                (Some(a), Some(b)) => Some(a.min(b)),
                (a, b) => a.or(b),
            }
        }
        _ => time_upper_bound,
    };
    let run = BestFirstSearch {
        moves: None,
        from: setup.start,
        success: |n: &Node| setup.is_goal(n),
        opts,
        time_upper_bound,
    };
    let s = setup.best_first(&est, run, term, &mut stats);
    BestFirstEnd {
        outcome: finish(outcome(&setup, s.end, quality, max_depth, stats), term),
        h_start,
        time_bound: s.time_bound,
    }
}

/// Pattern tables weighted by action durations under `lim` for the whole grid, where they
/// apply and fit; `None` otherwise (the time heuristic keeps its other terms).
pub(crate) fn time_tables(
    setup: &SearchSetup<'_>,
    cache: &TableCache,
    goal: PatternGoal,
    lim: Limits,
    term: &Termination,
) -> Option<HeldTables> {
    let spec = TableSpec {
        cost: TableCost::time(lim, &setup.pk),
        ..TableSpec::new(goal, whole_grid(setup.problem), TIME_PAIRINGS)
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(2));
    setup
        .pattern_tables(cache, &spec, threads, None, term)
        .ok()
        .flatten()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::moves::skip_bit;
    use crate::exact::packing::Packing;
    use crate::exact::patterns::PatternGoal;
    use crate::search::{Budget, Termination};
    use crate::{Cell, Config, Env, Limb, Profile, Rect, Robot, World};
    use std::cell::RefCell;

    /// A small cluttered world under `profile`, from one corner to the other.
    fn problem(profile: Profile) -> Problem {
        let mut world = World::empty(9, 8);
        world.obstacles = vec![
            Rect::new(Cell::new(4, 0), Cell::new(4, 2)),
            Rect::new(Cell::new(2, 5), Cell::new(3, 5)),
        ];
        Problem::new(
            Env::new(world, Robot::new(3.0)),
            profile,
            Config::default_stance(Cell::new(1, 1)),
            Config::default_stance(Cell::new(6, 5)),
        )
    }

    /// What one search did: its path, statistics, the nodes expanded in order with the
    /// feet the kernel let them skip, and every expanded node with its `g`.
    type Run = (SearchEnd<Node>, Stats, Vec<(u64, u8)>, Vec<(u64, u32)>);

    /// The search of [`SearchSetup::best_first`]'s fewest-actions branch, foot fibers on or
    /// off, at `weight`, body moves kept to `window` when given, every expansion whole
    /// unless `partial`.
    fn run(
        p: &Problem,
        fibers: bool,
        weight: f64,
        window: Option<(Cell, Cell)>,
        partial: bool,
    ) -> Run {
        let term = Termination::start(Budget::default());
        let setup = SearchSetup::new(p, &term).expect("sets up");
        assert!(
            setup.foot_fibers,
            "the profile's foot moves ignore the foot's cell"
        );
        let mut moves = MoveGen::new(p, setup.pk);
        moves.set_window(window);
        let h = Heuristic::fallback(PatternGoal::Config(p.goal));
        let order = RefCell::new(Vec::new());
        let successors = |n: &Node, skip: u8| {
            order.borrow_mut().push((n.key(), skip));
            let mut out = Vec::new();
            moves.successors_skipping(n.key(), setup.skip_bits(n) | skip, &mut out);
            out
        };
        let opts = BestFirstOptions {
            weight,
            upper_bound: None,
        };
        let mut search = BestFirst::new(
            setup.start_node(),
            successors,
            |n: &Node| setup.h(&h, n.key()),
            |n: &Node| setup.is_goal(n),
            opts,
            FootFibers::new(setup.pk, fibers),
        );
        if !partial {
            search = search.expand_fully();
        }
        let mut stats = Stats::default();
        let end = drive(&mut search, &term, &mut stats);
        let expanded = search.expanded().into_iter().map(|(n, g)| (n.key(), g));
        let expanded = expanded.collect();
        drop(search);
        (end, stats, order.into_inner(), expanded)
    }

    #[test]
    fn foot_fibers_skip_only_duplicates() {
        let window = Some((Cell::new(1, 1), Cell::new(6, 5)));
        for (profile, weight, window) in [
            (Profile::paper(), 1.0, None),
            (Profile::paper(), 2.5, None),
            (Profile::paper(), 1.0, window),
            (Profile::strict(), 1.0, None),
            (Profile::strict(), 3.0, None),
        ] {
            let p = problem(profile);
            let (end, stats, order, expanded) = run(&p, true, weight, window, false);
            let (end0, stats0, order0, expanded0) = run(&p, false, weight, window, false);
            assert!(matches!(end, SearchEnd::Found(_)));
            // The same path, the same nodes expanded in the same order at the same g...
            assert_eq!(end, end0);
            assert_eq!(expanded, expanded0);
            let keys = |o: &[(u64, u8)]| o.iter().map(|&(k, _)| k).collect::<Vec<_>>();
            assert_eq!(keys(&order), keys(&order0));
            assert!(order0.iter().all(|&(_, skip)| skip == 0));
            // ... and the same successors that were not duplicates: only duplicates were
            // left out, and many were.
            let fresh = |s: &Stats| s.generated - s.duplicates;
            assert_eq!(fresh(&stats), fresh(&stats0));
            assert_eq!(stats.expanded, stats0.expanded);
            assert!(
                stats.generated * 10 < stats0.generated * 9,
                "{stats:?} {stats0:?}"
            );
            // The body is never a fiber, and every skip follows an expansion of a node
            // that differs only in that foot.
            let pk = Packing::new(&p.env).expect("packs");
            let mut seen = std::collections::HashSet::new();
            for &(key, skip) in &order {
                assert_eq!(skip & skip_bit(Limb::Body), 0);
                for (i, foot) in Limb::FEET.into_iter().enumerate() {
                    let fiber = (i, key & !pk.foot_mask(i));
                    assert!(skip & skip_bit(foot) == 0 || seen.contains(&fiber));
                    seen.insert(fiber);
                }
            }
            // Under partial expansion (A*) a skipped successor may not be stored yet when
            // it is skipped: a member of its fiber at the same `g`, expanded again later,
            // stores it. So ties may go to another parent, but the cost, the bound and the
            // fresh successors' savings stay.
            if weight == 1.0 {
                let (end1, stats1, ..) = run(&p, true, weight, window, true);
                let (end2, stats2, ..) = run(&p, false, weight, window, true);
                let (SearchEnd::Found(a), SearchEnd::Found(b)) = (&end1, &end2) else {
                    panic!("{end1:?} {end2:?}")
                };
                let SearchEnd::Found(c) = &end else {
                    unreachable!()
                };
                assert_eq!((a.len(), b.len()), (c.len(), c.len()));
                assert!(stats1.generated * 10 < stats2.generated * 9);
                assert!(stats1.peak_visited <= stats.peak_visited);
            }
        }
    }
}
