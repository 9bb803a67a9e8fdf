//! Step 4 of `auto`: windowed exact re-planning of the incumbent while time remains.

use super::proof::Anytime;
use super::Auto;
use crate::exact::moves::MoveGen;
use crate::planner::action_elimination::eliminate_actions;
use crate::planner::search_setup::SearchSetup;
use crate::planner::window_improve::{improve_sweep, WindowSettings};
use crate::planner::{Limit, Problem, Stats, Termination};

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
        let mut wm = MoveGen::new(problem, pk);
        let mut k = self.windows.k;
        loop {
            if let Some(limit) = term.exceeded(0, 0) {
                return Some(limit);
            }
            let settings = WindowSettings { k, ..self.windows };
            let (next, st) =
                improve_sweep(problem, setup, &mut wm, &self.tables, &plan, settings, term);
            stats.absorb(&st.stats);
            let better = next.len() < plan.len();
            plan = eliminate_actions(problem, &next);
            any.offer(plan.clone(), term, &format!("windows of {k} actions"));
            if any.proved() {
                return None;
            }
            if !better {
                if k >= plan.len() {
                    // Every window, up to the whole plan, searched without a shorter path.
                    return stopped.or_else(|| term.exceeded(0, 0));
                }
                k *= 2;
            }
        }
    }
}
