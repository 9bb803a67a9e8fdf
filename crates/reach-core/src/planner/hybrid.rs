//! `hybrid`: the paper's body path and line-of-sight subgoals, each segment solved by A*.

use super::exact::{finish, with_defaults, Heuristic, HeuristicKind, Setup};
use super::greedy::plan_subgoals;
use super::{Budget, Outcome, Planner, Problem, Quality, Stats, Status, Step, Termination};
use crate::exact::packing::Node;
use crate::exact::patterns::PatternGoal;
use crate::search::astar::{BestFirst, BestFirstOptions};
use crate::search::{drive, SearchEnd};
use crate::Cell;

/// The greedy planner's A* body path and line-of-sight subgoals, with each segment solved
/// by exact search (A*, pattern tables toward the segment's goal) instead of the fixed
/// gait. An intermediate segment ends on any legal stance with the body on the subgoal
/// cell; the last one on the full goal configuration.
///
/// Each segment's search keeps the body inside a window: the box around the segment's two
/// body cells grown by `margin` cells (clipped to the grid). A segment's plan is the
/// fewest actions among plans that keep the body in that window; the whole plan has no
/// bound (the split itself is a heuristic), so it is reported as feasible.
#[derive(Clone, Copy, Debug)]
pub struct Hybrid {
    /// Cells by which obstacles and the border grow for the body path (paper: 2).
    pub inflate: u32,
    /// Cells by which a segment's window extends beyond its two body cells.
    pub margin: i32,
    /// The heuristic of the segment searches.
    pub heuristic: HeuristicKind,
}

impl Default for Hybrid {
    fn default() -> Self {
        Self {
            inflate: 2,
            margin: 5,
            heuristic: HeuristicKind::Patterns,
        }
    }
}

impl Planner for Hybrid {
    fn name(&self) -> &'static str {
        "hybrid"
    }

    fn solve(&self, problem: &Problem, budget: &Budget) -> Outcome {
        let term = Termination::start(with_defaults(budget));
        let mut stats = Stats::default();
        let mut setup = match Setup::new(problem) {
            Ok(s) => s,
            Err(status) => return finish(Outcome::failed(status, stats), &term),
        };
        let Some((body_path, subgoals)) = plan_subgoals(problem, self.inflate) else {
            return finish(Outcome::failed(Status::NoBodyPath, stats), &term);
        };
        let mut steps: Vec<Step> = Vec::new();
        let mut cur = setup.start;
        let mut status = Status::Solved {
            quality: Quality::Feasible,
        };
        let skip = setup.skip_last_is_safe();
        let last = subgoals.len().saturating_sub(1);
        for (k, sg) in subgoals.iter().enumerate() {
            let final_goal = k == last;
            let here = setup.body(cur);
            if final_goal && cur == setup.goal || !final_goal && here == sg.body {
                continue;
            }
            let window = self.window(problem, here, sg.body);
            setup.moves.set_window(Some(window));
            let goal = if final_goal {
                PatternGoal::Config(problem.goal)
            } else {
                PatternGoal::Body(sg.body)
            };
            let h = match Heuristic::build(self.heuristic, &setup, goal, window, &term) {
                Ok(h) => h,
                Err(limit) => {
                    status = Status::BudgetExhausted {
                        limit,
                        lower_bound: None,
                    };
                    break;
                }
            };
            let (goal_key, goal_body) = (setup.goal, sg.body);
            let setup_ref = &setup;
            let mut search = BestFirst::new(
                Node::new(cur, None),
                |n: &Node| setup_ref.successors(n, skip),
                |n: &Node| h.h(setup_ref, n.key()),
                |n: &Node| {
                    if final_goal {
                        n.key() == goal_key
                    } else {
                        setup_ref.body(n.key()) == goal_body
                    }
                },
                BestFirstOptions::default(),
            );
            search.extra_bytes = h.bytes();
            let mut seg = Stats {
                expanded: stats.expanded,
                ..Stats::default()
            };
            let end = drive(&mut search, &term, &mut seg);
            stats.generated += seg.generated;
            stats.duplicates += seg.duplicates;
            stats.expanded = seg.expanded;
            stats.depth = stats.depth.max(seg.depth);
            stats.peak_visited = stats.peak_visited.max(seg.peak_visited);
            match end {
                SearchEnd::Found(path) => {
                    steps.extend(setup.steps(&path));
                    cur = path.last().map_or(cur, |n| n.key());
                }
                SearchEnd::Exhausted { .. } => {
                    status = Status::Stuck {
                        subproblem: k,
                        state: setup.pk.decode(cur),
                    };
                    break;
                }
                SearchEnd::Stopped { limit, .. } => {
                    status = Status::BudgetExhausted {
                        limit,
                        lower_bound: None,
                    };
                    break;
                }
            }
        }
        finish(
            Outcome {
                status,
                steps,
                body_path,
                subgoals,
                stats,
            },
            &term,
        )
    }
}

impl Hybrid {
    fn window(&self, problem: &Problem, a: Cell, b: Cell) -> (Cell, Cell) {
        let w = &problem.env.world;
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
