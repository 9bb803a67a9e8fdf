//! `auto`'s incumbent and lower bound, and what its outcome may claim from them.

use super::{Auto, AutoEvent};
use crate::planner::outcome::{finish, quality_of};
use crate::planner::{Limit, Outcome, Stats, Status, Step, Termination};
use crate::search::DEAD_END;

/// The incumbent and the bound, reported to a listener at every change.
pub(super) struct Anytime<'e> {
    pub(super) best: Option<Vec<Step>>,
    pub(super) lb: u32,
    pub(super) on_event: &'e mut dyn FnMut(&AutoEvent),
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
    pub(super) fn offer(&mut self, steps: Vec<Step>, term: &Termination, source: &str) {
        if self.best.as_ref().is_none_or(|b| steps.len() < b.len()) {
            self.best = Some(steps);
            self.emit(term, source);
        }
    }

    pub(super) fn raise(&mut self, lb: u32, term: &Termination, source: &str) {
        if lb > self.lb {
            self.lb = lb;
            self.emit(term, source);
        }
    }

    pub(super) fn proved(&self) -> bool {
        self.best
            .as_ref()
            .is_some_and(|b| self.lb as usize >= b.len())
    }
}

/// `ceil(x / w)` for a bound that must stay a lower bound (`w` read as the search reads it,
/// to 1/1000).
pub(super) fn div_ceil_weight(x: u32, w: f64) -> u32 {
    // At most `x`: the weight is at least 1.
    div_ceil_weight_u64(u64::from(x), w) as u32
}

/// [`div_ceil_weight`] on costs in microseconds (the time objective's).
pub(super) fn div_ceil_weight_u64(x: u64, w: f64) -> u64 {
    let milli = (w.clamp(1.0, 1000.0) * 1000.0).round() as u128;
    (u128::from(x) * 1000).div_ceil(milli) as u64
}

impl Auto {
    /// The outcome of the loop's end state.
    pub(super) fn outcome(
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
