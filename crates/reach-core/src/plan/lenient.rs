//! The reading side of plan files. The world, robot, configuration and render types are
//! shared with scenario files, which reject unknown fields; here each is read through a
//! `#[serde(remote)]` twin that skips them. A remote twin must name every field of its type
//! (the derive builds the value field by field), so a field added to a shared type fails to
//! compile here until it is added, rather than going missing from plan files silently.

use super::PlanFile;
use crate::guide::BodyRoute;
use crate::guide::SubgoalKind;
use crate::model::four_cells;
use crate::model::RobotFieldsLenient;
use crate::planner::{Stats, Step};
use crate::{Cell, Config, Limb, ObjectiveName, ProfileName, Rect, RenderSettings, Robot, World};
use serde::{Deserialize, Deserializer};

#[derive(Deserialize)]
#[serde(remote = "Rect", rename = "Rect")]
struct RectDef {
    min: Cell,
    max: Cell,
}

#[derive(Deserialize)]
#[serde(transparent)]
struct RectIn(#[serde(deserialize_with = "RectDef::deserialize")] Rect);

fn rects<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Rect>, D::Error> {
    Ok(Vec::<RectIn>::deserialize(d)?
        .into_iter()
        .map(|r| r.0)
        .collect())
}

#[derive(Deserialize)]
#[serde(remote = "World", rename = "World")]
struct WorldDef {
    width: i32,
    height: i32,
    #[serde(default, deserialize_with = "rects")]
    obstacles: Vec<Rect>,
    #[serde(default)]
    anchors: Option<Vec<Cell>>,
    #[serde(default)]
    stations: Vec<crate::model::Station>,
    grasp: Option<crate::model::GraspModel>,
}

#[derive(Deserialize)]
#[serde(remote = "Config", rename = "Config")]
struct ConfigDef {
    #[serde(deserialize_with = "four_cells::deserialize")]
    feet: [Cell; 4],
    body: Cell,
}

#[derive(Deserialize)]
#[serde(transparent)]
struct ConfigIn(#[serde(deserialize_with = "ConfigDef::deserialize")] Config);

#[derive(Deserialize)]
#[serde(
    remote = "RenderSettings",
    rename = "RenderSettings",
    default = "RenderSettings::default"
)]
struct RenderSettingsDef {
    title: Option<String>,
    width: u32,
    height: u32,
    y_down: bool,
    tick_step: u32,
    frame_ms: u32,
    hold_last_ms: u32,
    swivels: Option<bool>,
    show_body_path: bool,
}

#[derive(Deserialize)]
#[serde(transparent)]
struct RenderIn(#[serde(deserialize_with = "RenderSettingsDef::deserialize")] RenderSettings);

/// A step as written: the state may be left out, and the timing (`start`, `duration`).
#[derive(Deserialize)]
#[serde(rename = "Step")]
struct StepIn {
    limb: Limb,
    to: Cell,
    #[serde(default)]
    state: Option<ConfigIn>,
    #[serde(default)]
    start: Option<f64>,
    #[serde(default)]
    duration: Option<f64>,
}

/// A plan file as written; [`PlanFile`] is made from it.
#[derive(Deserialize)]
#[serde(rename = "PlanFile")]
pub(super) struct PlanFileIn {
    format: String,
    scenario: String,
    #[serde(deserialize_with = "WorldDef::deserialize")]
    world: World,
    robot: RobotFieldsLenient,
    constraints: ProfileName,
    planner: String,
    #[serde(deserialize_with = "ConfigDef::deserialize")]
    start: Config,
    #[serde(deserialize_with = "ConfigDef::deserialize")]
    goal: Config,
    #[serde(default)]
    body_path: Vec<Cell>,
    #[serde(default)]
    body_route: Option<BodyRoute>,
    #[serde(default)]
    subgoals: Vec<ConfigIn>,
    #[serde(default)]
    subgoal_kinds: Vec<SubgoalKind>,
    steps: Vec<StepIn>,
    reached_goal: bool,
    #[serde(default)]
    status: String,
    #[serde(default)]
    lower_bound: Option<u32>,
    #[serde(default)]
    message: String,
    #[serde(default)]
    stats: Stats,
    #[serde(default)]
    render: Option<RenderIn>,
    #[serde(default)]
    objective: Option<ObjectiveName>,
    #[serde(default)]
    cost_s: Option<f64>,
    #[serde(default)]
    lower_bound_s: Option<f64>,
}

impl From<PlanFileIn> for PlanFile {
    fn from(p: PlanFileIn) -> Self {
        // A missing state follows from the configuration before the step.
        let mut cur = p.start;
        let steps = p
            .steps
            .into_iter()
            .map(|s| {
                let state = s.state.map_or_else(|| cur.with(s.limb, s.to), |c| c.0);
                cur = state;
                Step {
                    limb: s.limb,
                    to: s.to,
                    state,
                    start: s.start,
                    duration: s.duration,
                }
            })
            .collect();
        // Before the vocabulary was settled, feasible plans said `solved`.
        let status = if p.status == "solved" {
            "feasible".to_string()
        } else {
            p.status
        };
        PlanFile {
            format: p.format,
            scenario: p.scenario,
            world: p.world,
            robot: Robot::from(p.robot),
            constraints: p.constraints,
            planner: p.planner,
            start: p.start,
            goal: p.goal,
            body_path: p.body_path,
            body_route: p.body_route,
            subgoals: p.subgoals.into_iter().map(|c| c.0).collect(),
            subgoal_kinds: p.subgoal_kinds,
            steps,
            reached_goal: p.reached_goal,
            status,
            lower_bound: p.lower_bound,
            message: p.message,
            stats: p.stats,
            render: p.render.map(|r| r.0),
            objective: p.objective,
            cost_s: p.cost_s,
            lower_bound_s: p.lower_bound_s,
        }
    }
}
