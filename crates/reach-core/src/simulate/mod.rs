//! Execution with slips (`docs/simulate.md`): a plan executed many times under its robot's
//! motion model, each grasp drawing a pull-out strength; a grasp whose planned tension
//! exceeds its strength slips, and the robot holds on the other booms if the tensions allow
//! (else it falls), loses that anchor, re-grasps, re-plans and goes on.
//!
//! A trial is a pure function of the plan, the settings and `(seed, trial)`: its generator
//! is [`SplitMix64`] seeded from both, so trial `k` replays alone (`reach simulate
//! --animate k`). Execution time is the sum of the executed actions' durations (the time
//! objective's `exact::risk::action_cost`), an aborted action counted whole; planning time is not
//! counted, so the figures do not depend on the machine.

mod strength;

pub use crate::motion::normal::phi_cdf as normal_cdf;
pub use strength::{grasp_strengths, Strength};

use crate::exact::time::action_cost;
use crate::library::Library;
use crate::motion::{stance_tensions, Limits, Trajectory};
use crate::planner::{planner_by_name, Budget, PlannerSettings, Step, TableCache, Termination};
use crate::rng::SplitMix64;
use crate::{Cell, Config, Env, Limb, PlanFile, Problem, Profile, Robot, World};
use std::collections::HashMap;
use std::rc::Rc;
use thiserror::Error;

/// Samples per action at which planned tensions are read (evenly spaced, ends included),
/// besides every instant where an acceleration switches.
pub const SAMPLES_PER_ACTION: usize = 9;

/// How the robot re-plans after a slip.
#[derive(Clone, Debug)]
pub enum Replan {
    /// It does not: a slip it survives ends the trial unsuccessfully (waiting for help).
    Never,
    /// With a planner (`auto` by default) within a budget.
    Planner {
        /// The planner and its options.
        settings: PlannerSettings,
        /// Its budget per re-plan.
        budget: Budget,
    },
    /// From a plan library built for the plan's world (the goal must be a station): a plan
    /// through a station, stored plans re-checked in the world with the lost anchors gone.
    Library {
        /// The library.
        library: Box<Library>,
        /// The budget of each `astar` leg to a station.
        budget: Budget,
    },
}

/// What `simulate` runs.
#[derive(Clone, Debug)]
pub struct Settings {
    /// Number of trials.
    pub trials: u32,
    /// The seed.
    pub seed: u64,
    /// How to re-plan.
    pub replan: Replan,
    /// Most re-plans in one trial (then it fails).
    pub max_replans: u32,
    /// Every grasp's strength distribution instead of the world's ([`grasp_strengths`]).
    pub strength: Option<Strength>,
}

/// Something that happened in a trial, after `action` executed actions.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// A grasp slipped: its boom, anchor, planned tension and drawn strength (N).
    Slip {
        /// Executed actions before it.
        action: usize,
        /// The boom.
        limb: Limb,
        /// The anchor lost.
        anchor: Cell,
        /// The planned tension (N).
        tension: f64,
        /// The grasp's strength (N).
        strength: f64,
    },
    /// The remaining booms could not hold the body: the trial ends.
    Fall {
        /// Executed actions before it.
        action: usize,
    },
    /// A new plan from where the robot is (its first action re-grasps the slipped boom).
    Replan {
        /// Executed actions before it.
        action: usize,
        /// Its actions.
        actions: usize,
    },
    /// No re-grasp or no plan: the robot holds, stranded; the trial ends unsuccessfully.
    Stranded {
        /// Executed actions before it.
        action: usize,
    },
}

/// One trial's result.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// Its number (0-based).
    pub trial: u32,
    /// Whether the robot reached the goal.
    pub success: bool,
    /// Execution time (s).
    pub time_s: f64,
    /// Grasps that slipped.
    pub slips: u32,
    /// Re-plans made.
    pub replans: u32,
    /// 1 when the trial ended in a fall.
    pub falls: u32,
    /// The actions executed (an aborted one not included).
    pub steps: Vec<Step>,
    /// What happened, in order.
    pub events: Vec<Event>,
}

/// Why a simulation cannot run.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SimulateError {
    /// The plan does not reach its goal, or cannot be timed.
    #[error("{0}")]
    Plan(String),
    /// The library does not fit the plan.
    #[error("{0}")]
    Library(String),
}

