//! The motion layer end to end: real plans timed under the physical model, every limit
//! checked densely (and at every switching time), tensions balancing the load, the
//! trajectory files' determinism and their verifier.

use reach_core::motion::*;
use reach_core::plan::PlanFile;
use reach_core::planner::Budget;
use reach_core::{Cell, Config, Env, Limb, Profile, Robot, World};
use std::sync::OnceLock;

use crate::support;

fn plan(name: &str, planner: &str) -> PlanFile {
    support::solve(&support::scenario(name), planner, &Budget::default()).1
}

fn trajectory(p: &PlanFile, lim: Limits) -> Trajectory {
    let states: Vec<Config> = p.steps.iter().map(|s| s.state).collect();
    Trajectory::new(lim, p.start, &states).expect("a plan moves one part a step")
}

/// The strict scenarios solved by greedy-recover (computed once for all tests).
fn strict_plans() -> &'static [PlanFile] {
    static PLANS: OnceLock<Vec<PlanFile>> = OnceLock::new();
    PLANS.get_or_init(|| {
        ["empty10-strict.ron", "cluttered-strict.ron"]
            .iter()
            .map(|n| {
                let p = plan(n, "greedy-recover");
                assert!(p.reached_goal, "{n}: greedy-recover solves it");
                p
            })
            .collect()
    })
}

fn paper_plans() -> &'static [PlanFile] {
    static PLANS: OnceLock<Vec<PlanFile>> = OnceLock::new();
    PLANS.get_or_init(|| {
        ["empty10.ron", "cluttered.ron"]
            .iter()
            .map(|n| plan(n, "greedy"))
            .collect()
    })
}

/// Every limit at one state, from the analytic rates and accelerations.
fn assert_within_limits(tr: &Trajectory, t: f64, what: &str) {
    let lim = &tr.limits;
    let s = tr.state_at(t);
    let rel = |max: f64| max * (1.0 + 1e-9) + 1e-12;
    let k = &s.kin;
    let speed = (k.body_rate[0].powi(2) + k.body_rate[1].powi(2)).sqrt();
    let accel = (k.body_accel[0].powi(2) + k.body_accel[1].powi(2)).sqrt();
    assert!(
        speed <= rel(lim.body_speed),
        "{what} t={t}: body speed {speed}"
    );
    assert!(
        accel <= rel(lim.body_accel),
        "{what} t={t}: body accel {accel}"
    );
    for (i, b) in k.booms.iter().enumerate() {
        let ctx = format!("{what} t={t} boom {}: {b:?}", i + 1);
        assert!(
            b.length >= lim.boom_min * (1.0 - 1e-12) && b.length <= rel(lim.boom_max),
            "{ctx}"
        );
        assert!(b.rate.abs() <= rel(lim.extend_speed), "{ctx}");
        assert!(b.accel.abs() <= rel(lim.extend_accel), "{ctx}");
        assert!(b.swivel_rate.abs() <= rel(lim.swivel_rate), "{ctx}");
        assert!(b.swivel_accel.abs() <= rel(lim.swivel_accel), "{ctx}");
    }
}

#[test]
fn every_sub_motion_obeys_every_limit_densely_and_at_switching_times() {
    for p in strict_plans().iter().chain(paper_plans()) {
        let tr = trajectory(p, Limits::defaults(&p.robot));
        let what = &p.scenario;
        // Dense: 20 points a second.
        let n = (tr.total_s() * 20.0) as usize;
        for k in 0..=n {
            assert_within_limits(&tr, k as f64 / 20.0, what);
        }
        // At every switching time and just either side of it.
        for t in tr.switch_times() {
            for dt in [-1e-7, 0.0, 1e-7] {
                assert_within_limits(&tr, t + dt, what);
            }
        }
    }
}

