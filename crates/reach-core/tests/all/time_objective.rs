//! `objective: time`: the exact planners' claims checked against exact execution times from
//! an independent Dijkstra over all legal configurations (paper and strict profiles), and a
//! world where the plan with the fewest actions is slower than the fastest plan.

use crate::support::{env, stance, tables};
use reach_core::motion::{action_duration, Limits};
use reach_core::plan::{check_plan, plan_micros, PlanFile};
use reach_core::planner::{
    AStar, Auto, Budget, HeuristicKind, Hybrid, Outcome, Planner, Problem, Quality, Status, WAStar,
};
use reach_core::{Cell, Config, Env, Limb, Objective, Profile, ProfileName};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

/// The cost the time objective gives an action, computed here from the motion model alone:
/// its duration in the body's own frame (body on the origin), rounded up to the
/// microsecond.
fn micros(lim: &Limits, from: &Config, limb: Limb, to: Cell) -> u64 {
    let b = from.body;
    let rel = |c: Cell| Cell::new(c.x - b.x, c.y - b.y);
    let local = Config::new(from.feet.map(rel), Cell::new(0, 0));
    (action_duration(lim, &local, limb, rel(to)) * 1e6).ceil() as u64
}

/// Least execution time (us) from `start` to every configuration within `cap` us: Dijkstra
/// that asks `Profile::check_move` about every cell within reach of the moving part's
/// anchor, skipping nothing (as the breadth-first harness of `exact_claims.rs`).
fn fastest_from(
    e: &Env,
    rules: &Profile,
    lim: &Limits,
    start: Config,
    cap: u64,
) -> HashMap<Config, u64> {
    let mut d = HashMap::from([(start, 0u64)]);
    let mut heap = BinaryHeap::from([Reverse((0u64, start))]);
    while let Some(Reverse((dc, c))) = heap.pop() {
        if d[&c] < dc {
            continue;
        }
        for limb in Limb::ALL {
            let around = if limb == Limb::Body {
                c.feet[0]
            } else {
                c.body
            };
            for to in e.cells_within_reach(around) {
                if to == c.get(limb) || rules.check_move(e, &c, limb, to).is_err() {
                    continue;
                }
                let next = c.with(limb, to);
                let dn = dc + micros(lim, &c, limb, to);
                if dn <= cap && d.get(&next).is_none_or(|&old| dn < old) {
                    d.insert(next, dn);
                    heap.push(Reverse((dn, next)));
                }
            }
        }
    }
    d
}

fn timed(p: Problem) -> Problem {
    let lim = Limits::defaults(p.env.robot());
    p.with_objective(Objective::Time(lim))
}

/// The time planners, with the factor each may claim (1: optimal).
fn planners() -> Vec<(Box<dyn Planner>, f64)> {
    vec![
        (
            Box::new(AStar {
                tables: tables(),
                ..AStar::default()
            }),
            1.0,
        ),
        (
            Box::new(AStar {
                heuristic: HeuristicKind::Parts,
                max_depth: None,
                tables: tables(),
            }),
            1.0,
        ),
        (
            Box::new(WAStar {
                tables: tables(),
                ..WAStar::default()
            }),
            1.5,
        ),
        // auto claims time-optimality only when its A* on time finished.
        (
            Box::new(Auto {
                inflate: 0,
                ..Auto::default()
            }),
            1.0,
        ),
        (
            Box::new(Hybrid {
                inflate: 0,
                tables: tables(),
                ..Hybrid::default()
            }),
            f64::INFINITY,
        ),
    ]
}

/// What is false in `o`'s claims, given the least time `best` (`None`: no plan).
fn false_claim(p: &Problem, o: &Outcome, best: Option<u64>, factor: f64) -> Option<String> {
    let file = PlanFile::new("time", p, "t", o);
    if let Err(v) = check_plan(&file) {
        return Some(format!("plan fails the checker: {v}"));
    }
    let Objective::Time(lim) = p.objective else {
        unreachable!()
    };
    let t = plan_micros(&lim, p.start, &o.steps);
    match (&o.status, best) {
        (Status::Solved { .. }, _) if !file.reached_goal => Some("off the goal".into()),
        (Status::Solved { .. }, None) => Some("a plan where none exists".into()),
        (Status::Solved { quality }, Some(b)) => {
            if file.cost_s != Some(t as f64 / 1e6) {
                return Some(format!("cost_s {:?}, plan {t} us", file.cost_s));
            }
            let ok = match quality {
                Quality::Optimal => t == b,
                Quality::Bounded { factor: f } => t as f64 <= f * b as f64,
                Quality::Feasible => true,
            };
            let claimed_ok = factor.is_infinite() || t as f64 <= factor * b as f64;
            (!ok || !claimed_ok).then(|| format!("{quality:?}: {t} us, least {b} us"))
        }
        (Status::Infeasible { .. }, Some(_)) => Some("no plan, yet one exists".into()),
        _ => None,
    }
}

