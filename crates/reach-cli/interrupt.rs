//! Ctrl-C (SIGINT) while a planner runs: the first one raises the solve's cancel flag, so the
//! search stops and the best plan so far is written (`auto` keeps its incumbent; a search
//! without a plan ends `budget_exhausted`, limit `cancelled`, exit 3, and writes nothing). Outside a solve, or
//! a second Ctrl-C, ends the process at once with exit code 130 (128 + SIGINT), as the
//! default action would. A Ctrl-C while an output set is committed waits for the commit
//! ([`during_commit`]), so that it never leaves half of the renames done.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

/// The cancel flag of the running solve, once the handler is installed.
static CANCEL: OnceLock<Option<Arc<AtomicBool>>> = OnceLock::new();
/// Whether a solve is running (only then does Ctrl-C cancel rather than end the process).
static SOLVING: AtomicBool = AtomicBool::new(false);
/// Whether an output set is being committed: Ctrl-C then waits for the commit to end.
static COMMITTING: AtomicBool = AtomicBool::new(false);
/// A Ctrl-C that came during a commit, to act on after it.
static PENDING: AtomicBool = AtomicBool::new(false);

/// The flag, installing the handler on first use (`None` when it cannot be installed: then
/// Ctrl-C keeps its default action).
fn flag() -> Option<Arc<AtomicBool>> {
    CANCEL
        .get_or_init(|| {
            let flag = Arc::new(AtomicBool::new(false));
            let raised = Arc::clone(&flag);
            ctrlc::set_handler(move || {
                if COMMITTING.load(Ordering::SeqCst) {
                    PENDING.store(true, Ordering::SeqCst);
                    return;
                }
                if !SOLVING.load(Ordering::SeqCst) || raised.swap(true, Ordering::SeqCst) {
                    std::process::exit(130);
                }
            })
            .ok()
            .map(|()| flag)
        })
        .clone()
}

/// Runs a solve with the Ctrl-C cancel flag (`None` when no handler could be installed).
pub fn during_solve<T>(solve: impl FnOnce(Option<Arc<AtomicBool>>) -> T) -> T {
    let flag = flag();
    if let Some(f) = &flag {
        f.store(false, Ordering::SeqCst);
    }
    SOLVING.store(true, Ordering::SeqCst);
    let out = solve(flag);
    SOLVING.store(false, Ordering::SeqCst);
    out
}

/// Runs the commit of an output set with Ctrl-C held off: the few renames that move a set
/// into place are not cut in two by an interrupt (the set is then whole, old or new), and a
/// Ctrl-C that came meanwhile ends the process with 130 right after.
pub fn during_commit<T>(commit: impl FnOnce() -> T) -> T {
    let _ = flag();
    COMMITTING.store(true, Ordering::SeqCst);
    let out = commit();
    COMMITTING.store(false, Ordering::SeqCst);
    if PENDING.load(Ordering::SeqCst) {
        std::process::exit(130);
    }
    out
}
