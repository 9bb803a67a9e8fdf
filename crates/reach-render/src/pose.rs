//! What the robot looks like at one instant, in world coordinates: the body square at any
//! position and each foot at its boom's tip. A discrete configuration is the special case
//! of a body on a cell and every foot gripping its cell; the smooth animation
//! ([`crate::smooth`]) draws the states in between.

use reach_core::sin_cos;
use reach_core::Config;
use reach_core::CORNER_OFFSETS;
use reach_core::{ActionMotion, Phase};

/// Side (in cells) of a foot in the air: drawn smaller than its cell, outlined, on top of
/// the robot, so it reads as lifted off the wall.
pub const LIFTED_SIDE: f64 = 0.6;

/// One foot: where its boom ends and how big it is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootPose {
    /// The boom's tip (the foot cell's centre while it grips).
    pub tip: (f64, f64),
    /// Side of the foot square in cells: 1 while it grips (it fills its cell), down to
    /// [`LIFTED_SIDE`] in the air.
    pub side: f64,
    /// Whether the gripper is off the wall (drawn outlined, over the body and legs).
    pub lifted: bool,
}

/// The robot at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// The body cell's lower-left corner (cells; any real position).
    pub body: (f64, f64),
    /// The four feet, foot1 to foot4.
    pub feet: [FootPose; 4],
}

impl Pose {
    /// A configuration at rest: every foot grips its cell.
    pub fn of_config(c: &Config) -> Self {
        Self {
            body: (f64::from(c.body.x), f64::from(c.body.y)),
            feet: c.feet.map(|f| FootPose {
                tip: (f64::from(f.x) + 0.5, f64::from(f.y) + 0.5),
                side: 1.0,
                lifted: false,
            }),
        }
    }

    /// The pose during action `a` at absolute time `t` (clamped to the action): at its
    /// start and end exactly the configurations it joins. Gripping feet sit on their cells;
    /// the moving foot is lifted from the first instant of its release to the last of its
    /// grasp, at its boom's tip, shrinking to [`LIFTED_SIDE`] while its gripper releases
    /// and growing back while it grasps.
    pub fn during(a: &ActionMotion, t: f64) -> Self {
        if t <= a.start_s {
            return Self::of_config(&a.from);
        }
        let t = t.min(a.end_s());
        let kin = a.kinematics(t);
        let mut pose = Self::of_config(&a.from);
        pose.body = (kin.body[0], kin.body[1]);
        if let Some(i) = a.moving_boom() {
            let b = kin.booms[i];
            if b.contact {
                // The action is over: the foot grips its new cell.
                return Self::of_config(&a.to);
            }
            let (ox, oy) = CORNER_OFFSETS[i];
            let (s, c) = sin_cos(b.angle);
            let shoulder = (pose.body.0 + f64::from(ox), pose.body.1 + f64::from(oy));
            let span = a.phase_at(t);
            let progress = if span.duration_s > 0.0 {
                ((t - span.start_s) / span.duration_s).clamp(0.0, 1.0)
            } else {
                1.0
            };
            // Releasing and grasping, the foot is on its cell's centre (exactly, not as
            // the boom's length and angle give it).
            let centre = |c: &Config| Self::of_config(c).feet[i].tip;
            let (tip, side) = match span.phase {
                Phase::Release => (centre(&a.from), 1.0 + (LIFTED_SIDE - 1.0) * progress),
                Phase::Grasp => (centre(&a.to), LIFTED_SIDE + (1.0 - LIFTED_SIDE) * progress),
                _ => (
                    (shoulder.0 + b.length * c, shoulder.1 + b.length * s),
                    LIFTED_SIDE,
                ),
            };
            pose.feet[i] = FootPose {
                tip,
                side,
                lifted: true,
            };
        }
        pose
    }

    /// Boom `i`'s shoulder: the body corner it is attached to.
    pub fn shoulder(&self, i: usize) -> (f64, f64) {
        let (ox, oy) = CORNER_OFFSETS[i];
        (self.body.0 + f64::from(ox), self.body.1 + f64::from(oy))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use reach_core::{Cell, Limb, Robot};
    use reach_core::{Limits, Trajectory};

    fn limits() -> Limits {
        Limits::defaults(&Robot::new(5.0))
    }

    #[test]
    fn a_configuration_fills_its_cells_exactly() {
        let c = Config::default_stance(Cell::new(5, 5));
        let p = Pose::of_config(&c);
        assert_eq!(p.body, (5.0, 5.0));
        assert_eq!(p.feet[0].tip, (4.5, 6.5));
        assert!(p.feet.iter().all(|f| f.side == 1.0 && !f.lifted));
        assert_eq!(p.shoulder(1), (6.0, 6.0));
    }

    #[test]
    fn a_foot_move_lifts_swings_and_lands_on_its_new_cell() {
        let a = Config::default_stance(Cell::new(5, 5));
        let b = a.with(Limb::Foot1, Cell::new(4, 8));
        let traj = Trajectory::new(limits(), a, &[b]).unwrap();
        let m = &traj.actions[0];
        assert_eq!(Pose::during(m, m.start_s), Pose::of_config(&a));
        assert_eq!(Pose::during(m, m.end_s()), Pose::of_config(&b));
        let mid = |k: usize| m.phases[k].start_s + m.phases[k].duration_s / 2.0;
        // Half-way through the release the foot is half-way to its lifted size, in place.
        let r = Pose::during(m, mid(0)).feet[0];
        assert!(r.lifted && (r.side - (1.0 + LIFTED_SIDE) / 2.0).abs() < 1e-12);
        assert!((r.tip.0 - 4.5).abs() < 1e-12 && (r.tip.1 - 6.5).abs() < 1e-12);
        // Mid-swivel the boom is at its minimum length from its shoulder, lifted.
        let p = Pose::during(m, mid(2));
        let f = p.feet[0];
        let (sx, sy) = p.shoulder(0);
        let len = ((f.tip.0 - sx).powi(2) + (f.tip.1 - sy).powi(2)).sqrt();
        assert!((len - limits().boom_min).abs() < 1e-12, "{len}");
        assert_eq!(f.side, LIFTED_SIDE);
        // The other feet never move.
        for k in 1..4 {
            assert_eq!(p.feet[k], Pose::of_config(&a).feet[k]);
        }
    }

    #[test]
    fn a_body_move_glides_between_cells() {
        let a = Config::default_stance(Cell::new(5, 5));
        let b = a.with(Limb::Body, Cell::new(6, 5));
        let traj = Trajectory::new(limits(), a, &[b]).unwrap();
        let m = &traj.actions[0];
        let p = Pose::during(m, m.start_s + m.duration_s / 2.0);
        assert!(
            (p.body.0 - 5.5).abs() < 1e-12 && p.body.1 == 5.0,
            "{:?}",
            p.body
        );
        assert!(p.feet.iter().all(|f| !f.lifted && f.side == 1.0));
        assert_eq!(Pose::during(m, m.end_s()), Pose::of_config(&b));
    }
}
