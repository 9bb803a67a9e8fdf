//! Search budgets and the termination test every long loop of a solve calls.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Limits on one solve; `None` means unlimited.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Budget {
    /// Most nodes a search may expand.
    pub max_expansions: Option<u64>,
    /// Most wall-clock seconds.
    pub max_seconds: Option<f64>,
    /// Most memory, in MiB, for everything large a solve allocates: visited sets, open
    /// lists, heuristic tables and their scratch space, move tables.
    pub max_memory_mb: Option<u64>,
}

/// Which limit ended a search.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// `max_expansions`.
    Expansions,
    /// `max_seconds`.
    Seconds,
    /// `max_memory_mb`.
    Memory,
    /// The caller's cancel flag was raised (for example on Ctrl-C).
    Cancelled,
}

impl Limit {
    /// The name used in messages.
    pub fn as_str(self) -> &'static str {
        match self {
            Limit::Expansions => "max_expansions",
            Limit::Seconds => "max_seconds",
            Limit::Memory => "max_memory_mb",
            Limit::Cancelled => "cancelled",
        }
    }
}

/// A clock the caller supplies instead of the wall clock: seconds since the solve started.
/// Tests use one to stop a solve at a chosen point, deterministically.
pub type Clock = Arc<dyn Fn() -> f64 + Send + Sync>;

/// A running budget: started once per solve and asked by every long loop of it (search
/// expansions, table building, gait steps) whether a limit is exceeded.
///
/// It also keeps the solve's memory ledger: bytes of long-lived allocations (move tables,
/// heuristic tables and their scratch space) are reserved before they are allocated
/// ([`reserve`](Termination::reserve)) and released when dropped, so the memory limit
/// covers them as well as the bytes a search holds. Clones and
/// [`narrowed`](Termination::narrowed) copies share the clock, the cancel flag and the
/// ledger.
#[derive(Clone)]
pub struct Termination {
    budget: Budget,
    started: Instant,
    clock: Option<Clock>,
    cancel: Option<Arc<AtomicBool>>,
    held: Arc<AtomicU64>,
}

impl fmt::Debug for Termination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Termination")
            .field("budget", &self.budget)
            .field("elapsed", &self.elapsed())
            .field("cancelled", &self.cancelled())
            .field("held_bytes", &self.held_bytes())
            .finish()
    }
}

impl Termination {
    /// Starts the clock.
    pub fn start(budget: Budget) -> Self {
        Self {
            budget,
            started: Instant::now(),
            clock: None,
            cancel: None,
            held: Arc::new(AtomicU64::new(0)),
        }
    }

    /// The same, stopped with [`Limit::Cancelled`] as soon as `flag` is raised: the caller
    /// keeps the flag and may raise it from another thread or a signal handler.
    #[must_use]
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// The same, reading `clock` instead of the wall clock.
    #[must_use]
    pub fn with_clock(mut self, clock: Clock) -> Self {
        self.clock = Some(clock);
        self
    }

    /// A termination with another budget that shares this one's clock, cancel flag and
    /// memory ledger (a sub-search with its own caps, or the defaults filled in).
    pub fn narrowed(&self, budget: Budget) -> Self {
        Self {
            budget,
            ..self.clone()
        }
    }

    /// Seconds since the start.
    pub fn elapsed(&self) -> f64 {
        match &self.clock {
            Some(c) => c(),
            None => self.started.elapsed().as_secs_f64(),
        }
    }

