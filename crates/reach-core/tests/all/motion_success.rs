//! Mass, gravity and grasp strengths in the motion layer: the success probability against
//! Monte Carlo draws of the strengths, the inertial load of body moves, and the tensions
//! most likely to hold.

use reach_core::model::{GraspModel, GraspSite, GraspTable};
use reach_core::motion::*;
use reach_core::{Cell, Config, Limb, Robot};

/// Two foot moves, a body move, two foot moves (legal under strict, see tests/all/motion.rs).
fn fixed_plan() -> (Config, Vec<Config>) {
    let start = Config::default_stance(Cell::new(1, 1));
    let a = start.with(Limb::Foot2, Cell::new(4, 5));
    let b = a.with(Limb::Foot1, Cell::new(3, 5));
    let c = b.with(Limb::Body, Cell::new(2, 2));
    let d = c.with(Limb::Foot2, Cell::new(5, 6));
    let e = d.with(Limb::Foot1, Cell::new(4, 6));
    (start, vec![a, b, c, d, e])
}

/// A robot of 10.4 kg without gravity: only the inertia of the body move loads the booms.
fn heavy() -> Limits {
    let mut robot = Robot::new(5.0);
    robot.motion.mass = Some(10.4);
    robot.motion_limits().unwrap()
}

/// Weak grasps, so that the probabilities are far from 0 and 1; one cell weaker still.
fn weak() -> GraspModel {
    GraspModel {
        mean: Some(2.0),
        sd: Some(0.6),
        cells: vec![GraspSite {
            cell: Cell::new(3, 5),
            mean: 1.5,
            sd: 0.4,
        }],
    }
}

/// A small deterministic generator of standard normal draws (Box-Muller).
struct Normal(u64);

