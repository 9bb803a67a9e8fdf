//! Seeded random scenarios, in the spirit of the `generate_planning_problem` helper the
//! paper's reference code imports (random rectangles, start and goal far apart).
//!
//! Scenario `seed` is drawn from one [`SplitMix64`] stream started at `seed`, in this order:
//! 1. the obstacle count `K` (uniform in 4..=8 unless fixed);
//! 2. `K` rectangles: lower-left corner uniform over the integers in
//!    `[-size/10, size + size/10)` on each axis (rectangles may stick out of the grid, as in
//!    the reference), width and height uniform in `min_size..=max_size` (the paper's
//!    cluttered world uses sides of 4 and 8 on 40x40), clipped to the grid; a rectangle left
//!    empty by clipping is drawn again;
//! 3. anchors, when a density is given ([`generate_anchors`]);
//! 4. the start body: uniform cells until one has a legal stance under the chosen profile
//!    ([`stance_around`]: the default stance, or feet on the nearest anchors);
//! 5. the goal body likewise, also at least 0.4 of the grid's diagonal from the start (the
//!    reference's rule for "far apart") and, unless `routable` is off, joined to the start
//!    by a body path in the world inflated by the planner's `inflate` (the A* route the
//!    subgoal planners follow; without this check most random maps put a start or goal
//!    next to the border or an obstacle, where the paper's pipeline cannot even begin:
//!    120 of the first 200 default maps).
//!
//! Steps 4 and 5 try at most [`BODY_TRIES`] cells each; if either fails the whole map is
//! drawn again (continuing the stream), at most [`MAP_TRIES`] times. Nothing checks that a
//! plan exists: the benchmark reports success relative to the maps some planner solves.
//! Integer arithmetic and the documented generator only, so a seed gives the same scenario
//! on every machine.

use crate::anchors::generate_anchors;
use crate::rng::SplitMix64;
use reach_core::body_path;
use reach_core::stance_around;
use reach_core::{planner_by_name, PlannerSettings};
use reach_core::{validate_robot, Scenario};
use reach_core::{
    Cell, Config, Env, Profile, ProfileName, Rect, RenderSettings, Robot, Stance, World,
};
use reach_core::{MAX_GRID_SIDE, MAX_OBSTACLES};
use serde::Serialize;
use thiserror::Error;

/// Cells tried for the start body, and again for the goal body, per map.
pub const BODY_TRIES: usize = 400;
/// Maps drawn before giving up on a seed.
pub const MAP_TRIES: usize = 50;

/// What to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct GenSettings {
    /// Grid width and height.
    pub size: i32,
    /// Number of obstacles; `None` draws it uniformly from 4..=8.
    pub obstacles: Option<usize>,
    /// Smallest obstacle side, in cells.
    pub min_size: i32,
    /// Largest obstacle side, in cells.
    pub max_size: i32,
    /// Fraction of free cells that are anchors; `None` makes every cell graspable.
    pub anchor_density: Option<f64>,
    /// The constraint profile start and goal must obey (and the scenario uses).
    pub constraints: ProfileName,
    /// The robot's boom reach.
    pub max_reach: f64,
    /// The planner written into the scenario.
    pub planner: PlannerSettings,
    /// Require a body path from start to goal in the world inflated by `planner.inflate`.
    pub routable: bool,
    /// Draw every graspable cell's mean pull-out strength from a normal of mean
    /// `tension_max` and this standard deviation (N), written as `world.grasp.cells`;
    /// `None` leaves the default grasp model. Drawn from a stream of its own after the map,
    /// so the map of a seed does not change.
    pub grasp_sd: Option<f64>,
}

impl Default for GenSettings {
    fn default() -> Self {
        Self {
            size: 40,
            obstacles: None,
            min_size: 4,
            max_size: 8,
            anchor_density: None,
            constraints: ProfileName::Paper,
            max_reach: 5.0,
            planner: PlannerSettings::default(),
            routable: true,
            grasp_sd: None,
        }
    }
}

