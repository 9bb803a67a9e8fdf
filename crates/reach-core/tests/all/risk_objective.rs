//! `objective: risk` and `--min-success`: the exact planners' claims checked against an
//! independent Dijkstra over all legal configurations on `-ln` of the success probability,
//! the plan's search cost against its trajectory's `success`, and `--min-success` against
//! the most likely plan that exists.

use crate::support::{stance, tables, world};
use reach_core::exact::risk::{action_cost, plan_risk_cost, plan_success};
use reach_core::model::{GraspModel, GraspSite, GraspTable};
use reach_core::motion::{action_ln_hold, stance_ln_hold, Limits, Trajectory};
use reach_core::plan::{check_plan, PlanFile};
use reach_core::planner::{
    AStar, Auto, Budget, HeuristicKind, MinSuccess, Outcome, Planner, Problem, Quality, Status,
    WAStar,
};
use reach_core::{Cell, Config, Env, Limb, Objective, Profile, ProfileName, Robot};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use crate::support;

/// A robot of 1 kg under 1 m/s^2 with weak grasps (mean 2 N, sd 0.6 N), one cell weaker
/// still: hold probabilities well inside (0, 1), so plans differ in risk.
fn risky_env(w: i32, h: i32, obstacles: &[support::Corners]) -> Env {
    let mut wd = world(w, h, obstacles);
    wd.grasp = Some(GraspModel {
        mean: Some(2.0),
        sd: Some(0.6),
        cells: vec![GraspSite {
            cell: Cell::new(2, 3),
            mean: 1.2,
            sd: 0.4,
        }],
    });
    let mut robot = Robot::new(2.0);
    robot.motion.mass = Some(1.0);
    robot.motion.gravity = Some([0.0, -1.0]);
    Env::new(wd, robot)
}

fn limits(e: &Env) -> Limits {
    e.robot().motion_limits().unwrap()
}

fn grasps(e: &Env) -> GraspTable {
    GraspTable::new(e.world().grasp.as_ref(), limits(e).tension_max)
}

/// Least risk cost from `start` to every legal configuration (Dijkstra asking
/// `Profile::check_move` about every cell within reach, costs from the motion layer), with
/// the most likely plan's `-ln p` summed in floating point beside it.
fn least_risk(e: &Env, rules: &Profile, start: Config) -> HashMap<Config, (u64, f64)> {
    let (lim, grasp) = (limits(e), grasps(e));
    let mut d = HashMap::from([(start, (0u64, 0.0f64))]);
    let mut heap = BinaryHeap::from([Reverse((0u64, start))]);
    while let Some(Reverse((dc, c))) = heap.pop() {
        if d[&c].0 < dc {
            continue;
        }
        let nats = d[&c].1;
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
                let ln = action_ln_hold(&lim, &grasp, &c, &next);
                let dn = dc + action_cost(ln);
                if d.get(&next).is_none_or(|&(old, _)| dn < old) {
                    d.insert(next, (dn, nats - ln));
                    heap.push(Reverse((dn, next)));
                }
            }
        }
    }
    d
}

fn risky(p: Problem) -> Problem {
    let lim = limits(&p.env);
    p.with_objective(Objective::Risk(lim))
}

/// The risk planners with the factor on the cost each may claim (1: optimal).
fn planners() -> Vec<(&'static str, Box<dyn Planner>, f64)> {
    vec![
        (
            "astar",
            Box::new(AStar {
                tables: tables(),
                ..AStar::default()
            }),
            1.0,
        ),
        (
            "astar parts",
            Box::new(AStar {
                heuristic: HeuristicKind::Parts,
                max_depth: None,
                tables: tables(),
            }),
            1.0,
        ),
        (
            "wastar",
            Box::new(WAStar {
                weight: 2.0,
                tables: tables(),
                ..WAStar::default()
            }),
            2.0,
        ),
        // auto's own claim (optimal, or bounded by its proven bound) must hold; its risk A*
        // gets what the action phases leave of the budget.
        (
            "auto",
            Box::new(Auto {
                inflate: 0,
                ..Auto::default()
            }),
            f64::INFINITY,
        ),
    ]
}

fn budget() -> Budget {
    Budget {
        max_expansions: Some(300_000),
        ..Budget::default()
    }
}

