//! Ghosts (the subgoals still ahead) clear when the robot reaches them, whatever the
//! planner: for a body-cell subgoal when the body stands on its cell, for a
//! whole-configuration subgoal when every part does.

use crate::common;

use reach_core::Config;
use reach_core::SubgoalKind;
use reach_render::frame::render_frame;
use reach_render::style::{GHOST, GHOST_LEG};
use reach_render::{Frame, Scene};

fn ghost_pixels(f: &Frame) -> usize {
    f.rgb
        .chunks_exact(3)
        .filter(|p| {
            let c = [GHOST, GHOST_LEG].map(|g| [g.0, g.1, g.2]);
            c.contains(&[p[0], p[1], p[2]])
        })
        .count()
}

/// The last frame of `scene` shows no ghost: it equals the frame drawn without subgoals.
fn last_frame_has_no_ghosts(scene: &Scene, what: &str) {
    let last = scene.frame_count() - 1;
    let drawn = render_frame(scene, last).expect("render");
    let mut bare = scene.clone();
    bare.subgoals.clear();
    bare.next_subgoal.iter_mut().for_each(|n| *n = 0);
    let clean = render_frame(&bare, last).expect("render");
    assert_eq!(
        ghost_pixels(&drawn),
        ghost_pixels(&clean),
        "{what}: ghost-grey pixels in the last frame, {} ghosts left",
        scene.ghosts(last).len()
    );
    assert!(scene.ghosts(last).is_empty(), "{what}");
}

#[test]
fn tailored_stance_plans_clear_every_ghost() {
    let scene = Scene::from_plan(&common::plan_with("cluttered", "greedy-recover"));
    last_frame_has_no_ghosts(&scene, "greedy-recover on cluttered");
}

#[test]
fn a_body_cell_subgoal_clears_when_the_body_arrives_a_configuration_when_all_parts_do() {
    let mut plan = common::plan("empty10");
    let configs: Vec<Config> = plan.configurations().collect();
    // The first frame where the body has moved; a subgoal there with other feet.
    let i = configs
        .iter()
        .position(|c| c.body != plan.start.body)
        .expect("the body moves");
    let mut sg = configs[i];
    sg.feet[0] = sg.feet[0].offset(0, 1);
    assert_ne!(sg, configs[i]);
    assert!(configs.iter().all(|c| *c != sg));
    plan.subgoals = vec![sg, plan.goal];
    let last = configs.len() - 1;

    plan.subgoal_kinds = vec![SubgoalKind::Body, SubgoalKind::Configuration];
    let scene = Scene::from_plan(&plan);
    assert_eq!(scene.next_subgoal[i - 1], 0);
    assert_eq!(scene.next_subgoal[i], 1);
    assert_eq!(scene.next_subgoal[last], 2);
    last_frame_has_no_ghosts(&scene, "body-cell subgoal");

    // Unstated kinds (older plan files): the goal is a configuration, the rest body cells.
    plan.subgoal_kinds.clear();
    assert_eq!(Scene::from_plan(&plan).next_subgoal, scene.next_subgoal);

    // As a whole configuration it is never stood on, so its ghost (and, in order, the
    // goal's) stays.
    plan.subgoal_kinds = vec![SubgoalKind::Configuration, SubgoalKind::Configuration];
    let scene = Scene::from_plan(&plan);
    assert!(scene.next_subgoal.iter().all(|&n| n == 0));
}

#[test]
fn every_ghost_of_a_tailored_plan_clears_where_the_body_first_reaches_it() {
    let plan = common::plan_with("cluttered", "greedy-recover");
    assert!(plan
        .subgoal_kinds
        .iter()
        .rev()
        .skip(1)
        .all(|&k| k == SubgoalKind::Body));
    let scene = Scene::from_plan(&plan);
    let mut from = 0;
    for (k, g) in scene.subgoals.iter().enumerate() {
        let at = scene
            .next_subgoal
            .iter()
            .position(|&n| n > k)
            .expect("reached");
        let first = (from..scene.frame_count())
            .find(|&i| plan.subgoal_kind(k).reached(&scene.configs[i], g))
            .expect("stood on");
        assert_eq!(at, first, "subgoal {k}");
        from = at;
    }
}
