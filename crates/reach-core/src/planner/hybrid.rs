//! `hybrid`: the paper's body path and line-of-sight subgoals, each segment solved by A*.

use super::best_first::BestFirstSearch;
use super::follow_guide::follow_guide;
use super::outcome::finish;
use super::search_setup::{defaults, whole_grid, SearchSetup};
use super::{Outcome, Planner, Problem, Stats, Status, Termination};
use crate::exact::packing::Node;
use crate::exact::patterns::{PatternGoal, ALL_PAIRINGS};
use crate::exact::{HeuristicKind, TableCache};
use crate::guide::{plan_guide, GivenGuide, SubgoalKind, SubgoalStance};
use crate::search::{BestFirstOptions, SearchEnd};
use crate::Cell;

/// The greedy planner's A* body path and line-of-sight subgoals, with each segment solved
/// by exact search (A*, pattern tables toward the segment's goal) instead of the fixed
/// gait. An intermediate segment ends on any legal stance with the body on the subgoal
/// cell (on the whole configuration for a subgoal the scenario gives with its feet); the
/// last one on the full goal configuration.
///
/// Each segment's search keeps the body inside a window: the box around the segment's two
/// body cells grown by `margin` cells (clipped to the grid). A segment's plan is the
/// fewest actions among plans that keep the body in that window; the whole plan has no
/// bound (the split itself is a heuristic), so it is reported as feasible. When no plan
/// keeps the body in the window, the segment is searched again over the whole grid; only
/// when that fails too is the plan `Stuck` there.
///
/// With the objective [`Objective::Time`](crate::Objective::Time) each segment's A* minimises execution time
/// instead (costs and heuristic of `exact/time.rs`); the whole plan is feasible, as
/// with actions.
#[derive(Clone, Debug)]
pub struct Hybrid {
    /// Cells by which obstacles and the border grow for the body path (paper: 2).
    pub inflate: u32,
    /// A body path or subgoals to follow instead of the planned ones.
    pub guide: GivenGuide,
    /// Cells by which a segment's window extends beyond its two body cells.
    pub margin: i32,
    /// The heuristic of the segment searches.
    pub heuristic: HeuristicKind,
    /// Pattern tables of all three pairings of the feet per segment (default), rather than
    /// only the one splitting them into front and hind pairs.
    pub all_pairings: bool,
    /// Where the pattern shapes come from (and stay for later segments and solves).
    pub tables: TableCache,
}

impl Default for Hybrid {
    fn default() -> Self {
        Self {
            inflate: 2,
            guide: GivenGuide::default(),
            margin: 1,
            heuristic: HeuristicKind::Patterns,
            all_pairings: true,
            tables: TableCache::default(),
        }
    }
}

impl Planner for Hybrid {
    fn name(&self) -> &'static str {
        "hybrid"
    }

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        let term = defaults(term);
        let stats = Stats::default();
        let mut setup = match SearchSetup::new(problem, &term) {
            Ok(s) => s,
            Err(status) => return finish(Outcome::failed(status, stats), &term),
        };
        // Intermediate subgoals ask for the body cell only, unless given with their feet.
        let guide = match plan_guide(
            problem,
            self.inflate,
            &self.guide,
            SubgoalStance::BodyOnly,
            &term,
        ) {
            Ok(g) => g,
            Err(e) => return finish(Outcome::failed(e.into(), stats), &term),
        };
        let start = setup.start;
        follow_guide(guide, start, &term, |leg, cur, steps, stats| {
            let (sg, kind) = (leg.goal, leg.kind);
            let here = setup.body(*cur);
            if kind.reached(&setup.pk.decode(*cur), sg) {
                return None;
            }
            let goal = match kind {
                SubgoalKind::Configuration => PatternGoal::Config(*sg),
                SubgoalKind::Body => PatternGoal::Body(sg.body),
            };
            // All three pairings by default; with `all_pairings: false` only the one that
            // splits the feet into front and hind pairs along the segment (a third of the
            // tables' cost, but on cluttered 350 times the expansions: slower overall).
            let d = (sg.body.x - here.x, sg.body.y - here.y);
            let one = [if d.1.abs() >= d.0.abs() { 0 } else { 1 }];
            let pairings = if self.all_pairings {
                ALL_PAIRINGS
            } else {
                &one[..]
            };
            // The segment's window first; if no plan keeps the body in it, the whole grid.
            let small = self.window(problem, here, sg.body);
            let whole = whole_grid(problem);
            let windows = if small == whole {
                vec![small]
            } else {
                vec![small, whole]
            };
            let mut end = SearchEnd::Exhausted { complete: false };
            for window in windows {
                setup.moves.set_window(Some(window));
                let seg = Segment {
                    cur: *cur,
                    goal,
                    window,
                    pairings,
                };
                end = match self.segment(&setup, seg, &term, stats) {
                    Ok(end) => end,
                    Err(limit) => SearchEnd::Stopped {
                        limit,
                        lower_bound: None,
                    },
                };
                if !matches!(end, SearchEnd::Exhausted { .. }) {
                    break;
                }
            }
            match end {
                SearchEnd::Found(path) => {
                    steps.extend(setup.steps(&path));
                    *cur = path.last().map_or(*cur, |n| n.key());
                    None
                }
                SearchEnd::Exhausted { .. } => Some(Status::Stuck {
                    subproblem: leg.k,
                    state: setup.pk.decode(*cur),
                }),
                SearchEnd::Stopped { limit, .. } => Some(Status::BudgetExhausted {
                    limit,
                    lower_bound: None,
                }),
            }
        })
    }
}

/// One segment's search: from `cur` toward `goal`, bodies kept in `window`.
struct Segment<'p> {
    cur: u64,
    goal: PatternGoal,
    window: (Cell, Cell),
    pairings: &'p [usize],
}

impl Hybrid {
    /// One segment's A*.
    fn segment(
        &self,
        setup: &SearchSetup<'_>,
        seg: Segment<'_>,
        term: &Termination,
        stats: &mut Stats,
    ) -> Result<SearchEnd<Node>, super::Limit> {
        let Segment {
            cur,
            goal,
            window,
            pairings,
        } = seg;
        let h = setup.heuristic(self.heuristic, &self.tables, goal, window, pairings, term)?;
        // A configuration that cannot be packed is never reached.
        let goal_key = match goal {
            PatternGoal::Config(c) => setup.pk.encode(&c),
            PatternGoal::Body(_) => None,
        };
        let success = |n: &Node| match goal {
            PatternGoal::Config(_) => Some(n.key()) == goal_key,
            PatternGoal::Body(b) => setup.body(n.key()) == b,
        };
        // Every segment's search counts in the solve's statistics directly, so the expansion
        // budget counts over all segments.
        let run = BestFirstSearch {
            moves: None,
            from: cur,
            success,
            opts: BestFirstOptions::default(),
            time_upper_bound: None,
        };
        Ok(setup
            .best_first(&setup.estimate(h, goal), run, term, stats)
            .end)
    }

    fn window(&self, problem: &Problem, a: Cell, b: Cell) -> (Cell, Cell) {
        let w = &problem.env.world();
        let m = self.margin.max(0);
        (
            Cell::new((a.x.min(b.x) - m).max(0), (a.y.min(b.y) - m).max(0)),
            Cell::new(
                (a.x.max(b.x) + m).min(w.width - 1),
                (a.y.max(b.y) + m).min(w.height - 1),
            ),
        )
    }
}
