//! The anytime contract of `auto` on small worlds whose optimum an independent
//! breadth-first search over `Profile::check_move` gives: every incumbent is a legal plan
//! (by the independent checker) from the start to the goal, never longer than the one
//! before; every lower bound, at every point and at the end, is at most the optimum; a plan
//! reported `optimal` has the optimum's length, a `bounded` one is within its factor. Under
//! `paper` and `strict`, with and without obstacles, run to the end and stopped early.

use crate::support::{env, scenario, stance};
use reach_core::plan::{check_plan, PlanFile};
use reach_core::planner::{
    Auto, Budget, Clock, GreedyRecover, Outcome, Planner, Problem, Quality, Status, Termination,
};
use reach_core::{Config, Env, Limb, Profile, ProfileName};
use rustc_hash::FxHashMap;
use std::collections::VecDeque;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, OnceLock};

/// The fewest actions from `start` to `goal` (`None`: unreachable), by a breadth-first
/// search that asks the profile about every candidate move to a configuration not yet
/// reached (one already reached has its distance) and skips nothing else. It stops when it
/// first generates the goal, whose distance is then final: a breadth-first search reaches
/// each configuration first at its fewest actions.
fn optimum(e: &Env, profile: &Profile, start: Config, goal: Config) -> Option<u32> {
    if start == goal {
        return Some(0);
    }
    let mut d = FxHashMap::from_iter([(start, 0u32)]);
    let mut queue = VecDeque::from([start]);
    while let Some(c) = queue.pop_front() {
        let dc = d[&c];
        for limb in Limb::ALL {
            let around = if limb == Limb::Body {
                c.feet[0]
            } else {
                c.body
            };
            for to in e.cells_within_reach(around) {
                if to == c.get(limb) {
                    continue;
                }
                let next = c.with(limb, to);
                if d.contains_key(&next) || profile.check_move(e, &c, limb, to).is_err() {
                    continue;
                }
                if next == goal {
                    return Some(dc + 1);
                }
                d.insert(next, dc + 1);
                queue.push_back(next);
            }
        }
    }
    None
}

/// Worlds large enough that `auto` improves on its first plan, small enough for the BFS.
/// Built once per profile and shared by the tests: the BFS over every configuration is
/// most of this file's time (three tests use each profile's worlds).
fn problems(profile: ProfileName) -> &'static [(String, Problem, Option<u32>)] {
    static PAPER: OnceLock<Vec<(String, Problem, Option<u32>)>> = OnceLock::new();
    static STRICT: OnceLock<Vec<(String, Problem, Option<u32>)>> = OnceLock::new();
    let cell = match profile {
        ProfileName::Paper => &PAPER,
        ProfileName::Strict => &STRICT,
        other => panic!("no worlds for {other}"),
    };
    cell.get_or_init(|| build_problems(profile))
}

fn build_problems(profile: ProfileName) -> Vec<(String, Problem, Option<u32>)> {
    let mut out = Vec::new();
    for (size, reach, obstacles, a, b) in [
        (7, 2.5, &[][..], (2, 2), (4, 4)),
        (8, 2.5, &[((4, 0), (5, 3))][..], (2, 2), (5, 5)),
        (7, 3.0, &[][..], (2, 3), (4, 3)),
        (9, 2.5, &[((3, 3), (5, 5))][..], (2, 2), (6, 6)),
        (8, 3.0, &[][..], (2, 2), (5, 5)),
    ] {
        let e = env(size, size, obstacles, reach);
        let (s, g) = (stance(a.0, a.1), stance(b.0, b.1));
        let p = Problem::new(e.clone(), Profile::new(profile), s, g);
        if p.validate().is_ok() {
            let opt = optimum(&e, &Profile::new(profile), s, g);
            out.push((
                format!("{profile} {size}x{size} r{reach} {a:?}->{b:?}"),
                p,
                opt,
            ));
        }
    }
    out
}

