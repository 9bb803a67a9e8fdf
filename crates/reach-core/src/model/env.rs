//! The world and robot with their lookup tables, built once: what every rule and planner
//! reads.

use super::physical::Limits;
use super::{Cell, Robot, World};

/// A world and robot with lookup tables built once, shared by every check and planner.
///
/// The fields are private so that the tables cannot fall out of step with the world: an
/// `Env` is built from a world and a robot and never changes (build another for another
/// world).
#[derive(Clone, Debug)]
pub struct Env {
    world: World,
    robot: Robot,
    reach_sq: i64,
    blocked: Vec<bool>,
    anchor: Option<Vec<bool>>,
    /// The robot's physical limits, resolved once (the strict rules read the load on the
    /// body and the tension limits from them); `None` for a robot whose model is invalid,
    /// which scenario and plan files never are.
    limits: Option<Limits>,
}

impl Env {
    /// Builds the lookup tables. The world should have passed scenario validation (sizes
    /// positive and capped); cells outside the grid are simply reported as not inside.
    pub fn new(world: World, robot: Robot) -> Self {
        let n = (world.width.max(0) as usize) * (world.height.max(0) as usize);
        // Each obstacle marks only the cells of its own bounding range (a cell is blocked when
        // its centre, x + 1/2, lies in [min, max]: x in min.x ..= max.x - 1), so building
        // costs the obstacles' area, not cells x obstacles (600 obstacles on a 400x400 grid
        // took seconds).
        let mut blocked = vec![false; n];
        for o in &world.obstacles {
            let (x0, x1) = (o.min.x.max(0), (o.max.x - 1).min(world.width - 1));
            let (y0, y1) = (o.min.y.max(0), (o.max.y - 1).min(world.height - 1));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let c = Cell::new(x, y);
                    if o.blocks(c) {
                        blocked[(y * world.width + x) as usize] = true;
                    }
                }
            }
        }
        let anchor = world.anchors.as_ref().map(|list| {
            let mut a = vec![false; n];
            for &c in list {
                if world.contains(c) {
                    a[(c.y * world.width + c.x) as usize] = true;
                }
            }
            a
        });
        Self {
            reach_sq: robot.reach_sq(),
            // Resolving walks every cell within reach: skip a reach no file accepts.
            limits: (robot.max_reach > 0.0 && robot.max_reach <= 1024.0)
                .then(|| robot.motion_limits().ok())
                .flatten(),
            world,
            robot,
            blocked,
            anchor,
        }
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    fn index(&self, c: Cell) -> Option<usize> {
        self.world
            .contains(c)
            .then(|| (c.y * self.world.width + c.x) as usize)
    }

    /// Whether the cell is inside the grid.
    pub fn inside(&self, c: Cell) -> bool {
        self.world.contains(c)
    }

    /// Whether an inside cell is blocked by an obstacle (cells outside count as not blocked;
    /// the in-grid rule reports them).
    pub fn blocked(&self, c: Cell) -> bool {
        self.index(c).is_some_and(|i| self.blocked[i])
    }

    /// Index of the first obstacle blocking the cell.
    pub fn blocking_obstacle(&self, c: Cell) -> Option<usize> {
        self.world.obstacles.iter().position(|o| o.blocks(c))
    }

    /// Whether a foot may stand on the cell as far as anchors go: always when the world has
    /// no anchor list, otherwise only on listed cells.
    pub fn graspable(&self, c: Cell) -> bool {
        match (&self.anchor, self.index(c)) {
            (None, _) => true,
            (Some(a), Some(i)) => a[i],
            (Some(_), None) => false,
        }
    }

    /// The robot's physical limits (its motion model with the defaults filled in), or
    /// `None` when the model is invalid.
    pub fn limits(&self) -> Option<&Limits> {
        self.limits.as_ref()
    }

    /// `floor(max_reach^2)`.
    pub fn reach_sq(&self) -> i64 {
        self.reach_sq
    }

    /// Whether cell `a` is within boom reach of cell `b`.
    pub fn within_reach(&self, a: Cell, b: Cell) -> bool {
        a.dist_sq(b) <= self.reach_sq
    }

    /// The inside cells within reach of `c`, in x-major then y order.
    pub fn cells_within_reach(&self, c: Cell) -> impl Iterator<Item = Cell> + '_ {
        let r = self.robot.reach_cells();
        (c.x - r..=c.x + r)
            .flat_map(move |x| (c.y - r..=c.y + r).map(move |y| Cell::new(x, y)))
            .filter(move |&n| self.inside(n) && self.within_reach(n, c))
    }
}

#[cfg(test)]
mod blocked_tests {
    use super::*;
    use crate::model::Rect;

    #[test]
    fn blocked_cells_match_the_centre_rule_for_every_cell() {
        // Rectangles inside, across the border, outside, thin and degenerate.
        let rects = [
            ((2, 2), (4, 3)),
            ((-3, 5), (1, 9)),
            ((8, -2), (13, 1)),
            ((5, 5), (5, 8)),
            ((6, 6), (7, 7)),
            ((20, 20), (25, 25)),
            ((3, 9), (2, 11)),
        ];
        let mut w = World::empty(12, 12);
        w.obstacles = rects
            .iter()
            .map(|&(a, b)| Rect::new(Cell::from(a), Cell::from(b)))
            .collect();
        let env = Env::new(w.clone(), Robot::new(3.0));
        for y in -1..13 {
            for x in -1..13 {
                let c = Cell::new(x, y);
                let expect = w.contains(c) && w.obstacles.iter().any(|o| o.blocks(c));
                assert_eq!(env.blocked(c), expect, "{c}");
            }
        }
    }
}
