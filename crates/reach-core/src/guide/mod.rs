//! The paper's guidance pipeline, which the subgoal-driven planners (`greedy`,
//! `greedy-recover`, `hybrid`) follow: a body path and the subgoals along it, planned or
//! given by the scenario.
//!
//! Planned, the body path comes from [`route_body`] (the paper's inflated A* of
//! `body_path.rs`, falling back to less inflation and then to the cells the body may stand
//! on) and is cut into subgoals at line of sight ([`bresenham`] lines, `line_of_sight.rs`
//! and `subgoals.rs`); the subgoals' feet follow a [`SubgoalStance`] (`stances.rs`). A
//! scenario may instead give the body path (then only the cut is planned) or the subgoals
//! themselves ([`GivenGuide`]).

mod body_path;
mod line_of_sight;
mod stances;
mod subgoals;

pub use body_path::{
    body_path, route_body, route_body_within, BodyMoves, BodyRoute, PathCost, RoutedPath, Stopped,
};
pub use line_of_sight::bresenham;
pub use stances::{stance_around, SubgoalStance, TAILOR_STEPS};
pub use subgoals::SubgoalKind;

use crate::problem::Problem;
use crate::search::Termination;
use crate::{Cell, Config, Stance};
use body_path::polyline;
use line_of_sight::visibility;
use stances::apply_stance;
use subgoals::line_of_sight_subgoals;

/// A body path or subgoals given instead of the planned ones (`planner.body_path`,
/// `planner.subgoals` in a scenario).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GivenGuide {
    /// The body path's points, start body first, goal body last; consecutive points are
    /// joined by Bresenham lines, so corner points are enough.
    pub body_path: Option<Vec<Cell>>,
    /// The subgoals in order. A body cell alone is a subgoal like a line-of-sight one (its
    /// feet follow the `stance` option); with feet it is a whole configuration the robot
    /// must stand on exactly. The goal is always last: appended unless the list already
    /// ends on the goal's body cell.
    pub subgoals: Option<Vec<Stance>>,
}

/// Why no guide was made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum NoGuide {
    /// No body path joins start and goal at any level: no plan exists.
    NoBodyPath,
    /// The time budget ran out while the body path was searched.
    OutOfTime,
}

/// A solve's body path and subgoals.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Guide {
    /// The body path, start first.
    pub body_path: Vec<Cell>,
    /// How it was found.
    pub route: BodyRoute,
    /// The subgoal configurations, the goal last.
    pub subgoals: Vec<Config>,
    /// What reaching each subgoal means.
    pub kinds: Vec<SubgoalKind>,
}

/// The guide for `problem`: the given one, or the body path planned from `inflate` and cut
/// at line of sight; subgoal feet by `stance`. `Err(NoBodyPath)` when nothing is given and
/// no body path exists (then no plan exists either: see [`route_body`]); `Err(OutOfTime)`
/// when the time budget runs out first.
pub(crate) fn plan_guide(
    problem: &Problem,
    inflate: u32,
    given: &GivenGuide,
    stance: SubgoalStance,
    term: &Termination,
) -> Result<Guide, NoGuide> {
    let env = &problem.env;
    let (start, goal) = (problem.start.body, problem.goal.body);
    let moves = BodyMoves::of(&problem.profile, env.robot().reach_cells());
    let (body_path, route) = match (&given.body_path, &given.subgoals) {
        (Some(points), _) => (polyline(points), BodyRoute::Given),
        (None, Some(subgoals)) => {
            let points: Vec<Cell> = std::iter::once(start)
                .chain(subgoals.iter().map(|s| s.body))
                .chain(std::iter::once(goal))
                .collect();
            (polyline(&points), BodyRoute::Given)
        }
        (None, None) => {
            let out_of_time = || {
                term.budget()
                    .max_seconds
                    .is_some_and(|s| term.elapsed() >= s)
            };
            let found =
                route_body_within(env, &problem.profile, start, goal, inflate, &out_of_time)
                    .map_err(|_| NoGuide::OutOfTime)?
                    .ok_or(NoGuide::NoBodyPath)?;
            (found.path, found.route)
        }
    };
    // (configuration, whether its feet are fixed) per subgoal, the goal last.
    let mut specs: Vec<(Config, bool)> = match &given.subgoals {
        Some(list) => list
            .iter()
            .map(|s| (s.config(), s.feet.is_some()))
            .collect(),
        None => {
            let visible = visibility(env, moves, route, inflate);
            line_of_sight_subgoals(&body_path, visible)
                .into_iter()
                .map(|b| (Config::default_stance(b), false))
                .collect()
        }
    };
    if specs.last().is_some_and(|(c, _)| c.body == goal) {
        specs.pop();
    }
    specs.push((problem.goal, true));
    let fixed: Vec<bool> = specs.iter().map(|&(_, f)| f).collect();
    let mut subgoals: Vec<Config> = specs.into_iter().map(|(c, _)| c).collect();
    apply_stance(problem, stance, &mut subgoals, &fixed);
    let kinds = fixed
        .iter()
        .map(|&f| {
            if f || stance == SubgoalStance::Default {
                SubgoalKind::Configuration
            } else {
                SubgoalKind::Body
            }
        })
        .collect();
    Ok(Guide {
        body_path,
        route,
        subgoals,
        kinds,
    })
}
