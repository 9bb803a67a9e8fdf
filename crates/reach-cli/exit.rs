//! Exit codes, in bands that tell apart what happened (as Fast Downward's do).

use std::process::ExitCode;

/// A plan was found, or a checked plan is valid.
pub const SUCCESS: u8 = 0;
/// No plan: the planner got stuck or proved none exists; or a checked plan is invalid.
pub const NO_PLAN: u8 = 1;
/// Bad input or usage: unreadable or invalid files, flags, impossible scenarios, I/O errors.
pub const BAD_INPUT: u8 = 2;
/// A search budget ran out before a plan or a proof was found.
pub const BUDGET_EXHAUSTED: u8 = 3;

/// The exit code as the process returns it.
pub fn code(c: u8) -> ExitCode {
    ExitCode::from(c)
}
