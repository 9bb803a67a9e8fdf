//! What is drawn: a plan's world, body path and subgoals, and for each frame the robot's
//! configuration and the subgoals it has still to reach.

use reach_core::PlanFile;
use reach_core::{Config, RenderSettings, World};

/// Title used when the render settings name none.
pub const DEFAULT_TITLE: &str = "ReachBot Task Planning Solution";

/// A plan prepared for drawing: frame 0 is the start, frame `i` the state after action `i`.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The world.
    pub world: World,
    /// The body path (cell coordinates, drawn through cell corners as the paper does).
    pub body_path: Vec<(i32, i32)>,
    /// Subgoal configurations, the goal last.
    pub subgoals: Vec<Config>,
    /// Start configuration.
    pub start: Config,
    /// Goal configuration.
    pub goal: Config,
    /// Settings in force.
    pub settings: RenderSettings,
    /// The configuration of each frame.
    pub configs: Vec<Config>,
    /// For each frame, the index of the first subgoal not yet reached.
    pub next_subgoal: Vec<usize>,
}

impl Scene {
    /// The scene of a plan, with the plan's render settings (or the defaults).
    pub fn from_plan(plan: &PlanFile) -> Self {
        Self::with_settings(plan, plan.render.clone().unwrap_or_default())
    }

    /// The scene of a plan drawn with `settings`.
    pub fn with_settings(plan: &PlanFile, settings: RenderSettings) -> Self {
        let configs: Vec<Config> = plan.configurations().collect();
        // A subgoal counts as reached, in order, once the body stands on its cell, and for a
        // whole-configuration subgoal once every part does.
        let mut next = 0;
        let next_subgoal = configs
            .iter()
            .map(|c| {
                while next < plan.subgoals.len()
                    && plan.subgoal_kind(next).reached(c, &plan.subgoals[next])
                {
                    next += 1;
                }
                next
            })
            .collect();
        Self {
            world: plan.world.clone(),
            body_path: plan.body_path.iter().map(|c| (c.x, c.y)).collect(),
            subgoals: plan.subgoals.clone(),
            start: plan.start,
            goal: plan.goal,
            settings,
            configs,
            next_subgoal,
        }
    }

    /// Number of frames: the start, then one per action.
    pub fn frame_count(&self) -> usize {
        self.configs.len()
    }

    /// The figure title.
    pub fn title(&self) -> &str {
        self.settings.title.as_deref().unwrap_or(DEFAULT_TITLE)
    }

    /// Cells between ticks: the setting, or one giving at most about 20 ticks.
    pub fn tick_step(&self) -> u32 {
        if self.settings.tick_step > 0 {
            return self.settings.tick_step;
        }
        let side = self.world.width.max(self.world.height).max(1) as u32;
        side.div_ceil(20).max(1)
    }

    /// Whether legs get swivel dots: the setting, or on grids of at most 16 cells a side.
    pub fn swivels(&self) -> bool {
        self.settings
            .swivels
            .unwrap_or(self.world.width.max(self.world.height) <= 16)
    }

    /// The subgoals still ahead in frame `i`.
    pub fn ghosts(&self, i: usize) -> &[Config] {
        &self.subgoals[self.next_subgoal[i]..]
    }
}