/// What is false in `auto`'s time claims on `p` (whose problem under the action
/// objective is `a`), given the least time `best`: its time plan is never slower than its
/// own plan under the action objective at the same budget, and its time bound
/// (`lower_bound_us`, stated when the time search stopped early or finished) is never above
/// the least time, at budgets that stop the action phases, the weighted time searches or
/// A* on time, and at one that does not. `beaten` counts the outcomes faster than the
/// action plan yet not proven optimal (a weighted time search's plan with its bound).
fn auto_time_claims(
    p: &Problem,
    a: &Problem,
    best: Option<u64>,
    beaten: &mut usize,
) -> Option<String> {
    let Objective::Time(lim) = p.objective else {
        unreachable!()
    };
    let auto = Auto {
        inflate: 0,
        ..Auto::default()
    };
    for max_expansions in [Some(40), Some(120), Some(400), Some(1_500), Some(200_000)] {
        let budget = Budget {
            max_expansions,
            ..Budget::default()
        };
        let timed = auto.solve(p, &budget);
        if let Some(lb) = timed.lower_bound_us {
            if best.is_none_or(|b| lb > b) {
                return Some(format!("time bound {lb} us, least {best:?} us"));
            }
        }
        if timed.lower_bound.is_some() {
            return Some("an action bound under the time objective".into());
        }
        // A claim beyond `feasible` needs a stated (proven) time bound: a stopped time
        // search that proved nothing claims nothing.
        if let Status::Solved { quality } = &timed.status {
            if timed.lower_bound_us.is_none() && *quality != Quality::Feasible {
                return Some(format!(
                    "{quality:?} without a time bound ({max_expansions:?})"
                ));
            }
        }
        let fewest = auto.solve(a, &budget);
        match (fewest.status.reaches_goal(), timed.status.reaches_goal()) {
            (true, false) => return Some(format!("no time plan: {}", timed.status)),
            (true, true) => {
                let (tf, tt) = (
                    plan_micros(&lim, a.start, &fewest.steps),
                    plan_micros(&lim, p.start, &timed.steps),
                );
                if tt > tf {
                    return Some(format!(
                        "time plan {tt} us slower than the action plan {tf} us ({max_expansions:?})"
                    ));
                }
                *beaten += usize::from(
                    tt < tf
                        && timed.status
                            != Status::Solved {
                                quality: Quality::Optimal,
                            },
                );
            }
            _ => {}
        }
    }
    None
}

struct Case {
    name: &'static str,
    env: Env,
    start: Config,
    unreachable: Option<Config>,
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "empty 5x5 r2",
            env: env(5, 5, &[], 2.0),
            start: stance(1, 1),
            unreachable: None,
        },
        Case {
            name: "6x5 r2 block",
            env: env(6, 5, &[((3, 2), (4, 3))], 2.0),
            start: stance(1, 1),
            unreachable: None,
        },
        Case {
            name: "9x5 r2 wall",
            env: env(9, 5, &[((4, 0), (5, 5))], 2.0),
            start: stance(1, 1),
            unreachable: Some(stance(7, 2)),
        },
    ]
}

