//! Windowed exact re-planning of an incumbent plan (`auto`'s improvement step where the
//! whole-problem searches cannot finish).
//!
//! Cut the plan into windows of `k` actions (consecutive windows overlap by half). For a
//! window from state `s_a` (before action `a`) to state `s_b` (after action `b - 1`), run
//! A* from `s_a` to the full configuration `s_b`, the body kept inside the bounding box of
//! the window's body cells grown by `margin`, with pattern tables built for that box and
//! goal, and the incumbent's `b - a` as the upper bound. A shorter path replaces the
//! window: it ends on the same configuration, so the rest of the plan stays legal, and
//! every move comes from the successor generator, so the new plan is legal; it is never
//! longer than the last.

use super::best_first::{BestFirstSearch, Estimate};
use super::search_setup::SearchSetup;
use super::{Budget, Limit, Problem, Stats, Step, Termination};
use crate::exact::heuristic::Heuristic;
use crate::exact::moves::MoveGen;
use crate::exact::packing::Node;
use crate::exact::patterns::{PatternGoal, TableSpec};
use crate::exact::TableCache;
use crate::search::{BestFirstOptions, SearchEnd};
use crate::{Cell, Config};

/// Settings of one improvement sweep.
#[derive(Clone, Copy, Debug)]
pub struct WindowSettings {
    /// Actions per window.
    pub k: usize,
    /// Cells by which a window's body box grows.
    pub margin: i32,
    /// Most expansions of one window's search.
    pub max_expansions: u64,
}

/// Counters of a sweep.
#[derive(Clone, Debug, Default)]
pub(crate) struct SweepStats {
    /// Windows searched.
    pub windows: usize,
    /// Windows that found a shorter path.
    pub improved: usize,
    /// Windows whose search stopped at its expansion cap (a larger cap may still find a
    /// shorter path there).
    pub capped: usize,
    /// What the windows' searches did, over all windows.
    pub stats: Stats,
}

/// One sweep over the plan; returns the (possibly) shorter plan.
#[allow(clippy::too_many_arguments)]
pub(crate) fn improve_sweep(
    problem: &Problem,
    setup: &SearchSetup<'_>,
    moves: &mut MoveGen<'_>,
    cache: &TableCache,
    plan: &[Step],
    ws: WindowSettings,
    term: &Termination,
) -> (Vec<Step>, SweepStats) {
    let mut plan = plan.to_vec();
    let mut st = SweepStats::default();
    let pk = setup.pk;
    let (w, h) = (problem.env.world().width, problem.env.world().height);
    let mut a = 0usize;
    while a + 1 < plan.len() {
        if term.exceeded(0, 0).is_some() {
            break;
        }
        let b = (a + ws.k).min(plan.len());
        let before = |i: usize, plan: &[Step]| -> Config {
            if i == 0 {
                problem.start
            } else {
                plan[i - 1].state
            }
        };
        let (sa, sb) = (before(a, &plan), plan[b - 1].state);
        let (mut lo, mut hi) = (sa.body, sa.body);
        for s in &plan[a..b] {
            lo = Cell::new(lo.x.min(s.state.body.x), lo.y.min(s.state.body.y));
            hi = Cell::new(hi.x.max(s.state.body.x), hi.y.max(s.state.body.y));
        }
        let lo = Cell::new((lo.x - ws.margin).max(0), (lo.y - ws.margin).max(0));
        let hi = Cell::new((hi.x + ws.margin).min(w - 1), (hi.y + ws.margin).min(h - 1));
        let (Some(ka), Some(kb)) = (pk.encode(&sa), pk.encode(&sb)) else {
            a += ws.k.div_ceil(2);
            continue;
        };
        // The window's tables count in the solve's memory ledger while they live.
        let goal = PatternGoal::Config(sb);
        let spec = TableSpec::new(goal, (lo, hi), &[0, 1]);
        let mut tables = Heuristic::fallback(goal);
        if let Ok(Some(t)) = setup.pattern_tables(cache, &spec, 1, None, term) {
            tables.add(t);
        }
        moves.set_window(Some((lo, hi)));
        // The solve's clock, cancel flag and ledger; its own expansion cap.
        let inner = term.narrowed(Budget {
            max_expansions: Some(ws.max_expansions),
            ..*term.budget()
        });
        // A window is shorter by its count of actions: the estimate is the action
        // heuristic whatever the problem's objective.
        let run = BestFirstSearch {
            moves: Some(&*moves),
            from: ka,
            success: |n: &Node| n.key() == kb,
            opts: BestFirstOptions {
                weight: 1.0,
                upper_bound: Some((b - a) as u32),
            },
            time_upper_bound: None,
        };
        let mut s = Stats::default();
        let end = setup
            .best_first(&Estimate::Actions(tables), run, &inner, &mut s)
            .end;
        st.windows += 1;
        st.stats.absorb(&s);
        match end {
            SearchEnd::Found(path) => {
                let steps = setup.steps(&path);
                if steps.len() < b - a {
                    st.improved += 1;
                    plan.splice(a..b, steps);
                }
            }
            SearchEnd::Stopped {
                limit: Limit::Expansions,
                ..
            } => st.capped += 1,
            _ => {}
        }
        moves.set_window(None);
        a += ws.k.div_ceil(2);
    }
    (plan, st)
}
