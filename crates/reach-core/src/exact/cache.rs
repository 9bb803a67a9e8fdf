//! The cache of pattern shapes and tables that solves share.

use super::moves::MoveGen;
use super::patterns::{CellMask, PatternShapes, Patterns, TableSpec, Tension};
use crate::search::{Limit, Reservation, Termination};
use std::fmt;
use std::sync::{Arc, Mutex};

/// Pattern shapes (`PatternShapes`: the world-independent part of the pattern tables,
/// 29 MB for all six projections at reach 5, 358 MB at reach 7), built once per reach and
/// tension rule, each projection at the first table that uses it, and
/// the pattern tables themselves (`Patterns`), shared by every solve that holds this cache.
///
/// The caller owns it: create one, hand clones of it to the planners that should share it
/// (clones share one store; [`planner_with_tables`](crate::planner::planner_with_tables)
/// makes a registry planner with it), and drop it to free what it holds once no solve holds
/// it. A planner made without one gets a cache of its own, so nothing is kept between
/// planners behind the caller's back. Tables are kept up to [`TableCache::KEEP_BYTES`]
/// (the oldest dropped first); a solve counts whatever it takes from the cache in its own
/// memory ledger while it holds it.
#[derive(Clone, Default)]
pub struct TableCache {
    store: Arc<Mutex<Store>>,
}

/// What the shapes depend on: whole cells of reach, `floor(max_reach^2)`, the tension rule.
type ShapesKey = (i32, i64, Tension);

/// What a set of tables depends on: its shapes, the cells of the world, the spec.
#[derive(PartialEq, Eq)]
struct TablesKey {
    shapes: ShapesKey,
    cells: CellMask,
    spec: TableSpec,
}

#[derive(Default)]
struct Store {
    shapes: Vec<(ShapesKey, Arc<PatternShapes>)>,
    /// Oldest first.
    tables: Vec<(TablesKey, Arc<Patterns>)>,
}

/// Tables taken from (or put in) a cache, with their bytes in the ledger of the solve that
/// holds them.
#[derive(Debug)]
pub struct HeldTables {
    /// The tables.
    pub tables: Arc<Patterns>,
    _held: Reservation,
    /// The shape projections this solve built for them (none when they were built).
    _shapes: Reservation,
}

impl fmt::Debug for TableCache {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (s, t) = self
            .store
            .lock()
            .map_or((0, 0), |s| (s.shapes.len(), s.tables.len()));
        f.debug_struct("TableCache")
            .field("shapes", &s)
            .field("tables", &t)
            .finish()
    }
}

fn shapes_key(moves: &MoveGen<'_>) -> Option<ShapesKey> {
    let tension = Tension::of(&moves.problem().profile, &moves.problem().env)?;
    Some((moves.packing().reach_cells(), moves.reach_sq(), tension))
}

impl TableCache {
    /// Most bytes of tables the cache keeps between solves.
    pub const KEEP_BYTES: u64 = 256 << 20;

    /// A new, empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// How many sets of shapes (one per reach and tension rule) the cache holds.
    pub fn len(&self) -> usize {
        self.store.lock().map_or(0, |s| s.shapes.len())
    }

    /// How many sets of tables the cache holds.
    pub fn tables_len(&self) -> usize {
        self.store.lock().map_or(0, |s| s.tables.len())
    }

    /// Whether the cache holds nothing.
    pub fn is_empty(&self) -> bool {
        self.store
            .lock()
            .map_or(true, |s| s.shapes.is_empty() && s.tables.is_empty())
    }

