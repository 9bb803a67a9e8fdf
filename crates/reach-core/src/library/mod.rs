//! The plan library (`docs/library.md`): for one world, robot and profile, the proven-optimal
//! plan between every ordered pair of the world's stations, each found by `astar` and
//! re-checked by the independent checker; queries to a station from any legal configuration
//! (a stored plan when the start is a station, otherwise the best plan through a station
//! with a stated lower bound); updates after a change that only removes moves.

mod file;

pub use file::{fnv1a64, LIBRARY_FORMAT};

use crate::exact::heuristic::parts;
use crate::plan::check_plan;
use crate::planner::{
    AStar, Budget, Outcome, Planner, Quality, Stats, Status, Step, TableCache, Termination,
};
use crate::scenario::files::{read_capped, write_atomic};
use crate::scenario::Scenario;
use crate::{Config, Env, PlanFile, Problem, Profile, ProfileName, Robot, Station, World};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// Largest library file read, in bytes.
pub const MAX_LIBRARY_BYTES: u64 = 256 << 20;

/// One stored entry: the optimal plan from one station to another, or the proof that none
/// exists.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// The station it starts at.
    pub from: String,
    /// The station it ends at.
    pub to: String,
    /// Whether a plan exists (`astar` proved it does not when `false`).
    pub reachable: bool,
    /// The actions (empty when unreachable).
    pub steps: Vec<Step>,
    /// Nodes `astar` expanded to find and prove it.
    pub expanded: u64,
}

/// A plan library for one world, robot and profile.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Library {
    /// The scenario it was built from.
    pub scenario: String,
    /// The world, with its stations.
    pub world: World,
    /// The robot.
    pub robot: Robot,
    /// The constraint profile.
    pub constraints: ProfileName,
    /// One entry per ordered pair of distinct stations, in station order.
    pub entries: Vec<Entry>,
}

/// Why a library could not be built, read, used or updated.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum LibraryError {
    /// The file could not be read or written.
    #[error("{path}: {cause}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        cause: std::io::Error,
    },
    /// The file is not an intact library.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// The library was built for another world, robot or profile.
    #[error("the library was built for another {what}: {detail}; build one for this scenario with `reach library build`")]
    Mismatch {
        /// `world`, `robot` or `profile`.
        what: &'static str,
        /// What differs.
        detail: String,
    },
    /// The world has fewer than two stations, or the query's goal is not one.
    #[error("{0}")]
    Stations(String),
    /// `astar` ran out of budget on an entry, so it cannot be stored as optimal.
    #[error("astar found no proven-optimal plan from station {from:?} to {to:?}: {message}; raise the budget (planner.budget)")]
    Unsolved {
        /// Start station.
        from: String,
        /// Goal station.
        to: String,
        /// The planner's status.
        message: String,
    },
    /// A stored plan fails the checker: a bug.
    #[error("the stored plan from {from:?} to {to:?} fails the checker: {message}")]
    Rejected {
        /// Start station.
        from: String,
        /// Goal station.
        to: String,
        /// The first violation.
        message: String,
    },
}

/// What a build or update did.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Work {
    /// Entries planned by `astar` (all of them for a build).
    pub recomputed: usize,
    /// Entries kept from the old library (update only).
    pub kept: usize,
    /// Nodes expanded by the searches run.
    pub expanded: u64,
    /// Why everything was recomputed, when it was (update only).
    pub full_reason: Option<String>,
}

/// A library's answer to a query.
#[derive(Clone, Debug, PartialEq)]
pub struct Answer {
    /// The plan, as a planner's outcome (status `optimal` for a station start, `feasible`
    /// otherwise, with the bound in `lower_bound`).
    pub outcome: Outcome,
    /// The station the plan passes through, when the start is not one.
    pub via: Option<String>,
}

fn stored_outcome(steps: Vec<Step>, quality: Quality, lower_bound: u32, expanded: u64) -> Outcome {
    let stats = Stats {
        actions: steps.len(),
        expanded,
        ..Stats::default()
    };
    let mut o = Outcome::failed(Status::Solved { quality }, stats);
    o.steps = steps;
    o.lower_bound = Some(lower_bound);
    o
}