/// Why no scenario was generated.
#[derive(Debug, Error, PartialEq)]
#[non_exhaustive]
pub enum GenError {
    /// One setting is out of its range: `setting` is the [`GenSettings`] field, `value`
    /// its value as given, `range` what it must be.
    #[error("{setting} {value} must be {range}")]
    OutOfRange {
        /// The field of [`GenSettings`] (`size`, `anchor_density`).
        setting: &'static str,
        /// Its value.
        value: String,
        /// What it must be (`between 4 and 1024`).
        range: String,
    },
    /// The settings do not fit together, or the scenario they make is refused.
    #[error("{0}")]
    Invalid(String),
    /// Not even the empty map of this size holds a legal stance (a reach too short for four
    /// feet around the body, or a map too small): no seed could give a scenario.
    #[error("no stance is legal with max_reach {max_reach} under `{profile}`, even on an empty {size}x{size} map: four feet around the body need a longer reach (or a larger map)")]
    NoStanceAtAll {
        /// The robot's reach.
        max_reach: f64,
        /// The profile's name.
        profile: &'static str,
        /// The map's side.
        size: i32,
    },
    /// No map drawn for this seed had a legal start and a legal, distant goal.
    #[error("seed {seed}: no legal start and goal {MAP_TRIES} maps in a row (too many obstacles, or too few anchors?)")]
    NoLegalStances {
        /// The seed.
        seed: u64,
    },
}

impl GenSettings {
    /// Checks the settings' ranges.
    pub fn validate(&self) -> Result<(), GenError> {
        let bad = |m: String| Err(GenError::Invalid(m));
        if !(4..=MAX_GRID_SIDE).contains(&self.size) {
            return Err(GenError::OutOfRange {
                setting: "size",
                value: self.size.to_string(),
                range: format!("between 4 and {MAX_GRID_SIDE}"),
            });
        }
        if self.min_size < 1 || self.min_size > self.max_size || self.max_size > self.size {
            return bad(format!(
                "obstacle sides {}..{} must satisfy 1 <= min <= max <= size ({})",
                self.min_size, self.max_size, self.size
            ));
        }
        if self.obstacles.is_some_and(|k| k > MAX_OBSTACLES) {
            return bad(format!("at most {MAX_OBSTACLES} obstacles"));
        }
        if let Some(sd) = self.grasp_sd {
            if !(sd.is_finite() && sd > 0.0 && sd <= 1e6) {
                return Err(GenError::OutOfRange {
                    setting: "grasp_sd",
                    value: sd.to_string(),
                    range: "above 0 and at most 1e6".into(),
                });
            }
        }
        if let Some(d) = self.anchor_density {
            if !(d > 0.0 && d <= 1.0) {
                return Err(GenError::OutOfRange {
                    setting: "anchor_density",
                    value: d.to_string(),
                    range: "above 0 and at most 1".into(),
                });
            }
        }
        planner_by_name(&self.planner).map_err(|e| GenError::Invalid(e.to_string()))?;
        validate_robot(&Robot::new(self.max_reach)).or_else(bad)
    }
}

fn draw_obstacle(rng: &mut SplitMix64, s: &GenSettings) -> Rect {
    let margin = i64::from(s.size / 10);
    let size = i64::from(s.size);
    loop {
        let x0 = rng.range(-margin, size + margin - 1);
        let y0 = rng.range(-margin, size + margin - 1);
        let w = rng.range(i64::from(s.min_size), i64::from(s.max_size));
        let h = rng.range(i64::from(s.min_size), i64::from(s.max_size));
        let (x1, y1) = ((x0 + w).min(size), (y0 + h).min(size));
        let (x0, y0) = (x0.max(0), y0.max(0));
        if x0 < x1 && y0 < y1 {
            // Inside 0..=size, so the casts are exact.
            return Rect::new(
                Cell::new(x0 as i32, y0 as i32),
                Cell::new(x1 as i32, y1 as i32),
            );
        }
    }
}

fn draw_body(
    rng: &mut SplitMix64,
    env: &Env,
    profile: &Profile,
    near: impl Fn(Cell) -> bool,
    route: impl Fn(Cell) -> bool,
) -> Option<Config> {
    let size = i64::from(env.world().width);
    (0..BODY_TRIES).find_map(|_| {
        let body = Cell::new(rng.range(0, size - 1) as i32, rng.range(0, size - 1) as i32);
        if !near(body) {
            return None;
        }
        stance_around(env, profile, body).filter(|_| route(body))
    })
}

