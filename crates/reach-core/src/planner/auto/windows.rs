//! Step 4 of `auto`: windowed exact re-planning of the incumbent while time remains.

use super::proof::Anytime;
use super::Auto;
use crate::exact::heuristic::Heuristic;
use crate::exact::moves::MoveGen;
use crate::exact::packing::Node;
use crate::exact::patterns::PatternGoal;
use crate::planner::action_elimination::eliminate_actions;
use crate::planner::best_first::{BestFirstSearch, Estimate};
use crate::planner::search_setup::SearchSetup;
use crate::planner::window_improve::{improve_sweep, WindowSettings};
use crate::planner::{Limit, Problem, Stats, Termination};
use crate::search::{BestFirstOptions, SearchEnd, DEAD_END};

impl Auto {
    /// Step 4, after the restarts stopped with `stopped` (or none): re-plans every window
    /// of the incumbent, doubling the windows while a sweep finds nothing shorter.
    pub(super) fn windows(
        &self,
        problem: &Problem,
        setup: &SearchSetup<'_>,
        term: &Termination,
        stats: &mut Stats,
        any: &mut Anytime<'_>,
        stopped: Option<Limit>,
    ) -> Option<Limit> {
        let pk = setup.pk;
        if any.proved() {
            return None;
        }
        // 4. Windowed exact re-planning of the incumbent while time remains.
        let Some(mut plan) = any.best.clone() else {
            return stopped.or_else(|| term.exceeded(0, 0));
        };
        // The windows' own generator (its window moves), built within the budget: at reach 7
        // under strict its tables take some 0.3 s, which an unbudgeted build spent after a
        // 0.2 s budget had run out.
        if let Some(limit) = term.exceeded(0, 0) {
            return Some(limit);
        }
        let mut wm = match MoveGen::budgeted(problem, pk, term) {
            Ok(wm) => wm,
            Err(limit) => return Some(limit),
        };
        let mut k = self.windows.k;
        let mut cap = self.windows.max_expansions;
        // Whether a window of the sweeps since the last reset stopped at its cap.
        let mut capped = false;
        loop {
            if let Some(limit) = term.exceeded(0, 0) {
                return Some(limit);
            }
            let settings = WindowSettings {
                k,
                max_expansions: cap,
                ..self.windows
            };
            let (next, st) =
                improve_sweep(problem, setup, &mut wm, &self.tables, &plan, settings, term);
            stats.absorb(&st.stats);
            capped |= st.capped > 0;
            let better = next.len() < plan.len();
            plan = eliminate_actions(problem, &next);
            any.offer(plan.clone(), term, &format!("windows of {k} actions"));
            if any.proved() {
                return None;
            }
            if !better {
                if k < plan.len() {
                    k *= 2;
                } else if capped {
                    // Every window, up to the whole plan, searched without a shorter path,
                    // but some only up to their cap: again, with four times the cap.
                    (k, cap, capped) = (self.windows.k, cap.saturating_mul(4), false);
                } else {
                    // Every window searched to the end: what time is left goes to raising
                    // the bound (a memory stop of the restarts left no time for that).
                    return match stopped {
                        Some(limit) => Some(limit),
                        None => self.raise_bound(problem, setup, term, stats, any),
                    };
                }
            }
        }
    }

    /// A* on the whole problem, bounded by the incumbent, with the per-part bound (the
    /// windows' end when no tables fit): an open list that empties proves the incumbent
    /// optimal; stopped, its largest expanded `f` is a lower bound.
    fn raise_bound(
        &self,
        problem: &Problem,
        setup: &SearchSetup<'_>,
        term: &Termination,
        stats: &mut Stats,
        any: &mut Anytime<'_>,
    ) -> Option<Limit> {
        let tables = Heuristic::fallback(PatternGoal::Config(problem.goal));
        let bound = any.best.as_ref().map(|b| b.len() as u32);
        let run = BestFirstSearch {
            moves: None,
            from: setup.start,
            success: |n: &Node| setup.is_goal(n),
            opts: BestFirstOptions {
                weight: 1.0,
                upper_bound: bound,
            },
            time_upper_bound: None,
        };
        let before = stats.expanded;
        let mut s = Stats {
            expanded: before,
            ..Stats::default()
        };
        let searched = setup.best_first(&Estimate::Actions(&tables), run, term, &mut s);
        s.expanded -= before;
        stats.absorb(&s);
        match searched.end {
            SearchEnd::Found(path) => {
                // Admissible at weight 1: shorter than the incumbent and optimal.
                let steps = setup.steps(&path);
                any.raise(steps.len() as u32, term, "A*: plan found");
                any.offer(steps, term, "A* after the windows");
                None
            }
            SearchEnd::Exhausted { .. } => {
                if let Some(u) = bound.filter(|_| searched.proves_bound) {
                    any.raise(u, term, "A*: nothing shorter");
                }
                None
            }
            SearchEnd::Stopped { limit, lower_bound } => {
                if let Some(l) = lower_bound.filter(|&l| l != DEAD_END) {
                    any.raise(l, term, "A*: f frontier");
                }
                Some(limit)
            }
        }
    }
}
