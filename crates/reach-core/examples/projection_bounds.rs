//! How tight can a bound built from projections onto some of the feet be under `strict`?
//! On an empty world small enough to search whole, the exact distance of every
//! configuration to a goal stance (breadth-first over `Profile::check_move`; strict moves
//! are reversible) against the pattern tables and three bounds computed on exact images of
//! that state space (so at least as tight as any table of the same projection):
//!
//! - `tables`: the pattern tables `astar` and `auto` read (pairings 0 and 1);
//! - `pairs`: the tables' combination on exact images, the largest over all three pairings
//!   of `ceil((d_ij + d_kl) / 2)`, each pattern counting its body moves 1 and its feet's 2;
//! - `triples`: the four projections onto three feet with the costs shared out evenly
//!   (body moves 3, each of the three feet's moves 4, the fourth foot's 0), `ceil(sum / 12)`;
//! - `triple+foot`: the largest over the dropped foot `l` of the projection onto the other
//!   three (every move of theirs and of the body 1) plus that onto `l` alone (its moves 1).
//!
//! `cargo run --release -p reach-core --example projection_bounds -- [WIDTH [HEIGHT [REACH [LOAD]]]]`
//! (defaults 14, 7, 2.5, 0; the goal is the default stance with the body at (2, HEIGHT / 2);
//! `LOAD` newtons pull the body down, as `robot.load: (0, -LOAD)`).
//! Figures in `docs/strict.md`, "The bound with three feet".

use reach_core::exact::moves::MoveGen;
use reach_core::exact::packing::Packing;
use reach_core::exact::patterns::{CellMask, PatternGoal, PatternShapes, Patterns, TableSpec};
use reach_core::planner::{Budget, Termination};
use reach_core::rules::Profile;
use reach_core::{Cell, Config, Env, Limb, Problem, Robot, World};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, VecDeque};

/// A projected configuration: the body and the kept feet's cells (`i32::MIN` for the rest).
type Key = [i32; 10];

/// A strict move: from, to, and the index in `Limb::ALL` of the limb it moves.
type Move = (Config, Config, usize);

fn main() {
    let mut args = std::env::args().skip(1);
    let mut next = |default: f64| {
        args.next()
            .map_or(default, |a| a.parse().expect("a number"))
    };
    let (w, h, reach) = (next(14.0) as i32, next(7.0) as i32, next(2.5));
    let load = next(0.0);
    let mut robot = Robot::new(reach);
    if load != 0.0 {
        robot.motion.load = Some([0.0, -load]);
    }
    let env = Env::new(World::empty(w, h), robot);
    let goal = Config::default_stance(Cell::new(2, h / 2));
    let (dist, edges) = exact_distances(&env, goal);
    println!(
        "{w}x{h}, reach {reach}: {} configurations, {} moves",
        dist.len(),
        edges.len()
    );

    let pairs = [(0, 1), (2, 3), (0, 2), (1, 3), (0, 3), (1, 2)];
    let pair_d: Vec<_> = pairs
        .iter()
        .map(|&(i, j)| {
            (
                vec![i, j],
                image(goal, &edges, &[i, j], costs(&[i, j], 2, 1)),
            )
        })
        .collect();
    let rest = |l: usize| -> Vec<usize> { (0..4).filter(|&f| f != l).collect() };
    let even: Vec<_> = (0..4)
        .map(|l| {
            (
                rest(l),
                image(goal, &edges, &rest(l), costs(&rest(l), 4, 3)),
            )
        })
        .collect();
    let three: Vec<_> = (0..4)
        .map(|l| {
            (
                rest(l),
                image(goal, &edges, &rest(l), costs(&rest(l), 1, 1)),
            )
        })
        .collect();
    let one: Vec<_> = (0..4)
        .map(|l| (vec![l], image(goal, &edges, &[l], costs(&[l], 1, 0))))
        .collect();
    let at = |p: &(Vec<usize>, HashMap<Key, u32>), c: &Config| p.1[&key(c, &p.0)];
    let tables = Tables::new(&env, goal);

    let bounds = |c: &Config| -> [u32; 4] {
        let pair = (0..3)
            .map(|k| (at(&pair_d[2 * k], c) + at(&pair_d[2 * k + 1], c)).div_ceil(2))
            .max()
            .unwrap_or(0);
        let triples = even.iter().map(|p| at(p, c)).sum::<u32>().div_ceil(12);
        let plus = (0..4)
            .map(|l| at(&three[l], c) + at(&one[l], c))
            .max()
            .unwrap_or(0);
        [tables.h(c), pair, triples, plus]
    };
    let (mut sum_d, mut sums, mut above) = (0u64, [0u64; 4], [0usize; 4]);
    let mut stances = Vec::new();
    for (c, &d) in &dist {
        let b = bounds(c);
        for k in 0..4 {
            sums[k] += u64::from(b[k]);
            above[k] += usize::from(b[k] > d);
        }
        sum_d += u64::from(d);
        if *c == Config::default_stance(c.body) {
            stances.push((c.body.x, c.body.y, d, b));
        }
    }
    let n = dist.len() as f64;
    println!(
        "mean over all: optimum {:.3}, tables {:.3}, pairs {:.3}, triples {:.3}, triple+foot {:.3}",
        sum_d as f64 / n,
        sums[0] as f64 / n,
        sums[1] as f64 / n,
        sums[2] as f64 / n,
        sums[3] as f64 / n
    );
    // Every bound is admissible; a count above 0 is a bug in this example.
    println!("above the optimum: {above:?}");
    stances.sort();
    println!("default stances (body x, y): optimum, tables, pairs, triples, triple+foot");
    for (x, y, d, b) in stances.iter().filter(|s| s.1 == h / 2) {
        println!("  ({x}, {y}): {d}, {}, {}, {}, {}", b[0], b[1], b[2], b[3]);
    }
}

