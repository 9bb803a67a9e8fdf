//! The cache of pattern shapes that solves share.

use super::moves::MoveGen;
use super::patterns::PatternShapes;
use crate::search::{Limit, Reservation, Termination};
use std::fmt;
use std::sync::{Arc, Mutex};

/// Pattern shapes ([`PatternShapes`]: the world-independent part of the pattern tables,
/// about 50 ms and 29 MB to build at reach 5), built once per reach and shared by every solve
/// that holds this cache.
///
/// The caller owns it: create one, hand clones of it to the planners that should share it
/// (clones share one store; [`planner_with_tables`](crate::planner::planner_with_tables)
/// makes a registry planner with it), and drop it to free the shapes once no solve holds
/// them. A planner made without one gets a cache of its own, so nothing is kept between
/// planners behind the caller's back.
#[derive(Clone, Default)]
pub struct TableCache {
    shapes: Arc<Mutex<Vec<CacheEntry>>>,
}

/// What the shapes depend on: whole cells of reach and `floor(max_reach^2)`.
type CacheKey = (i32, i64);

/// One reach's shapes.
type CacheEntry = (CacheKey, Arc<PatternShapes>);

impl fmt::Debug for TableCache {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let held = self.shapes.lock().map_or(0, |s| s.len());
        f.debug_struct("TableCache")
            .field("reaches", &held)
            .finish()
    }
}

impl TableCache {
    /// A new, empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// How many sets of shapes (one per reach) the cache holds.
    pub fn len(&self) -> usize {
        self.shapes.lock().map_or(0, |s| s.len())
    }

    /// Whether the cache holds nothing.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The shapes for the generator's problem, from the cache or built now within `term`
    /// (and then kept), with their bytes reserved in `term`'s ledger while the caller holds
    /// the reservation. `Ok(None)` where pattern tables do not apply; `Err` when the budget
    /// stopped the build.
    pub(crate) fn shapes(
        &self,
        moves: &MoveGen<'_>,
        term: &Termination,
    ) -> Result<Option<(Arc<PatternShapes>, Reservation)>, Limit> {
        // Shapes are keyed by reach only: a problem whose moves they do not describe (a
        // profile other than `paper`) must not be handed another problem's shapes.
        if moves.shapes().is_none() {
            return Ok(None);
        }
        let key = (moves.packing().reach_cells(), moves.reach_sq());
        let cached = self.shapes.lock().ok().and_then(|c| {
            c.iter()
                .find(|(k, _)| *k == key)
                .map(|(_, s)| Arc::clone(s))
        });
        match cached {
            Some(s) => term.reserve(s.bytes()).map(|held| Some((s, held))),
            None => PatternShapes::budgeted(moves, term).map(|built| {
                built.map(|(s, held)| {
                    let s = Arc::new(s);
                    if let Ok(mut c) = self.shapes.lock() {
                        c.push((key, Arc::clone(&s)));
                    }
                    (s, held)
                })
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::packing::Packing;
    use crate::planner::Problem;
    use crate::search::Budget;
    use crate::{Cell, Config, Env, Profile, Robot, World};

    /// Shapes cached for a paper problem are not handed to a strict one of the same reach
    /// (they describe the paper profile's moves; under strict they once made A* call a
    /// reachable goal unreachable).
    #[test]
    fn shapes_of_one_profile_are_not_served_to_another() {
        let env = Env::new(World::empty(6, 6), Robot::new(2.0));
        let cache = TableCache::new();
        let term = Termination::start(Budget::default());
        let (s, g) = (Cell::new(2, 2), Cell::new(3, 3));
        let paper = Problem::new(
            env.clone(),
            Profile::paper(),
            Config::default_stance(s),
            Config::default_stance(g),
        );
        let strict = Problem::new(
            env.clone(),
            Profile::strict(),
            Config::default_stance(s),
            Config::default_stance(g),
        );
        let pk = Packing::new(&env).unwrap();
        assert!(cache
            .shapes(&MoveGen::new(&paper, pk), &term)
            .unwrap()
            .is_some());
        assert!(cache
            .shapes(&MoveGen::new(&strict, pk), &term)
            .unwrap()
            .is_none());
    }
}
