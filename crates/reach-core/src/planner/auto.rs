//! `auto`: the anytime planner a user runs without choosing one. A first legal plan in
//! milliseconds, then shorter plans and a rising lower bound until the budget runs out, the
//! caller cancels, or the plan is proved optimal.
//!
//! 1. **First plan**: `greedy-recover` (whose body path already falls back to less
//!    inflation), shortened by action elimination.
//! 2. **Heuristic**: the pattern tables of [`crate::exact::patterns`] (from the planner's
//!    [`TableCache`]) with the
//!    profile's tension rule (`Box` for `paper`, positive spanning for `strict`: the paper
//!    tables are not admissible under `strict`; see `docs/search.md`), two pairings of the
//!    feet, the first built alone so the weighted searches can start; the per-part bound
//!    where no table fits (reach above 5 cells, tables over their memory share).
//! 3. **Restarting weighted A*** (as LAMA, Richter et al. 2010): one search per weight of a
//!    falling schedule, each from scratch, each pruned by the incumbent (`g + h >= best` is
//!    dropped), each plan shortened by action elimination. The last weight is 1: A* bounded
//!    by the incumbent, which finds a shorter plan, proves the incumbent optimal (its open
//!    list empties) or leaves its largest expanded `f` as a lower bound.
//! 4. **Windows**: with time left and no proof (or no tables), every window of the
//!    incumbent is re-planned exactly ([`super::window_improve`]).
//!
//! The lower bound is the largest of `h(start)`, `ceil(L / w)` for each weighted search that
//! found a plan of length `L`, `ceil(U / w)` for each that emptied its open list under the
//! incumbent `U`, and the largest `f` a stopped A* expanded (arguments in `docs/search.md`).

use super::action_elimination::eliminate_actions;
use super::astar::{solve_best_first, BestFirstRun};
use super::outcome::states;
use super::outcome::{finish, plan_micros, quality_of};
use super::search_setup::{whole_grid, with_defaults, SearchSetup};
use super::window_improve::{improve_sweep, WindowSettings};
use super::{
    Budget, GreedyRecover, Limit, Outcome, Planner, Problem, Quality, Stats, Status, Step,
    Termination,
};
use crate::exact::heuristic::{self, Heuristic, HeuristicKind};
use crate::exact::moves::MoveGen;
use crate::exact::packing::Node;
use crate::exact::patterns::{PatternGoal, TableSpec, ASTAR_PAIRINGS};
use crate::exact::risk::{plan_risk_cost, plan_success};
use crate::exact::{HeldTables, TableCache};
use crate::rules::Profile;
use crate::search::astar::BestFirst;
use crate::search::{drive, BestFirstOptions, SearchEnd, DEAD_END};
use crate::Objective;

/// Seconds `auto` searches when the budget sets none.
pub const AUTO_DEFAULT_SECONDS: f64 = 1.0;

/// One improvement of the anytime loop (for tests and measurements; the listener reads the
/// clock itself if it wants the time: the solve reads it only to stop).
#[derive(Clone, Debug)]
pub struct AutoEvent {
    /// The incumbent plan (empty when there is none yet).
    pub plan: Vec<Step>,
    /// Whether there is an incumbent (a plan reaching the goal).
    pub has_plan: bool,
    /// The lower bound known then.
    pub lower_bound: u32,
    /// What produced it.
    pub source: String,
}

/// The anytime planner `auto` (see the module documentation and `docs/search.md`).
#[derive(Clone, Debug)]
pub struct Auto {
    /// Cells by which obstacles grow for greedy-recover's body path.
    pub inflate: u32,
    /// Weights of the restarting weighted A*, falling, ending with 1.
    pub weights: Vec<f64>,
    /// Most MiB the pattern tables may take (the per-part bound beyond; also at most a
    /// quarter of the memory budget).
    pub max_table_mb: u64,
    /// Threads building the pattern tables.
    pub threads: usize,
    /// The second pairing's tables are built before the first search whose weight is below
    /// this.
    pub full_below: f64,
    /// Windowed exact re-planning of the incumbent.
    pub windows: WindowSettings,
    /// Where the pattern shapes and tables come from (and stay for later solves).
    pub tables: TableCache,
}

impl Default for Auto {
    fn default() -> Self {
        Self {
            inflate: 2,
            // 1.2 on the first pairing reaches 48 on cluttered in about 0.4 s, where
            // stopping at 1.25 leaves 49 until the other pairing is built.
            weights: vec![3.0, 2.0, 1.5, 1.25, 1.2, 1.15, 1.1, 1.0],
            max_table_mb: 512,
            threads: 2,
            full_below: 1.2,
            windows: WindowSettings {
                k: 24,
                margin: 2,
                max_expansions: 20_000,
            },
            tables: TableCache::default(),
        }
    }
}

