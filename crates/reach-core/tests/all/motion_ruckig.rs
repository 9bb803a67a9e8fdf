//! Cross-check of the hand-written time-optimal ramps against Ruckig (Berscheid and
//! Kroeger, RSS 2021; the pure-Rust port `rsruckig`), with the jerk limit off so both solve
//! the same acceleration-limited rest-to-rest problem.

use reach_core::motion::Ramp;
use rsruckig::prelude::*;

fn ruckig_duration(d: f64, v: f64, a: f64) -> f64 {
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 0.01);
    let mut input = InputParameter::new(None);
    input.current_position[0] = 0.0;
    input.target_position[0] = d;
    input.max_velocity[0] = v;
    input.max_acceleration[0] = a;
    input.max_jerk[0] = f64::INFINITY;
    let mut traj = Trajectory::new(None);
    otg.calculate(&input, &mut traj).expect("ruckig solves it");
    traj.get_duration()
}

#[test]
fn ramps_are_as_fast_as_ruckig() {
    let mut seed: u64 = 7;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64) / ((1u64 << 53) as f64)
    };
    let mut triangles = 0;
    for _ in 0..500 {
        let d = 0.01 + next() * 6.0;
        let v = 0.05 + next() * 2.0;
        let a = 0.05 + next() * 2.0;
        let ours = Ramp::new(d, v, a);
        let theirs = ruckig_duration(d, v, a);
        assert!(
            (ours.duration() - theirs).abs() <= 1e-9 * theirs,
            "d {d} v {v} a {a}: {} vs ruckig {theirs}",
            ours.duration()
        );
        if ours.t_coast == 0.0 {
            triangles += 1;
        }
    }
    assert!(triangles > 50 && triangles < 450, "{triangles} triangles");
}