fn states(o: &Outcome) -> Vec<Config> {
    o.steps.iter().map(|s| s.state).collect()
}

/// What is false in `o`'s claims given the least cost and `-ln p` (`None`: no plan).
fn false_claim(p: &Problem, o: &Outcome, best: Option<(u64, f64)>, w: f64) -> Option<String> {
    let file = PlanFile::new("risk", p, "t", o);
    if let Err(v) = check_plan(&file) {
        return Some(format!("plan fails the checker: {v}"));
    }
    let lim = limits(&p.env);
    let cost = plan_risk_cost(&lim, &p.env, p.start, &states(o));
    let success = plan_success(&lim, &p.env, p.start, &states(o));
    let (Status::Solved { quality }, Some((b, nats))) = (&o.status, best) else {
        return match (&o.status, best) {
            (Status::Solved { .. }, None) => Some("a plan where none exists".into()),
            (Status::Infeasible { .. }, Some(_)) => Some("no plan, yet one exists".into()),
            _ => None,
        };
    };
    // The most likely plan's success: the start stance's term times e^-nats.
    let start_ln = stance_ln_hold(&lim, &grasps(&p.env), &p.start);
    let most = (start_ln - nats).exp();
    let ok = match quality {
        Quality::Optimal => cost == b && (success - most).abs() <= 1e-9 * most.max(1e-300),
        Quality::Bounded { factor } => cost as f64 <= factor * b as f64,
        Quality::Feasible => true,
    };
    // wastar's factor in probability terms: success >= most^w, to within 1e-8 nats an
    // action.
    let slack = (o.steps.len() as f64 + 1.0) * 2e-8;
    let prob_ok = w.is_infinite() || success.ln() >= w * most.ln() - slack;
    (!ok || !prob_ok || (w.is_finite() && cost as f64 > w * b as f64))
        .then(|| format!("{quality:?}: cost {cost}, least {b}; success {success}, most {most}"))
}

struct Case {
    name: &'static str,
    env: Env,
    start: Config,
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "empty 5x5 r2",
            env: risky_env(5, 5, &[]),
            start: stance(1, 1),
        },
        Case {
            name: "6x5 r2 block",
            env: risky_env(6, 5, &[((3, 2), (4, 3))]),
            start: stance(1, 1),
        },
    ]
}

/// Goals at an equal stride through the configurations sorted by least risk.
fn goals(d: &HashMap<Config, (u64, f64)>) -> Vec<(Config, (u64, f64))> {
    let mut all: Vec<_> = d
        .iter()
        .map(|(&c, &v)| (v, c))
        .filter(|&(v, _)| v.0 > 0)
        .collect();
    all.sort_by_key(|&(v, c)| (v.0, c));
    let stride = (all.len() / 8).max(1);
    all.iter().step_by(stride).map(|&(v, c)| (c, v)).collect()
}

