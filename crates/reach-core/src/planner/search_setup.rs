//! The search setup the exact planners share: default limits, a problem packed for search
//! with its move tables, heuristics from a [`TableCache`], and turning a search's end into
//! an [`Outcome`].

use super::outcome::finish;
use super::Termination;
use super::{Budget, Limit, Outcome, Problem, Quality, Reservation, Stats, Status, Step};
use crate::exact::heuristic::{Heuristic, HeuristicKind};
use crate::exact::moves::MoveGen;
use crate::exact::packing::{FootFibers, Node, Packing};
use crate::exact::patterns::{PatternGoal, PatternShapes, TableSpec};
use crate::exact::time::TimeCosts;
use crate::exact::{HeldTables, TableCache};
use crate::motion::Limits;
use crate::search::SearchEnd;
use crate::{Cell, Limb, Objective};
use std::cell::OnceCell;
use std::sync::Arc;

/// Memory cap (MiB) of an exact search whose budget sets none: everything large the solve
/// allocates (visited set, open list, heuristic and move tables) stops growing there, so no
/// default run can exhaust the machine.
pub const DEFAULT_MAX_MEMORY_MB: u64 = 2048;
/// Time cap (seconds) of an exact search whose budget sets none, so no default run hangs.
pub const DEFAULT_MAX_SECONDS: f64 = 300.0;

/// The budget with the defaults above filled in.
pub(crate) fn with_defaults(b: &Budget) -> Budget {
    Budget {
        max_expansions: b.max_expansions,
        max_seconds: Some(b.max_seconds.unwrap_or(DEFAULT_MAX_SECONDS)),
        max_memory_mb: Some(b.max_memory_mb.unwrap_or(DEFAULT_MAX_MEMORY_MB)),
    }
}

/// `term` with the defaults filled in (same clock, cancel flag and memory ledger).
pub(crate) fn defaults(term: &Termination) -> Termination {
    term.narrowed(with_defaults(term.budget()))
}

/// A problem set up for search.
pub(crate) struct SearchSetup<'a> {
    pub problem: &'a Problem,
    pub pk: Packing,
    pub moves: MoveGen<'a>,
    pub start: u64,
    pub goal: u64,
    /// Per part (`Limb as usize`), whether a move of it may be skipped right after another
    /// move of it: true when the profile merges its repeated moves and, when the objective
    /// is time, the merged move is never slower (a foot's, not the body's: see
    /// `docs/search.md`).
    skip_repeat: [bool; 5],
    /// Whether best-first searches may skip a foot's moves from a node when a node that
    /// differs from it only in that foot was expanded at no larger `g`: fewest actions
    /// (every action costs 1), and foot moves that do not depend on the foot's own cell
    /// (`search/fibers.rs`).
    pub foot_fibers: bool,
    shapes: OnceCell<Option<(Arc<PatternShapes>, Reservation)>>,
    /// Execution-time costs, built at the first search on time and kept for the next
    /// (hybrid's segments, auto's phases).
    time_costs: OnceCell<TimeCosts>,
}

impl<'a> SearchSetup<'a> {
    /// Validates the problem, packs start and goal and builds the move tables within the
    /// budget (their bytes reserved in its ledger). A world whose configurations do not fit
    /// the packing is [`Status::TooLarge`].
    pub fn new(problem: &'a Problem, term: &Termination) -> Result<Self, Status> {
        problem.validate()?;
        let too_large = || {
            let w = problem.env.world();
            Status::TooLarge {
                width: w.width,
                height: w.height,
                reach_cells: problem.env.robot().reach_cells(),
            }
        };
        let pk = Packing::new(&problem.env).ok_or_else(too_large)?;
        // A legal start and goal keep their feet within reach, so they always pack.
        let start = pk.encode(&problem.start).ok_or_else(too_large)?;
        let goal = pk.encode(&problem.goal).ok_or_else(too_large)?;
        let moves =
            MoveGen::budgeted(problem, pk, term).map_err(|limit| Status::BudgetExhausted {
                limit,
                lower_bound: None,
            })?;
        Ok(Self {
            problem,
            pk,
            moves,
            start,
            goal,
            skip_repeat: Limb::ALL.map(|l| {
                // Two body moves cost another time and risk than one along both.
                let timed = !matches!(problem.objective, Objective::Actions);
                problem.profile.merges_repeated_moves(l) && !(timed && l == Limb::Body)
            }),
            foot_fibers: matches!(problem.objective, Objective::Actions)
                && Limb::FEET
                    .iter()
                    .all(|&f| problem.profile.moves_ignore_own_cell(f)),
            shapes: OnceCell::new(),
            time_costs: OnceCell::new(),
        })
    }