/// The pattern tables of `astar` and `auto` (pairings 0 and 1) toward `goal`.
struct Tables {
    pk: Packing,
    tables: Patterns,
}

impl Tables {
    fn new(env: &Env, goal: Config) -> Self {
        let problem = Problem::new(env.clone(), Profile::strict(), goal, goal);
        let pk = Packing::new(env).expect("the world packs");
        let moves = MoveGen::new(&problem, pk);
        let shapes = PatternShapes::new(&moves).expect("shapes at this reach");
        let world = env.world();
        let window = (
            Cell::new(0, 0),
            Cell::new(world.width - 1, world.height - 1),
        );
        let spec = TableSpec::new(PatternGoal::Config(goal), window, &[0, 1]);
        let term = Termination::start(Budget::default());
        let cells = CellMask::new(&moves);
        let (tables, _held) =
            Patterns::build_spec(&pk, &shapes, &cells, &spec, 2, &term).expect("tables");
        Self { pk, tables }
    }

    fn h(&self, c: &Config) -> u32 {
        let key = self.pk.encode(c).expect("packs");
        self.tables
            .h(&self.pk, key)
            .expect("no dead end: every state reaches the goal")
    }
}

/// Costs per limb (indices of `Limb::ALL`, the body last): `foot` for the kept feet,
/// `body` for the body, 0 for the others.
fn costs(kept: &[usize], foot: u32, body: u32) -> [u32; 5] {
    let mut c = [0; 5];
    for &f in kept {
        c[f] = foot;
    }
    c[4] = body;
    c
}

fn key(c: &Config, kept: &[usize]) -> Key {
    let mut k = [i32::MIN; 10];
    k[..2].copy_from_slice(&[c.body.x, c.body.y]);
    for &f in kept {
        k[2 + 2 * f] = c.feet[f].x;
        k[3 + 2 * f] = c.feet[f].y;
    }
    k
}

/// Exact distances to `goal` of every configuration that reaches it under `strict`, and
/// every strict move between them (with the index of the limb it moves).
fn exact_distances(env: &Env, goal: Config) -> (HashMap<Config, u32>, Vec<Move>) {
    let strict = Profile::strict();
    assert!(strict.is_legal(env, &goal), "the goal stance is not legal");
    let mut dist = HashMap::from([(goal, 0u32)]);
    let mut edges = Vec::new();
    let mut queue = VecDeque::from([goal]);
    while let Some(c) = queue.pop_front() {
        let d = dist[&c];
        for (k, limb) in Limb::ALL.into_iter().enumerate() {
            let around = if limb == Limb::Body {
                c.feet[0]
            } else {
                c.body
            };
            for to in env.cells_within_reach(around) {
                if to == c.get(limb) || strict.check_move(env, &c, limb, to).is_err() {
                    continue;
                }
                let n = c.with(limb, to);
                edges.push((c, n, k));
                dist.entry(n).or_insert_with(|| {
                    queue.push_back(n);
                    d + 1
                });
            }
        }
    }
    (dist, edges)
}

/// Distances to the goal's image in the image of the move graph on the `kept` feet, each
/// move costing `cost` of the limb it moves (Dijkstra; the moves are reversible).
fn image(goal: Config, edges: &[Move], kept: &[usize], cost: [u32; 5]) -> HashMap<Key, u32> {
    let mut adj: HashMap<Key, Vec<(Key, u32)>> = HashMap::new();
    for (a, b, limb) in edges {
        let (ka, kb) = (key(a, kept), key(b, kept));
        if ka != kb {
            adj.entry(ka).or_default().push((kb, cost[*limb]));
        }
    }
    let g = key(&goal, kept);
    let mut d = HashMap::from([(g, 0u32)]);
    let mut heap = BinaryHeap::from([Reverse((0u32, g))]);
    while let Some(Reverse((dk, k))) = heap.pop() {
        if d[&k] < dk {
            continue;
        }
        for &(n, c) in adj.get(&k).into_iter().flatten() {
            if d.get(&n).is_none_or(|&old| dk + c < old) {
                d.insert(n, dk + c);
                heap.push(Reverse((dk + c, n)));
            }
        }
    }
    d
}
