//! Faults injected on purpose, so that tests can reach the paths a bug takes (a panic, a plan
//! the checker rejects). Only with the `fault-injection` feature (off by default; the test
//! command turns it on): without it the check folds to `false`, so no user's binary
//! (`cargo install --path .`, `cargo build --release`) obeys the variable.

/// The environment variable naming the fault to inject.
const VAR: &str = "REACH_DEBUG_FAULT";

/// Whether the fault `name` is asked for (`REACH_DEBUG_FAULT=name`, `fault-injection` only).
/// Known names: `panic` (at the start of the command), `worker-panic` (in a `reach bench`
/// worker thread), `reject-plan` (a plan the checker rejects: `reach plan`/`run`/`render`
/// corrupt the plan before the re-check; `reach bench` marks its first row as failed).
pub fn injected(name: &str) -> bool {
    cfg!(feature = "fault-injection") && std::env::var_os(VAR).is_some_and(|v| v == name)
}

/// Panics when the fault `name` is asked for: a stand-in for a bug anywhere in the program.
pub fn panic_if_injected(name: &str) {
    if injected(name) {
        panic!("fault injected by REACH_DEBUG_FAULT={name}");
    }
}
