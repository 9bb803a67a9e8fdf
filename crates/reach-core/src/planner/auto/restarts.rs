//! Steps 2 and 3 of `auto`: the pattern tables and the restarting weighted A*.

use super::proof::{div_ceil_weight, Anytime};
use super::{Auto, AUTO_PAIRINGS, STAGED_EXPANSIONS};
use crate::exact::heuristic::Heuristic;
use crate::exact::packing::Node;
use crate::exact::patterns::{PatternGoal, TableSpec};
use crate::exact::HeldTables;
use crate::planner::action_elimination::eliminate_actions;
use crate::planner::best_first::{BestFirstSearch, Estimate};
use crate::planner::search_setup::{whole_grid, SearchSetup};
use crate::planner::{Budget, Limit, Problem, Stats, Termination};
use crate::search::{BestFirstOptions, SearchEnd, DEAD_END};
use std::ops::ControlFlow;

impl Auto {
    /// Steps 2 and 3: `Break` with the solve's end (the limit that stopped it before a
    /// proof, if any), or `Continue` to the windows with the limit that stopped the last
    /// search (a memory stop leaves time for them).
    pub(super) fn restarts(
        &self,
        problem: &Problem,
        setup: &SearchSetup<'_>,
        term: &Termination,
        stats: &mut Stats,
        any: &mut Anytime<'_>,
    ) -> ControlFlow<Option<Limit>, Option<Limit>> {
        let memory_mb = term.budget().max_memory_mb.unwrap_or(u64::MAX);
        let table_bytes = self.max_table_mb.min(memory_mb / 4) << 20;
        let goal = PatternGoal::Config(problem.goal);
        let window = whole_grid(problem);
        // `Ok(None)` where no table fits (the per-part bound instead) or where the first
        // build did not finish in its share of the time; `Err` when the solve's own budget
        // or the cancel flag stopped it: the solve ends there.
        let build = |pairings: &[usize], first: bool| -> Result<Option<HeldTables>, Limit> {
            let spec = TableSpec::new(goal, window, pairings);
            // The first build only: the second, which proofs under `paper` at 1 s need,
            // keeps the whole budget (a share there cost 6 of 18 proofs on 30 maps).
            let share = if first {
                build_share(term)
            } else {
                term.clone()
            };
            match setup.pattern_tables(&self.tables, &spec, self.threads, Some(table_bytes), &share)
            {
                Err(Limit::Expansions) => Ok(None),
                Err(Limit::Seconds) if term.exceeded(0, 0).is_none() => Ok(None),
                r => r,
            }
        };
        let mut rest = AUTO_PAIRINGS[1..].to_vec();
        let mut tables = Heuristic::fallback(goal);
        match build(&AUTO_PAIRINGS[..1], true) {
            Ok(Some(t)) => tables.add(t),
            Ok(None) => {}
            Err(limit) => return ControlFlow::Break(Some(limit)),
        }
        let h0 = setup.h(&tables, setup.start);
        if h0 == DEAD_END {
            // Complete admissible tables prove that no plan exists.
            any.best = None;
            any.lb = DEAD_END;
            return ControlFlow::Break(None);
        }
        any.raise(h0, term, "pattern tables: h(start)");
        // 3. Restarting weighted A*. Without tables the per-part bound leads the
        // whole-problem searches nowhere in useful time: go to the windows.
        let mut k = if !tables.has_tables() && any.best.is_some() {
            self.weights.len()
        } else {
            0
        };
        let mut stopped = None;
        let mut force_full = false;
        while k < self.weights.len() {
            let wt = self.weights[k];
            k += 1;
            if !rest.is_empty() && (wt < self.full_below || force_full) && tables.has_tables() {
                match build(&rest, false) {
                    Ok(Some(more)) => {
                        tables.add(more);
                        let h1 = setup.h(&tables, setup.start);
                        if h1 != DEAD_END {
                            any.raise(h1, term, "both pairings: h(start)");
                        }
                    }
                    Ok(None) => {}
                    Err(limit) => return ControlFlow::Break(Some(limit)),
                }
                rest.clear();
            }
            if any.proved() {
                return ControlFlow::Break(None);
            }
            if let Some(limit) = term.exceeded(stats.expanded, 0) {
                return ControlFlow::Break(Some(limit));
            }
            let bound = any.best.as_ref().map(|b| b.len() as u32);
            // The search counts on from the solve's expansions, so the budget's cap holds.
            let before = stats.expanded;
            let mut s = Stats {
                expanded: before,
                ..Stats::default()
            };
            // On the first pairing alone, a weighted search that fails to find a plan can
            // expand far more than the same search on both (empty10: 53,000 against 6,000
            // to exhaust under the incumbent): cap it, and build the other pairing first.
            let staged_cap = (!rest.is_empty() && tables.has_tables())
                .then(|| stats.expanded + STAGED_EXPANSIONS)
                .filter(|&c| term.budget().max_expansions.is_none_or(|m| c < m));
            let capped;
            let run_term = match staged_cap {
                Some(c) => {
                    capped = term.narrowed(Budget {
                        max_expansions: Some(c),
                        ..*term.budget()
                    });
                    &capped
                }
                None => term,
            };
            // The action phases count actions (under the time objective they plan the
            // action problem), so the estimate is the action heuristic, borrowed: tables
            // are added to it between searches.
            let run = BestFirstSearch {
                moves: None,
                from: setup.start,
                success: |n: &Node| setup.is_goal(n),
                opts: BestFirstOptions {
                    weight: wt,
                    upper_bound: bound,
                },
                time_upper_bound: None,
            };
            let searched = setup.best_first(&Estimate::Actions(&tables), run, run_term, &mut s);
            let end = searched.end;
            s.expanded -= before;
            stats.absorb(&s);
            match end {
                SearchEnd::Found(path) => {
                    let steps = setup.steps(&path);
                    let l = steps.len() as u32;
                    any.raise(div_ceil_weight(l, wt), term, "weighted A*: plan found");
                    let steps = eliminate_actions(problem, &steps);
                    any.offer(steps, term, &format!("weighted A* (w {wt})"));
                }
                SearchEnd::Exhausted { .. } => match bound {
                    // No expanded node was reached more cheaply later: at any weight the
                    // open list emptied under the incumbent proves it optimal (on
                    // rand-7101 this saves A* re-expanding the same 79,035 nodes).
                    Some(u) if searched.proves_bound => {
                        any.raise(u, term, "weighted A*: nothing shorter, proved");
                        return ControlFlow::Break(None);
                    }
                    // An expanded node was reached more cheaply (never at weight 1 with the
                    // consistent tables; then nothing is claimed): `ceil(U / w)` holds.
                    Some(u) => {
                        if wt > 1.0 {
                            any.raise(div_ceil_weight(u, wt), term, "weighted A*: nothing shorter");
                            // The weights in between would cost nearly as much as A* and
                            // prove less, so go to 1.
                            k = self.weights.len() - 1;
                        }
                    }
                    None => {
                        // No plan at all, and the heuristic is admissible: infeasible.
                        any.lb = DEAD_END;
                        return ControlFlow::Break(None);
                    }
                },
                SearchEnd::Stopped {
                    limit: Limit::Expansions,
                    ..
                } if staged_cap.is_some() => {
                    // Build the other pairing before the next weight (going straight to A*
                    // instead costs dearly under `strict`, where A* rarely finishes).
                    force_full = true;
                }
                SearchEnd::Stopped { limit, lower_bound } => {
                    if wt <= 1.0 {
                        if let Some(l) = lower_bound.filter(|&l| l != DEAD_END) {
                            any.raise(l, term, "A*: f frontier");
                        }
                    }
                    // A memory stop of one search leaves time for the windows.
                    if limit != Limit::Memory {
                        return ControlFlow::Break(Some(limit));
                    }
                    stopped = Some(limit);
                    break;
                }
            }
        }
        ControlFlow::Continue(stopped)
    }
}

/// The budget of the first table build: two thirds of the time left, so that a build too slow
/// for the budget (reach 7 on a 40x40 map with every cell graspable: 21 to 46 s on a loaded
/// machine) leaves the rest to the windows instead of ending the solve with the first plan.
fn build_share(term: &Termination) -> Termination {
    share_of(term, BUILD_SHARE)
}

/// `term` narrowed to `share` of the seconds left (unchanged without a time limit).
pub(super) fn share_of(term: &Termination, share: f64) -> Termination {
    let Some(total) = term.budget().max_seconds else {
        return term.clone();
    };
    let now = term.elapsed();
    term.narrowed(Budget {
        max_seconds: Some(now + (total - now).max(0.0) * share),
        ..*term.budget()
    })
}

/// The share of the time left that the first table build may take.
const BUILD_SHARE: f64 = 2.0 / 3.0;
