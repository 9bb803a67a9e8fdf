//! `greedy-recover`: the paper's greedy gait, with stuck recovery by bounded exact search
//! and (by default) tailored subgoal stances.
//!
//! The gait, the body path and the line-of-sight subgoals are the paper's ([`Greedy`]'s).
//! Two things differ:
//!
//! - **Stuck recovery** (the paper's to-do). When a gait cycle changes nothing, or the gait
//!   comes back to a configuration it ended a cycle on before (it would loop), a
//!   breadth-first search over configurations starts from where the gait stopped. It uses
//!   the exact planners' successor generator ([`MoveGen`](crate::exact::moves::MoveGen)),
//!   so every move obeys the problem's profile, strict motion rules included. It stops at
//!   the nearest configuration that either completes the subproblem or *makes progress*:
//!   the body strictly nearer (L1) the subgoal's body than at any stuck point of this
//!   subproblem so far, or, with the body there, the feet strictly nearer (summed L1) their
//!   subgoal cells. The gait then resumes from there. Progress is strict, so a subproblem
//!   recovers only finitely often. Each search starts capped at
//!   [`recovery_expansions`](GreedyRecover::recovery_expansions) expansions; one that hits
//!   its cap resumes with four times the cap, up to
//!   [`RECOVERY_ESCALATION`] times the first (under `strict` a body move needs the feet
//!   arranged first, so the nearest progress can lie beyond the first cap: cluttered with
//!   the paper's subgoals needs more than the first cap in its fourth subproblem). Toward
//!   the goal (a whole configuration) with the body on its cell, the search past the first
//!   cap is A* with the per-part bound toward it. When the search
//!   exhausts its reachable configurations, or the last cap finds nothing, the planner
//!   reports `stuck` with its partial plan.
//! - **Subgoal stances** ([`SubgoalStance`]): `tailored` unless the scenario says otherwise
//!   (measured best, `docs/bench.md`).
//!
//! [`Greedy`]: super::Greedy

use super::best_first::{BestFirstSearch, Estimate};
use super::follow_guide::follow_guide;
use super::gait::{prepare, run_gait, Cycles, GaitEnd, GaitTarget, HindDistance};
use super::outcome::finish;
use super::search_setup::SearchSetup;
use super::{Budget, Limit, Outcome, Planner, Problem, Stats, Status, Step, Termination};
use crate::exact::heuristic::Heuristic;
use crate::exact::packing::Node;
use crate::guide::{GivenGuide, SubgoalKind, SubgoalStance};
use crate::search::bfs::Bfs;
use crate::search::{drive, BestFirstOptions, SearchEnd};
use crate::Config;

/// Expansions one recovery search may use unless set otherwise.
pub const DEFAULT_RECOVERY_EXPANSIONS: u64 = 2000;
/// How many times the first cap a stuck recovery may grow to (by fourfold steps).
pub const RECOVERY_ESCALATION: u64 = 64;
/// Memory (MiB) one recovery search may hold when the budget sets no limit.
pub const RECOVERY_MEMORY_MB: u64 = 256;

/// The greedy planner with stuck recovery and tailored subgoal stances.
#[derive(Clone, Debug)]
pub struct GreedyRecover {
    /// Cells by which obstacles and the border are grown for the body path.
    pub inflate: u32,
    /// Which feet intermediate subgoals fix.
    pub stance: SubgoalStance,
    /// How the hind-foot rule measures distance.
    pub hind: HindDistance,
    /// A body path or subgoals to follow instead of the planned ones.
    pub guide: GivenGuide,
    /// Most expansions of one recovery search (also bounded by the solve's budget).
    pub recovery_expansions: u64,
}

impl Default for GreedyRecover {
    fn default() -> Self {
        Self {
            inflate: 2,
            stance: SubgoalStance::Tailored,
            hind: HindDistance::Cells,
            guide: GivenGuide::default(),
            recovery_expansions: DEFAULT_RECOVERY_EXPANSIONS,
        }
    }
}

/// The progress measure of a subproblem, compared lexicographically: body distance to the
/// target's body, then (for a whole configuration) the feet's summed distance.
fn potential(target: &GaitTarget, c: &Config) -> (i64, i64) {
    let goal = &target.goal;
    let body = c.body.l1(goal.body);
    let feet = match target.kind {
        SubgoalKind::Body => 0,
        SubgoalKind::Configuration => (0..4).map(|i| c.feet[i].l1(goal.feet[i])).sum(),
    };
    (body, feet)
}

/// How one recovery search ended.
enum Recovery {
    /// The moves to a configuration that completes the subproblem or makes progress.
    Found(Vec<Step>),
    /// No configuration within reach completes the subproblem or makes progress.
    Failed,
    /// The solve's budget ran out.
    OutOfBudget(Limit),
}

