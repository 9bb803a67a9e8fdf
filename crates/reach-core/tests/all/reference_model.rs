//! A slow, obviously-correct reimplementation of the paper profile in floating point with
//! textbook algorithms, and a property test that it judges random configurations exactly as
//! the library's constraint checks do. All coordinates are half-integers, so every float
//! operation here is exact.

use proptest::prelude::*;
use reach_core::{Cell, Config, Env, Profile, Rect, Robot, World};

type P = (f64, f64);

fn cross(o: P, a: P, b: P) -> f64 {
    (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
}

fn on_segment(p: P, a: P, b: P) -> bool {
    cross(a, b, p) == 0.0
        && p.0 >= a.0.min(b.0)
        && p.0 <= a.0.max(b.0)
        && p.1 >= a.1.min(b.1)
        && p.1 <= a.1.max(b.1)
}

/// Closed segments intersect: proper crossing, or an end point of one on the other.
fn intersects(a: P, b: P, c: P, d: P) -> bool {
    let (d1, d2, d3, d4) = (
        cross(c, d, a),
        cross(c, d, b),
        cross(a, b, c),
        cross(a, b, d),
    );
    (d1 * d2 < 0.0 && d3 * d4 < 0.0)
        || on_segment(a, c, d)
        || on_segment(b, c, d)
        || on_segment(c, a, b)
        || on_segment(d, a, b)
}

fn legal_reference(world: &World, reach: f64, cfg: &Config) -> bool {
    let cells = cfg.cells();
    // Inside the grid.
    if cells
        .iter()
        .any(|c| c.x < 0 || c.y < 0 || c.x >= world.width || c.y >= world.height)
    {
        return false;
    }
    // Not on an obstacle: the centre in the closed rectangle.
    let centre = |c: Cell| (f64::from(c.x) + 0.5, f64::from(c.y) + 0.5);
    for c in cells {
        let (x, y) = centre(c);
        for o in &world.obstacles {
            if x >= f64::from(o.min.x)
                && x <= f64::from(o.max.x)
                && y >= f64::from(o.min.y)
                && y <= f64::from(o.max.y)
            {
                return false;
            }
        }
    }
    // Distinct cells.
    for i in 0..5 {
        for j in 0..i {
            if cells[i] == cells[j] {
                return false;
            }
        }
    }
    // Reach, measured as the reference does: Euclidean distance between cell coordinates.
    for f in cfg.feet {
        let d = (f64::from(f.x - cfg.body.x).powi(2) + f64::from(f.y - cfg.body.y).powi(2)).sqrt();
        if d > reach {
            return false;
        }
    }
    // Bounding box, strictly.
    let xs: Vec<i32> = cfg.feet.iter().map(|f| f.x).collect();
    let ys: Vec<i32> = cfg.feet.iter().map(|f| f.y).collect();
    let (bx, by) = (cfg.body.x, cfg.body.y);
    if !(*xs.iter().min().unwrap() < bx && bx < *xs.iter().max().unwrap()) {
        return false;
    }
    if !(*ys.iter().min().unwrap() < by && by < *ys.iter().max().unwrap()) {
        return false;
    }
    let offsets = [(0.0, 1.0), (1.0, 1.0), (0.0, 0.0), (1.0, 0.0)];
    let legs: Vec<(P, P)> = (0..4)
        .map(|i| {
            (
                (f64::from(bx) + offsets[i].0, f64::from(by) + offsets[i].1),
                centre(cfg.feet[i]),
            )
        })
        .collect();
    // Legs clear of the body's plus.
    let (x0, y0) = (f64::from(bx), f64::from(by));
    let h = ((x0, y0 + 0.5), (x0 + 1.0, y0 + 0.5));
    let v = ((x0 + 0.5, y0), (x0 + 0.5, y0 + 1.0));
    for &(a, b) in &legs {
        if intersects(a, b, h.0, h.1) || intersects(a, b, v.0, v.1) {
            return false;
        }
    }
    // Legs pairwise disjoint.
    for i in 0..4 {
        for j in 0..i {
            if intersects(legs[i].0, legs[i].1, legs[j].0, legs[j].1) {
                return false;
            }
        }
    }
    true
}

fn cell_in(n: i32) -> impl Strategy<Value = Cell> {
    (-1..=n, -1..=n).prop_map(|(x, y)| Cell::new(x, y))
}

/// Configurations near a body cell, so that a fair share of them is legal.
fn config_near(n: i32) -> impl Strategy<Value = Config> {
    (
        1..n - 1,
        1..n - 1,
        prop::array::uniform4((-4i32..=4, -4i32..=4)),
    )
        .prop_map(|(bx, by, offs)| {
            let body = Cell::new(bx, by);
            Config::new(offs.map(|(dx, dy)| body.offset(dx, dy)), body)
        })
}

fn world() -> World {
    World {
        width: 12,
        height: 10,
        obstacles: vec![
            Rect::new(Cell::new(7, 6), Cell::new(9, 9)),
            Rect::new(Cell::new(1, 1), Cell::new(3, 2)),
        ],
        anchors: None,
        stations: Vec::new(),
        grasp: None,
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20_000, ..ProptestConfig::default() })]

    #[test]
    fn library_agrees_with_the_reference_on_nearby_configurations(cfg in config_near(12), reach in prop::sample::select(vec![2.0, 2.5, 3.0, 5.0])) {
        let w = world();
        let env = Env::new(w.clone(), Robot::new(reach));
        prop_assert_eq!(Profile::paper().is_legal(&env, &cfg), legal_reference(&w, reach, &cfg), "{}", cfg);
    }

    #[test]
    fn library_agrees_with_the_reference_anywhere(feet in prop::array::uniform4(cell_in(12)), body in cell_in(12)) {
        let w = world();
        let cfg = Config::new(feet, body);
        let env = Env::new(w.clone(), Robot::new(5.0));
        prop_assert_eq!(Profile::paper().is_legal(&env, &cfg), legal_reference(&w, 5.0, &cfg), "{}", cfg);
    }
}

/// The proptest above must see both verdicts often, or it proves little.
#[test]
fn nearby_configurations_are_often_legal() {
    let w = world();
    let env = Env::new(w.clone(), Robot::new(5.0));
    let mut legal = 0;
    let mut total = 0;
    for bx in 2..10 {
        for by in 2..8 {
            let body = Cell::new(bx, by);
            for dx in -2..=2 {
                for dy in -2..=2 {
                    let mut c = Config::default_stance(body);
                    c.feet[1] = body.offset(dx, dy);
                    total += 1;
                    let ok = Profile::paper().is_legal(&env, &c);
                    assert_eq!(ok, legal_reference(&w, 5.0, &c), "{c}");
                    legal += usize::from(ok);
                }
            }
        }
    }
    assert!(
        legal > total / 10 && legal < total,
        "{legal} of {total} legal"
    );
}
