//! The body path: A* over body cells, first in the inflated world as the paper's reference
//! does, then with less inflation, then over every cell the body may stand on.
//!
//! The reference treats a body cell `(x, y)` as the point `(x, y)` (its lower-left corner)
//! and calls it free when `inflate < x < width - inflate`, `inflate < y < height - inflate`
//! and the point lies in no obstacle grown by `inflate` on every side (closed). Moves go to
//! the 8 neighbours with Euclidean costs (1 or sqrt 2). [`body_path`] keeps those rules so
//! the subgoals match the paper's; costs are exact (`a + b*sqrt2` compared in integers) and
//! the heuristic is the octile distance, which equals the cost of an obstacle-free path, so
//! it is admissible and consistent and the path is a shortest one.
//!
//! Inflation is a margin for the feet, not a property of the world: a start or goal within
//! `inflate` cells of the border or an obstacle has no inflated route at all. [`route_body`]
//! therefore falls back, level by level, and says which level it used ([`BodyRoute`]):
//!
//! 1. the reference's rule at the asked inflation, then at each smaller one down to 0;
//! 2. [`BodyRoute::Cells`]: every cell the body may stand on (unblocked; under a profile with
//!    the bounding-box rule also off the outer ring of the grid, where no stance can surround
//!    it), 8-connected;
//! 3. [`BodyRoute::Hops`], only for profiles without a body-motion rule (`paper`): as 2, but a
//!    step may also pass over blocked cells, as far as one body move can jump.
//!
//! Only when the last level finds nothing is there no body path, and then no plan exists:
//! - under a profile with `body_translation` (`strict`) a body move sweeps the body square
//!   through obstacle-free space, so the cells it overlaps along the way form a 4-connected
//!   chain of unblocked cells: the body of any plan passes through such a chain;
//! - without it (`paper`) the body may jump, but not far: with the bounding-box rule the
//!   feet, which stay put, must lie strictly on both sides of the body before and after, and
//!   within reach of it, so a body move changes x and y by at most `floor(max_reach) - 1`;
//!   without the bounding-box rule by at most `2 floor(max_reach)`. Level 3 lets the path
//!   cross any run of blocked cells that such a move could jump.
//!
//! So the levels search a superset of the body's possible tracks: "no body path" is a proof
//! that no plan exists. The converse does not hold: a path found at levels 2 or 3 may run
//! where no stance fits, and the gait then gets stuck there.
//!
//! [`route_body_within`] asks its caller every 1024 expansions whether to stop (the
//! planners' time budget), and then says it was stopped rather than that there is no path.

use crate::{Cell, Env, Profile};
use pathfinding::num_traits::Zero;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::fmt;
use std::ops::Add;

/// A path length `straight + diagonal * sqrt(2)`, compared exactly.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct PathCost {
    /// Number of axis-aligned unit steps.
    pub straight: u32,
    /// Number of diagonal unit steps.
    pub diagonal: u32,
}

impl PathCost {
    /// The length as a float.
    pub fn length(self) -> f64 {
        f64::from(self.straight) + f64::from(self.diagonal) * std::f64::consts::SQRT_2
    }
}

impl Add for PathCost {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            straight: self.straight + o.straight,
            diagonal: self.diagonal + o.diagonal,
        }
    }
}

impl Zero for PathCost {
    fn zero() -> Self {
        Self::default()
    }
    fn is_zero(&self) -> bool {
        self.straight == 0 && self.diagonal == 0
    }
}

impl Ord for PathCost {
    fn cmp(&self, o: &Self) -> Ordering {
        // Compare a1 + b1 r with a2 + b2 r (r = sqrt 2): sign of (a1 - a2) + (b1 - b2) r.
        let a = i64::from(self.straight) - i64::from(o.straight);
        let b = i64::from(self.diagonal) - i64::from(o.diagonal);
        match (a.signum(), b.signum()) {
            (0, 0) => Ordering::Equal,
            (x, y) if x >= 0 && y >= 0 => Ordering::Greater,
            (x, y) if x <= 0 && y <= 0 => Ordering::Less,
            // Opposite signs: compare a^2 with 2 b^2.
            (x, _) => {
                let lhs = a * a;
                let rhs = 2 * b * b;
                if x > 0 {
                    lhs.cmp(&rhs)
                } else {
                    rhs.cmp(&lhs)
                }
            }
        }
    }
}