    /// The shapes for the generator's problem (its reach and its profile's tension rule),
    /// from the cache or built now within `term` (and then kept), with their bytes reserved
    /// in `term`'s ledger while the caller holds the reservation. `Ok(None)` where pattern
    /// tables do not apply; `Err` when the budget stopped the build.
    pub(crate) fn shapes(
        &self,
        moves: &MoveGen<'_>,
        term: &Termination,
    ) -> Result<Option<(Arc<PatternShapes>, Reservation)>, Limit> {
        let Some(key) = shapes_key(moves) else {
            return Ok(None);
        };
        let cached = self.store.lock().ok().and_then(|c| {
            c.shapes
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(_, s)| Arc::clone(s))
        });
        if let Some(s) = cached {
            return term.reserve(s.bytes()).map(|held| Some((s, held)));
        }
        let built = PatternShapes::budgeted(&moves.packing(), key.1, key.2, term)?;
        Ok(built.map(|(s, held)| {
            let s = Arc::new(s);
            if let Ok(mut c) = self.store.lock() {
                c.shapes.push((key, Arc::clone(&s)));
            }
            (s, held)
        }))
    }

    /// The tables of `spec` over the cells of the generator's problem, from the cache or
    /// built now from `shapes` (on up to `threads` threads) and kept; their bytes are
    /// reserved in `term`'s ledger before they are built (or taken). `Ok(None)` when they
    /// would take more than `max_bytes`; `Err` when the budget stopped the build.
    pub(crate) fn tables(
        &self,
        moves: &MoveGen<'_>,
        shapes: &PatternShapes,
        spec: &TableSpec,
        threads: usize,
        max_bytes: Option<u64>,
        term: &Termination,
    ) -> Result<Option<HeldTables>, Limit> {
        // The projections the spec uses, built at their first use (their pair counts size
        // the tables).
        let shapes_held = shapes.ensure(&spec.projections(), threads, term)?;
        if max_bytes.is_some_and(|m| spec.bytes(shapes) > m) {
            return Ok(None);
        }
        let key = TablesKey {
            shapes: (
                moves.packing().reach_cells(),
                moves.reach_sq(),
                shapes.tension(),
            ),
            cells: CellMask::new(moves),
            spec: spec.clone(),
        };
        let cached = self.store.lock().ok().and_then(|c| {
            c.tables
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(_, t)| Arc::clone(t))
        });
        if let Some(tables) = cached {
            let held = term.reserve(tables.bytes())?;
            return Ok(Some(HeldTables {
                tables,
                _held: held,
                _shapes: shapes_held,
            }));
        }
        let (t, held) =
            Patterns::build_spec(&moves.packing(), shapes, &key.cells, spec, threads, term)?;
        let tables = Arc::new(t);
        if tables.bytes() <= Self::KEEP_BYTES {
            if let Ok(mut c) = self.store.lock() {
                c.tables.push((key, Arc::clone(&tables)));
                let mut kept: u64 = c.tables.iter().map(|(_, t)| t.bytes()).sum();
                while kept > Self::KEEP_BYTES {
                    kept -= c.tables.remove(0).1.bytes();
                }
            }
        }
        Ok(Some(HeldTables {
            tables,
            _held: held,
            _shapes: shapes_held,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::packing::Packing;
    use crate::exact::patterns::{PatternGoal, ALL_PAIRINGS};
    use crate::planner::Problem;
    use crate::search::Budget;
    use crate::{Cell, Config, Env, Profile, Robot, World};

    /// Shapes cached for a paper problem are not handed to a strict one of the same reach
    /// (the box rule is not admissible under strict: it once made A* call a reachable goal
    /// unreachable); each profile gets its own rule.
    #[test]
    fn shapes_of_one_profile_are_not_served_to_another() {
        let env = Env::new(World::empty(6, 6), Robot::new(2.0));
        let cache = TableCache::new();
        let term = Termination::start(Budget::default());
        let (s, g) = (Cell::new(2, 2), Cell::new(3, 3));
        let problem = |p: Profile| {
            Problem::new(
                env.clone(),
                p,
                Config::default_stance(s),
                Config::default_stance(g),
            )
        };
        let (paper, strict) = (problem(Profile::paper()), problem(Profile::strict()));
        let pk = Packing::new(&env).unwrap();
        let tension = |p: &Problem| {
            cache
                .shapes(&MoveGen::new(p, pk), &term)
                .unwrap()
                .map(|(s, _)| s.tension())
        };
        assert_eq!(tension(&paper), Some(Tension::Box));
        assert_eq!(tension(&strict), Some(Tension::Spanning));
        assert_eq!(cache.len(), 2);
    }

    /// Tables are served again for the same problem and spec, and not for another goal.
    #[test]
    fn tables_are_served_for_the_same_key_only() {
        let env = Env::new(World::empty(8, 8), Robot::new(2.0));
        let cache = TableCache::new();
        let term = Termination::start(Budget::default());
        let p = Problem::new(
            env.clone(),
            Profile::paper(),
            Config::default_stance(Cell::new(2, 2)),
            Config::default_stance(Cell::new(5, 5)),
        );
        let moves = MoveGen::new(&p, Packing::new(&env).unwrap());
        let (shapes, _held) = cache.shapes(&moves, &term).unwrap().unwrap();
        let window = (Cell::new(0, 0), Cell::new(7, 7));
        let spec = |c: Cell| {
            TableSpec::new(
                PatternGoal::Config(Config::default_stance(c)),
                window,
                ALL_PAIRINGS,
            )
        };
        let get = |s: &TableSpec| {
            cache
                .tables(&moves, &shapes, s, 1, None, &term)
                .unwrap()
                .unwrap()
                .tables
        };
        let a = get(&spec(Cell::new(5, 5)));
        assert!(Arc::ptr_eq(&a, &get(&spec(Cell::new(5, 5)))));
        assert!(!Arc::ptr_eq(&a, &get(&spec(Cell::new(4, 5)))));
        assert_eq!(cache.tables_len(), 2);
        // Over `max_bytes`: not built.
        let none = cache.tables(&moves, &shapes, &spec(Cell::new(3, 3)), 1, Some(1), &term);
        assert!(none.unwrap().is_none());
    }

    /// The cache builds only the shape projections a table uses (`astar`'s pairings: four
    /// of six), the rest at their first use, and the tables are those of shapes built
    /// whole, under both profiles.
    #[test]
    fn shapes_are_built_per_projection_as_tables_need_them() {
        use crate::exact::patterns::ASTAR_PAIRINGS;
        let env = Env::new(World::empty(9, 8), Robot::new(3.0));
        let term = Termination::start(Budget::default());
        let window = (Cell::new(0, 0), Cell::new(8, 7));
        let goal = PatternGoal::Config(Config::default_stance(Cell::new(5, 4)));
        for profile in [Profile::paper(), Profile::strict()] {
            let cache = TableCache::new();
            let p = Problem::new(
                env.clone(),
                profile,
                Config::default_stance(Cell::new(3, 3)),
                Config::default_stance(Cell::new(5, 4)),
            );
            let moves = MoveGen::new(&p, Packing::new(&env).unwrap());
            let (shapes, _held) = cache.shapes(&moves, &term).unwrap().unwrap();
            assert_eq!(shapes.pair_counts(), [0; 6]);
            let whole = PatternShapes::new(&moves).unwrap();
            let counts = whole.pair_counts();
            for (pairings, built) in [(ASTAR_PAIRINGS, [1, 1, 0, 0, 1, 1]), (ALL_PAIRINGS, [1; 6])]
            {
                let spec = TableSpec::new(goal, window, pairings);
                let lazy = cache
                    .tables(&moves, &shapes, &spec, 2, None, &term)
                    .unwrap()
                    .unwrap();
                let got = shapes.pair_counts();
                assert_eq!(got, std::array::from_fn(|k| counts[k] * built[k]));
                let eager = Patterns::build(&moves, &whole, goal, window, pairings, &term).unwrap();
                assert_eq!(lazy.tables.all_distances(), eager.all_distances());
            }
            assert_eq!(shapes.bytes(), whole.bytes());
        }
    }
}
