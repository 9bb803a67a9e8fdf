//! The range checks of scenario files (and of the world, robot and render options a plan
//! file carries): one-line reasons, caps from [`super::limits`].

use super::limits::*;
use super::{RenderSettings, Scenario};
use crate::planner::PlannerSettings;
use crate::{Cell, Env, Profile, Robot, World};

/// Checks a world's sizes, obstacles and anchors against their ranges and caps.
pub(crate) fn world(w: &World) -> Result<(), String> {
    for (what, v) in [("width", w.width), ("height", w.height)] {
        if !(1..=MAX_GRID_SIDE).contains(&v) {
            return Err(format!(
                "`world.{what}` is {v}; it must be between 1 and {MAX_GRID_SIDE}"
            ));
        }
    }
    if w.obstacles.len() > MAX_OBSTACLES {
        return Err(format!(
            "{} obstacles; at most {MAX_OBSTACLES} are allowed",
            w.obstacles.len()
        ));
    }
    for (i, o) in w.obstacles.iter().enumerate() {
        if o.min.x >= o.max.x || o.min.y >= o.max.y {
            return Err(format!(
                "obstacle #{i} {}..{} is empty: `min` must be below and left of `max`",
                o.min, o.max
            ));
        }
        if o.min.x < 0 || o.min.y < 0 || o.max.x > w.width || o.max.y > w.height {
            return Err(format!(
                "obstacle #{i} {}..{} lies outside the {}x{} grid",
                o.min, o.max, w.width, w.height
            ));
        }
    }
    if let Some(anchors) = &w.anchors {
        if anchors.len() > MAX_ANCHORS {
            return Err(format!(
                "{} anchors; at most {MAX_ANCHORS} are allowed",
                anchors.len()
            ));
        }
        if let Some(a) = anchors.iter().find(|a| !w.contains(**a)) {
            return Err(format!(
                "anchor {a} lies outside the {}x{} grid",
                w.width, w.height
            ));
        }
    }
    stations(w)
}

/// Checks the stations' names (non-empty, unique, at most [`MAX_STATIONS`]) and that their
/// cells lie inside the grid; [`station_stances`] checks them against the rules.
fn stations(w: &World) -> Result<(), String> {
    if w.stations.len() > MAX_STATIONS {
        return Err(format!(
            "{} stations; at most {MAX_STATIONS} are allowed",
            w.stations.len()
        ));
    }
    for (i, s) in w.stations.iter().enumerate() {
        if s.name.trim().is_empty() {
            return Err(format!("station #{i} has an empty `name`"));
        }
        if let Some(j) = w.stations[..i].iter().position(|o| o.name == s.name) {
            return Err(format!(
                "stations #{j} and #{i} are both named {:?}; station names are unique",
                s.name
            ));
        }
        let cfg = s.config();
        let cells = [cfg.feet[0], cfg.feet[1], cfg.feet[2], cfg.feet[3], cfg.body];
        if let Some(c) = cells.iter().find(|c| !w.contains(**c)) {
            return Err(format!(
                "station {:?} has cell {c} outside the {}x{} grid",
                s.name, w.width, w.height
            ));
        }
    }
    Ok(())
}

/// Checks that the robot can stand at every station: its configuration obeys every rule of
/// the profile (so its cells are free and its feet on anchors).
pub(crate) fn station_stances(env: &Env, profile: &Profile) -> Result<(), String> {
    for s in &env.world().stations {
        if let Err(v) = profile.check(env, &s.config()) {
            return Err(format!(
                "the robot cannot stand at station {:?} ({}): {v}",
                s.name,
                s.config()
            ));
        }
    }
    Ok(())
}

/// Checks the robot's parameters: its reach, then its physical model against the reach.
pub fn robot(r: &Robot) -> Result<(), String> {
    if !r.max_reach.is_finite() || r.max_reach <= 0.0 || r.max_reach > MAX_REACH {
        return Err(format!(
            "`robot.max_reach` is {}; it must be above 0 and at most {MAX_REACH}",
            r.max_reach
        ));
    }
    r.motion_limits().map(|_| ()).map_err(|e| e.to_string())
}

/// Checks render options against the image caps.
pub(crate) fn render(r: &RenderSettings) -> Result<(), String> {
    for (what, v) in [("width", r.width), ("height", r.height)] {
        if !(MIN_IMAGE_SIDE..=MAX_IMAGE_SIDE).contains(&v) {
            return Err(format!(
                "`render.{what}` is {v} pixels; it must be between {MIN_IMAGE_SIDE} and {MAX_IMAGE_SIDE}"
            ));
        }
    }
    Ok(())
}