#[test]
fn body_moves_are_limited_by_their_booms_and_converge_from_above() {
    // Refining the path grid (nested: each interval halved) can only shorten a
    // translation, and the default grid is within 1% of 4096 intervals on every body move
    // of the cluttered plans.
    let mut worst: f64 = 0.0;
    let mut binding = 0;
    for p in strict_plans().iter().chain(paper_plans()) {
        let lim = Limits::defaults(&p.robot);
        let mut from = p.start;
        for s in &p.steps {
            if s.limb == Limb::Body {
                let d = |n: usize| {
                    BodyPath::with_intervals(&lim, &from.feet, from.body, s.to, Some(n)).duration()
                };
                let ts: Vec<f64> = [64, 128, 256, 512, 1024, 2048, 4096]
                    .iter()
                    .map(|&n| d(n))
                    .collect();
                for w in ts.windows(2) {
                    assert!(w[1] <= w[0] * (1.0 + 1e-12), "{}: {ts:?}", p.scenario);
                }
                let default = BodyPath::new(&lim, &from.feet, from.body, s.to).duration();
                let fine = ts[ts.len() - 1];
                worst = worst.max(default / fine - 1.0);
                let dist = ((from.body.dist_sq(s.to)) as f64).sqrt();
                if fine > body_lower_bound(&lim, dist) * 1.01 {
                    binding += 1;
                }
                assert!(fine >= body_lower_bound(&lim, dist) * (1.0 - 1e-9));
            }
            from = s.state;
        }
    }
    assert!(
        worst < 0.01,
        "default grid {:.3}% slower than 4096 intervals",
        worst * 100.0
    );
    assert!(binding > 0, "some body moves are slowed by their booms");
}

#[test]
fn strict_plans_have_no_violation_under_the_default_model() {
    for p in strict_plans() {
        let tr = trajectory(p, Limits::defaults(&p.robot));
        assert_eq!(tr.violations, vec![], "{}", p.scenario);
        // And the sampled file passes the verifier.
        let f = tr.to_file(2.0).expect("samples");
        verify_trajectory(&f).unwrap_or_else(|v| panic!("{}: {v}", p.scenario));
    }
}

#[test]
fn tensions_balance_the_load_within_their_limits_where_the_plan_is_legal() {
    // A load on a strict plan (gravity down the wall, 10 kg on Mars: 37.1 N, with the
    // maximum raised to carry it): at every sample the gripping booms' tensions are in
    // their limits and balance the load; where no tensions exist the trajectory says so.
    for p in strict_plans() {
        for load in [[0.0, 0.0], [0.0, -37.1]] {
            let model = MotionModel {
                load: Some(load),
                tension_max: Some(100.0),
                ..MotionModel::default()
            };
            let lim = model.limits(&p.robot).expect("model");
            let tr = trajectory(p, lim);
            let states = tr.sample_states(1.0).expect("samples");
            let mut held = 0;
            for s in &states {
                if s.unheld.is_some() {
                    // The instant that ends one action starts the next: a violation
                    // reported there for the action that ends covers the sample too.
                    assert!(
                        tr.violations
                            .iter()
                            .any(|v| v.step == s.step || (v.step + 1 == s.step && v.t_s == s.t)),
                        "{} t={}: unheld but not reported (step {})",
                        p.scenario,
                        s.t,
                        s.step
                    );
                    continue;
                }
                held += 1;
                let mut net = load;
                let mut gripping = 0;
                for i in 0..4 {
                    let b = s.kin.booms[i];
                    if !b.contact {
                        assert_eq!(s.tensions[i], 0.0);
                        continue;
                    }
                    gripping += 1;
                    let (sn, cs) = angle::sin_cos(b.angle);
                    net[0] += s.tensions[i] * cs;
                    net[1] += s.tensions[i] * sn;
                }
                let lo = if gripping == 4 {
                    lim.tension_min
                } else {
                    lim.tension_min_stepping
                };
                for i in (0..4).filter(|&i| s.kin.booms[i].contact) {
                    assert!(
                        s.tensions[i] >= lo - 1e-9 && s.tensions[i] <= lim.tension_max + 1e-9,
                        "{:?}",
                        s.tensions
                    );
                }
                assert!(
                    net[0].abs() < 1e-9 && net[1].abs() < 1e-9,
                    "{} t={}: net {net:?}",
                    p.scenario,
                    s.t
                );
            }
            if load == [0.0, 0.0] {
                assert_eq!(held, states.len(), "{}", p.scenario);
            } else {
                assert!(held > 0, "{}", p.scenario);
            }
        }
    }
}