/// The first false claim of an outcome, if any.
fn false_claim(p: &Problem, o: &Outcome, opt: Option<u32>) -> Option<String> {
    let file = PlanFile::new("anytime", p, "auto", o);
    if let Err(v) = check_plan(&file) {
        return Some(format!("plan fails the checker: {v}"));
    }
    if let (Some(b), Some(opt)) = (o.lower_bound, opt) {
        if b > opt {
            return Some(format!("lower bound {b} above the optimum {opt}"));
        }
    }
    let len = o.steps.len();
    match (&o.status, opt) {
        (Status::Solved { .. }, _) if !file.reached_goal => Some("solved off the goal".into()),
        (Status::Solved { .. }, None) => Some("a plan where none exists".into()),
        (Status::Solved { quality }, Some(opt)) => match *quality {
            Quality::Optimal if len != opt as usize => Some(format!("optimal with {len}")),
            Quality::Bounded { factor } if len as f64 > factor * f64::from(opt) + 1e-9 => {
                Some(format!("within {factor} with {len}"))
            }
            _ => None,
        },
        (Status::Infeasible { .. }, Some(_)) => Some("infeasible, yet a plan exists".into()),
        (
            Status::BudgetExhausted {
                lower_bound: Some(b),
                ..
            },
            Some(opt),
        ) if *b > opt => Some(format!("any plan has at least {b}")),
        _ => None,
    }
}

fn contract_holds(profile: ProfileName, auto: &Auto) {
    let ps = problems(profile);
    assert!(ps.len() >= 4, "{profile}: {} valid problems", ps.len());
    let started = std::time::Instant::now();
    let mut improved = 0;
    let mut proved = 0;
    for (name, p, opt) in ps {
        let opt_len = opt.expect("every problem here has a plan");
        for max_expansions in [Some(30), Some(300), Some(3_000), None] {
            let term = Termination::start(Budget {
                max_expansions,
                max_seconds: Some(20.0),
                ..Budget::default()
            });
            let mut last: Option<usize> = None;
            let mut events = 0;
            let o = auto.solve_anytime(p, &term, &mut |e| {
                events += 1;
                assert!(
                    e.lower_bound <= opt_len,
                    "{name}: bound {} above the optimum {opt_len} ({})",
                    e.lower_bound,
                    e.source
                );
                if !e.has_plan {
                    return;
                }
                let mut shown = Outcome::failed(
                    Status::Solved {
                        quality: Quality::Feasible,
                    },
                    Default::default(),
                );
                shown.steps = e.plan.clone();
                let file = PlanFile::new("anytime", p, "auto", &shown);
                assert!(
                    check_plan(&file).is_ok() && file.reached_goal,
                    "{name}: incumbent from {} is not a legal plan to the goal",
                    e.source
                );
                assert!(
                    last.is_none_or(|l| e.plan.len() <= l),
                    "{name}: incumbent grew from {last:?} to {} ({})",
                    e.plan.len(),
                    e.source
                );
                if last.is_some_and(|l| e.plan.len() < l) {
                    improved += 1;
                }
                last = Some(e.plan.len());
            });
            assert!(events > 0, "{name}: no event");
            eprintln!(
                "{name} {max_expansions:?}: optimum {opt_len}, auto {} {} bound {:?} ({:.2} s)",
                o.steps.len(),
                o.status.code(),
                o.lower_bound,
                started.elapsed().as_secs_f64()
            );
            if let Some(why) = false_claim(p, &o, *opt) {
                panic!("{name} (max_expansions {max_expansions:?}): {why}");
            }
            if let Some(l) = last {
                assert!(
                    o.steps.len() <= l,
                    "{name}: final plan longer than an incumbent"
                );
            }
            // It ends at a proof or at a named limit, never early with time left.
            if o.status.code() != "optimal" {
                assert!(o.stopped.is_some(), "{name}: {} with no limit", o.status);
            }
            if max_expansions.is_none() {
                assert!(o.status.reaches_goal(), "{name}: auto {}", o.status);
                if o.status.code() == "optimal" {
                    proved += 1;
                }
            }
        }
    }
    // The contract must have been exercised: plans improved and optima proved.
    assert!(improved >= 2, "{profile}: only {improved} improvements");
    assert!(proved >= 3, "{profile}: only {proved} proofs");
}

#[test]
fn anytime_contract_under_paper() {
    contract_holds(ProfileName::Paper, &Auto::default());
}

#[test]
fn anytime_contract_under_strict() {
    contract_holds(ProfileName::Strict, &Auto::default());
}

/// Without pattern tables (as at a reach above the tables' or over their memory share) the
/// windows improve the plan and A* on the per-part bound proves it.
#[test]
fn anytime_contract_without_tables() {
    let auto = Auto {
        max_table_mb: 0,
        ..Auto::default()
    };
    contract_holds(ProfileName::Paper, &auto);
    contract_holds(ProfileName::Strict, &auto);
}