/// A stretch of plan with what executing it loads each boom with.
#[derive(Debug)]
struct Segment {
    steps: Vec<Step>,
    /// Per action, the largest planned tension of each boom (N).
    loads: Vec<[f64; 4]>,
    /// Per action, its duration (us).
    micros: Vec<u64>,
}

/// The largest planned tension of each boom over each action of a trajectory, and whether
/// the body is held throughout ([`SAMPLES_PER_ACTION`] samples and every switch time).
pub fn planned_loads(traj: &Trajectory) -> Vec<([f64; 4], bool)> {
    traj.actions
        .iter()
        .map(|a| {
            let mut times: Vec<f64> = (0..SAMPLES_PER_ACTION)
                .map(|k| a.start_s + a.duration_s * k as f64 / (SAMPLES_PER_ACTION - 1) as f64)
                .collect();
            times.extend(a.switch_times());
            let mut load = [0.0f64; 4];
            let mut held = true;
            for t in times {
                let s = traj.state_in(a, t);
                held &= s.unheld.is_none();
                for (l, t) in load.iter_mut().zip(s.tensions) {
                    *l = l.max(t);
                }
            }
            (load, held)
        })
        .collect()
}

impl Segment {
    /// The segment `steps` from `start`, its loads the tensions the plan is executed with:
    /// those of its trajectory under the world's grasp model `grasp` (most likely to hold
    /// under a load or declared strengths).
    fn new(
        lim: &Limits,
        grasp: &crate::model::GraspTable,
        start: Config,
        steps: Vec<Step>,
    ) -> Result<Self, String> {
        let states: Vec<Config> = steps.iter().map(|s| s.state).collect();
        let traj = Trajectory::with_grasp(*lim, grasp.clone(), start, &states)
            .map_err(|e| e.to_string())?;
        // Where no tensions hold the body the plan breaks the motion model (`reach
        // trajectory` lists it): those instants load no grasp and are not slip tests.
        let loads = planned_loads(&traj).into_iter().map(|(l, _)| l).collect();
        let mut cur = start;
        let micros = steps
            .iter()
            .map(|s| {
                let m = action_cost(lim, &cur, s.limb, s.to);
                cur = s.state;
                m
            })
            .collect();
        Ok(Self {
            steps,
            loads,
            micros,
        })
    }
}

/// The world with the `lost` anchors no longer graspable.
fn without(world: &World, lost: &[Cell]) -> World {
    let mut w = world.clone();
    if lost.is_empty() {
        return w;
    }
    let env = Env::new(world.clone(), Robot::new(1.0));
    let all: Vec<Cell> = match &world.anchors {
        Some(a) => a.clone(),
        None => (0..world.height)
            .flat_map(|y| (0..world.width).map(move |x| Cell::new(x, y)))
            .filter(|&c| env.graspable(c))
            .collect(),
    };
    w.anchors = Some(all.into_iter().filter(|c| !lost.contains(c)).collect());
    w
}

/// The simulator of one plan.
pub struct Simulator<'a> {
    plan: &'a PlanFile,
    lim: Limits,
    settings: &'a Settings,
    strengths: crate::model::GraspTable,
    tables: TableCache,
    /// Segments by where they start and which anchors are lost (`None`: no plan).
    cache: HashMap<(Config, Vec<Cell>), Option<Rc<Segment>>>,
}

impl<'a> Simulator<'a> {
    /// A simulator of `plan` (which must reach its goal) under `settings`.
    pub fn new(plan: &'a PlanFile, settings: &'a Settings) -> Result<Self, SimulateError> {
        if !plan.reached_goal {
            return Err(SimulateError::Plan(
                "the plan does not reach its goal; simulate a plan that does".into(),
            ));
        }
        let lim = plan
            .robot
            .motion_limits()
            .map_err(|e| SimulateError::Plan(e.to_string()))?;
        if let Replan::Library { library, .. } = &settings.replan {
            if library.world.station_at(&plan.goal).is_none() {
                return Err(SimulateError::Library(format!(
                    "the plan's goal ({}) is not a station of the library ({}); re-plans from a library go to a station",
                    plan.goal,
                    library.station_names()
                )));
            }
            if library.robot != plan.robot || library.constraints != plan.constraints {
                return Err(SimulateError::Library(
                    "the library was built for another robot or profile than the plan's".into(),
                ));
            }
        }
        let mut sim = Self {
            plan,
            lim,
            settings,
            strengths: grasp_strengths(&plan.world, &lim),
            tables: TableCache::new(),
            cache: HashMap::new(),
        };
        let first = Segment::new(&lim, &sim.strengths, plan.start, plan.steps.clone())
            .map_err(SimulateError::Plan)?;
        sim.cache
            .insert((plan.start, Vec::new()), Some(Rc::new(first)));
        Ok(sim)
    }