impl PartialOrd for PathCost {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// The world with obstacles and border grown by `inflate` cells, for the body's route.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Inflated<'a> {
    env: &'a Env,
    inflate: i32,
}

impl<'a> Inflated<'a> {
    /// The inflated view of a world.
    pub fn new(env: &'a Env, inflate: u32) -> Self {
        Self {
            env,
            inflate: i32::try_from(inflate).unwrap_or(i32::MAX),
        }
    }

    /// Whether the point `c` lies in no inflated obstacle (the grid border is not checked:
    /// the reference's line-of-sight test uses this one).
    pub fn clear_of_obstacles(&self, c: Cell) -> bool {
        let b = self.inflate;
        !self.env.world().obstacles.iter().any(|o| {
            c.x >= o.min.x.saturating_sub(b)
                && c.x <= o.max.x.saturating_add(b)
                && c.y >= o.min.y.saturating_sub(b)
                && c.y <= o.max.y.saturating_add(b)
        })
    }

    /// Whether the body may route through `c`: strictly inside the inflated border and clear
    /// of inflated obstacles.
    pub fn free(&self, c: Cell) -> bool {
        let (w, h, b) = (
            self.env.world().width,
            self.env.world().height,
            self.inflate,
        );
        c.x > b && c.y > b && c.x < w - b && c.y < h - b && self.clear_of_obstacles(c)
    }

    /// Whether every cell of the Bresenham line from `a` to `b` is clear of inflated
    /// obstacles.
    pub fn line_of_sight(&self, a: Cell, b: Cell) -> bool {
        super::line_of_sight::bresenham(a, b).all(|c| self.clear_of_obstacles(c))
    }
}

fn octile(a: Cell, b: Cell) -> PathCost {
    let dx = a.x.abs_diff(b.x);
    let dy = a.y.abs_diff(b.y);
    PathCost {
        straight: dx.max(dy) - dx.min(dy),
        diagonal: dx.min(dy),
    }
}

/// A shortest 8-connected body path from `start` to `goal` through free cells of the
/// inflated world (start itself need not be free, as in the reference), or `None`.
pub fn body_path(
    env: &Env,
    start: Cell,
    goal: Cell,
    inflate: u32,
) -> Option<(Vec<Cell>, PathCost)> {
    body_path_within(env, start, goal, inflate, &Watch::never()).unwrap_or(None)
}

/// A body-path search its caller stopped (a time budget ran out) before it could decide.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stopped;

/// Asks a caller's `stop` every 1024 expansions of a search, and remembers a yes.
struct Watch<'a> {
    stop: &'a dyn Fn() -> bool,
    count: std::cell::Cell<u32>,
    stopped: std::cell::Cell<bool>,
}

impl<'a> Watch<'a> {
    fn new(stop: &'a dyn Fn() -> bool) -> Self {
        Self {
            stop,
            count: std::cell::Cell::new(0),
            stopped: std::cell::Cell::new(false),
        }
    }

    fn never() -> Watch<'static> {
        Watch::new(&|| false)
    }

    /// Whether the search must end now (it then expands nothing more).
    fn halted(&self) -> bool {
        if !self.stopped.get() {
            let n = self.count.get().wrapping_add(1);
            self.count.set(n);
            if n.is_multiple_of(1024) && (self.stop)() {
                self.stopped.set(true);
            }
        }
        self.stopped.get()
    }

    /// `Err(Stopped)` when the search was cut short, else what it found.
    fn verdict<T>(&self, found: Option<T>) -> Result<Option<T>, Stopped> {
        match found {
            None if self.stopped.get() => Err(Stopped),
            found => Ok(found),
        }
    }
}

