//! Plumbing shared by the exact planners: default limits, setting a problem up for search,
//! heuristics, and turning a search's end into an [`Outcome`].

use super::Termination;
use super::{Budget, Limit, Outcome, Problem, Quality, Reservation, Stats, Status, Step};
use crate::exact::heuristic;
use crate::exact::moves::MoveGen;
use crate::exact::packing::{Node, Packing};
use crate::exact::patterns::{PatternGoal, PatternShapes, Patterns};
use crate::search::astar::DEAD_END;
use crate::search::SearchEnd;
use crate::{Cell, Limb};
use std::cell::OnceCell;
use std::sync::{Arc, Mutex, OnceLock};

/// Memory cap (MiB) of an exact search whose budget sets none: everything large the solve
/// allocates (visited set, open list, heuristic and move tables) stops growing there, so no
/// default run can exhaust the machine.
pub const DEFAULT_MAX_MEMORY_MB: u64 = 2048;
/// Time cap (seconds) of an exact search whose budget sets none, so no default run hangs.
pub const DEFAULT_MAX_SECONDS: f64 = 300.0;

/// The budget with the defaults above filled in.
pub fn with_defaults(b: &Budget) -> Budget {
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

/// Which admissible heuristic an informed search uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HeuristicKind {
    /// Per part, the fewest actions its distance needs (admissible under every profile:
    /// it uses only the reach rule).
    Parts,
    /// The (body, foot i, foot j) pattern tables, max over pairings. They are exact
    /// distances in projections of the paper profile's moves, so they are built only where
    /// the moves are the paper's (the fast move tables: the `paper` profile, with or
    /// without anchors) and the reach is at most 5 cells; elsewhere, and when the tables do
    /// not fit the memory budget, [`Parts`](HeuristicKind::Parts) is used.
    #[default]
    Patterns,
}

/// A problem set up for search.
pub(crate) struct Setup<'a> {
    pub problem: &'a Problem,
    pub pk: Packing,
    pub moves: MoveGen<'a>,
    pub start: u64,
    pub goal: u64,
    /// Per part (`Limb as usize`), whether a move of it may be skipped right after another
    /// move of it: true when the profile merges its repeated moves.
    skip_repeat: [bool; 5],
    shapes: OnceCell<Option<(Arc<PatternShapes>, Reservation)>>,
}

impl<'a> Setup<'a> {
    /// Validates the problem, packs start and goal and builds the move tables within the
    /// budget (their bytes reserved in its ledger).
    pub fn new(problem: &'a Problem, term: &Termination) -> Result<Self, Status> {
        problem.validate()?;
        let unpackable = Status::BudgetExhausted {
            limit: Limit::Memory,
            lower_bound: None,
        };
        let pk = Packing::new(&problem.env).ok_or(unpackable.clone())?;
        let start = pk.encode(&problem.start).ok_or(unpackable.clone())?;
        let goal = pk.encode(&problem.goal).ok_or(unpackable)?;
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
            skip_repeat: Limb::ALL.map(|l| problem.profile.merges_repeated_moves(l)),
            shapes: OnceCell::new(),
        })
    }

    /// The world-independent pattern shapes, `Ok(None)` where they do not apply. Built once
    /// per reach in a process (about 50 ms and 29 MB for reach 5) and shared by every later
    /// problem with that reach; their bytes count in this solve's memory ledger while it
    /// holds them. `Err` when the budget stopped the build; a memory limit gives `Ok(None)`
    /// (the caller falls back to the per-part bound).
    pub fn pattern_shapes(&self, term: &Termination) -> Result<Option<&PatternShapes>, Limit> {
        if let Some(s) = self.shapes.get() {
            return Ok(s.as_ref().map(|(s, _)| s.as_ref()));
        }
        type Cache = Mutex<Vec<((i32, i64), Arc<PatternShapes>)>>;
        static CACHE: OnceLock<Cache> = OnceLock::new();
        let key = (self.pk.reach_cells(), self.problem.env.reach_sq());
        let cache = CACHE.get_or_init(|| Mutex::new(Vec::new()));
        let cached = cache.lock().ok().and_then(|c| {
            c.iter()
                .find(|(k, _)| *k == key)
                .map(|(_, s)| Arc::clone(s))
        });
        let got = match cached {
            Some(s) => term.reserve(s.bytes()).map(|held| Some((s, held))),
            None => PatternShapes::budgeted(&self.moves, term).map(|built| {
                built.map(|(s, held)| {
                    let s = Arc::new(s);
                    if let Ok(mut c) = cache.lock() {
                        c.push((key, Arc::clone(&s)));
                    }
                    (s, held)
                })
            }),
        };
        let got = match got {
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
        let mut out = Vec::with_capacity(128);
        let skip = n.last().filter(|&l| self.skip_repeat[l as usize]);
        self.moves.successors(n.key(), skip, &mut out);
        out
    }

    /// The plan's steps along a path of nodes.
    pub fn steps(&self, path: &[Node]) -> Vec<Step> {
        path.windows(2)
            .filter_map(|w| {
                let (a, b) = (self.pk.decode(w[0].key()), self.pk.decode(w[1].key()));
                let limb = *a.diff(&b).first()?;
                Some(Step {
                    limb,
                    to: b.get(limb),
                    state: b,
                })
            })
            .collect()
    }

    /// The body cell of a key.
    pub fn body(&self, key: u64) -> Cell {
        self.pk.decode(key).body
    }
}

