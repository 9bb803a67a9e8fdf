//! Studies behind the figures of `docs/motion.md` (slow: run in release with
//! `cargo test --release -p reach-core --test all motion_study:: -- --ignored --nocapture`).
//! Each asserts the figures the document quotes.

use reach_bench::generate::{generate, GenSettings};
use reach_core::motion::*;
use reach_core::planner::{planner_by_name, Budget};
use reach_core::scenario::Scenario;
use reach_core::{Cell, Config, Env, Limb, Profile, ProfileName, Robot, World};
use std::path::Path;

use crate::support;

fn dirs_at(body: [f64; 2], feet: &[Cell; 4]) -> Vec<[f64; 2]> {
    (0..4)
        .map(|i| {
            let s = shoulder(body, i);
            let f = foot_point(feet[i]);
            let d = [f[0] - s[0], f[1] - s[1]];
            let n = (d[0] * d[0] + d[1] * d[1]).sqrt();
            [d[0] / n, d[1] / n]
        })
        .collect()
}

fn body_at(c: Cell) -> [f64; 2] {
    [f64::from(c.x), f64::from(c.y)]
}

/// Every strict-legal stance around one body cell (the strict rules are translation
/// invariant, so on a world large enough this is every stance anywhere; obstacles and
/// anchors only remove stances): the least tension ratio each needs.
#[test]
#[ignore]
fn worst_tension_ratio_of_strict_stances() {
    let expected = [
        (2.0, 307, 0, 4.4721),
        (3.0, 13010, 0, 16.1245),
        (4.0, 144476, 512, 36.0555),
        (5.0, 1263925, 7680, 64.0312),
    ];
    for (reach, count, above, worst_expected) in expected {
        let env = Env::new(World::empty(16, 16), Robot::new(reach));
        let strict = Profile::strict();
        let body = Cell::new(8, 8);
        let cells: Vec<Cell> = env
            .cells_within_reach(body)
            .filter(|&c| c != body)
            .collect();
        let (mut worst, mut at, mut legal, mut over30) = (0.0f64, None, 0u64, 0u64);
        for &a in &cells {
            for &b in &cells {
                for &c in &cells {
                    for &d in &cells {
                        let cfg = Config::new([a, b, c, d], body);
                        if !strict.is_legal(&env, &cfg) {
                            continue;
                        }
                        legal += 1;
                        let r = least_ratio(&dirs_at(body_at(body), &cfg.feet))
                            .expect("strict stances span positively");
                        if r > 30.0 + 1e-6 {
                            over30 += 1;
                        }
                        if r > worst {
                            (worst, at) = (r, Some(cfg));
                        }
                    }
                }
            }
        }
        println!("reach {reach}: {legal} strict-legal stances, {over30} need a ratio above 30, worst {worst:.4} at {}", at.unwrap());
        assert_eq!((legal, over30), (count, above));
        assert!((worst - worst_expected).abs() < 1e-4, "{worst}");
    }
}

/// greedy-recover on the strict paper scenarios and random strict maps: no violation of the
/// default model at all, the worst tension ratio at stances and along body moves, and no
/// body move bringing a shoulder within `boom_min` of a foot.
#[test]
#[ignore]
fn strict_plans_against_the_model() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut scs: Vec<Scenario> = ["empty10-strict.ron", "cluttered-strict.ron"]
        .iter()
        .map(|n| Scenario::load(&dir.join(n)).unwrap())
        .collect();
    let gs = GenSettings {
        constraints: ProfileName::Strict,
        ..GenSettings::default()
    };
    for seed in 0..30 {
        scs.push(generate(&gs, seed).expect("map"));
    }
    let (mut stance, mut along, mut moves, mut solved, mut total) = (0.0f64, 0.0f64, 0, 0, 0.0);
    let (mut slowed, mut slow_sum) = (0, 0.0);
    let mut short = Vec::new();
    let mut violations = 0;
    for mut sc in scs {
        sc.planner.name = "greedy-recover".into();
        let p = planner_by_name(&sc.planner).unwrap();
        let o = p.solve(&sc.problem(), &Budget::default());
        if !o.status.is_solved() {
            // Which maps the boom_min bound costs: solved with a boom retracting further.
            let mut short_boom = sc.clone();
            short_boom.robot.motion.boom_min = Some(0.01);
            let again = p.solve(&short_boom.problem(), &Budget::default());
            println!(
                "{}: not solved: {}{}",
                sc.name,
                o.status,
                if again.status.is_solved() {
                    "; solved with boom_min 0.01"
                } else {
                    ""
                }
            );
            continue;
        }
        solved += 1;
        let lim = Limits::defaults(&sc.robot);
        let mut from: Config = sc.start.config();
        let states: Vec<Config> = o.steps.iter().map(|s| s.state).collect();
        let tr = Trajectory::new(lim, from, &states).unwrap();
        total += tr.total_s();
        for v in &tr.violations {
            println!("{}: {v}", sc.name);
            violations += 1;
        }
        for s in &o.steps {
            let r = least_ratio(&dirs_at(body_at(s.state.body), &s.state.feet)).unwrap();
            stance = stance.max(r);
            if s.limb == Limb::Body {
                moves += 1;
                let bp = BodyPath::new(&lim, &from.feet, from.body, s.to);
                let free = body_lower_bound(&lim, bp.length);
                if bp.duration() > free * 1.001 {
                    slowed += 1;
                }
                slow_sum += bp.duration() / free;
                if let Some((boom, _, l)) = bp.too_short {
                    short.push(format!(
                        "{}: {from} to body {} brings boom {} to {l:.3}",
                        sc.name,
                        s.to,
                        boom + 1
                    ));
                }
                for k in 0..=200 {
                    let sp = bp.length * f64::from(k) / 200.0;
                    along = along.max(least_ratio(&dirs_at(bp.point(sp), &from.feet)).unwrap());
                }
            }
            from = s.state;
        }
    }
    println!(
        "{solved} of 32 solved, {total:.0} s of motion; worst stance ratio {stance:.3}, worst along {moves} body moves {along:.3}; {} body moves below boom_min:",
        short.len()
    );
    for s in &short {
        println!("  {s}");
    }
    println!(
        "{slowed} of {moves} body moves slowed by their booms (over 0.1%); on average {:.3} x the body's own ramp",
        slow_sum / f64::from(moves)
    );
    // Strict's body_translation rule bounds every leg by boom_min along a body move, so a
    // plan legal under strict breaks nothing in the default model.
    assert_eq!((short.len(), violations), (0, 0), "{short:?}");
    // Before strict bounded legs by boom_min: 23 solved, 476 body moves (3 below
    // boom_min), 145 slowed; the rule costs greedy-recover one random map (rand-17, which
    // it solves with a boom retracting to 0.01 cells).
    assert_eq!((solved, moves), (22, 455));
    assert!(stance < 64.04 && along < 30.0);
    assert_eq!(slowed, 135);
}