fn body_path_within(
    env: &Env,
    start: Cell,
    goal: Cell,
    inflate: u32,
    watch: &Watch<'_>,
) -> Result<Option<(Vec<Cell>, PathCost)>, Stopped> {
    let inflated = Inflated::new(env, inflate);
    let found = pathfinding::directed::astar::astar(
        &start,
        |&c| {
            let halted = watch.halted();
            STEPS.iter().filter_map(move |&(dx, dy)| {
                let n = c.offset(dx, dy);
                (!halted && inflated.free(n)).then_some((n, step_cost(dx, dy)))
            })
        },
        |&c| octile(c, goal),
        |&c| c == goal,
    );
    watch.verdict(found)
}

/// Which rules the cells of a body path obeyed: the level [`route_body`] found it at, or
/// a path the scenario gave.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum BodyRoute {
    /// The scenario gave the body path, or the subgoals it runs through.
    Given,
    /// The reference's rule with obstacles and border grown by this many cells.
    Inflated(u32),
    /// Every cell the body may stand on, 8-connected (no inflation).
    Cells,
    /// As [`Cells`](BodyRoute::Cells), with steps over blocked cells that one body move can
    /// jump (profiles without a body-motion rule).
    Hops,
}

impl fmt::Display for BodyRoute {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BodyRoute::Given => f.write_str("given"),
            BodyRoute::Inflated(k) => write!(f, "inflate {k}"),
            BodyRoute::Cells => f.write_str("cells"),
            BodyRoute::Hops => f.write_str("hops"),
        }
    }
}

impl BodyRoute {
    /// A note for summaries when the path is not what was asked for (the reference's rule
    /// at `asked` inflation): which level was used and why.
    pub fn fallback_note(self, asked: u32) -> Option<String> {
        match self {
            BodyRoute::Given => None,
            BodyRoute::Inflated(k) if k == asked => None,
            BodyRoute::Inflated(k) => Some(format!(
                "body path at inflate {k} (none at inflate {asked})"
            )),
            BodyRoute::Cells => Some(
                "body path over the cells the body can stand on (none at any inflation)".into(),
            ),
            BodyRoute::Hops => Some(
                "body path jumping over blocked cells (none over the cells the body can stand on)"
                    .into(),
            ),
        }
    }
}

impl From<BodyRoute> for String {
    fn from(r: BodyRoute) -> String {
        r.to_string()
    }
}

impl TryFrom<String> for BodyRoute {
    type Error = String;
    fn try_from(s: String) -> Result<Self, String> {
        match s.as_str() {
            "given" => Ok(BodyRoute::Given),
            "cells" => Ok(BodyRoute::Cells),
            "hops" => Ok(BodyRoute::Hops),
            _ => s
                .strip_prefix("inflate ")
                .and_then(|k| k.parse().ok())
                .map(BodyRoute::Inflated)
                .ok_or_else(|| {
                    format!("unknown body route {s:?} (known: given, inflate N, cells, hops)")
                }),
        }
    }
}

/// How far one body move can take the body under a profile: what [`BodyRoute::Cells`] and
/// [`BodyRoute::Hops`] search over.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BodyMoves {
    /// Whether the body must stay off the outer ring of the grid (the bounding-box rule
    /// needs a foot strictly on each side).
    pub off_border: bool,
    /// The longest run of blocked cells one body move can pass over (0: none, as under a
    /// body-motion rule).
    pub max_jump: u32,
}