impl GreedyRecover {
    /// Searches from `from` for the nearest configuration that completes the subproblem or
    /// has a potential below `best`.
    ///
    /// Breadth-first, capped at [`recovery_expansions`](Self::recovery_expansions)
    /// expansions; while it finds nothing it resumes with four times the cap, up to
    /// [`RECOVERY_ESCALATION`] times the first. A resumed search expands exactly what a
    /// fresh one with the larger cap would, without expanding the first nodes again.
    ///
    /// Toward a whole configuration (the goal) with the body on its cell already, the search
    /// past the first cap is A* with the per-part bound toward it instead, within the same
    /// total cap. There only the feet are left, the nearest progress can lie several moves
    /// away, and breadth-first expands every configuration within that depth: under the
    /// Stanford group's Mars load (38.6 N, 30 N booms) a top foot can lift only once the
    /// lower feet pull up, and the last recovery of rand-16001 took 97,572 expansions
    /// breadth-first for 5 moves, 132 by A* past the first cap. With the body still away,
    /// progress is a body nearer, which the bound toward the whole goal does not lead to
    /// (the last recovery of rand-7305 of `strict`: 9,258 expansions with A* past the cap,
    /// 2,146 breadth-first).
    fn recover(
        &self,
        setup: &SearchSetup<'_>,
        from: &Config,
        target: &GaitTarget,
        best: (i64, i64),
        stats: &mut Stats,
        term: &Termination,
    ) -> Recovery {
        let Some(start) = setup.pk.encode(from) else {
            return Recovery::Failed;
        };
        let outer = term.budget();
        let pk = setup.pk;
        let success = |n: &Node| {
            let c = pk.decode(n.key());
            target.done(&c) || potential(target, &c) < best
        };
        let base = stats.expanded;
        let mut own = Stats::default();
        let mut cap = self.recovery_expansions.max(1);
        let max_cap = cap.saturating_mul(RECOVERY_ESCALATION);
        // The solve's clock, cancel flag and memory ledger, with the recovery's own caps
        // (`cap` expansions in all, or fewer when the solve's own cap comes first); whether
        // an expansion stop is the recovery's own.
        let narrow = |cap: u64, own: &Stats| {
            let remaining = outer
                .max_expansions
                .map_or(u64::MAX, |m| m.saturating_sub(base + own.expanded));
            let limit = cap.min(own.expanded.saturating_add(remaining));
            let sub = term.narrowed(Budget {
                max_expansions: Some(limit),
                max_seconds: outer.max_seconds,
                max_memory_mb: Some(outer.max_memory_mb.unwrap_or(RECOVERY_MEMORY_MB)),
            });
            (sub, limit == cap)
        };
        let own_cap = |end: &SearchEnd<Node>, ours: bool, own: &Stats| {
            matches!(
                end,
                SearchEnd::Stopped {
                    limit: Limit::Expansions,
                    ..
                }
            ) && ours
                && outer.max_expansions.is_none_or(|m| base + own.expanded < m)
        };
        // A part's second move in a row is skipped only where that loses nothing (as in
        // the exact planners: not the body's under motion rules), and so are a foot's moves
        // that a node of its fiber generated no deeper (foot fibers: the same plans, under
        // the Mars load 60% fewer successors generated).
        let mut search = Bfs::with_keys(
            Node::new(start, None),
            |n: &Node, fibers: u8| setup.successors_skipping(n, fibers),
            &success,
            setup.recovery_keys(),
        );
        let (end, capped) = loop {
            let (sub, ours) = narrow(cap, &own);
            let end = drive(&mut search, &sub, &mut own);
            let capped = own_cap(&end, ours, &own);
            if !capped || cap >= max_cap {
                break (end, capped);
            }
            if target.kind == SubgoalKind::Configuration && from.body == target.goal.body {
                let (sub, ours) = narrow(max_cap, &own);
                let run = BestFirstSearch {
                    moves: None,
                    from: start,
                    success: &success,
                    opts: BestFirstOptions::default(),
                    time_upper_bound: None,
                };
                let h = Estimate::Actions(Heuristic::Parts(target.goal));
                let end = setup.best_first(&h, run, &sub, &mut own).end;
                let capped = own_cap(&end, ours, &own);
                break (end, capped);
            }
            cap = cap.saturating_mul(4).min(max_cap);
        };
        stats.absorb(&own);
        match end {
            SearchEnd::Found(path) => Recovery::Found(setup.steps(&path)),
            SearchEnd::Exhausted { .. } => Recovery::Failed,
            // The recovery's own expansion cap at its largest: as far as it may go.
            SearchEnd::Stopped { .. } if capped => Recovery::Failed,
            // The recovery's own memory cap: as far as it can go.
            SearchEnd::Stopped {
                limit: Limit::Memory,
                ..
            } if outer.max_memory_mb.is_none() => Recovery::Failed,
            // Anything else (or the solve's own cap) is the solve's budget running out.
            SearchEnd::Stopped { limit, .. } => Recovery::OutOfBudget(limit),
        }
    }