fn stance(cfg: Config) -> Stance {
    let feet = (cfg != Config::default_stance(cfg.body)).then_some(cfg.feet);
    Stance {
        body: cfg.body,
        feet,
    }
}

/// Every graspable cell's strength: mean from `N(tension_max, sd)` (clamped at 0, rounded
/// to 1e-3 N), the default standard deviation `tension_max / 5`; seeded by `seed` through
/// a stream of its own (Box-Muller with the motion layer's deterministic functions).
fn draw_grasps(env: &Env, sd: f64, seed: u64) -> reach_core::GraspModel {
    use reach_core::{ln, sin_cos};
    let lim = env.robot().motion_limits().expect("a validated robot");
    let base = reach_core::GraspStrength::default_for(lim.tension_max);
    let mut rng = SplitMix64::new(seed ^ 0x6772_6173_705f_7364);
    let mut cells = Vec::new();
    let w = env.world();
    for y in 0..w.height {
        for x in 0..w.width {
            let c = Cell::new(x, y);
            if !env.graspable(c) {
                continue;
            }
            let (u, v) = (1.0 - rng.unit(), rng.unit());
            let z = (-2.0 * ln(u)).sqrt() * sin_cos(std::f64::consts::TAU * v).1;
            let mean = ((base.mean + sd * z).max(0.0) * 1e3).round() / 1e3;
            cells.push(reach_core::GraspSite {
                cell: c,
                mean,
                sd: base.sd,
            });
        }
    }
    reach_core::GraspModel {
        mean: None,
        sd: None,
        cells,
    }
}

/// The scenario of `seed` (named `rand-SEED`).
pub fn generate(settings: &GenSettings, seed: u64) -> Result<Scenario, GenError> {
    settings.validate()?;
    let mut rng = SplitMix64::new(seed);
    let profile = Profile::new(settings.constraints);
    let robot = Robot::new(settings.max_reach);
    let size = settings.size;
    let empty = Env::new(World::empty(size, size), robot);
    let centre = Cell::new(size / 2, size / 2);
    if stance_around(&empty, &profile, centre).is_none() {
        return Err(GenError::NoStanceAtAll {
            max_reach: settings.max_reach,
            profile: settings.constraints.as_str(),
            size,
        });
    }
    // (0.4 d)^2 with d^2 = 2 size^2, kept exact: dist^2 >= 8 size^2 / 25.
    let far = |a: Cell, b: Cell| 25 * a.dist_sq(b) >= 8 * i64::from(size) * i64::from(size);
    for _ in 0..MAP_TRIES {
        let k = match settings.obstacles {
            Some(k) => k,
            None => rng.range(4, 8) as usize,
        };
        let mut world = World::empty(size, size);
        world.obstacles = (0..k).map(|_| draw_obstacle(&mut rng, settings)).collect();
        if let Some(d) = settings.anchor_density {
            world.anchors = Some(generate_anchors(&world, d, &mut rng));
        }
        let env = Env::new(world, robot);
        let Some(start) = draw_body(&mut rng, &env, &profile, |_| true, |_| true) else {
            continue;
        };
        let routed = |b: Cell| {
            !settings.routable || body_path(&env, start.body, b, settings.planner.inflate).is_some()
        };
        let Some(goal) = draw_body(&mut rng, &env, &profile, |b| far(b, start.body), routed) else {
            continue;
        };
        let mut world = env.world().clone();
        if let Some(sd) = settings.grasp_sd {
            world.grasp = Some(draw_grasps(&env, sd, seed));
        }
        let scenario = Scenario {
            name: format!("rand-{seed}"),
            world,
            robot,
            start: stance(start),
            goal: stance(goal),
            constraints: settings.constraints,
            planner: settings.planner.clone(),
            render: RenderSettings::default(),
        };
        scenario
            .validate("generated")
            .map_err(|e| GenError::Invalid(e.to_string()))?;
        return Ok(scenario);
    }
    Err(GenError::NoLegalStances { seed })
}

