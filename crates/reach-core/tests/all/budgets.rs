//! Time budgets and the cancel flag, tested without timing anything: a clock injected into
//! the `Termination` counts how often the solve reads it and jumps past `max_seconds` at a
//! chosen read, so each test stops a solve at an exact point (in table building, in a
//! `hybrid` segment, in a `greedy-recover` recovery) and checks that it stops there.

use reach_core::exact::moves::MoveGen;
use reach_core::exact::packing::Packing;
use reach_core::exact::patterns::{PatternGoal, PatternShapes, Patterns, Tension, ALL_PAIRINGS};
use reach_core::plan::check_plan;
use reach_core::plan::PlanFile;
use reach_core::planner::{
    planner_by_name, Budget, Clock, Limit, Outcome, Planner, PlannerSettings, Status, Termination,
    PLANNER_NAMES,
};
use reach_core::scenario::Scenario;
use reach_core::Cell;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;

use crate::support;

fn planner(name: &str, sc: &Scenario) -> Box<dyn Planner> {
    let settings = PlannerSettings {
        name: name.into(),
        ..sc.planner.clone()
    };
    planner_by_name(&settings).expect("registered")
}

/// A clock that reads 0 s until its `fire_at`-th reading and 1000 s from then on, and
/// counts its readings.
#[derive(Clone)]
struct Alarm {
    reads: Arc<AtomicU64>,
}

impl Alarm {
    fn new(fire_at: u64) -> (Self, Clock) {
        let reads = Arc::new(AtomicU64::new(0));
        let r = Arc::clone(&reads);
        let clock: Clock = Arc::new(move || {
            let n = r.fetch_add(1, Ordering::Relaxed) + 1;
            if n >= fire_at {
                1000.0
            } else {
                0.0
            }
        });
        (Self { reads }, clock)
    }

    fn reads(&self) -> u64 {
        self.reads.load(Ordering::Relaxed)
    }
}

/// A termination with a 1 s budget on the alarm clock firing at read `fire_at` (and caps
/// on expansions and memory, so that the uninformed searches end without it).
fn alarm(fire_at: u64) -> (Alarm, Termination) {
    let (a, clock) = Alarm::new(fire_at);
    let budget = Budget {
        max_seconds: Some(1.0),
        max_expansions: Some(3_000),
        max_memory_mb: Some(256),
    };
    (a, Termination::start(budget).with_clock(clock))
}

/// Solves with the clock firing at `fire_at`; returns the outcome and how many more times
/// the clock was read after it fired (each loop stops at its next reading, then the solve
/// unwinds and `finish` reads it once for `stats.seconds`).
/// A fresh planner each time: a planner's table cache keeps its tables between its solves,
/// so a second solve with the same planner reads the clock less often.
fn solve_until(name: &str, sc: &Scenario, fire_at: u64) -> (Outcome, u64) {
    let p = planner(name, sc);
    let (a, term) = alarm(fire_at);
    let o = p.solve_with(&sc.problem(), &term);
    let plan = PlanFile::from_outcome(sc, p.name(), &o);
    if let Err(v) = check_plan(&plan) {
        panic!("{} stopped at read {fire_at}: {v}", p.name());
    }
    (o, a.reads().saturating_sub(fire_at))
}

/// Whether the time limit stopped the solve: a status that says so, or (`auto`, whose
/// budget ending with a plan in hand is its normal end) a plan with `stopped` set.
fn stopped_by_time(o: &Outcome) -> bool {
    o.stopped == Some(Limit::Seconds) && o.status.reaches_goal()
        || stopped_by_time_status(&o.status)
}

fn stopped_by_time_status(s: &Status) -> bool {
    matches!(
        s,
        Status::BudgetExhausted {
            limit: Limit::Seconds,
            ..
        } | Status::SeedKept {
            limit: Limit::Seconds,
            ..
        }
    )
}