    fn strength(&self, rng: &mut SplitMix64, cell: Cell) -> f64 {
        let d = self
            .settings
            .strength
            .unwrap_or_else(|| self.strengths.at(cell));
        d.mean + d.sd * rng.normal()
    }

    /// A plan from `from` to the goal with the `lost` anchors gone, first re-grasping
    /// `limb` (which lost its anchor) on the nearest cell it legally can.
    fn recover(&mut self, from: Config, limb: Limb, lost: &[Cell]) -> Option<Rc<Segment>> {
        let key = (from, lost.to_vec());
        if let Some(s) = self.cache.get(&key) {
            return s.clone();
        }
        let seg = self.plan_recovery(from, limb, lost).map(Rc::new);
        self.cache.insert(key, seg.clone());
        seg
    }

    fn plan_recovery(&self, from: Config, limb: Limb, lost: &[Cell]) -> Option<Segment> {
        let world = without(&self.plan.world, lost);
        let env = Env::new(world, self.plan.robot);
        let profile = Profile::new(self.plan.constraints);
        let old = from.get(limb);
        let r = env.robot().reach_cells();
        let mut cells: Vec<Cell> = (-r..=r)
            .flat_map(|dy| (-r..=r).map(move |dx| from.body.offset(dx, dy)))
            .filter(|&c| c != old && profile.check_move(&env, &from, limb, c).is_ok())
            .collect();
        cells.sort_by_key(|c| (c.dist_sq(old), c.y, c.x));
        let to = *cells.first()?;
        let regrasp = Step::new(limb, to, from.with(limb, to));
        let problem = Problem::new(env, profile, regrasp.state, self.plan.goal);
        let rest = match &self.settings.replan {
            Replan::Never => return None,
            Replan::Planner { settings, budget } => {
                let planner = planner_by_name(settings).ok()?;
                let o = planner.solve_with(&problem, &Termination::start(*budget));
                o.status.reaches_goal().then_some(o.steps)?
            }
            Replan::Library { library, budget } => {
                library
                    .answer(&problem, *budget, &self.tables)
                    .ok()??
                    .outcome
                    .steps
            }
        };
        let mut steps = vec![regrasp];
        steps.extend(rest);
        Segment::new(&self.lim, &self.strengths, from, steps).ok()
    }