/// The keys a generated scenario file holds (render options are left to their defaults).
#[derive(Serialize)]
#[serde(rename = "Scenario")]
struct ScenarioFile<'a> {
    name: &'a str,
    world: &'a World,
    robot: &'a Robot,
    start: &'a Stance,
    goal: &'a Stance,
    constraints: ProfileName,
    planner: &'a PlannerSettings,
}

/// A generated scenario as RON text, with a comment saying how to make it again. Anchor
/// lists are written ten cells to a line.
pub fn scenario_ron(scenario: &Scenario, command: &str) -> String {
    let mut world = scenario.world.clone();
    let anchors = world.anchors.take();
    let file = ScenarioFile {
        name: &scenario.name,
        world: &world,
        robot: &scenario.robot,
        start: &scenario.start,
        goal: &scenario.goal,
        constraints: scenario.constraints,
        planner: &scenario.planner,
    };
    let cfg = ron::ser::PrettyConfig::new()
        .struct_names(true)
        .depth_limit(3);
    let mut body = ron::ser::to_string_pretty(&file, cfg).expect("scenario serialises");
    if let Some(anchors) = anchors {
        let mut list = String::from("anchors: Some([\n");
        for row in anchors.chunks(10) {
            let cells: Vec<String> = row.iter().map(|c| format!("({}, {})", c.x, c.y)).collect();
            list.push_str(&format!("            {},\n", cells.join(", ")));
        }
        list.push_str("        ]),");
        body = body.replacen("anchors: None,", &list, 1);
    }
    format!("// Generated by `{command}`; the same command gives the same file.\n{body}\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_seed_same_scenario_and_seeds_differ() {
        let s = GenSettings::default();
        let a = generate(&s, 7).expect("generates");
        assert_eq!(a, generate(&s, 7).expect("generates"));
        assert_ne!(a.world, generate(&s, 8).expect("generates").world);
    }

    #[test]
    fn maps_follow_the_settings() {
        let s = GenSettings::default();
        for seed in 0..40 {
            let sc = generate(&s, seed).expect("generates");
            let w = &sc.world;
            assert_eq!((w.width, w.height), (40, 40));
            assert!((4..=8).contains(&w.obstacles.len()), "seed {seed}");
            for o in &w.obstacles {
                let (dx, dy) = (o.max.x - o.min.x, o.max.y - o.min.y);
                assert!((1..=8).contains(&dx) && (1..=8).contains(&dy));
                // Sides below 4 only where the grid's edge clipped them.
                let clipped = o.min.x == 0 || o.min.y == 0 || o.max.x == 40 || o.max.y == 40;
                assert!(clipped || (dx >= 4 && dy >= 4), "seed {seed}: {o:?}");
            }
            let (a, b) = (sc.start.body, sc.goal.body);
            assert!(25 * a.dist_sq(b) >= 8 * 1600, "seed {seed}: far apart");
            let env = sc.problem().env;
            assert!(body_path(&env, a, b, 2).is_some(), "seed {seed}: routable");
            assert_eq!(sc.name, format!("rand-{seed}"));
        }
    }

    #[test]
    fn pinned_scenario() {
        // Pins the generator's output: any change to the stream order, the RNG or the
        // rules shows up here (and in every benchmark built on these seeds). Seed 1's first
        // map was drawn again: its start (1, 14) lies in the inflated border, so no goal
        // had a body path from it; without the route check that map is kept.
        let sc = generate(&GenSettings::default(), 1).expect("generates");
        let rect = |a: (i32, i32), b: (i32, i32)| Rect::new(Cell::from(a), Cell::from(b));
        assert_eq!(
            sc.world.obstacles,
            [
                rect((0, 11), (4, 18)),
                rect((31, 26), (35, 30)),
                rect((18, 18), (22, 23)),
                rect((19, 28), (27, 32)),
                rect((36, 20), (40, 26)),
                rect((25, 30), (29, 35)),
            ]
        );
        assert_eq!(
            (sc.start, sc.goal),
            (
                Stance {
                    body: Cell::new(15, 4),
                    feet: None
                },
                Stance {
                    body: Cell::new(12, 36),
                    feet: None
                }
            )
        );
    }

    #[test]
    fn the_route_check_can_be_turned_off() {
        let s = GenSettings {
            routable: false,
            ..GenSettings::default()
        };
        let sc = generate(&s, 1).expect("generates");
        assert_eq!(sc.world.obstacles.len(), 4);
        assert_eq!(sc.start.body, Cell::new(1, 14));
        let p = sc.problem();
        assert!(body_path(&p.env, p.start.body, p.goal.body, 2).is_none());
    }

    #[test]
    fn strict_and_anchored_maps_have_legal_ends() {
        let s = GenSettings {
            anchor_density: Some(0.3),
            constraints: ProfileName::Strict,
            ..GenSettings::default()
        };
        for seed in 0..10 {
            let sc = generate(&s, seed).expect("generates");
            let anchors = sc.world.anchors.as_ref().expect("anchors");
            assert!(!anchors.is_empty());
            let p = sc.problem();
            assert!(p.profile.is_legal(&p.env, &p.start), "seed {seed}");
            assert!(p.profile.is_legal(&p.env, &p.goal), "seed {seed}");
            assert!(p.start.feet.iter().all(|f| anchors.contains(f)));
        }
    }

    #[test]
    fn ron_round_trips_through_the_scenario_reader() {
        let s = GenSettings {
            anchor_density: Some(0.3),
            ..GenSettings::default()
        };
        let sc = generate(&s, 3).expect("generates");
        let text = scenario_ron(&sc, "reach gen --seed 3 --anchor-density 0.3");
        assert!(text.starts_with("// Generated by `reach gen --seed 3"));
        let back = Scenario::from_ron(&text, "rand-3.ron").expect("reads back");
        assert_eq!(back, sc);
    }

    #[test]
    fn bad_settings_and_hopeless_maps_are_errors() {
        let bad = GenSettings {
            min_size: 9,
            ..GenSettings::default()
        };
        assert!(matches!(generate(&bad, 1), Err(GenError::Invalid(_))));
        let bad = GenSettings {
            anchor_density: Some(1.5),
            ..GenSettings::default()
        };
        assert_eq!(
            generate(&bad, 1).unwrap_err().to_string(),
            "anchor_density 1.5 must be above 0 and at most 1"
        );
        // On an empty 4x4 grid the legal bodies are (1..=2, 1..=2), none of them 0.4
        // diagonals from another.
        let tiny = GenSettings {
            size: 4,
            min_size: 1,
            max_size: 1,
            obstacles: Some(0),
            ..GenSettings::default()
        };
        assert_eq!(
            generate(&tiny, 5).unwrap_err(),
            GenError::NoLegalStances { seed: 5 }
        );
        // Within reach 0.5 no cell but the body's own is: said before any map is drawn.
        let short = GenSettings {
            max_reach: 0.5,
            ..GenSettings::default()
        };
        assert_eq!(
            generate(&short, 5).unwrap_err().to_string(),
            "no stance is legal with max_reach 0.5 under `paper`, even on an empty 40x40 map: \
             four feet around the body need a longer reach (or a larger map)"
        );
    }

    #[test]
    fn drawn_grasp_strengths_are_seeded_and_leave_the_map_alone() {
        let plain = GenSettings::default();
        let drawn = GenSettings {
            grasp_sd: Some(5.0),
            ..GenSettings::default()
        };
        let a = generate(&drawn, 3).expect("generates");
        let b = generate(&drawn, 3).expect("generates");
        let c = generate(&plain, 3).expect("generates");
        assert_eq!(a, b);
        assert_eq!(a.world.obstacles, c.world.obstacles);
        assert_eq!((a.start, a.goal), (c.start, c.goal));
        let g = a.world.grasp.as_ref().expect("drawn");
        let means: Vec<f64> = g.cells.iter().map(|s| s.mean).collect();
        let avg = means.iter().sum::<f64>() / means.len() as f64;
        assert!(means.len() > 1000 && (avg - 30.0).abs() < 1.0, "{avg}");
        assert!(g.cells.iter().all(|s| s.sd == 6.0));
        let bad = GenSettings {
            grasp_sd: Some(0.0),
            ..GenSettings::default()
        };
        assert!(bad.validate().is_err());
    }
}