impl BodyMoves {
    /// What the profile's rules allow a body move, with boom reach `max_reach_cells`
    /// (`floor(max_reach)`): see the module documentation for why.
    pub fn of(profile: &Profile, max_reach_cells: i32) -> Self {
        let off_border = profile.state_rules().any(|c| c.name() == "tension_box");
        let sweeps = profile
            .motion_rules()
            .any(|m| m.name() == "body_translation");
        let m = u32::try_from(max_reach_cells).unwrap_or(0);
        // A move changes each coordinate by at most `step` cells, so it passes at most
        // `step - 1` cells in a row.
        let step = if off_border {
            m.saturating_sub(1)
        } else {
            2 * m
        };
        Self {
            off_border,
            max_jump: if sweeps { 0 } else { step.saturating_sub(1) },
        }
    }

    /// Whether the body may stand on `c` as far as these levels go.
    pub fn can_stand(&self, env: &Env, c: Cell) -> bool {
        let (w, h) = (env.world().width, env.world().height);
        let ring = i32::from(self.off_border);
        c.x >= ring && c.y >= ring && c.x < w - ring && c.y < h - ring && !env.blocked(c)
    }

    /// Whether the body may pass over `c` during a jump.
    fn can_pass(&self, env: &Env, c: Cell) -> bool {
        let (w, h) = (env.world().width, env.world().height);
        let ring = i32::from(self.off_border);
        c.x >= ring && c.y >= ring && c.x < w - ring && c.y < h - ring
    }
}

/// A body path and the level it was found at.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RoutedPath {
    /// The cells, start first, goal last.
    pub path: Vec<Cell>,
    /// How it was found.
    pub route: BodyRoute,
}

const STEPS: [(i32, i32); 8] = [
    (0, 1),
    (0, -1),
    (1, 0),
    (-1, 0),
    (1, 1),
    (-1, 1),
    (1, -1),
    (-1, -1),
];

fn step_cost(dx: i32, dy: i32) -> PathCost {
    if dx != 0 && dy != 0 {
        PathCost {
            straight: 0,
            diagonal: 1,
        }
    } else {
        PathCost {
            straight: 1,
            diagonal: 0,
        }
    }
}

/// The body path from `start` to `goal`: the reference's rule at `inflate`, else the
/// largest smaller inflation that has one, else [`BodyRoute::Cells`], else (profiles
/// without a body-motion rule) [`BodyRoute::Hops`]. `None` means no plan exists (see the
/// module documentation). The same inputs give the same path on every machine.
pub fn route_body(
    env: &Env,
    profile: &Profile,
    start: Cell,
    goal: Cell,
    inflate: u32,
) -> Option<RoutedPath> {
    route_body_within(env, profile, start, goal, inflate, &|| false).unwrap_or(None)
}

/// [`route_body`], asking `stop` now and then (every 1024 expansions) whether to give up:
/// `Err(Stopped)` when it said so before the answer was known.
pub fn route_body_within(
    env: &Env,
    profile: &Profile,
    start: Cell,
    goal: Cell,
    inflate: u32,
    stop: &dyn Fn() -> bool,
) -> Result<Option<RoutedPath>, Stopped> {
    let watch = Watch::new(stop);
    let at = |k: u32| -> Result<Option<RoutedPath>, Stopped> {
        Ok(
            body_path_within(env, start, goal, k, &watch)?.map(|(path, _)| RoutedPath {
                path,
                route: BodyRoute::Inflated(k),
            }),
        )
    };
    if let Some(found) = at(inflate)? {
        return Ok(Some(found));
    }
    // A route at inflation k is one at every smaller k too (the free cells only grow), so
    // the largest inflation with a route is found by bisection over 0..inflate.
    let (mut lo, mut hi) = (0u32, inflate);
    let mut best = None;
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        match at(mid)? {
            Some(found) => {
                best = Some(found);
                lo = mid + 1;
            }
            None => hi = mid,
        }
    }
    if best.is_some() {
        return Ok(best);
    }
    let moves = BodyMoves::of(profile, env.robot().reach_cells());
    if let Some(path) = jump_path(env, &moves, start, goal, 0, &watch)? {
        return Ok(Some(RoutedPath {
            path,
            route: BodyRoute::Cells,
        }));
    }
    if moves.max_jump == 0 {
        return Ok(None);
    }
    Ok(
        jump_path(env, &moves, start, goal, moves.max_jump, &watch)?.map(|path| RoutedPath {
            path,
            route: BodyRoute::Hops,
        }),
    )
}