/// The two pairings of the feet the tables use (indices into `PAIRINGS`): top/bottom and
/// left/right pairs. The diagonal pairing adds almost nothing (A* expansions within 1% on
/// the measured maps) and is the largest, so it is left out.
const AUTO_PAIRINGS: [usize; 2] = [0, 1];

/// Most expansions of one weighted search on the first pairing's tables alone.
const STAGED_EXPANSIONS: u64 = 10_000;

/// The incumbent and the bound, reported to a listener at every change.
struct Anytime<'e> {
    best: Option<Vec<Step>>,
    lb: u32,
    on_event: &'e mut dyn FnMut(&AutoEvent),
}

impl Anytime<'_> {
    fn emit(&mut self, _term: &Termination, source: &str) {
        (self.on_event)(&AutoEvent {
            plan: self.best.clone().unwrap_or_default(),
            has_plan: self.best.is_some(),
            lower_bound: self.lb,
            source: source.to_string(),
        });
    }

    /// Takes `steps` when shorter than the incumbent; reports it.
    fn offer(&mut self, steps: Vec<Step>, term: &Termination, source: &str) {
        if self.best.as_ref().is_none_or(|b| steps.len() < b.len()) {
            self.best = Some(steps);
            self.emit(term, source);
        }
    }

    fn raise(&mut self, lb: u32, term: &Termination, source: &str) {
        if lb > self.lb {
            self.lb = lb;
            self.emit(term, source);
        }
    }

    fn proved(&self) -> bool {
        self.best
            .as_ref()
            .is_some_and(|b| self.lb as usize >= b.len())
    }
}

/// `ceil(x / w)` for a bound that must stay a lower bound (`w` read as the search reads it,
/// to 1/1000).
fn div_ceil_weight(x: u32, w: f64) -> u32 {
    let milli = (w.clamp(1.0, 1000.0) * 1000.0).round() as u64;
    (u64::from(x) * 1000).div_ceil(milli) as u32
}

impl Auto {
    /// Solves within `term`, calling `on_event` at every new incumbent or bound.
    pub fn solve_anytime(
        &self,
        problem: &Problem,
        term: &Termination,
        on_event: &mut dyn FnMut(&AutoEvent),
    ) -> Outcome {
        let seconds = term.budget().max_seconds.unwrap_or(AUTO_DEFAULT_SECONDS);
        let outer = term.narrowed(with_defaults(&Budget {
            max_seconds: Some(seconds),
            ..*term.budget()
        }));
        // Stop a little early to leave time for checking and writing the plan.
        let term = outer.narrowed(Budget {
            max_seconds: Some(seconds * 0.95),
            ..*outer.budget()
        });
        let mut any = Anytime {
            best: None,
            lb: 0,
            on_event,
        };
        if let Objective::Actions = problem.objective {
            return match self.fewest_actions(problem, &outer, &term, &mut any) {
                Ok((stopped, stats)) => self.outcome(any, stopped, stats, &term),
                Err(o) => *o,
            };
        }
        // Under the time (risk) objective the action phases run first, with half the budget
        // (the first plan with all of it if it needs it): their plan, timed (costed), is the
        // incumbent the cost search must beat, so `auto` never returns a plan slower (less
        // likely to succeed) than its own action-objective plan. Under `--min-success` only
        // a plan that meets it is an incumbent.
        let actions = Problem::new(
            problem.env.clone(),
            Profile::new(problem.profile.name()),
            problem.start,
            problem.goal,
        );
        let half = term.narrowed(Budget {
            max_seconds: Some(seconds * 0.5),
            ..*term.budget()
        });
        match self.fewest_actions(&actions, &outer, &half, &mut any) {
            Ok((_, stats)) if any.lb == DEAD_END => self.outcome(any, None, stats, &term),
            Ok((_, stats)) => self.fastest(problem, &term, any.best, stats),
            Err(o) => *o,
        }
    }