#[test]
fn a_stance_with_all_feet_on_one_side_is_reported() {
    // The paper's Figure 5a: inside the feet's bounding box, but every leg pulls up or
    // right. The start stance cannot be held (step 0), nor any step from it.
    let env = Env::new(World::empty(12, 12), Robot::new(5.0));
    let start = Config::new(
        [
            Cell::new(5, 10),
            Cell::new(9, 9),
            Cell::new(10, 5),
            Cell::new(10, 8),
        ],
        Cell::new(6, 6),
    );
    assert!(Profile::paper().is_legal(&env, &start));
    let next = start.with(Limb::Foot1, Cell::new(4, 10));
    let tr = Trajectory::new(Limits::defaults(env.robot()), start, &[next]).unwrap();
    let v = tr.violations[0];
    assert_eq!(
        (v.step, v.limit, v.t_s),
        (0, MotionLimit::Tension(TensionLimit::Equilibrium), 0.0)
    );
    assert_eq!(
        v.to_string(),
        "start at 0.000 s: no pulling tensions of the gripping booms balance the load (limit `equilibrium`)"
    );
    assert!(tr.violations.iter().any(|v| v.step == 1));
    // The samples say so too, and the verifier refuses the file.
    let f = tr.to_file(1.0).unwrap();
    assert!(!f.samples[0].held);
    let err = verify_trajectory(&f).unwrap_err();
    assert_eq!((err.sample, err.limit), (Some(0), "held"));
}

#[test]
fn paper_plans_break_the_model_where_strict_refuses() {
    // Each step of a paper plan that the physical model refuses is one the strict rules
    // refuse too (its end state, or its motion); the model is never stricter there.
    for p in paper_plans() {
        let tr = trajectory(p, Limits::defaults(&p.robot));
        assert!(!tr.violations.is_empty(), "{}", p.scenario);
        let env = Env::new(p.world.clone(), p.robot);
        let strict = Profile::strict();
        let configs: Vec<Config> = p.configurations().collect();
        for v in &tr.violations {
            let refused = if v.step == 0 {
                !strict.is_legal(&env, &configs[0])
            } else {
                let s = &p.steps[v.step - 1];
                strict.check(&env, &s.state).is_err()
                    || strict
                        .check_move(&env, &configs[v.step - 1], s.limb, s.to)
                        .is_err()
            };
            assert!(refused, "{}: {v}, but strict accepts the step", p.scenario);
        }
    }
}

#[test]
fn time_bounds_are_admissible_and_durations_agree() {
    for p in strict_plans().iter().chain(paper_plans()) {
        let lim = Limits::defaults(&p.robot);
        let tr = trajectory(p, lim);
        let total = tr.total_s();
        let mut from = p.start;
        for (a, s) in tr.actions.iter().zip(&p.steps) {
            let d = action_duration(&lim, &from, s.limb, s.to);
            assert!((d - a.duration_s).abs() < 1e-9, "{}", p.scenario);
            if s.limb != Limb::Body {
                assert!(d >= foot_move_lower_bound(&lim));
            }
            // Consistent too: no step lowers the bound by more than it costs.
            let after = time_to_go_lower_bound(&lim, &s.state, &p.goal);
            assert!(
                time_to_go_lower_bound(&lim, &from, &p.goal) <= d + after + 1e-9,
                "{} step {}",
                p.scenario,
                a.step
            );
            let lb = time_to_go_lower_bound(&lim, &from, &p.goal);
            assert!(
                lb <= total - a.start_s + 1e-9,
                "{} step {}: {lb} > {}",
                p.scenario,
                a.step,
                total - a.start_s
            );
            from = s.state;
        }
        assert_eq!(time_to_go_lower_bound(&lim, &p.goal, &p.goal), 0.0);
    }
}