/// Plans from `start` to `goal` with `astar`; `Ok(None)` when it proves no plan exists.
fn optimal(
    env: &Env,
    profile: ProfileName,
    (start, goal): (Config, Config),
    budget: Budget,
    tables: &TableCache,
) -> Result<(Option<Vec<Step>>, u64), String> {
    let problem = Problem::new(env.clone(), Profile::new(profile), start, goal);
    let astar = AStar {
        tables: tables.clone(),
        ..AStar::default()
    };
    let o = astar.solve_with(&problem, &Termination::start(budget));
    match o.status {
        Status::Solved {
            quality: Quality::Optimal,
        } => Ok((Some(o.steps), o.stats.expanded)),
        Status::Infeasible { max_depth: None } => Ok((None, o.stats.expanded)),
        _ => Err(o.message()),
    }
}

/// Whether `steps` from `start` pass the independent checker in `world` (ending on `goal`).
fn checks(
    world: &World,
    robot: Robot,
    constraints: ProfileName,
    (start, goal): (Config, Config),
    steps: &[Step],
) -> Result<(), String> {
    let problem = Problem::new(
        Env::new(world.clone(), robot),
        Profile::new(constraints),
        start,
        goal,
    );
    let o = stored_outcome(steps.to_vec(), Quality::Feasible, 0, 0);
    let plan = PlanFile::new("library", &problem, "astar", &o);
    match check_plan(&plan) {
        Ok(r) if r.reached_goal => Ok(()),
        Ok(_) => Err("it does not end on its goal".into()),
        Err(v) => Err(v.to_string()),
    }
}

impl Library {
    /// Builds the library of a scenario's world, robot and profile: `astar` (within
    /// `budget` per entry, pattern shapes from `tables`) between every ordered pair of
    /// stations, each plan re-checked by the checker.
    pub fn build(
        scenario: &Scenario,
        budget: Budget,
        tables: &TableCache,
    ) -> Result<(Self, Work), LibraryError> {
        let lib = Self {
            scenario: scenario.name.clone(),
            world: scenario.world.clone(),
            robot: scenario.robot,
            constraints: scenario.constraints,
            entries: Vec::new(),
        };
        lib.rebuild(None, budget, tables)
    }

    /// Fills the entries, reusing those of `old` that `keep` allows.
    fn rebuild(
        mut self,
        old: Option<&Library>,
        budget: Budget,
        tables: &TableCache,
    ) -> Result<(Self, Work), LibraryError> {
        let stations = &self.world.stations;
        if stations.len() < 2 {
            return Err(LibraryError::Stations(format!(
                "the world has {} station(s); a library joins at least two (`world.stations`)",
                stations.len()
            )));
        }
        let env = Env::new(self.world.clone(), self.robot);
        let profile = self.constraints;
        let mut work = Work::default();
        let mut entries = Vec::new();
        for a in stations {
            for b in stations {
                if a.name == b.name {
                    continue;
                }
                let ends = (a.config(), b.config());
                if let Some(e) = old.and_then(|o| o.reusable(&self, a, b)) {
                    work.kept += 1;
                    entries.push(e);
                    continue;
                }
                let (steps, expanded) =
                    optimal(&env, profile, ends, budget, tables).map_err(|message| {
                        LibraryError::Unsolved {
                            from: a.name.clone(),
                            to: b.name.clone(),
                            message,
                        }
                    })?;
                if let Some(s) = &steps {
                    checks(&self.world, self.robot, self.constraints, ends, s).map_err(
                        |message| LibraryError::Rejected {
                            from: a.name.clone(),
                            to: b.name.clone(),
                            message,
                        },
                    )?;
                }
                work.recomputed += 1;
                work.expanded += expanded;
                entries.push(Entry {
                    from: a.name.clone(),
                    to: b.name.clone(),
                    reachable: steps.is_some(),
                    steps: steps.unwrap_or_default(),
                    expanded,
                });
            }
        }
        self.entries = entries;
        Ok((self, work))
    }

    /// The old entry from `a` to `b`, when it is still optimal in `new`'s world: both
    /// stations unchanged and the stored plan still legal (a change that only removes moves
    /// cannot make any plan shorter, so a legal optimum stays optimal; an unreachable pair
    /// stays unreachable).
    fn reusable(&self, new: &Library, a: &Station, b: &Station) -> Option<Entry> {
        let same = |s: &Station| self.world.stations.iter().any(|o| o == s);
        if !same(a) || !same(b) {
            return None;
        }
        let e = self.entry(&a.name, &b.name)?;
        if !e.reachable {
            return Some(e.clone());
        }
        checks(
            &new.world,
            new.robot,
            new.constraints,
            (a.config(), b.config()),
            &e.steps,
        )
        .ok()
        .map(|()| e.clone())
    }