    /// The world-independent pattern shapes, `Ok(None)` where they do not apply: from
    /// `cache`, or built there now (about 50 ms and 29 MB for reach 5) for every later solve
    /// that shares it; their bytes count in this solve's memory ledger while it holds them.
    /// `Err` when the budget stopped the build; a memory limit gives `Ok(None)` (the caller
    /// falls back to the per-part bound).
    fn pattern_shapes(
        &self,
        cache: &TableCache,
        term: &Termination,
    ) -> Result<Option<&PatternShapes>, Limit> {
        if let Some(s) = self.shapes.get() {
            return Ok(s.as_ref().map(|(s, _)| s.as_ref()));
        }
        let got = match cache.shapes(&self.moves, term) {
            Ok(g) => g,
            Err(Limit::Memory) => None,
            Err(limit) => return Err(limit),
        };
        let s = self.shapes.get_or_init(|| got);
        Ok(s.as_ref().map(|(s, _)| s.as_ref()))
    }

    /// The successors of a node. A move of the part moved last is skipped where that loses
    /// no plan: when the profile merges two moves of that part in a row into one (always
    /// without motion rules; under `strict` for the feet, not for the body, whose straight
    /// translation may be blocked where two are not).
    pub fn successors(&self, n: &Node) -> Vec<Node> {
        self.successors_skipping(n, 0)
    }

    /// [`successors`](Self::successors) leaving out, too, the moves of the feet set in
    /// `fibers` (bit `i` foot `i`), which a kernel found to be duplicates.
    pub fn successors_skipping(&self, n: &Node, fibers: u8) -> Vec<Node> {
        let mut out = Vec::with_capacity(128);
        self.moves
            .successors_skipping(n.key(), self.skip_bits(n) | fibers, &mut out);
        out
    }

    /// The visited set's keys of greedy-recover's breadth-first recoveries, with the feet as
    /// fibers where the profile's foot moves ignore the foot's own cell: breadth first
    /// counts edges whatever the objective, so only the profile decides
    /// (`search/fibers.rs`). Not for the `bfs` planner: there the fiber maps cost half as
    /// much memory again (rand-22104, 43 to 65 MiB) where memory is what limits it.
    pub(crate) fn recovery_keys(&self) -> FootFibers {
        let on = Limb::FEET
            .iter()
            .all(|&f| self.problem.profile.moves_ignore_own_cell(f));
        FootFibers::new(self.pk, on)
    }

    /// The part whose move may be skipped after `n` (see [`successors`](Self::successors)),
    /// for other successor generators of the same problem.
    pub fn skip(&self, n: &Node) -> Option<Limb> {
        n.last().filter(|&l| self.skip_repeat[l as usize])
    }

    /// [`skip`](Self::skip) as a set of parts ([`crate::exact::moves::skip_bit`]).
    pub fn skip_bits(&self, n: &Node) -> u8 {
        self.skip(n).map_or(0, crate::exact::moves::skip_bit)
    }

    /// The plan's steps along a path of nodes.
    pub fn steps(&self, path: &[Node]) -> Vec<Step> {
        path.windows(2)
            .filter_map(|w| {
                let (a, b) = (self.pk.decode(w[0].key()), self.pk.decode(w[1].key()));
                let limb = *a.diff(&b).first()?;
                Some(Step::new(limb, b.get(limb), b))
            })
            .collect()
    }

    /// The body cell of a key.
    pub fn body(&self, key: u64) -> Cell {
        self.pk.decode(key).body
    }

    /// The search node of the start.
    pub fn start_node(&self) -> Node {
        Node::new(self.start, None)
    }

    /// Whether a node is the goal configuration.
    pub fn is_goal(&self, n: &Node) -> bool {
        n.key() == self.goal
    }