#[test]
fn swivels_never_cut_through_the_body() {
    for p in strict_plans().iter().chain(paper_plans()) {
        let tr = trajectory(p, Limits::defaults(&p.robot));
        for a in &tr.actions {
            let Some(i) = a.moving_boom() else { continue };
            let sw = a.phases[2];
            for k in 0..=50 {
                let t = sw.start_s + sw.duration_s * f64::from(k) / 50.0;
                let ang = tr.state_at(t).kin.booms[i].angle;
                // Corner offsets: the body lies at +x for the left corners, +y for the bottom.
                let (ox, oy) = reach_core::model::CORNER_OFFSETS[i];
                let (sn, cs) = angle::sin_cos(ang);
                let into_x = if ox == 0 { cs > 1e-9 } else { cs < -1e-9 };
                let into_y = if oy == 0 { sn > 1e-9 } else { sn < -1e-9 };
                assert!(
                    !(into_x && into_y),
                    "{} step {}: boom {} at {ang}",
                    p.scenario,
                    a.step,
                    i + 1
                );
            }
        }
    }
}

/// A fixed plan, independent of any planner: the first five steps greedy-recover takes on
/// `empty10-strict` (two foot moves, a body move, two foot moves).
fn fixed_plan() -> (Robot, Config, Vec<Config>) {
    let start = Config::default_stance(Cell::new(1, 1));
    let a = start.with(Limb::Foot2, Cell::new(4, 5));
    let b = a.with(Limb::Foot1, Cell::new(3, 5));
    let c = b.with(Limb::Body, Cell::new(2, 2));
    let d = c.with(Limb::Foot2, Cell::new(5, 6));
    let e = d.with(Limb::Foot1, Cell::new(4, 6));
    (Robot::new(5.0), start, vec![a, b, c, d, e])
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf29ce484222325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100000001b3)
    })
}

/// The JSON and CSV texts without the keys the success probability added.
fn without_success_keys(json: &str, csv: &str) -> (String, String) {
    let mut j = String::new();
    for line in json.split_inclusive('\n') {
        if line.starts_with("  \"success\": ") {
            continue;
        }
        match line.find(",\"p_hold\":") {
            Some(at) => {
                let end = at + line[at..].find('}').expect("a sample ends");
                j.push_str(&line[..at]);
                j.push_str(&line[end..]);
            }
            None => j.push_str(line),
        }
    }
    let mut c = String::new();
    for line in csv.lines() {
        c.push_str(line.rsplit_once(',').expect("columns").0);
        c.push('\n');
    }
    (j, c)
}

#[test]
fn trajectory_files_are_deterministic_bytes() {
    let (robot, start, states) = fixed_plan();
    let env = Env::new(World::empty(10, 10), robot);
    let strict = Profile::strict();
    let mut prev = start;
    for s in &states {
        let limb = prev.diff(s)[0];
        strict
            .check_move(&env, &prev, limb, s.get(limb))
            .expect("a strict plan");
        assert!(strict.is_legal(&env, s));
        prev = *s;
    }
    let make = || {
        let tr = Trajectory::new(Limits::defaults(&robot), start, &states).unwrap();
        let f = tr.to_file(10.0).unwrap();
        (f.to_json(), f.to_csv())
    };
    let (j1, c1) = make();
    let (j2, c2) = make();
    assert_eq!(j1, j2);
    assert_eq!(c1, c2);
    // Pinned: any change to these bytes (on any machine) is a change of the model or of the
    // format, to be made on purpose. Without the keys the success probability added (the
    // top-level `success`, each sample's `p_hold`, the CSV's last column) they are the
    // bytes of the files before it: a weightless, massless plan with default grasps keeps
    // its least-effort tensions.
    let (old_json, old_csv) = without_success_keys(&j1, &c1);
    assert_eq!(
        (old_json.len(), fnv1a(old_json.as_bytes())),
        (428976, 3593034899111438151),
        "json before the success keys"
    );
    assert_eq!(
        (old_csv.len(), fnv1a(old_csv.as_bytes())),
        (133179, 15627483383841569708),
        "csv before the success keys"
    );
    // Re-pinned when `success` became a product over actions (docs/motion.md): only its
    // value changed, the keys-stripped bytes above and the CSV did not.
    assert_eq!(
        (j1.len(), fnv1a(j1.as_bytes())),
        (449205, 5082300511306311292),
        "json"
    );
    assert_eq!(
        (c1.len(), fnv1a(c1.as_bytes())),
        (145808, 17021983095230401790),
        "csv"
    );
    // The JSON reads back to the same file.
    let f = TrajectoryFile::parse(&j1, "fixed.json").unwrap();
    assert_eq!(f.to_json(), j1);
    assert!(c1.starts_with("t,action,phase,body_x,body_y,"));
}