/// Every planner on goals at every time scale up to 100 s from the start (an equal stride
/// through them sorted by least time), under `profile`; returns the false claims, how many
/// plans were optimal, the goals where the fewest actions are slower than the fastest
/// plan, and how often `auto` beat its action plan without a proof.
fn check_all(profile: ProfileName) -> (Vec<String>, usize, Vec<String>, usize) {
    let budget = Budget {
        max_expansions: Some(200_000),
        ..Budget::default()
    };
    let (mut wrong, mut optimal, mut slower, mut beaten) = (Vec::new(), 0, Vec::new(), 0);
    for case in cases() {
        let rules = Profile::new(profile);
        let lim = Limits::defaults(case.env.robot());
        let d = fastest_from(&case.env, &rules, &lim, case.start, 100_000_000);
        let mut all: Vec<(u64, Config)> = d
            .iter()
            .map(|(&c, &t)| (t, c))
            .filter(|&(t, _)| t > 0)
            .collect();
        all.sort();
        let stride = (all.len() / 16).max(1);
        let mut goals: Vec<(Config, Option<u64>)> = all
            .iter()
            .step_by(stride)
            .map(|&(t, c)| (c, Some(t)))
            .collect();
        if let Some(u) = case.unreachable {
            assert!(rules.is_legal(&case.env, &u));
            goals.push((u, None));
        }
        for (goal, best) in goals {
            let p = timed(Problem::new(
                case.env.clone(),
                Profile::new(profile),
                case.start,
                goal,
            ));
            for (planner, factor) in planners() {
                let o = planner.solve(&p, &budget);
                optimal += usize::from(
                    o.status
                        == Status::Solved {
                            quality: Quality::Optimal,
                        },
                );
                if let Some(why) = false_claim(&p, &o, best, factor) {
                    wrong.push(format!(
                        "{profile} {} -> {goal}: {}: {why} ({}, {} expanded)",
                        case.name,
                        planner.name(),
                        o.status,
                        o.stats.expanded
                    ));
                }
            }
            // The fewest actions, timed.
            let a = Problem::new(case.env.clone(), Profile::new(profile), case.start, goal);
            if let Some(why) = auto_time_claims(&p, &a, best, &mut beaten) {
                wrong.push(format!("{profile} {} -> {goal}: auto: {why}", case.name));
            }
            let o = AStar {
                tables: tables(),
                ..AStar::default()
            }
            .solve(&a, &budget);
            if let (Some(b), true) = (best, o.status.is_solved()) {
                let t = plan_micros(&lim, case.start, &o.steps);
                if t > b {
                    slower.push(format!(
                        "{} -> {goal}: {} actions {t} us, fastest {b} us",
                        case.name,
                        o.steps.len()
                    ));
                }
            }
        }
    }
    (wrong, optimal, slower, beaten)
}

#[test]
fn time_claims_hold_under_paper() {
    let (wrong, optimal, slower, beaten) = check_all(ProfileName::Paper);
    assert!(
        wrong.is_empty(),
        "{} false claims:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
    assert!(optimal >= 60, "{optimal}");
    // Some budgets stop A* on time after a weighted time search beat the action plan, so
    // the weighted searches' bounds are checked too.
    assert!(beaten > 0);
    eprintln!(
        "fewest actions slower than the fastest plan:\n{}\nauto faster than its action plan without a proof: {beaten}",
        slower.join("\n")
    );
}

#[test]
fn time_claims_hold_under_strict() {
    let (wrong, optimal, slower, beaten) = check_all(ProfileName::Strict);
    assert!(
        wrong.is_empty(),
        "{} false claims:\n{}",
        wrong.len(),
        wrong.join("\n")
    );
    assert!(optimal >= 60, "{optimal}");
    // Some budgets stop A* on time after a weighted time search beat the action plan, so
    // the weighted searches' bounds are checked too.
    assert!(beaten > 0);
    eprintln!(
        "fewest actions slower than the fastest plan:\n{}\nauto faster than its action plan without a proof: {beaten}",
        slower.join("\n")
    );
}

/// On an empty 5x5 world with reach 2 (strict profile), the plan with the fewest actions to
/// this goal (8) takes 107.9 s; the fastest takes 96.4 s.
#[test]
fn the_fewest_actions_can_be_slower_than_the_fastest_plan() {
    let e = env(5, 5, &[], 2.0);
    let feet = [(2, 2), (3, 1), (0, 2), (0, 0)].map(|(x, y)| Cell::new(x, y));
    let goal = Config::new(feet, Cell::new(1, 1));
    let p = Problem::new(e, Profile::strict(), stance(1, 1), goal);
    let lim = Limits::defaults(p.env.robot());
    let few = AStar::default().solve(&p, &Budget::default());
    let p = timed(p);
    let fast = AStar::default().solve(&p, &Budget::default());
    for o in [&few, &fast] {
        assert_eq!(
            o.status,
            Status::Solved {
                quality: Quality::Optimal
            }
        );
        assert!(check_plan(&PlanFile::new("t", &p, "astar", o)).is_ok());
    }
    let (tf, tt) = (
        plan_micros(&lim, p.start, &few.steps),
        plan_micros(&lim, p.start, &fast.steps),
    );
    eprintln!(
        "fewest actions: {} actions, {tf} us; fastest: {} actions, {tt} us",
        few.steps.len(),
        fast.steps.len()
    );
    assert_eq!((few.steps.len(), tf), (8, 107_900_808));
    assert!(fast.steps.len() >= few.steps.len());
    assert_eq!(tt, 96_355_728);
}