    /// Steps 1 to 4 under the action objective: the limit that stopped them before a
    /// proof, if any, and the statistics; `Err` with the whole outcome when the problem is
    /// invalid or has no body path.
    fn fewest_actions(
        &self,
        problem: &Problem,
        outer: &Termination,
        term: &Termination,
        any: &mut Anytime<'_>,
    ) -> Result<(Option<Limit>, Stats), Box<Outcome>> {
        let mut stats = Stats::default();
        if let Err(e) = problem.validate() {
            return Err(Box::new(finish(Outcome::failed(e.into(), stats), term)));
        }
        // 1. The first plan, with the whole budget if it needs it: a fixed share lost plans
        // that greedy-recover alone finds in the budget (under `strict` its recovery
        // searches can take most of it), and on a loaded machine the weighted searches
        // rarely get to a first plan in the rest either.
        let o = self.first_plan(problem, outer);
        stats.absorb(&o.stats);
        match o.status {
            Status::Solved { .. } => {
                let steps = eliminate_actions(problem, &o.steps);
                any.offer(steps, term, "greedy-recover and action elimination");
            }
            // A proof that no plan exists.
            Status::NoBodyPath => return Err(Box::new(finish(o, term))),
            _ => {}
        }
        let parts = heuristic::parts(&problem.env, &problem.start, &problem.goal);
        any.raise(parts, term, "per-part bound");
        if let Some(limit) = term.exceeded(stats.expanded, 0) {
            return Ok((Some(limit), stats));
        }
        let end = match SearchSetup::new(problem, term) {
            Ok(setup) => self.search(problem, &setup, term, &mut stats, any),
            // Too large for the packing, or the move tables over the memory budget: the
            // first plan and the per-part bound are what there is.
            Err(_) => term.exceeded(0, 0),
        };
        Ok((end, stats))
    }

    /// greedy-recover's plan within the whole budget `outer` (not the early stop of the
    /// later phases), no expansion cap.
    fn first_plan(&self, problem: &Problem, outer: &Termination) -> Outcome {
        let first = outer.narrowed(Budget {
            max_expansions: None,
            ..*outer.budget()
        });
        let gr = GreedyRecover {
            inflate: self.inflate,
            ..GreedyRecover::default()
        };
        gr.solve_with(problem, &first)
    }

    /// Under the time objective, after the action phases left `seed` (the plan with the
    /// fewest actions they found): A* on execution time with the rest of the budget,
    /// pruned by the seed's time, so that a plan it finds is faster than the seed and
    /// optimal, and an open list that empties proves the seed time-optimal. Stopped, it
    /// keeps the seed and states the largest `f` it expanded as a bound on the time
    /// (`lower_bound_us`; `lower_bound`, which counts actions, is left out).
    fn fastest(
        &self,
        problem: &Problem,
        term: &Termination,
        seed: Option<Vec<Step>>,
        mut stats: Stats,
    ) -> Outcome {
        let seed_cost = |s: &Vec<Step>| match problem.objective {
            Objective::Time(lim) => plan_micros(&lim, problem.start, s),
            Objective::Risk(lim) => plan_risk_cost(&lim, &problem.env, problem.start, &states(s)),
            Objective::Actions => s.len() as u64,
        };
        // Under `--min-success` a seed less likely to succeed is no incumbent; its success
        // is the best the message can name if nothing better is found.
        let mut seed_success = None;
        let seed = match (problem.objective, problem.min_success) {
            (Objective::Risk(lim), Some(p)) => seed.filter(|s| {
                let ok = plan_success(&lim, &problem.env, problem.start, &states(s));
                seed_success = Some(ok);
                ok >= p
            }),
            _ => seed,
        };
        let seed_us = seed.as_ref().map(seed_cost);
        let rest = term.narrowed(Budget {
            max_expansions: term
                .budget()
                .max_expansions
                .map(|m| m.saturating_sub(stats.expanded)),
            ..*term.budget()
        });
        let run = BestFirstRun {
            kind: HeuristicKind::default(),
            tables: &TableCache::new(),
            pairings: ASTAR_PAIRINGS,
            opts: BestFirstOptions::default(),
            quality: Quality::Optimal,
            max_depth: None,
            time_upper_bound: seed_us,
        };
        let end = solve_best_first(problem, &rest, run);
        let mut best = end.outcome;
        stats.absorb(&best.stats);
        best.stats = stats;
        if best.status.is_solved() {
            if let Objective::Time(_) = problem.objective {
                best.lower_bound_us = Some(seed_cost(&best.steps));
            }
            return finish(best, term);
        }
        let Some(steps) = seed else {
            // No seed: whatever the cost search found out (a proof of infeasibility, or
            // what stopped it), naming the action plan's success under `--min-success`.
            if let (Some(p), Some(_)) = (problem.min_success, seed_success) {
                let limit = match best.status {
                    Status::Infeasible { .. } => Some(None),
                    Status::BudgetExhausted { limit, .. } => Some(Some(limit)),
                    _ => None,
                };
                if let Some(limit) = limit {
                    best.status = Status::TooRisky {
                        min_success: p,
                        best: seed_success,
                        limit,
                    };
                }
            }
            return finish(best, term);
        };
        let seed_us = seed_us.unwrap_or(u64::MAX);
        let (lb, stopped) = match best.status {
            // Nothing faster than the seed exists.
            Status::Infeasible { .. } => (seed_us, None),
            Status::BudgetExhausted { limit, .. } => (end.time_bound.unwrap_or(0), Some(limit)),
            _ => (0, term.exceeded(best.stats.expanded, 0)),
        };
        let lb = lb.min(seed_us);
        let quality = quality_of(seed_us, lb);
        let mut o = Outcome::failed(Status::Solved { quality }, best.stats);
        o.steps = steps;
        if let Objective::Time(_) = problem.objective {
            o.lower_bound_us = Some(lb).filter(|&b| b > 0);
        }
        o.stopped = if lb >= seed_us { None } else { stopped };
        finish(o, term)
    }