#[test]
fn the_verifier_catches_a_faster_replay_and_a_wrong_end() {
    let (robot, start, states) = fixed_plan();
    let tr = Trajectory::new(Limits::defaults(&robot), start, &states).unwrap();
    let f = tr.to_file(10.0).unwrap();
    let report = verify_trajectory(&f).expect("the generated file passes");
    assert_eq!(report.steps, 5);
    // Replayed 5% faster: every time scaled by 0.95, nothing else changed.
    let mut fast = f.clone();
    fast.total_s *= 0.95;
    for s in &mut fast.steps {
        s.start_s *= 0.95;
        s.duration_s *= 0.95;
    }
    for s in &mut fast.samples {
        s.t *= 0.95;
    }
    let v = verify_trajectory(&fast).unwrap_err();
    assert!(v.sample.is_some() && v.boom.is_some(), "{v}");
    assert_eq!(
        v.to_string(),
        "sample 11, boom 2: length rate changes at -0.263158 cells/s^2 since the previous sample, above 0.25 (limit `extend_accel`)"
    );
    // A sample's rate field above the limit.
    let mut bad = f.clone();
    bad.samples[3].booms[1].rate = 0.6;
    let v = verify_trajectory(&bad).unwrap_err();
    assert_eq!(
        (v.sample, v.boom, v.limit),
        (Some(3), Some(2), "extend_speed")
    );
    // The last sample of step 1 not on its foot cell.
    let mut bad = f.clone();
    let end = bad.samples.iter().rposition(|s| s.action == 1).unwrap();
    bad.samples[end].booms[1].length += 3e-5;
    let v = verify_trajectory(&bad).unwrap_err();
    assert_eq!((v.sample, v.boom, v.limit), (Some(end), Some(2), "end"));
    // Step 1's motion cut short: its last sample is not at its end.
    let mut bad = f.clone();
    bad.samples.remove(end);
    let v = verify_trajectory(&bad).unwrap_err();
    assert_eq!((v.sample, v.limit), (Some(end - 1), "end"));
    // The robot block must be a valid model.
    let mut bad = f.clone();
    bad.robot.boom_max = 3.0;
    assert_eq!(verify_trajectory(&bad).unwrap_err().limit, "robot");
}

#[test]
fn gap_strict_stances_may_need_a_tension_ratio_of_64() {
    // The worst stance legal under `strict` at max_reach 5 (exhaustive search, see
    // tests/all/motion_study.rs): the legs positively span the plane, so strictly positive
    // tensions balance, but the least ratio max/min among them is sqrt(4100) = 64.03. The
    // strict rule is scale-free and cannot see it; with 1 N .. 30 N the stance cannot be
    // held, with the default 0.4 N .. 30 N (ratio 75) it can.
    let env = Env::new(World::empty(16, 16), Robot::new(5.0));
    let c = Config::new(
        [
            Cell::new(3, 8),
            Cell::new(12, 9),
            Cell::new(8, 4),
            Cell::new(9, 4),
        ],
        Cell::new(8, 8),
    );
    assert!(Profile::strict().is_legal(&env, &c));
    let dirs: Vec<[f64; 2]> = (0..4)
        .map(|i| {
            let (s, co) = angle::sin_cos(boom(&c, i).angle);
            [co, s]
        })
        .collect();
    let r = least_ratio(&dirs).unwrap();
    assert!((r - 4100f64.sqrt()).abs() < 1e-9, "{r}");
    let next = c.with(Limb::Foot3, Cell::new(7, 4));
    let narrow = MotionModel {
        tension_min: Some(1.0),
        ..MotionModel::default()
    };
    let tr = Trajectory::new(narrow.limits(env.robot()).unwrap(), c, &[next]).unwrap();
    assert_eq!(
        tr.violations[0].limit,
        MotionLimit::Tension(TensionLimit::Max)
    );
    assert_eq!(tr.violations[0].step, 0);
    let tr = Trajectory::new(Limits::defaults(env.robot()), c, &[next]).unwrap();
    assert!(
        tr.violations.iter().all(|v| v.step != 0),
        "{:?}",
        tr.violations
    );
}