/// Where a given body cell may not be: off the grid or on an obstacle.
fn cell_error(env: &Env, c: Cell) -> Option<String> {
    if !env.inside(c) {
        let w = &env.world();
        return Some(format!("lies outside the {}x{} grid", w.width, w.height));
    }
    env.blocking_obstacle(c)
        .map(|o| format!("lies on obstacle #{o}"))
}

/// Checks `planner.body_path` and `planner.subgoals` against the world, the start, the
/// goal and the rules.
pub(super) fn guide(sc: &Scenario, env: &Env, profile: &Profile) -> Result<(), String> {
    let (start, goal) = (sc.start.body, sc.goal.config());
    if let Some(path) = &sc.planner.body_path {
        if path.len() > MAX_GUIDE_POINTS {
            return Err(format!(
                "`planner.body_path` has {} points; at most {MAX_GUIDE_POINTS} are allowed",
                path.len()
            ));
        }
        let (Some(&first), Some(&last)) = (path.first(), path.last()) else {
            return Err(
                "`planner.body_path` is empty; it runs from the start body to the goal body".into(),
            );
        };
        for (i, &c) in path.iter().enumerate() {
            if let Some(why) = cell_error(env, c) {
                return Err(format!("`planner.body_path` point #{i} {c} {why}"));
            }
        }
        if first != start {
            return Err(format!(
                "`planner.body_path` starts at {first}, not at the start body {start}"
            ));
        }
        if last != goal.body {
            return Err(format!(
                "`planner.body_path` ends at {last}, not at the goal body {}",
                goal.body
            ));
        }
        let cells: u64 = path
            .windows(2)
            .map(|w| w[0].linf(w[1]).unsigned_abs())
            .sum();
        if cells > MAX_GUIDE_CELLS {
            return Err(format!(
                "`planner.body_path` joins its points with {cells} cells; at most {MAX_GUIDE_CELLS} are allowed"
            ));
        }
    }
    if let Some(list) = &sc.planner.subgoals {
        if list.len() > MAX_GUIDE_POINTS {
            return Err(format!(
                "`planner.subgoals` has {} entries; at most {MAX_GUIDE_POINTS} are allowed",
                list.len()
            ));
        }
        for (i, s) in list.iter().enumerate() {
            if let Some(why) = cell_error(env, s.body) {
                return Err(format!("`planner.subgoals[{i}]` body {} {why}", s.body));
            }
            if s.feet.is_some() {
                if let Err(v) = profile.check(env, &s.config()) {
                    return Err(format!(
                        "`planner.subgoals[{i}]` is an illegal configuration: {v}"
                    ));
                }
            }
        }
        if let Some(s) = list.last() {
            if s.body == goal.body && s.feet.is_some() && s.config() != goal {
                return Err(format!(
                    "`planner.subgoals[{}]` stands on the goal body {} with other feet than the goal's; the goal ends the subgoals",
                    list.len() - 1,
                    goal.body
                ));
            }
        }
        if sc.planner.body_path.is_none() {
            // The body path drawn is then the polyline through the subgoals.
            let cells: u64 = std::iter::once(start)
                .chain(list.iter().map(|s| s.body))
                .chain(std::iter::once(goal.body))
                .collect::<Vec<_>>()
                .windows(2)
                .map(|w| w[0].linf(w[1]).unsigned_abs())
                .sum();
            if cells > MAX_GUIDE_CELLS {
                return Err(format!(
                    "`planner.subgoals` are {cells} cells apart in all; at most {MAX_GUIDE_CELLS} are allowed"
                ));
            }
        }
    }
    Ok(())
}

pub(super) fn budget(p: &PlannerSettings) -> Result<(), String> {
    if let Some(s) = p.budget.max_seconds {
        if !s.is_finite() || s <= 0.0 {
            return Err(format!(
                "`planner.budget.max_seconds` is {s}; it must be a positive number"
            ));
        }
    }
    if p.budget.max_expansions == Some(0) {
        return Err("`planner.budget.max_expansions` must be at least 1".into());
    }
    if p.budget.max_memory_mb == Some(0) {
        return Err("`planner.budget.max_memory_mb` must be at least 1".into());
    }
    Ok(())
}