    /// Steps 2 to 4 on a problem set up for search; returns the limit that stopped them
    /// before a proof, if any. An infeasibility proof leaves no incumbent and a bound of
    /// [`DEAD_END`].
    fn search(
        &self,
        problem: &Problem,
        setup: &SearchSetup<'_>,
        term: &Termination,
        stats: &mut Stats,
        any: &mut Anytime<'_>,
    ) -> Option<Limit> {
        let pk = setup.pk;
        let env = &problem.env;
        let memory_mb = term.budget().max_memory_mb.unwrap_or(u64::MAX);
        let table_bytes = self.max_table_mb.min(memory_mb / 4) << 20;
        let goal = PatternGoal::Config(problem.goal);
        let window = whole_grid(problem);
        // `Ok(None)` where no table fits (the per-part bound instead); `Err` when the time
        // budget or the cancel flag stopped the build: the solve ends there.
        let build = |pairings: &[usize]| -> Result<Option<HeldTables>, Limit> {
            let spec = TableSpec::new(goal, window, pairings);
            match setup.pattern_tables(&self.tables, &spec, self.threads, Some(table_bytes), term) {
                Err(Limit::Expansions) => Ok(None),
                r => r,
            }
        };
        let mut rest = AUTO_PAIRINGS[1..].to_vec();
        let mut tables = Heuristic::fallback(goal);
        match build(&AUTO_PAIRINGS[..1]) {
            Ok(Some(t)) => tables.add(t),
            Ok(None) => {}
            Err(limit) => return Some(limit),
        }
        let hfun = |t: &Heuristic, k: u64| -> u32 { t.h(env, &pk, k) };
        let h0 = hfun(&tables, setup.start);
        if h0 == DEAD_END {
            // Complete admissible tables prove that no plan exists.
            any.best = None;
            any.lb = DEAD_END;
            return None;
        }
        any.raise(h0, term, "pattern tables: h(start)");
        // 3. Restarting weighted A*. Without tables the per-part bound leads the
        // whole-problem searches nowhere in useful time: go to the windows.
        let mut k = if !tables.has_tables() && any.best.is_some() {
            self.weights.len()
        } else {
            0
        };
        let mut stopped = None;
        let mut force_full = false;
        while k < self.weights.len() {
            let wt = self.weights[k];
            k += 1;
            if !rest.is_empty() && (wt < self.full_below || force_full) && tables.has_tables() {
                match build(&rest) {
                    Ok(Some(more)) => {
                        tables.add(more);
                        let h1 = hfun(&tables, setup.start);
                        if h1 != DEAD_END {
                            any.raise(h1, term, "both pairings: h(start)");
                        }
                    }
                    Ok(None) => {}
                    Err(limit) => return Some(limit),
                }
                rest.clear();
            }
            if any.proved() {
                return None;
            }
            if let Some(limit) = term.exceeded(stats.expanded, 0) {
                return Some(limit);
            }
            let bound = any.best.as_ref().map(|b| b.len() as u32);
            let tref = &tables;
            let mut search = BestFirst::new(
                setup.start_node(),
                |n: &Node| setup.successors(n),
                |n: &Node| hfun(tref, n.key()),
                |n: &Node| setup.is_goal(n),
                BestFirstOptions {
                    weight: wt,
                    upper_bound: bound,
                },
            );
            // The search counts on from the solve's expansions, so the budget's cap holds.
            let before = stats.expanded;
            let mut s = Stats {
                expanded: before,
                ..Stats::default()
            };
            // On the first pairing alone, a weighted search that fails to find a plan can
            // expand far more than the same search on both (empty10: 53,000 against 6,000
            // to exhaust under the incumbent): cap it, and build the other pairing first.
            let staged_cap = (!rest.is_empty() && tables.has_tables())
                .then(|| stats.expanded + STAGED_EXPANSIONS)
                .filter(|&c| term.budget().max_expansions.is_none_or(|m| c < m));
            let capped;
            let run_term = match staged_cap {
                Some(c) => {
                    capped = term.narrowed(Budget {
                        max_expansions: Some(c),
                        ..*term.budget()
                    });
                    &capped
                }
                None => term,
            };
            let end = drive(&mut search, run_term, &mut s);
            s.expanded -= before;
            stats.absorb(&s);
            match end {
                SearchEnd::Found(path) => {
                    let steps = setup.steps(&path);
                    let l = steps.len() as u32;
                    any.raise(div_ceil_weight(l, wt), term, "weighted A*: plan found");
                    let steps = eliminate_actions(problem, &steps);
                    any.offer(steps, term, &format!("weighted A* (w {wt})"));
                }
                SearchEnd::Exhausted { .. } => match bound {
                    Some(u) => {
                        any.raise(div_ceil_weight(u, wt), term, "weighted A*: nothing shorter");
                        // Nothing shorter at this weight: the weights in between would cost
                        // nearly as much as A* and prove less, so go to 1.
                        if wt > 1.0 {
                            k = self.weights.len() - 1;
                        }
                    }
                    None => {
                        // No plan at all, and the heuristic is admissible: infeasible.
                        any.lb = DEAD_END;
                        return None;
                    }
                },
                SearchEnd::Stopped {
                    limit: Limit::Expansions,
                    ..
                } if staged_cap.is_some() => {
                    // Build the other pairing before the next weight (going straight to A*
                    // instead costs dearly under `strict`, where A* rarely finishes).
                    force_full = true;
                }
                SearchEnd::Stopped { limit, lower_bound } => {
                    if wt <= 1.0 {
                        if let Some(l) = lower_bound.filter(|&l| l != DEAD_END) {
                            any.raise(l, term, "A*: f frontier");
                        }
                    }
                    // A memory stop of one search leaves time for the windows.
                    if limit != Limit::Memory {
                        return Some(limit);
                    }
                    stopped = Some(limit);
                    break;
                }
            }
        }
        drop(tables);
        if any.proved() {
            return None;
        }
        // 4. Windowed exact re-planning of the incumbent while time remains.
        let Some(mut plan) = any.best.clone() else {
            return stopped.or_else(|| term.exceeded(0, 0));
        };
        let mut wm = MoveGen::new(problem, pk);
        let mut k = self.windows.k;
        loop {
            if let Some(limit) = term.exceeded(0, 0) {
                return Some(limit);
            }
            let settings = WindowSettings { k, ..self.windows };
            let (next, st) =
                improve_sweep(problem, setup, &mut wm, &self.tables, &plan, settings, term);
            stats.expanded += st.expanded;
            let better = next.len() < plan.len();
            plan = eliminate_actions(problem, &next);
            any.offer(plan.clone(), term, &format!("windows of {k} actions"));
            if any.proved() {
                return None;
            }
            if !better {
                if k >= plan.len() {
                    // Every window, up to the whole plan, searched without a shorter path.
                    return stopped.or_else(|| term.exceeded(0, 0));
                }
                k *= 2;
            }
        }
    }