#[test]
fn gap_keeping_every_holding_boom_taut_pins_the_default_stance() {
    // While a foot is in the air, strict's `support` rule lets a holding boom go slack:
    // from the default stance the two holding booms on one diagonal are opposed, and the
    // third must pull nothing. The default model follows the rule (tension_min_stepping 0);
    // demanding the minimum of every holding boom refuses every first step.
    let env = Env::new(World::empty(12, 12), Robot::new(5.0));
    let start = Config::default_stance(Cell::new(6, 6));
    let taut = MotionModel {
        tension_min_stepping: Some(0.4),
        ..MotionModel::default()
    };
    // Each foot one cell out along its diagonal and one more along the side.
    let steps = [
        (Limb::Foot1, (4, 9)),
        (Limb::Foot2, (8, 9)),
        (Limb::Foot3, (4, 3)),
        (Limb::Foot4, (8, 3)),
    ];
    for (foot, to) in steps {
        let next = start.with(foot, Cell::from(to));
        assert!(Profile::strict().is_legal(&env, &next), "{foot}");
        Profile::strict()
            .check_move(&env, &start, foot, next.get(foot))
            .expect("strict allows it");
        let ok = Trajectory::new(Limits::defaults(env.robot()), start, &[next]).unwrap();
        assert_eq!(ok.violations, vec![]);
        let tr = Trajectory::new(taut.limits(env.robot()).unwrap(), start, &[next]).unwrap();
        let v = tr.violations[0];
        assert_eq!(
            (v.step, v.limit),
            (1, MotionLimit::Tension(TensionLimit::Min)),
            "{foot}"
        );
    }
}

#[test]
fn strict_refuses_a_body_move_that_shrinks_a_boom_below_its_minimum() {
    // A body move a strict plan on a random map used to make (rand-7 of `reach gen
    // --constraints strict`, moved to the origin): body (6, 5) to (5, 7), foot3 on (5, 5).
    // Foot3's shoulder, the bottom-left corner, runs from (6, 5) to (5, 7) and passes 0.224
    // cells from the foot's centre (5.5, 5.5). The model reports it for any boom_min above
    // that, and strict's body_translation rule refuses it for the same boom_min.
    let env = Env::new(World::empty(14, 14), Robot::new(5.0));
    let from = Config::new(
        [
            Cell::new(4, 9),
            Cell::new(7, 5),
            Cell::new(5, 5),
            Cell::new(6, 4),
        ],
        Cell::new(6, 5),
    );
    let to = from.with(Limb::Body, Cell::new(5, 7));
    let strict = Profile::strict();
    assert!(strict.is_legal(&env, &from) && strict.is_legal(&env, &to));
    let refused = strict
        .check_move(&env, &from, Limb::Body, to.body)
        .expect_err("strict refuses the move");
    assert_eq!(
        refused.to_string(),
        "rule `body_translation`: moving body passes through an illegal configuration at \
         0.100 of the move: the leg of foot3 gets shorter than the fully retracted boom \
         (`robot.boom_min`)"
    );
    let tr = Trajectory::new(Limits::defaults(env.robot()), from, &[to]).unwrap();
    let v = tr.violations[0];
    assert_eq!(
        (v.step, v.limit, v.boom),
        (1, MotionLimit::BoomMin, Some(2))
    );
    let (boom, _, shortest) = tr.actions[0].body_path().unwrap().too_short.unwrap();
    assert_eq!(boom, 2);
    assert!((shortest - 0.05f64.sqrt()).abs() < 1e-12, "{shortest}");
    // With a boom that retracts below that, the move is fine.
    let short = MotionModel {
        boom_min: Some(0.2),
        ..MotionModel::default()
    };
    let tr = Trajectory::new(short.limits(env.robot()).unwrap(), from, &[to]).unwrap();
    assert_eq!(tr.violations, vec![]);
    // And strict, told of that boom, accepts it.
    let short_env = Env::new(
        World::empty(14, 14),
        Robot {
            max_reach: 5.0,
            motion: short,
        },
    );
    strict
        .check_move(&short_env, &from, Limb::Body, to.body)
        .expect("strict accepts the move with boom_min 0.2");
}