#[test]
fn risk_claims_hold_against_dijkstra_on_minus_ln_success() {
    let mut wrong = Vec::new();
    let (mut optimal, mut auto_optimal) = (0, 0);
    for profile in [ProfileName::Paper, ProfileName::Strict] {
        for case in cases() {
            let rules = Profile::new(profile);
            if rules.check(&case.env, &case.start).is_err() {
                continue;
            }
            let d = least_risk(&case.env, &rules, case.start);
            for (goal, best) in goals(&d) {
                let p = risky(Problem::new(
                    case.env.clone(),
                    Profile::new(profile),
                    case.start,
                    goal,
                ));
                for (name, planner, w) in planners() {
                    let o = planner.solve(&p, &budget());
                    optimal += usize::from(o.status.code() == "optimal");
                    auto_optimal += usize::from(name == "auto" && o.status.code() == "optimal");
                    if let Some(why) = false_claim(&p, &o, Some(best), w) {
                        wrong.push(format!("{profile:?} {} {goal}: {name}: {why}", case.name));
                    }
                }
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
    assert!(optimal > 20, "{optimal}");
    assert!(auto_optimal > 5, "{auto_optimal}");
}

#[test]
fn a_plans_cost_is_its_trajectorys_success_decomposed_per_action() {
    let case = &cases()[1];
    let rules = Profile::new(ProfileName::Paper);
    let d = least_risk(&case.env, &rules, case.start);
    let (lim, grasp) = (limits(&case.env), grasps(&case.env));
    // The riskiest goal whose most likely plan holds with some probability.
    let (goal, _) = *goals(&d)
        .iter()
        .filter(|(_, (_, nats))| *nats < 5.0)
        .max_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
        .unwrap();
    let p = risky(Problem::new(case.env.clone(), rules, case.start, goal));
    let o = AStar::default().solve(&p, &budget());
    assert_eq!(o.status.code(), "optimal");
    let s = states(&o);
    let traj = Trajectory::with_grasp(lim, grasp.clone(), p.start, &s).unwrap();
    // The trajectory's ln success is the start stance's term plus each action's, bit for
    // bit, and each action's term depends on the action alone.
    let mut sum = stance_ln_hold(&lim, &grasp, &p.start);
    let mut cur = p.start;
    for n in &s {
        let alone = Trajectory::with_grasp(lim, grasp.clone(), cur, &[*n]).unwrap();
        let one = action_ln_hold(&lim, &grasp, &cur, n);
        assert_eq!(alone.ln_success(), stance_ln_hold(&lim, &grasp, &cur) + one);
        sum += one;
        cur = *n;
    }
    assert_eq!(traj.ln_success(), sum);
    assert!(
        traj.success() > 0.0 && traj.success() < 0.99,
        "{}",
        traj.success()
    );
    // And is never above the probability with one strength per cell for the whole plan.
    let per_cell: f64 = traj
        .peak_tensions()
        .unwrap()
        .iter()
        .map(|&(c, t)| reach_core::motion::hold_probability(grasp.at(c), t))
        .product();
    assert!(traj.success() <= per_cell * (1.0 + 1e-12));
}

#[test]
fn min_success_never_returns_a_plan_below_it_and_finds_one_when_one_exists() {
    let mut wrong = Vec::new();
    let mut refused = 0;
    for case in cases() {
        let rules = Profile::new(ProfileName::Paper);
        let d = least_risk(&case.env, &rules, case.start);
        let lim = limits(&case.env);
        let start_ln = stance_ln_hold(&lim, &grasps(&case.env), &case.start);
        for (goal, (_, nats)) in goals(&d) {
            let most = (start_ln - nats).exp();
            // Just below the most likely plan (one exists), and above it (none does).
            for (p_min, exists) in [(most * (1.0 - 1e-6), true), (most * 1.01, false)] {
                if p_min > 1.0 || most == 0.0 {
                    continue;
                }
                for objective in [Objective::Risk(lim), Objective::Actions] {
                    let p = Problem::new(
                        case.env.clone(),
                        Profile::new(ProfileName::Paper),
                        case.start,
                        goal,
                    )
                    .with_objective(objective)
                    .with_min_success(Some(p_min));
                    let inner: Box<dyn Planner + Send + Sync> = Box::new(AStar {
                        tables: tables(),
                        ..AStar::default()
                    });
                    let planner = MinSuccess {
                        inner,
                        tables: tables(),
                    };
                    let o = planner.solve(&p, &budget());
                    let tag = format!("{} {goal} {objective:?} P {p_min}", case.name);
                    if o.status.reaches_goal() {
                        let s = plan_success(&lim, &p.env, p.start, &states(&o));
                        if s < p_min {
                            wrong.push(format!("{tag}: plan of success {s}"));
                        }
                        if check_plan(&PlanFile::new("risk", &p, "t", &o)).is_err() {
                            wrong.push(format!("{tag}: checker"));
                        }
                    }
                    match (&o.status, exists) {
                        (Status::Solved { .. }, true) => {}
                        (
                            Status::TooRisky {
                                limit: None, best, ..
                            },
                            false,
                        ) => {
                            refused += 1;
                            if o.status.code() != "infeasible"
                                || !o.status.to_string().contains(&p_min.to_string())
                                || best.is_some_and(|b| b >= p_min)
                            {
                                wrong.push(format!("{tag}: {}", o.status));
                            }
                        }
                        (s, _) => wrong.push(format!("{tag}: {s} (exists {exists})")),
                    }
                }
            }
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
    assert!(refused > 5, "{refused}");
}