/// Pattern tables read the clock for every window cell while they classify states and
/// every 1024 states settled, so a time limit stops them within a few microseconds of work
/// (they read it only every 65,536 states before, and never while classifying).
#[test]
fn table_building_reads_the_clock_often_and_stops_when_it_fires() {
    let p = support::scenario("cluttered.ron").problem();
    let moves = MoveGen::new(&p, Packing::new(&p.env).unwrap());
    let shapes = PatternShapes::new(&moves).expect("paper profile");
    let window = (Cell::new(0, 0), Cell::new(39, 39));
    let goal = PatternGoal::Config(p.goal);
    let (a, term) = alarm(u64::MAX);
    let tables = Patterns::build(&moves, &shapes, goal, window, ALL_PAIRINGS, &term)
        .expect("the alarm never fires");
    let cells = 40 * 40;
    // One reading per cell and table, one per 1024 states settled in each table.
    let at_least = 6 * cells + tables.counts.settled / 1024 - 6;
    assert!(
        a.reads() >= at_least,
        "{} reads, {at_least} expected",
        a.reads()
    );
    for fire_at in [1, 100, 5_000, 9_000, a.reads() / 2, a.reads() - 1] {
        let (b, term) = alarm(fire_at);
        let r = Patterns::build(&moves, &shapes, goal, window, ALL_PAIRINGS, &term);
        assert_eq!(r.err(), Some(Limit::Seconds), "fired at {fire_at}");
        // The build that saw it stops; the other thread stops at its next check.
        assert!(
            b.reads() - fire_at <= 2,
            "{} reads after firing",
            b.reads() - fire_at
        );
    }
}

/// The pattern shapes read the clock for every offset of a projection's first foot and
/// every 64 pairs' body moves, so a time limit stops a projection part-way: at reach 7 one
/// projection takes some 0.3 s, and `auto` at `--max-seconds 0.2` ran to 0.57 s (a fresh
/// `reach gen` map, strict, reach 7) when the clock was read between projections only.
#[test]
fn pattern_shapes_read_the_clock_within_a_projection_and_stop_when_it_fires() {
    let p = support::scenario("empty10.ron").problem();
    let moves = MoveGen::new(&p, Packing::new(&p.env).unwrap());
    let tension = Tension::of(&p.profile, &p.env).expect("paper has admissible tables");
    let all: Vec<usize> = (0..6).collect();
    let build = |term: &Termination| -> Result<(), Limit> {
        let (shapes, _held) =
            PatternShapes::budgeted(&moves.packing(), moves.reach_sq(), tension, term)?
                .expect("reach 5 fits the masks");
        shapes.ensure(&all, 2, term).map(|_| ())
    };
    let (a, term) = alarm(u64::MAX);
    build(&term).expect("the alarm never fires");
    // Six projections, each reading it once per offset of its first foot (the offsets
    // within reach: more than half of the (2 * 5 + 1)^2 of the square).
    let offsets = moves.packing().offsets() as u64;
    assert!(
        a.reads() >= 6 * offsets / 2,
        "{} reads for 6 projections of {offsets} offsets",
        a.reads()
    );
    for fire_at in [1, 2, 50, a.reads() / 2, a.reads() - 1] {
        let (b, term) = alarm(fire_at);
        assert_eq!(build(&term), Err(Limit::Seconds), "fired at {fire_at}");
        // The thread that saw it stops; the other stops at its next check.
        assert!(
            b.reads() - fire_at <= 2,
            "{} reads after firing at {fire_at}",
            b.reads() - fire_at
        );
    }
}

/// Every planner on empty10, stopped at many points of its solve (setup, table building,
/// search, segments): each reports the time limit, keeps only moves that check, and reads
/// the clock at most a few times after it fired.
#[test]
fn every_planner_stops_where_the_clock_fires() {
    let sc = support::scenario("empty10.ron");
    for name in PLANNER_NAMES {
        let p = planner(name, &sc);
        let (a, term) = alarm(u64::MAX);
        let full = p.solve_with(&sc.problem(), &term);
        let total = a.reads();
        assert!(
            total >= full.stats.expanded,
            "{name}: {total} reads for {} expansions",
            full.stats.expanded
        );
        // Up to 12/13 of the way: at the very end the full solve stops by its own caps.
        let points: Vec<u64> = (1..=12).map(|k| 1 + total * k / 13).collect();
        for fire_at in points {
            let (o, after) = solve_until(name, &sc, fire_at);
            assert!(
                stopped_by_time(&o),
                "{name} fired at read {fire_at} of {total}: {}",
                o.status
            );
            // `auto` unwinds through two phases that each report once (greedy-recover's
            // solve inside it, then its own), so it may read the clock twice more.
            let allowed = if *name == "auto" { 5 } else { 3 };
            assert!(
                after <= allowed,
                "{name}: {after} reads after firing at {fire_at}"
            );
        }
    }
}