    /// The entry from station `from` to station `to`.
    pub fn entry(&self, from: &str, to: &str) -> Option<&Entry> {
        self.entries.iter().find(|e| e.from == from && e.to == to)
    }

    /// `Ok` when the library was built for this scenario's world, robot and profile;
    /// otherwise which one differs, and how.
    pub fn matches(&self, sc: &Scenario) -> Result<(), LibraryError> {
        let (a, b) = (&self.world, &sc.world);
        let world = |detail: String| LibraryError::Mismatch {
            what: "world",
            detail,
        };
        if (a.width, a.height) != (b.width, b.height) {
            return Err(world(format!(
                "{}x{} grid, the scenario's is {}x{}",
                a.width, a.height, b.width, b.height
            )));
        }
        if a.obstacles != b.obstacles {
            return Err(world(format!(
                "{} obstacles, the scenario has {} (or they differ); after a change run `reach library update`",
                a.obstacles.len(),
                b.obstacles.len()
            )));
        }
        if a.anchors != b.anchors {
            return Err(world(
                "its anchors differ from the scenario's; after a change run `reach library update`"
                    .into(),
            ));
        }
        if a.stations != b.stations {
            return Err(world("its stations differ from the scenario's".into()));
        }
        if self.robot != sc.robot {
            return Err(LibraryError::Mismatch {
                what: "robot",
                detail: format!(
                    "`{}`, the scenario's is `{}`",
                    ron::to_string(&self.robot).unwrap_or_default(),
                    ron::to_string(&sc.robot).unwrap_or_default()
                ),
            });
        }
        if self.constraints != sc.constraints {
            return Err(LibraryError::Mismatch {
                what: "profile",
                detail: format!(
                    "`{}`, the scenario's is `{}`",
                    self.constraints, sc.constraints
                ),
            });
        }
        Ok(())
    }

    /// Answers `problem` (its goal a station of this library) in `problem`'s world, which
    /// may have lost moves since the build (a simulated slip): from a station start, the
    /// stored optimum; otherwise the shortest plan "optimal plan to some station `s`, then
    /// the stored plan from `s`", over every station (each leg to `s` by `astar` within
    /// `budget`; a station is skipped once its lower bound cannot beat the best so far),
    /// with the per-part lower bound on the true optimum. A stored plan is used only if it
    /// passes the checker in `problem`'s world; when none does, `Ok(None)`.
    pub fn answer(
        &self,
        problem: &Problem,
        budget: Budget,
        tables: &TableCache,
    ) -> Result<Option<Answer>, LibraryError> {
        let goal = self.world.station_at(&problem.goal).ok_or_else(|| {
            LibraryError::Stations(format!(
                "the goal ({}) is not a station of the library; its stations are {}",
                problem.goal,
                self.station_names()
            ))
        })?;
        let same_world = problem.env.world() == &self.world;
        let usable = |e: &Entry, from: Config| {
            e.reachable
                && (same_world
                    || checks(
                        problem.env.world(),
                        self.robot,
                        self.constraints,
                        (from, problem.goal),
                        &e.steps,
                    )
                    .is_ok())
        };
        if problem.start == problem.goal {
            return Ok(Some(Answer {
                outcome: stored_outcome(Vec::new(), Quality::Optimal, 0, 0),
                via: None,
            }));
        }
        if let Some(s) = self.world.station_at(&problem.start) {
            let e = self
                .entry(&s.name, &goal.name)
                .expect("every pair is stored");
            if !e.reachable && same_world {
                return Ok(Some(Answer {
                    outcome: Outcome::failed(
                        Status::Infeasible { max_depth: None },
                        Stats::default(),
                    ),
                    via: None,
                }));
            }
            if usable(e, s.config()) {
                let n = e.steps.len() as u32;
                return Ok(Some(Answer {
                    outcome: stored_outcome(e.steps.clone(), Quality::Optimal, n, 0),
                    via: None,
                }));
            }
        }
        let env = &problem.env;
        let lower = parts(env, &problem.start, &problem.goal);
        let mut legs: Vec<(u32, &Station, &Entry)> = self
            .world
            .stations
            .iter()
            .filter(|s| s.name != goal.name && s.config() != problem.start)
            .filter_map(|s| {
                let e = self.entry(&s.name, &goal.name)?;
                e.reachable.then(|| {
                    (
                        parts(env, &problem.start, &s.config()) + e.steps.len() as u32,
                        s,
                        e,
                    )
                })
            })
            .collect();
        legs.sort_by_key(|l| l.0);
        let mut best: Option<(Vec<Step>, &Station)> = None;
        let mut expanded = 0;
        for (key, s, e) in legs {
            if best.as_ref().is_some_and(|b| key as usize >= b.0.len()) {
                break;
            }
            if !usable(e, s.config()) {
                continue;
            }
            let Ok((Some(first), n)) = optimal(
                env,
                problem.profile.name(),
                (problem.start, s.config()),
                budget,
                tables,
            ) else {
                continue;
            };
            expanded += n;
            let total = first.len() + e.steps.len();
            if best.as_ref().is_none_or(|b| total < b.0.len()) {
                let mut steps = first;
                steps.extend(e.steps.iter().copied());
                best = Some((steps, s));
            }
        }
        Ok(best.map(|(steps, s)| {
            let quality = if lower as usize >= steps.len() {
                Quality::Optimal
            } else {
                Quality::Feasible
            };
            Answer {
                outcome: stored_outcome(steps, quality, lower, expanded),
                via: Some(s.name.clone()),
            }
        }))
    }