    /// The outcome of the loop's end state.
    fn outcome(
        &self,
        any: Anytime<'_>,
        stopped: Option<Limit>,
        stats: Stats,
        term: &Termination,
    ) -> Outcome {
        if any.lb == DEAD_END {
            let mut o = Outcome::failed(Status::Infeasible { max_depth: None }, stats);
            o.lower_bound = None;
            return finish(o, term);
        }
        let lb = any.lb;
        let o = match any.best {
            Some(steps) => {
                let len = steps.len() as u32;
                let lb = lb.min(len);
                let quality = quality_of(u64::from(len), u64::from(lb));
                let mut o = Outcome::failed(Status::Solved { quality }, stats);
                o.steps = steps;
                o.lower_bound = Some(lb);
                o.stopped = if lb >= len { None } else { stopped };
                o
            }
            None => {
                let limit = stopped.unwrap_or(Limit::Seconds);
                let mut o = Outcome::failed(
                    Status::BudgetExhausted {
                        limit,
                        lower_bound: Some(lb).filter(|&b| b > 0),
                    },
                    stats,
                );
                o.lower_bound = Some(lb).filter(|&b| b > 0);
                o
            }
        };
        finish(o, term)
    }
}

impl Planner for Auto {
    fn name(&self) -> &'static str {
        "auto"
    }

    fn solve_with(&self, problem: &Problem, term: &Termination) -> Outcome {
        self.solve_anytime(problem, term, &mut |_| {})
    }
}