/// `hybrid` stopped in a later segment keeps the segments it finished; `greedy-recover`
/// stopped while a recovery search runs (under `strict` it recovers 11 times on empty10)
/// stops in that search.
#[test]
fn segments_and_recoveries_stop_where_the_clock_fires() {
    let sc = support::scenario("cluttered.ron");
    let hybrid = planner("hybrid", &sc);
    let (a, term) = alarm(u64::MAX);
    let full = hybrid.solve_with(&sc.problem(), &term);
    assert!(full.status.is_solved());
    let total = a.reads();
    let (o, _) = solve_until("hybrid", &sc, total * 3 / 4);
    assert!(stopped_by_time(&o), "{}", o.status);
    assert!(
        !o.steps.is_empty() && o.steps.len() < full.steps.len(),
        "{} of {} steps kept",
        o.steps.len(),
        full.steps.len()
    );
    assert_eq!(o.steps[..], full.steps[..o.steps.len()]);

    let sc = support::scenario("empty10-strict.ron");
    let recover = planner("greedy-recover", &sc);
    let (a, term) = alarm(u64::MAX);
    let full = recover.solve_with(&sc.problem(), &term);
    // 11 since the recoveries use the strict back end (its successor order breaks ties
    // differently from the generic path's, which gave 10).
    assert_eq!(full.stats.recoveries, 11);
    let total = a.reads();
    let mut in_recovery = 0;
    for fire_at in 1..total {
        let (o, after) = solve_until("greedy-recover", &sc, fire_at);
        assert!(stopped_by_time(&o), "read {fire_at}: {}", o.status);
        assert!(after <= 3, "{after} reads after firing at {fire_at}");
        // Stopped inside a recovery: the moves kept end where the gait got stuck, and that
        // recovery is counted.
        if o.stats.recoveries > 0 && o.steps.len() < full.steps.len() {
            in_recovery += 1;
        }
    }
    assert!(in_recovery > 10, "{in_recovery} stops during recoveries");
}

/// The cancel flag the caller owns stops every planner, raised before the solve or while
/// it runs (here from the clock, at a chosen reading), and is reported as its own limit.
#[test]
fn the_cancel_flag_stops_every_planner() {
    let sc = support::scenario("cluttered.ron");
    for name in PLANNER_NAMES {
        let p = planner(name, &sc);
        let flag = Arc::new(AtomicBool::new(true));
        let term = Termination::start(Budget::default()).with_cancel(Arc::clone(&flag));
        let o = p.solve_with(&sc.problem(), &term);
        assert!(
            matches!(
                o.status,
                Status::BudgetExhausted {
                    limit: Limit::Cancelled,
                    ..
                }
            ),
            "{name}: {}",
            o.status
        );
        assert_eq!(o.status.code(), "budget_exhausted");
        assert!(o.status.to_string().contains("cancelled"), "{}", o.status);

        let flag = Arc::new(AtomicBool::new(false));
        let raise = Arc::clone(&flag);
        let reads = Arc::new(AtomicU64::new(0));
        let r = Arc::clone(&reads);
        let clock: Clock = Arc::new(move || {
            if r.fetch_add(1, Ordering::Relaxed) == 200 {
                raise.store(true, Ordering::Relaxed);
            }
            0.0
        });
        let term = Termination::start(Budget::default())
            .with_cancel(flag)
            .with_clock(clock);
        let o = p.solve_with(&sc.problem(), &term);
        let done = o.status.is_solved() && reads.load(Ordering::Relaxed) <= 201;
        let cancelled = matches!(
            o.status,
            Status::BudgetExhausted {
                limit: Limit::Cancelled,
                ..
            } | Status::SeedKept {
                limit: Limit::Cancelled,
                ..
            }
        );
        assert!(done || cancelled, "{name}: {}", o.status);
    }
}