    /// Solves one subproblem from `cur`, recovering when stuck. `None` on success, else the
    /// status that ends the plan.
    #[allow(clippy::too_many_arguments)]
    fn subproblem(
        &self,
        problem: &Problem,
        setup: Option<&SearchSetup<'_>>,
        k: usize,
        target: &GaitTarget,
        cur: &mut Config,
        steps: &mut Vec<Step>,
        stats: &mut Stats,
        term: &Termination,
    ) -> Option<Status> {
        let mut best = (i64::MAX, i64::MAX);
        loop {
            // Stuck also when the gait comes back to where a cycle ended before: it would
            // loop.
            let end = run_gait(
                problem,
                cur,
                target,
                self.hind,
                Cycles::Repeated,
                steps,
                stats,
                term,
            );
            match end {
                GaitEnd::Reached => return None,
                GaitEnd::OutOfBudget(limit) => {
                    return Some(Status::BudgetExhausted {
                        limit,
                        lower_bound: None,
                    })
                }
                GaitEnd::Stuck => {}
            }
            let stuck = Status::Stuck {
                subproblem: k,
                state: *cur,
            };
            let Some(setup) = setup else {
                return Some(stuck);
            };
            best = best.min(potential(target, cur));
            stats.recoveries += 1;
            let found = self.recover(setup, cur, target, best, stats, term);
            match found {
                Recovery::Found(moves) => {
                    if let Some(last) = moves.last() {
                        *cur = last.state;
                    }
                    steps.extend(moves);
                    best = best.min(potential(target, cur));
                    if target.done(cur) {
                        return None;
                    }
                }
                Recovery::Failed => return Some(stuck),
                Recovery::OutOfBudget(limit) => {
                    return Some(Status::BudgetExhausted {
                        limit,
                        lower_bound: None,
                    })
                }
            }
        }
    }
}

impl Planner for GreedyRecover {
    fn name(&self) -> &'static str {
        "greedy-recover"
    }

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        let guide = match prepare(problem, self.inflate, &self.guide, self.stance, term) {
            Ok(g) => g,
            Err(status) => return finish(Outcome::failed(status, Stats::default()), term),
        };
        // Without a packing (a world too large for 61 bits), or when the budget has no room
        // for the move tables, there is no recovery.
        let setup = SearchSetup::new(problem, term);
        // A budget that left no room for recovery is what stops a stuck gait then.
        let no_room = match &setup {
            Err(s @ Status::BudgetExhausted { .. }) => Some(s.clone()),
            _ => None,
        };
        let setup = setup.ok();
        follow_guide(guide, problem.start, term, |leg, cur, steps, stats| {
            let target = GaitTarget {
                goal: *leg.goal,
                kind: leg.kind,
            };
            let end = self.subproblem(
                problem,
                setup.as_ref(),
                leg.k,
                &target,
                cur,
                steps,
                stats,
                term,
            );
            end.map(|s| match (s, &no_room) {
                (Status::Stuck { .. }, Some(budget)) => budget.clone(),
                (s, _) => s,
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::exact::packing::{FootFibers, Node};
    use crate::planner::search_setup::SearchSetup;
    use crate::planner::Termination;
    use crate::search::bfs::Bfs;
    use crate::search::{drive, Budget, SearchEnd, Stats};
    use crate::{Cell, Config, Env, Problem, Profile, Rect, Robot, World};

    /// Breadth first from one corner of a small cluttered world to the other under
    /// `profile`, as a recovery searches, with foot fibers or without.
    fn run(profile: Profile, fibers: bool) -> (SearchEnd<Node>, Stats) {
        let mut world = World::empty(8, 7);
        world.obstacles = vec![Rect::new(Cell::new(4, 0), Cell::new(4, 2))];
        let p = Problem::new(
            Env::new(world, Robot::new(3.0)),
            profile,
            Config::default_stance(Cell::new(1, 1)),
            Config::default_stance(Cell::new(5, 4)),
        );
        let term = Termination::start(Budget::default());
        let s = SearchSetup::new(&p, &term).expect("sets up");
        assert!(s.recovery_keys().fibers_on());
        let mut search = Bfs::with_keys(
            s.start_node(),
            |n: &Node, skip: u8| s.successors_skipping(n, skip),
            |n: &Node| s.is_goal(n),
            FootFibers::new(s.pk, fibers),
        );
        let mut stats = Stats::default();
        let end = drive(&mut search, &term, &mut stats);
        (end, stats)
    }

    #[test]
    fn recoveries_leave_out_only_duplicate_foot_moves() {
        for profile in [Profile::paper as fn() -> Profile, Profile::strict] {
            let (end, with) = run(profile(), true);
            let (end0, without) = run(profile(), false);
            assert!(matches!(end, SearchEnd::Found(_)));
            // The same path, the same nodes expanded and the same fresh successors: only
            // duplicates were left out, and many were.
            assert_eq!(end, end0);
            assert_eq!(with.expanded, without.expanded);
            let fresh = |s: &Stats| s.generated - s.duplicates;
            assert_eq!(fresh(&with), fresh(&without));
            assert!(
                with.generated * 10 < without.generated * 9,
                "{with:?} {without:?}"
            );
        }
    }
}