/// With no time budget given, `auto` searches for [`reach_core::planner::AUTO_DEFAULT_SECONDS`]
/// at most, and ends with a proof where it can: a small world is proved optimal well within.
#[test]
fn auto_is_the_registry_default_and_proves_small_optima() {
    let settings = reach_core::planner::PlannerSettings::default();
    assert_eq!(settings.name, "auto");
    let planner = reach_core::planner::planner_by_name(&settings).expect("auto is registered");
    assert_eq!(planner.name(), "auto");
    let (_, p, opt) = &problems(ProfileName::Paper)[0];
    let o = planner.solve(p, &Budget::default());
    assert_eq!(o.status.code(), "optimal", "{}", o.status);
    assert_eq!(o.steps.len() as u32, opt.unwrap());
    assert_eq!(o.lower_bound, *opt);
}

/// A termination on a clock that advances a microsecond at every reading, so that a budget
/// in seconds is a deterministic number of readings (of every loop that asks the clock).
fn ticking(max_seconds: f64) -> (Arc<AtomicU64>, Termination) {
    let reads = Arc::new(AtomicU64::new(0));
    let r = Arc::clone(&reads);
    let clock: Clock = Arc::new(move || r.fetch_add(1, Ordering::Relaxed) as f64 * 1e-6);
    let budget = Budget {
        max_seconds: Some(max_seconds),
        ..Budget::default()
    };
    (reads, Termination::start(budget).with_clock(clock))
}

/// The first plan is never lost: with a budget just above what greedy-recover alone needs
/// (on the ticking clock), `auto` still returns a plan no longer than greedy-recover's.
/// (When the first phase had half the budget, it ended with none.)
#[test]
fn auto_keeps_greedy_recovers_plan_at_a_tiny_budget() {
    let empty10 = scenario("empty10.ron").problem();
    let mut strict10 = scenario("empty10.ron").problem();
    strict10.profile = Profile::new(ProfileName::Strict);
    let cluttered = scenario("cluttered.ron").problem();
    for (name, p) in [
        ("empty10 paper", empty10),
        ("empty10 strict", strict10),
        ("cluttered paper", cluttered),
    ] {
        let gr = GreedyRecover::default();
        let (reads, term) = ticking(1e6);
        let alone = gr.solve_with(&p, &term);
        assert!(alone.status.reaches_goal(), "{name}: {}", alone.status);
        let needed = reads.load(Ordering::Relaxed) as f64 * 1e-6;
        // A tenth more than greedy-recover used, and a few readings for auto's own start.
        let budget = needed * 1.1 + 1e-4;
        let (_, term) = ticking(budget);
        let alone = gr.solve_with(&p, &term);
        assert!(
            alone.status.reaches_goal(),
            "{name}: greedy-recover at {budget} s"
        );
        let (_, term) = ticking(budget);
        let o = Auto::default().solve_with(&p, &term);
        assert!(
            o.status.reaches_goal(),
            "{name}: auto at {budget} s: {}",
            o.status
        );
        assert!(
            o.steps.len() <= alone.steps.len(),
            "{name}: auto {} actions ({}, {:?}), greedy-recover {} ({}, {:?})",
            o.steps.len(),
            o.status,
            o.stats,
            alone.steps.len(),
            alone.status,
            alone.stats
        );
        let file = PlanFile::new("tiny", &p, "auto", &o);
        assert!(check_plan(&file).is_ok() && file.reached_goal, "{name}");
    }
}

/// Every search `auto` runs counts in every statistic it reports (merged by
/// `Stats::absorb`): sent straight to the windows (no weighted searches), the successors
/// its window searches generate add to greedy-recover's, not only their expansions.
#[test]
fn auto_counts_its_window_searches_in_every_statistic() {
    let p = scenario("empty10.ron").problem();
    let budget = Budget {
        max_seconds: Some(60.0),
        ..Budget::default()
    };
    let alone = GreedyRecover::default().solve(&p, &budget);
    let auto = Auto {
        weights: Vec::new(),
        ..Auto::default()
    };
    // Bounded by work, not by the clock (the time budget ran out on every machine): a few
    // window searches' worth of expansions (20,000 each at most) are enough to count.
    let o = auto.solve(
        &p,
        &Budget {
            max_expansions: Some(100_000),
            ..budget
        },
    );
    assert!(o.stats.expanded > alone.stats.expanded, "{:?}", o.stats);
    let window_expansions = o.stats.expanded - alone.stats.expanded;
    assert!(
        o.stats.generated > alone.stats.generated + window_expansions,
        "auto {:?}, greedy-recover {:?}",
        o.stats,
        alone.stats
    );
}