fn scenario_plan(name: &str, planner: &str) -> (Scenario, Vec<reach_core::planner::Step>) {
    let sc = support::scenario(name);
    let (o, _) = support::solve(&sc, planner, &Budget::default());
    (sc, o.steps)
}

/// Where the paper's plans break the model, execution times, and how close the default
/// path grid is to a fine one.
#[test]
#[ignore]
fn paper_and_strict_plans_timed() {
    for (name, planner) in [
        ("empty10.ron", "greedy"),
        ("cluttered.ron", "greedy"),
        ("empty10-strict.ron", "greedy-recover"),
        ("cluttered-strict.ron", "greedy-recover"),
    ] {
        let (sc, steps) = scenario_plan(name, planner);
        let lim = Limits::defaults(&sc.robot);
        let start = sc.start.config();
        let states: Vec<Config> = steps.iter().map(|s| s.state).collect();
        let tr = Trajectory::new(lim, start, &states).unwrap();
        let feet = steps.iter().filter(|s| s.limb != Limb::Body).count();
        let mut gap: f64 = 0.0;
        let mut sum = (0.0, 0.0);
        let mut from = start;
        for s in &steps {
            if s.limb == Limb::Body {
                let d = BodyPath::new(&lim, &from.feet, from.body, s.to).duration();
                let f = BodyPath::with_intervals(&lim, &from.feet, from.body, s.to, Some(4096))
                    .duration();
                gap = gap.max(d / f - 1.0);
                sum = (sum.0 + d, sum.1 + f);
            }
            from = s.state;
        }
        let steps_with: std::collections::BTreeSet<usize> =
            tr.violations.iter().map(|v| v.step).collect();
        println!(
            "{name} ({planner}): {} steps ({feet} foot moves), {:.1} s; body moves {:.1} s, {:.3}% above 4096 intervals in all, worst {:.3}%; {} violations in {} steps",
            steps.len(),
            tr.total_s(),
            sum.0,
            (sum.0 / sum.1 - 1.0) * 100.0,
            gap * 100.0,
            tr.violations.len(),
            steps_with.len()
        );
        let mut by_limit = std::collections::BTreeMap::new();
        for v in &tr.violations {
            *by_limit.entry(v.limit.name()).or_insert(0) += 1;
        }
        println!("   by limit: {by_limit:?}; steps: {steps_with:?}");
        for v in tr.violations.iter().take(3) {
            println!("   {v}");
        }
        assert!(
            gap < 0.01,
            "{name}: default path grid within 1% of 4096 intervals"
        );
        let expected = match name {
            "empty10.ron" => (18, 302.7, Some(3)),
            "cluttered.ron" => (96, 1467.8, Some(5)),
            _ => (steps.len(), tr.total_s(), None),
        };
        assert_eq!(steps.len(), expected.0, "{name}");
        assert!((tr.total_s() - expected.1).abs() < 0.05, "{name}");
        assert_eq!(
            steps_with.iter().next().copied(),
            expected.2,
            "{name}: first step broken"
        );
    }
}
