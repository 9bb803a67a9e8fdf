//! A quick proof that no plan exists under a load, before any search: a foot that must move
//! leaves three booms that cannot carry the load whatever the geometry.

use super::load::Loading;
use crate::model::CORNER_OFFSETS;
use crate::{Config, Env, Limb};
use std::fmt;

/// Proof that no plan exists: `lifted` must move at least once (its start and goal cells
/// differ), and while it is in the air the other three booms, each pulling at most
/// `tension_max` along the steepest leg any foot within reach gives it, cannot produce the
/// load's magnitude along the load's line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Unholdable {
    /// The foot that must move.
    pub lifted: Limb,
    /// The static load on the body (centinewtons).
    pub load_cn: u32,
    /// The most the other three booms can pull against it together (centinewtons, rounded
    /// up).
    pub capacity_cn: u32,
    /// The robot's `tension_max` (centinewtons).
    pub tension_max_cn: u32,
}

impl fmt::Display for Unholdable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = |cn: u32| f64::from(cn) / 100.0;
        write!(
            f,
            "no stance of three gripping booms holds {:.2} N with tension_max {} N: {} must move, and the other three booms pull against the load with at most {:.2} N together (each at most tension_max along its steepest leg within reach)",
            n(self.load_cn),
            n(self.tension_max_cn),
            self.lifted,
            n(self.capacity_cn)
        )
    }
}

/// The proof, when the cheap bound gives one; `None` says nothing (a plan may or may not
/// exist).
///
/// While foot `k` is lifted the three others balance the load `W`:
/// `|W| = sum_i t_i (u_i . w)` for the unit `w` along `-W`, so
/// `|W| <= tension_max sum_i max(u_i . w, 0)`, and each `u_i . w` is at most its largest
/// value over every foot cell within reach of the body (legal or not). Any plan moves each
/// foot whose start and goal cells differ at least once, so a bound below `|W|` for such
/// a foot proves that no plan exists.
pub fn unholdable(env: &Env, start: &Config, goal: &Config) -> Option<Unholdable> {
    let ld = Loading::of(env)?;
    let need = ld.need();
    let load = need[0].hypot(need[1]);
    if load == 0.0 {
        return None;
    }
    let w = [need[0] / load, need[1] / load];
    // The steepest pull along w each corner's leg can have.
    let r = env.robot().reach_cells();
    let steepest = CORNER_OFFSETS.map(|(ox, oy)| {
        let mut best = 0.0f64;
        for dx in -r..=r {
            for dy in -r..=r {
                if (dx, dy) == (0, 0) || i64::from(dx * dx + dy * dy) > env.reach_sq() {
                    continue;
                }
                // Corner to foot-cell centre, doubled.
                let (vx, vy) = (f64::from(2 * (dx - ox) + 1), f64::from(2 * (dy - oy) + 1));
                best = best.max((vx * w[0] + vy * w[1]) / vx.hypot(vy));
            }
        }
        best
    });
    let hi = ld.tension_max();
    for (k, lifted) in Limb::FEET.into_iter().enumerate() {
        if start.feet[k] == goal.feet[k] {
            continue;
        }
        let capacity: f64 = (0..4).filter(|&i| i != k).map(|i| hi * steepest[i]).sum();
        // A relative 1e-9 for rounding: only a clear shortfall is a proof.
        if capacity < load * (1.0 - 1e-9) {
            let cn = |v: f64| (v * 100.0).round() as u32;
            return Some(Unholdable {
                lifted,
                load_cn: cn(load),
                capacity_cn: (capacity * 100.0).ceil() as u32,
                tension_max_cn: cn(hi),
            });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Cell, Robot, World};

    fn env(load: [f64; 2], tension_max: f64) -> Env {
        let mut robot = Robot::new(5.0);
        robot.motion.load = Some(load);
        robot.motion.tension_max = Some(tension_max);
        Env::new(World::empty(20, 20), robot)
    }

    #[test]
    fn twelve_newton_booms_cannot_climb_with_38_6_n() {
        let start = Config::default_stance(Cell::new(6, 6));
        let goal = Config::default_stance(Cell::new(12, 12));
        let e = env([0.0, -38.6], 12.0);
        let u = unholdable(&e, &start, &goal).expect("a proof");
        assert_eq!(u.lifted, Limb::Foot1);
        assert!(u.capacity_cn < 3600 && u.capacity_cn > 3300, "{u:?}");
        assert_eq!(
            u.to_string(),
            format!("no stance of three gripping booms holds 38.60 N with tension_max 12 N: foot1 must move, and the other three booms pull against the load with at most {:.2} N together (each at most tension_max along its steepest leg within reach)", f64::from(u.capacity_cn) / 100.0)
        );
        // 30 N booms: three of them could carry it; no proof.
        assert_eq!(unholdable(&env([0.0, -38.6], 30.0), &start, &goal), None);
        // No foot has to move: no proof either.
        let body_only = start.with(Limb::Body, Cell::new(6, 7));
        assert_eq!(unholdable(&e, &start, &body_only), None);
    }
}