impl Normal {
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / ((1u64 << 53) as f64)
    }

    fn draw(&mut self) -> f64 {
        let (u, v) = (self.unit(), self.unit());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

#[test]
fn success_agrees_with_monte_carlo_draws_of_the_strengths() {
    let (start, states) = fixed_plan();
    let lim = heavy();
    let grasp = GraspTable::new(Some(&weak()), lim.tension_max);
    let tr = Trajectory::with_grasp(lim, grasp.clone(), start, &states).unwrap();
    assert!(tr.violations.is_empty(), "{:?}", tr.violations);
    assert!(tr.most_likely());
    let p = tr.success();
    // Each action (and the start stance) tests the grasps it loads: its peak tension per
    // boom, from the actions alone.
    let mut groups = vec![start_peaks(&lim, &grasp, &start).unwrap()];
    let mut cur = start;
    for s in &states {
        groups.push(local_action_peaks(&lim, &grasp, &cur, s).unwrap());
        cur = *s;
    }
    assert!(p > 0.01 && p < 0.95, "{p} {groups:?}");
    // Draw a strength per boom per action; the plan succeeds when every strength is above
    // the tension it carries in that action.
    let n = 200_000;
    let mut rng = Normal(7);
    let mut ok = 0u32;
    for _ in 0..n {
        let all = groups.iter().flatten().fold(true, |all, &(c, t)| {
            let g = grasp.at(c);
            let held = g.mean + g.sd * rng.draw() > t;
            all && held
        });
        ok += u32::from(all);
    }
    let freq = f64::from(ok) / f64::from(n);
    let se = (p * (1.0 - p) / f64::from(n)).sqrt();
    assert!(
        (freq - p).abs() < 3.0 * se,
        "success {p}, Monte Carlo {freq} (standard error {se})"
    );
    // Every sample's hold probability is at least the whole plan's.
    for s in tr.sample_states(10.0).unwrap() {
        assert!(s.hold_p >= p - 1e-12, "{} < {p}", s.hold_p);
    }
}

#[test]
fn a_body_move_carries_the_inertial_load() {
    let (start, states) = fixed_plan();
    let lim = heavy();
    let tr = Trajectory::new(lim, start, &states).unwrap();
    let body = tr.actions.iter().find(|a| a.limb == Limb::Body).unwrap();
    // While the body accelerates, the tensions balance W - m a (W = 0 here).
    let mut seen = 0;
    for k in 1..40 {
        let t = body.start_s + body.duration_s * f64::from(k) / 40.0;
        let s = tr.state_at(t);
        let a = s.kin.body_accel;
        if a[0].abs() + a[1].abs() < 1e-9 {
            continue;
        }
        seen += 1;
        let mut net = lim.load_accelerating(a);
        for i in 0..4 {
            let (sn, cs) = angle::sin_cos(s.kin.booms[i].angle);
            net[0] += s.tensions[i] * cs;
            net[1] += s.tensions[i] * sn;
        }
        assert!(net[0].abs() + net[1].abs() < 1e-9, "{t}: {net:?}");
    }
    assert!(seen > 5, "{seen}");
    // The file passes the verifier, which allows the inertial term of at most
    // mass x body_accel.
    let f = tr.to_file(10.0).unwrap();
    verify_trajectory(&f).unwrap();
    assert_eq!(f.success, Some(q12(tr.success())));
}

#[test]
fn body_load_is_weight_plus_external_load() {
    let mut robot = Robot::new(5.0);
    robot.motion.mass = Some(10.4);
    robot.motion.gravity = Some([0.5, -3.71]);
    robot.motion.load = Some([1.0, 2.0]);
    let l = robot.motion_limits().unwrap();
    let w = l.body_load();
    assert!((w[0] - 6.2).abs() < 1e-12 && (w[1] - (2.0 - 38.584)).abs() < 1e-12);
    let a = l.load_accelerating([0.1, 0.0]);
    assert!((a[0] - (6.2 - 1.04)).abs() < 1e-12);
    for (m, g, field) in [
        (-1.0, [0.0, 0.0], "mass"),
        (f64::NAN, [0.0, 0.0], "mass"),
        (1.0, [f64::NAN, 0.0], "gravity"),
        (1.0, [0.0, f64::INFINITY], "gravity"),
        (1.0, [0.0, -200.0], "gravity"),
    ] {
        let mut r = Robot::new(5.0);
        r.motion.mass = Some(m);
        r.motion.gravity = Some(g);
        assert_eq!(r.motion_limits().unwrap_err().field, field, "{m} {g:?}");
    }
}

#[test]
fn grasp_models_are_checked_and_resolved() {
    let g = GraspTable::new(Some(&weak()), 30.0);
    assert_eq!(g.at(Cell::new(3, 5)).mean, 1.5);
    assert_eq!(g.at(Cell::new(0, 0)).sd, 0.6);
    let d = GraspTable::new(None, 30.0);
    assert_eq!(
        (d.at(Cell::new(1, 1)).mean, d.at(Cell::new(1, 1)).sd),
        (30.0, 6.0)
    );
    assert!(!d.declared() && g.declared());
    let partial = GraspModel {
        sd: Some(2.0),
        ..GraspModel::default()
    };
    let p = GraspTable::new(Some(&partial), 30.0);
    assert_eq!(
        (p.at(Cell::new(1, 1)).mean, p.at(Cell::new(1, 1)).sd),
        (30.0, 2.0)
    );
    let check = reach_core::model::check_grasp;
    assert!(check(&weak(), 1e6).is_ok());
    let bad = |m: GraspModel| check(&m, 1e6).unwrap_err();
    assert_eq!(
        bad(GraspModel {
            sd: Some(0.0),
            ..GraspModel::default()
        }),
        "`world.grasp.sd` is 0; it must be above 0 and at most 1e6 N"
    );
    assert!(bad(GraspModel {
        mean: Some(-1.0),
        ..GraspModel::default()
    })
    .contains("world.grasp.mean"));
    let mut twice = weak();
    twice.cells.push(twice.cells[0]);
    assert!(bad(twice).contains("twice"));
}