/// A heuristic ready to evaluate packed configurations.
pub(crate) enum Heuristic {
    Parts(crate::Config),
    Body(Cell),
    Patterns(Box<Patterns>),
}

impl Heuristic {
    /// Builds the heuristic toward `goal` (window: body cells the tables cover). Pattern
    /// tables that do not fit the memory budget give way to the per-part bound; `Err` when
    /// another limit stopped the build.
    pub fn build(
        kind: HeuristicKind,
        setup: &Setup<'_>,
        goal: PatternGoal,
        window: (Cell, Cell),
        pairings: &[usize],
        term: &Termination,
    ) -> Result<Self, Limit> {
        if kind == HeuristicKind::Patterns {
            if let Some(shapes) = setup.pattern_shapes(term)? {
                match Patterns::build(&setup.moves, shapes, goal, window, pairings, term) {
                    Ok(p) => return Ok(Heuristic::Patterns(Box::new(p))),
                    Err(Limit::Memory) => {}
                    Err(limit) => return Err(limit),
                }
            }
        }
        Ok(match goal {
            PatternGoal::Config(c) => Heuristic::Parts(c),
            PatternGoal::Body(b) => Heuristic::Body(b),
        })
    }

    /// `h` of a key; [`DEAD_END`] where no plan exists.
    pub fn h(&self, setup: &Setup<'_>, key: u64) -> u32 {
        let env = &setup.problem.env;
        match self {
            Heuristic::Parts(g) => heuristic::parts(env, &setup.pk.decode(key), g),
            Heuristic::Body(b) => heuristic::body_only(env, &setup.pk.decode(key), *b),
            // The per-part bound adds nothing measurable to the pattern bound and costs
            // a decode per node, so it is left out.
            Heuristic::Patterns(p) => p.h(&setup.pk, key).unwrap_or(DEAD_END),
        }
    }
}

/// The whole grid as a window.
pub(crate) fn whole_grid(problem: &Problem) -> (Cell, Cell) {
    let w = &problem.env.world();
    (Cell::new(0, 0), Cell::new(w.width - 1, w.height - 1))
}

pub(crate) use super::outcome::finish;

/// The outcome of one search from the problem's start. An exhausted search proves that no
/// plan exists (within `max_depth` actions when its depth limit cut it off).
pub(crate) fn outcome(
    setup: &Setup<'_>,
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
