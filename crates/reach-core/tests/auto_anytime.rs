//! The anytime contract of the prototype `auto` planner on small worlds solved exactly by
//! breadth-first search: every incumbent is a legal plan from the start to the goal, never
//! longer than the one before; every lower bound is at most the optimum; a plan reported
//! optimal has the optimum's length. Under both profiles, with and without an obstacle.

use reach_core::planner::{Auto, Bfs, Budget, Planner, Problem};
use reach_core::{Cell, Config, Env, Profile, Rect, Robot, World};

fn problems() -> Vec<(String, Problem)> {
    let mut out = Vec::new();
    for (name, profile) in [
        ("paper", Profile::paper as fn() -> Profile),
        ("strict", Profile::strict),
    ] {
        for (size, reach, obstacle, a, b) in [
            (7, 2.5, None, (2, 2), (4, 4)),
            (8, 2.5, Some(((4, 0), (5, 3))), (2, 2), (5, 5)),
            (7, 3.0, None, (2, 3), (4, 3)),
            (9, 2.5, Some(((3, 3), (5, 5))), (2, 2), (6, 6)),
        ] {
            let mut w = World::empty(size, size);
            if let Some((lo, hi)) = obstacle {
                w.obstacles.push(Rect::new(Cell::from(lo), Cell::from(hi)));
            }
            let env = Env::new(w, Robot { max_reach: reach });
            let (s, g) = (
                Config::default_stance(Cell::from(a)),
                Config::default_stance(Cell::from(b)),
            );
            let p = Problem::new(env, profile(), s, g);
            if p.validate().is_ok() {
                out.push((
                    format!("{name} {size}x{size} reach {reach} {a:?}->{b:?}"),
                    p,
                ));
            }
        }
    }
    out
}

fn legal(p: &Problem, plan: &[reach_core::planner::Step]) -> bool {
    let mut cur = p.start;
    for s in plan {
        if p.profile.check_move(&p.env, &cur, s.limb, s.to).is_err() {
            return false;
        }
        cur = cur.with(s.limb, s.to);
        if cur != s.state {
            return false;
        }
    }
    cur == p.goal
}

#[test]
fn incumbents_are_legal_and_shrink_and_bounds_stay_below_the_optimum() {
    let ps = problems();
    assert!(ps.len() >= 6, "enough valid problems: {}", ps.len());
    for (name, p) in &ps {
        let exact = Bfs.solve(
            p,
            &Budget {
                max_seconds: Some(120.0),
                ..Budget::default()
            },
        );
        assert!(exact.status.is_solved(), "{name}: bfs {}", exact.status);
        let opt = exact.steps.len();
        let mut events = Vec::new();
        let (o, lb) = Auto::default().solve_anytime(
            p,
            &Budget {
                max_seconds: Some(10.0),
                ..Budget::default()
            },
            &mut |e| events.push(e.clone()),
        );
        let mut last = usize::MAX;
        for e in &events {
            assert!(
                e.lower_bound as usize <= opt,
                "{name}: bound {} above the optimum {opt} ({})",
                e.lower_bound,
                e.source
            );
            if let Some(plan) = &e.plan {
                assert!(
                    legal(p, plan),
                    "{name}: incumbent from {} is not a legal plan",
                    e.source
                );
                assert!(
                    plan.len() <= last,
                    "{name}: incumbent grew from {last} to {} ({})",
                    plan.len(),
                    e.source
                );
                assert!(plan.len() >= opt, "{name}: shorter than the optimum?");
                last = plan.len();
            }
        }
        assert!(o.status.is_solved(), "{name}: auto {}", o.status);
        assert!(legal(p, &o.steps), "{name}: final plan");
        assert!(lb.unwrap_or(0) as usize <= opt, "{name}: final bound");
        if o.status.code() == "optimal" {
            assert_eq!(o.steps.len(), opt, "{name}: reported optimal");
        }
        eprintln!(
            "{name}: optimum {opt}, auto {} ({}), bound {:?}, {} events",
            o.steps.len(),
            o.status.code(),
            lb,
            events.len()
        );
    }
}