    /// Whether the cancel flag is raised.
    pub fn cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    }

    /// The first limit exceeded, given the expansions so far and the bytes the caller holds
    /// beyond the reservations in the ledger. Reads the clock on every call (a few tens of
    /// nanoseconds; the loops that call it do microseconds of work between calls), so a
    /// slow expansion cannot carry a search far past its time limit.
    pub fn exceeded(&self, expanded: u64, bytes: u64) -> Option<Limit> {
        if self.cancelled() {
            return Some(Limit::Cancelled);
        }
        if self.budget.max_expansions.is_some_and(|m| expanded >= m) {
            return Some(Limit::Expansions);
        }
        if self
            .memory_cap()
            .is_some_and(|cap| bytes.saturating_add(self.held_bytes()) >= cap)
        {
            return Some(Limit::Memory);
        }
        if self.budget.max_seconds.is_some_and(|s| self.elapsed() >= s) {
            return Some(Limit::Seconds);
        }
        None
    }

    /// Reserves `bytes` in the memory ledger before they are allocated: `Err` when that
    /// would exceed the memory limit (nothing is reserved then). The reservation is
    /// released when the returned guard is dropped.
    pub fn reserve(&self, bytes: u64) -> Result<Reservation, Limit> {
        let mut r = Reservation {
            held: Arc::clone(&self.held),
            bytes: 0,
            cap: self.memory_cap(),
        };
        r.grow(bytes)?;
        Ok(r)
    }

    /// Bytes reserved in the ledger now.
    pub fn held_bytes(&self) -> u64 {
        self.held.load(Ordering::Relaxed)
    }

    fn memory_cap(&self) -> Option<u64> {
        self.budget.max_memory_mb.map(|m| m.saturating_mul(1 << 20))
    }

    /// The budget being enforced.
    pub fn budget(&self) -> &Budget {
        &self.budget
    }
}

/// Bytes reserved in a [`Termination`]'s memory ledger, released on drop.
#[derive(Debug)]
pub struct Reservation {
    held: Arc<AtomicU64>,
    bytes: u64,
    cap: Option<u64>,
}

impl Reservation {
    /// Reserves `bytes` more (a container about to grow): `Err` when the ledger would
    /// exceed the memory limit, reserving nothing.
    pub fn grow(&mut self, bytes: u64) -> Result<(), Limit> {
        let before = self.held.fetch_add(bytes, Ordering::Relaxed);
        if self
            .cap
            .is_some_and(|cap| before.saturating_add(bytes) > cap)
        {
            self.held.fetch_sub(bytes, Ordering::Relaxed);
            return Err(Limit::Memory);
        }
        self.bytes += bytes;
        Ok(())
    }

    /// Takes over the bytes of `other` (reservations made on several threads, kept as
    /// one).
    pub fn absorb(&mut self, mut other: Reservation) {
        self.bytes += std::mem::take(&mut other.bytes);
    }

    /// Bytes this reservation holds.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }
}

impl Drop for Reservation {
    fn drop(&mut self) {
        self.held.fetch_sub(self.bytes, Ordering::Relaxed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reservations_count_against_the_memory_limit_until_dropped() {
        let term = Termination::start(Budget {
            max_memory_mb: Some(1),
            ..Budget::default()
        });
        let a = term.reserve(600 << 10).expect("fits");
        assert_eq!(term.held_bytes(), 600 << 10);
        assert_eq!(term.reserve(600 << 10).unwrap_err(), Limit::Memory);
        assert_eq!(
            term.held_bytes(),
            600 << 10,
            "a refused reservation holds nothing"
        );
        assert_eq!(term.exceeded(0, 500 << 10), Some(Limit::Memory));
        let narrowed = term.narrowed(Budget {
            max_memory_mb: Some(1),
            ..Budget::default()
        });
        assert_eq!(narrowed.held_bytes(), 600 << 10, "the ledger is shared");
        drop(a);
        assert_eq!(term.held_bytes(), 0);
        assert_eq!(term.exceeded(0, 500 << 10), None);
    }

    #[test]
    fn the_cancel_flag_and_an_injected_clock_stop_a_solve() {
        let flag = Arc::new(AtomicBool::new(false));
        let now = Arc::new(AtomicU64::new(0));
        let clock = {
            let now = Arc::clone(&now);
            Arc::new(move || now.load(Ordering::Relaxed) as f64) as Clock
        };
        let budget = Budget {
            max_seconds: Some(5.0),
            ..Budget::default()
        };
        let term = Termination::start(budget)
            .with_cancel(Arc::clone(&flag))
            .with_clock(clock);
        assert_eq!(term.exceeded(0, 0), None);
        now.store(5, Ordering::Relaxed);
        assert_eq!(term.exceeded(0, 0), Some(Limit::Seconds));
        assert_eq!(term.elapsed(), 5.0);
        flag.store(true, Ordering::Relaxed);
        assert_eq!(term.exceeded(0, 0), Some(Limit::Cancelled));
        assert_eq!(Limit::Cancelled.as_str(), "cancelled");
    }
}