    /// The pattern tables of `spec` for this problem (its profile's tension rule), from
    /// `cache` or built there now on up to `threads` threads, reserved in the solve's
    /// ledger before they are built. `Ok(None)` where tables do not apply, do not fit the
    /// memory budget, or would take more than `max_bytes`; `Err` when another limit
    /// stopped the build.
    pub fn pattern_tables(
        &self,
        cache: &TableCache,
        spec: &TableSpec,
        threads: usize,
        max_bytes: Option<u64>,
        term: &Termination,
    ) -> Result<Option<HeldTables>, Limit> {
        let Some(shapes) = self.pattern_shapes(cache, term)? else {
            return Ok(None);
        };
        match cache.tables(&self.moves, shapes, spec, threads, max_bytes, term) {
            Err(Limit::Memory) => Ok(None),
            r => r,
        }
    }

    /// The heuristic `kind` toward `goal` for bodies in `window` (see [`Heuristic::build`]),
    /// with pattern tables from `cache` built on up to two threads.
    pub fn heuristic(
        &self,
        kind: HeuristicKind,
        cache: &TableCache,
        goal: PatternGoal,
        window: (Cell, Cell),
        pairings: &[usize],
        term: &Termination,
    ) -> Result<Heuristic, Limit> {
        let spec = TableSpec::new(goal, window, pairings);
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(2));
        let tables = || self.pattern_tables(cache, &spec, threads, None, term);
        Heuristic::build(kind, tables, goal)
    }

    /// The execution-time costs of actions under `lim` (the problem's time objective),
    /// built at the first call.
    pub fn time_costs(&self, lim: Limits) -> &TimeCosts {
        self.time_costs.get_or_init(|| TimeCosts::new(lim, self.pk))
    }

    /// `h` of a key under a heuristic built for this setup.
    pub fn h(&self, h: &Heuristic, key: u64) -> u32 {
        h.h(&self.problem.env, &self.pk, key)
    }
}

/// The whole grid as a window.
pub(crate) fn whole_grid(problem: &Problem) -> (Cell, Cell) {
    let w = &problem.env.world();
    (Cell::new(0, 0), Cell::new(w.width - 1, w.height - 1))
}

/// The outcome of one search from the problem's start. An exhausted search proves that no
/// plan exists (within `max_depth` actions when its depth limit cut it off).
pub(crate) fn outcome(
    setup: &SearchSetup<'_>,
    end: SearchEnd<Node>,
    quality: Quality,
    max_depth: Option<u32>,
    stats: Stats,
) -> Outcome {
    match end {
        SearchEnd::Found(path) => Outcome {
            status: Status::Solved { quality },
            steps: setup.steps(&path),
            body_path: Vec::new(),
            body_route: None,
            subgoals: Vec::new(),
            subgoal_kinds: Vec::new(),
            stats,
            lower_bound: None,
            lower_bound_us: None,
            stopped: None,
        },
        SearchEnd::Exhausted { complete } => Outcome::failed(
            Status::Infeasible {
                max_depth: if complete { None } else { max_depth },
            },
            stats,
        ),
        SearchEnd::Stopped { limit, lower_bound } => {
            Outcome::failed(Status::BudgetExhausted { limit, lower_bound }, stats)
        }
    }
}

/// The one solve of the uninformed exact planners (`bfs-tree`, `bfs`, `iddfs`): the
/// defaults filled in, the problem set up, `search` run from the start to the goal (it gets
/// the setup, the termination and the statistics to fill), and its end reported as an
/// optimal plan or a proof within `max_depth`.
pub(crate) fn solve_uninformed(
    problem: &Problem,
    term: &Termination,
    max_depth: Option<u32>,
    search: impl FnOnce(&SearchSetup<'_>, &Termination, &mut Stats) -> SearchEnd<Node>,
) -> Outcome {
    let term = defaults(term);
    let mut stats = Stats::default();
    let setup = match SearchSetup::new(problem, &term) {
        Ok(s) => s,
        Err(status) => return finish(Outcome::failed(status, stats), &term),
    };
    let end = search(&setup, &term, &mut stats);
    // These searches count actions: under another objective a plan claims only that it
    // reaches the goal (the registry refuses them an objective of time).
    let quality = match problem.objective {
        Objective::Actions => Quality::Optimal,
        Objective::Time(_) | Objective::Risk(_) => Quality::Feasible,
    };
    let o = outcome(&setup, end, quality, max_depth, stats);
    finish(o, &term)
}