/// The cells of the polyline through `points`: consecutive points joined by Bresenham
/// lines, each joint once (a list of neighbouring cells is returned as it is, minus
/// repeats).
pub(crate) fn polyline(points: &[Cell]) -> Vec<Cell> {
    let mut cells: Vec<Cell> = points.first().copied().into_iter().collect();
    for w in points.windows(2) {
        cells.extend(super::line_of_sight::bresenham(w[0], w[1]).skip(1));
    }
    cells
}

/// A shortest 8-connected path over cells the body may stand on, passing over runs of at
/// most `max_jump` other cells; the cells passed over are left out of the result.
fn jump_path(
    env: &Env,
    moves: &BodyMoves,
    start: Cell,
    goal: Cell,
    max_jump: u32,
    watch: &Watch<'_>,
) -> Result<Option<Vec<Cell>>, Stopped> {
    // A state is a cell and how many cells in a row the body has passed over to get there
    // (0: it may stand there).
    let found = pathfinding::directed::astar::astar(
        &(start, 0u32),
        |&(c, run)| {
            let halted = watch.halted();
            STEPS.iter().filter_map(move |&(dx, dy)| {
                let n = c.offset(dx, dy);
                let cost = step_cost(dx, dy);
                if halted {
                    None
                } else if moves.can_stand(env, n) {
                    Some(((n, 0), cost))
                } else if run < max_jump && moves.can_pass(env, n) {
                    Some(((n, run + 1), cost))
                } else {
                    None
                }
            })
        },
        |&(c, _)| octile(c, goal),
        |&(c, run)| c == goal && run == 0,
    );
    Ok(watch.verdict(found)?.map(|(states, _)| {
        states
            .into_iter()
            .filter(|&(_, run)| run == 0)
            .map(|(c, _)| c)
            .collect()
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Rect, Robot, World};

    #[test]
    fn exact_costs_order_like_their_lengths() {
        let c = |s, d| PathCost {
            straight: s,
            diagonal: d,
        };
        assert!(c(3, 0) > c(0, 2)); // 3 > 2.83
        assert!(c(1, 0) < c(0, 1));
        assert!(c(0, 5) > c(7, 0)); // 7.07 > 7
        assert!(c(10, 0) > c(3, 4)); // 10 > 8.66
        assert_eq!(c(2, 2).cmp(&c(2, 2)), Ordering::Equal);
    }

    #[test]
    fn path_goes_around_an_inflated_wall() {
        let world = World {
            width: 20,
            height: 20,
            obstacles: vec![Rect::new(Cell::new(9, 0), Cell::new(10, 14))],
            anchors: None,
            stations: Vec::new(),
            grasp: None,
        };
        let env = Env::new(world, Robot::new(5.0));
        let (path, cost) = body_path(&env, Cell::new(4, 4), Cell::new(15, 4), 2).expect("a path");
        assert_eq!(path.first(), Some(&Cell::new(4, 4)));
        assert_eq!(path.last(), Some(&Cell::new(15, 4)));
        let inflated = Inflated::new(&env, 2);
        assert!(path[1..].iter().all(|&c| inflated.free(c)));
        assert!(
            path.iter().any(|c| c.y >= 17),
            "must pass above the grown wall: {path:?}"
        );
        assert!(cost.length() > 11.0);
    }

    #[test]
    fn no_path_through_a_closed_wall() {
        let world = World {
            width: 20,
            height: 20,
            obstacles: vec![Rect::new(Cell::new(9, 0), Cell::new(10, 20))],
            anchors: None,
            stations: Vec::new(),
            grasp: None,
        };
        let env = Env::new(world, Robot::new(5.0));
        assert!(body_path(&env, Cell::new(4, 4), Cell::new(15, 4), 2).is_none());
    }
}