    /// Runs trial `k`.
    pub fn trial(&mut self, k: u32) -> Trial {
        let mut rng = SplitMix64::new(trial_seed(self.settings.seed, k));
        let plan = self.plan;
        let mut cur = plan.start;
        let mut strength = [0.0; 4];
        for (i, s) in strength.iter_mut().enumerate() {
            *s = self.strength(&mut rng, cur.feet[i]);
        }
        let mut t = Trial {
            trial: k,
            success: false,
            time_s: 0.0,
            slips: 0,
            replans: 0,
            falls: 0,
            steps: Vec::new(),
            events: Vec::new(),
        };
        let mut micros = 0u64;
        let mut lost: Vec<Cell> = Vec::new();
        let mut seg = self.cache[&(plan.start, Vec::new())]
            .clone()
            .expect("the plan's segment");
        let mut idx = 0;
        loop {
            let action = t.steps.len();
            if idx == seg.steps.len() {
                t.success = cur == plan.goal;
                break;
            }
            let step = seg.steps[idx];
            let moving = step.limb.foot_index();
            let load = seg.loads[idx];
            // The grasp most over its strength slips first.
            let slip = (0..4)
                .filter(|&i| Some(i) != moving && load[i] > strength[i])
                .max_by(|&a, &b| {
                    (load[a] - strength[a])
                        .partial_cmp(&(load[b] - strength[b]))
                        .expect("finite tensions")
                });
            let Some(i) = slip else {
                micros += seg.micros[idx];
                t.steps.push(step);
                cur = step.state;
                if let Some(m) = moving {
                    strength[m] = self.strength(&mut rng, cur.feet[m]);
                }
                idx += 1;
                continue;
            };
            micros += seg.micros[idx];
            t.slips += 1;
            let anchor = cur.feet[i];
            t.events.push(Event::Slip {
                action,
                limb: Limb::foot(i),
                anchor,
                tension: load[i],
                strength: strength[i],
            });
            // The action is aborted: the moving boom (if any) keeps its grasp, boom i lets go.
            let mut grip = [true; 4];
            grip[i] = false;
            let holds = stance_tensions(&self.lim, &cur, grip)
                .is_ok_and(|ten| (0..4).all(|j| !grip[j] || ten[j] <= strength[j]));
            if !holds {
                t.falls = 1;
                t.events.push(Event::Fall { action });
                break;
            }
            if matches!(self.settings.replan, Replan::Never)
                || t.replans >= self.settings.max_replans
            {
                t.events.push(Event::Stranded { action });
                break;
            }
            if !lost.contains(&anchor) {
                lost.push(anchor);
                lost.sort_by_key(|c| (c.y, c.x));
            }
            let Some(next) = self.recover(cur, Limb::foot(i), &lost) else {
                t.events.push(Event::Stranded { action });
                break;
            };
            t.replans += 1;
            t.events.push(Event::Replan {
                action,
                actions: next.steps.len(),
            });
            // The slipped boom's next grasp is the re-grasp, drawn when it is made.
            strength[i] = f64::INFINITY;
            seg = next;
            idx = 0;
        }
        t.time_s = micros as f64 / 1e6;
        t
    }

    /// Runs every trial.
    pub fn run(&mut self) -> Vec<Trial> {
        (0..self.settings.trials).map(|k| self.trial(k)).collect()
    }
}

/// The seed of trial `k`: the SplitMix64 output of `seed` mixed with `k`, so trials are
/// independent streams and each replays alone.
pub fn trial_seed(seed: u64, k: u32) -> u64 {
    SplitMix64::new(seed ^ ((u64::from(k) << 32) | u64::from(k))).next_u64()
}

/// Success rate, mean and 95th-percentile execution time (s, of every trial, nearest-rank),
/// and the totals of slips, re-plans and falls.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Trials run.
    pub trials: usize,
    /// Share that reached the goal.
    pub success_rate: f64,
    /// Mean execution time (s).
    pub mean_s: f64,
    /// 95th-percentile execution time (s).
    pub p95_s: f64,
    /// Slips in all.
    pub slips: u64,
    /// Re-plans in all.
    pub replans: u64,
    /// Falls in all.
    pub falls: u64,
}

impl Summary {
    /// The summary of `trials`.
    pub fn of(trials: &[Trial]) -> Self {
        let n = trials.len().max(1);
        let mut times: Vec<f64> = trials.iter().map(|t| t.time_s).collect();
        times.sort_by(f64::total_cmp);
        let p95 = times
            .get(((0.95 * times.len() as f64).ceil() as usize).saturating_sub(1))
            .copied()
            .unwrap_or(0.0);
        Self {
            trials: trials.len(),
            success_rate: trials.iter().filter(|t| t.success).count() as f64 / n as f64,
            mean_s: times.iter().sum::<f64>() / n as f64,
            p95_s: p95,
            slips: trials.iter().map(|t| u64::from(t.slips)).sum(),
            replans: trials.iter().map(|t| u64::from(t.replans)).sum(),
            falls: trials.iter().map(|t| u64::from(t.falls)).sum(),
        }
    }
}

/// `trials.csv`: a header, then one row per trial (`trial,success,time_s,slips,replans,falls`).
pub fn trials_csv(trials: &[Trial]) -> String {
    let mut s = String::from("trial,success,time_s,slips,replans,falls\n");
    for t in trials {
        s.push_str(&format!(
            "{},{},{:.6},{},{},{}\n",
            t.trial,
            u8::from(t.success),
            t.time_s,
            t.slips,
            t.replans,
            t.falls
        ));
    }
    s
}
