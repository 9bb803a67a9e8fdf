//! The configuration search through this crate's kernels and through the `pathfinding`
//! crate's, on the same successors and heuristic: time, peak memory, expansions.
//! One kernel per process so the peak resident size is its own:
//! `cargo run --release -p reach-core --example kernels -- {ours,pathfinding}-{astar,bfs}`
//! (A* on empty10 with the pattern heuristic; breadth-first search on an empty 6x6); add
//! `-cluttered` to an A* kernel for the cluttered 40x40 scenario.

use reach_core::exact::moves::MoveGen;
use reach_core::exact::packing::{Node, Packing};
use reach_core::exact::patterns::{PatternGoal, PatternShapes, Patterns, ALL_PAIRINGS};
use reach_core::planner::{Budget, Problem, Stats, Termination};
use reach_core::search::{astar, bfs, SearchEnd};
use reach_core::{Cell, Config, Env, Profile, Robot, World};
use std::time::Instant;

fn peak_rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(0.0, |kb| kb / 1024.0)
}

fn main() {
    let arg = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "ours-astar".into());
    let (which, problem) = match arg.strip_suffix("-cluttered") {
        Some(w) => {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../scenarios/cluttered.ron");
            let sc = reach_core::scenario::Scenario::load(&path).expect("scenario");
            (w.to_string(), sc.problem())
        }
        None => {
            let n = if arg.ends_with("bfs") { 6 } else { 10 };
            let env = Env::new(World::empty(n, n), Robot::new(5.0));
            let start = Config::default_stance(Cell::new(1, 1));
            let goal = Config::default_stance(Cell::new(n - 2, n - 2));
            (
                arg.clone(),
                Problem::new(env, Profile::paper(), start, goal),
            )
        }
    };
    let (start, goal) = (problem.start, problem.goal);
    let (w, h) = (problem.env.world().width, problem.env.world().height);
    let pk = Packing::new(&problem.env).expect("packs");
    let moves = MoveGen::new(&problem, pk);
    let term = Termination::start(Budget::default());
    let (s, g) = (pk.encode(&start).unwrap(), pk.encode(&goal).unwrap());
    let succ = |k: &u64| {
        let mut out = Vec::with_capacity(128);
        moves.successors(*k, None, &mut out);
        out.into_iter().map(|n: Node| n.key()).collect::<Vec<u64>>()
    };
    let t0 = Instant::now();
    let mut expanded = 0u64;
    let (len, label) = match which.as_str() {
        "ours-astar" | "pathfinding-astar" => {
            let shapes = PatternShapes::new(&moves).expect("paper profile");
            let window = (Cell::new(0, 0), Cell::new(w - 1, h - 1));
            let tables = Patterns::build(
                &moves,
                &shapes,
                PatternGoal::Config(goal),
                window,
                ALL_PAIRINGS,
                &term,
            )
            .expect("tables");
            let h = |k: &u64| tables.h(&pk, *k).unwrap_or(u32::MAX);
            if which == "ours-astar" {
                let mut stats = Stats::default();
                let end = astar(s, succ, h, |k| *k == g, &term, &mut stats);
                expanded = stats.expanded;
                let SearchEnd::Found(p) = end else {
                    panic!("{end:?}")
                };
                (p.len() - 1, "reach_core::search::astar")
            } else {
                let (p, _) = pathfinding::directed::astar::astar(
                    &s,
                    |k| {
                        expanded += 1;
                        succ(k).into_iter().map(|c| (c, 1u32))
                    },
                    h,
                    |k| *k == g,
                )
                .expect("plan");
                (p.len() - 1, "pathfinding::directed::astar::astar")
            }
        }
        "ours-bfs" => {
            let mut stats = Stats::default();
            let end = bfs(s, succ, |k| *k == g, &term, &mut stats);
            expanded = stats.expanded;
            let SearchEnd::Found(p) = end else {
                panic!("{end:?}")
            };
            (p.len() - 1, "reach_core::search::bfs")
        }
        "pathfinding-bfs" => {
            let p = pathfinding::directed::bfs::bfs(
                &s,
                |k| {
                    expanded += 1;
                    succ(k)
                },
                |k| *k == g,
            )
            .expect("plan");
            (p.len() - 1, "pathfinding::directed::bfs::bfs")
        }
        other => panic!("unknown kernel {other}"),
    };
    println!(
        "{label} on {arg}: plan {len}, expanded {expanded}, {:.3} s, peak rss {:.0} MB",
        t0.elapsed().as_secs_f64(),
        peak_rss_mb()
    );
}