    /// The stations' names, comma-separated.
    pub fn station_names(&self) -> String {
        let names: Vec<_> = self
            .world
            .stations
            .iter()
            .map(|s| s.name.as_str())
            .collect();
        names.join(", ")
    }

    /// The library for `sc`'s changed world (same robot and profile): when the change only
    /// removes moves (every old obstacle still there, no cell graspable that was not), only
    /// the entries whose stored plans it breaks, and those of new or moved stations, are
    /// planned again; a change that may add moves plans every entry again.
    pub fn update(
        &self,
        sc: &Scenario,
        budget: Budget,
        tables: &TableCache,
    ) -> Result<(Self, Work), LibraryError> {
        if self.robot != sc.robot || self.constraints != sc.constraints {
            let mut probe = self.clone();
            probe.world = sc.world.clone();
            probe.matches(sc)?;
        }
        let fresh = Self {
            scenario: sc.name.clone(),
            world: sc.world.clone(),
            robot: sc.robot,
            constraints: sc.constraints,
            entries: Vec::new(),
        };
        match only_removes_moves(&self.world, &sc.world) {
            Ok(()) => fresh.rebuild(Some(self), budget, tables),
            Err(reason) => {
                let (lib, mut work) = fresh.rebuild(None, budget, tables)?;
                work.full_reason = Some(reason);
                Ok((lib, work))
            }
        }
    }

    /// The file's bytes ([`LIBRARY_FORMAT`]).
    pub fn to_bytes(&self) -> Vec<u8> {
        file::encode(self)
    }

    /// Reads a library from its bytes; `origin` names it in errors.
    pub fn from_bytes(bytes: &[u8], origin: &str) -> Result<Self, LibraryError> {
        let lib = file::decode(bytes, origin)?;
        crate::scenario::validate::world(&lib.world).map_err(|message| LibraryError::File {
            path: origin.to_string(),
            message,
        })?;
        Ok(lib)
    }

    /// Reads a library file.
    pub fn load(path: &Path) -> Result<Self, LibraryError> {
        let shown = path.display().to_string();
        let bytes = read_capped(path, MAX_LIBRARY_BYTES).map_err(|cause| LibraryError::Io {
            path: shown.clone(),
            cause,
        })?;
        Self::from_bytes(&bytes, &shown)
    }

    /// Writes the library file atomically.
    pub fn save(&self, path: &Path) -> Result<(), LibraryError> {
        write_atomic(path, &self.to_bytes()).map_err(|cause| LibraryError::Io {
            path: path.display().to_string(),
            cause,
        })
    }
}

/// `Ok` when `new` has only fewer moves than `old`: the same grid, every old obstacle still
/// there, and every cell graspable in `new` graspable in `old` (stations aside); otherwise
/// why not.
pub fn only_removes_moves(old: &World, new: &World) -> Result<(), String> {
    if (old.width, old.height) != (new.width, new.height) {
        return Err("the grid's size changed".into());
    }
    if let Some(o) = old.obstacles.iter().find(|o| !new.obstacles.contains(o)) {
        return Err(format!(
            "obstacle {}..{} was removed or moved, which may add moves",
            o.min, o.max
        ));
    }
    match (&old.anchors, &new.anchors) {
        (_, None) if old.anchors.is_some() => {
            Err("every free cell became graspable, which may add moves".into())
        }
        (Some(a), Some(b)) => match b.iter().find(|c| !a.contains(c)) {
            Some(c) => Err(format!("anchor {c} was added, which may add moves")),
            None => Ok(()),
        },
        _ => Ok(()),
    }
}
