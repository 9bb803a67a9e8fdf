//! The body path: A* over body cells in the inflated world, as the paper's reference does.
//!
//! The reference treats a body cell `(x, y)` as the point `(x, y)` (its lower-left corner)
//! and calls it free when `inflate < x < width - inflate`, `inflate < y < height - inflate`
//! and the point lies in no obstacle grown by `inflate` on every side (closed). Moves go to
//! the 8 neighbours with Euclidean costs (1 or sqrt 2). This module keeps those rules so the
//! subgoals match the paper's; costs are exact (`a + b*sqrt2` compared in integers) and the
//! heuristic is the octile distance, which equals the cost of an obstacle-free path, so it
//! is admissible and consistent and the path is a shortest one.

use crate::{Cell, Env};
use pathfinding::num_traits::Zero;
use std::cmp::Ordering;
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
pub struct Inflated<'a> {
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
        !self.env.world.obstacles.iter().any(|o| {
            c.x >= o.min.x.saturating_sub(b)
                && c.x <= o.max.x.saturating_add(b)
                && c.y >= o.min.y.saturating_sub(b)
                && c.y <= o.max.y.saturating_add(b)
        })
    }

    /// Whether the body may route through `c`: strictly inside the inflated border and clear
    /// of inflated obstacles.
    pub fn free(&self, c: Cell) -> bool {
        let (w, h, b) = (self.env.world.width, self.env.world.height, self.inflate);
        c.x > b && c.y > b && c.x < w - b && c.y < h - b && self.clear_of_obstacles(c)
    }

    /// Whether every cell of the Bresenham line from `a` to `b` is clear of inflated
    /// obstacles.
    pub fn line_of_sight(&self, a: Cell, b: Cell) -> bool {
        crate::bresenham::line(a, b).all(|c| self.clear_of_obstacles(c))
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
    let inflated = Inflated::new(env, inflate);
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
    pathfinding::directed::astar::astar(
        &start,
        |&c| {
            STEPS.iter().filter_map(move |&(dx, dy)| {
                let n = c.offset(dx, dy);
                let cost = if dx != 0 && dy != 0 {
                    PathCost {
                        straight: 0,
                        diagonal: 1,
                    }
                } else {
                    PathCost {
                        straight: 1,
                        diagonal: 0,
                    }
                };
                inflated.free(n).then_some((n, cost))
            })
        },
        |&c| octile(c, goal),
        |&c| c == goal,
    )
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
        };
        let env = Env::new(world, Robot { max_reach: 5.0 });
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
        };
        let env = Env::new(world, Robot { max_reach: 5.0 });
        assert!(body_path(&env, Cell::new(4, 4), Cell::new(15, 4), 2).is_none());
    }
}
