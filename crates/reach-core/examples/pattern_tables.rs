//! The pattern tables of one scenario, measured: the shapes' and tables' bytes and build
//! times, the pairs per projection, the states settled and the bound at the start.
//! `cargo run --release -p reach-core --example pattern_tables -- SCENARIO.ron [PAIRINGS [CAP]]`
//! (`PAIRINGS`: indices into `PAIRINGS` separated by commas, default `0,1`; `CAP`: a level
//! cap, the Dijkstra stopped after that level).

use reach_core::exact::moves::MoveGen;
use reach_core::exact::packing::Packing;
use reach_core::exact::patterns::{CellMask, PatternGoal, PatternShapes, Patterns, TableSpec};
use reach_core::planner::{Budget, Termination};
use reach_core::scenario::Scenario;
use reach_core::Cell;
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .expect("usage: pattern_tables SCENARIO.ron [PAIRINGS]");
    let pairings: Vec<usize> = args
        .next()
        .unwrap_or_else(|| "0,1".into())
        .split(',')
        .map(|p| p.parse().expect("a pairing index"))
        .collect();
    let cap: Option<u8> = args.next().map(|c| c.parse().expect("a level cap"));
    let problem = Scenario::load(std::path::Path::new(&path))
        .expect("scenario")
        .problem();
    let pk = Packing::new(&problem.env).expect("packs");
    let moves = MoveGen::new(&problem, pk);
    let term = Termination::start(Budget::default());
    let t0 = Instant::now();
    let Some(shapes) = PatternShapes::new(&moves) else {
        println!("no pattern tables for this problem (profile or reach)");
        return;
    };
    println!(
        "reach {} cells, {:?}: shapes {:.1} MB in {:.2} s, pairs per projection {:?}",
        pk.reach_cells(),
        shapes.tension(),
        shapes.bytes() as f64 / 1e6,
        t0.elapsed().as_secs_f64(),
        shapes.pair_counts()
    );
    let (w, h) = (problem.env.world().width, problem.env.world().height);
    let window = (Cell::new(0, 0), Cell::new(w - 1, h - 1));
    let t1 = Instant::now();
    let goal = PatternGoal::Config(problem.goal);
    let spec = TableSpec {
        cap,
        ..TableSpec::new(goal, window, &pairings)
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(2));
    let cells = CellMask::new(&moves);
    let (tables, _held) =
        Patterns::build_spec(&pk, &shapes, &cells, &spec, threads, &term).expect("tables");
    let start = pk.encode(&problem.start).expect("packs");
    println!(
        "pairings {pairings:?}, cap {cap:?}: tables {:.1} MB in {:.2} s, {} states settled, {} edge tests, h(start) {:?}",
        tables.bytes() as f64 / 1e6,
        t1.elapsed().as_secs_f64(),
        tables.counts.settled,
        tables.counts.edge_tests,
        tables.h(&pk, start)
    );
}
