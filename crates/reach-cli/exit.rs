//! Exit codes, in bands that tell apart what happened (as Fast Downward's do).

use std::process::ExitCode;

/// A plan was found, or a checked plan is valid.
pub const SUCCESS: u8 = 0;
/// No plan: the planner got stuck or proved none exists; or a checked plan is invalid.
pub const NO_PLAN: u8 = 1;
/// Bad input or usage: unreadable or invalid files, flags, impossible scenarios.
pub const BAD_INPUT: u8 = 2;
/// A search budget ran out before a plan or a proof was found.
pub const BUDGET_EXHAUSTED: u8 = 3;
/// A bug in `reach`: a planner's plan failed the built-in re-check, or the program panicked.
pub const INTERNAL_ERROR: u8 = 4;

/// The machine refused, not the input: the disk or quota full, permission denied, a
/// read-only folder, or the output set locked by another run. The same command may succeed
/// once that is fixed; the outputs under their final names are as before (one whole set).
pub const MACHINE: u8 = 5;

/// What every report of a bug ends with.
pub const REPORT_REQUEST: &str =
    "this is a bug in reach: please report it, with the command line and its input files";

/// An error that is a bug in `reach`, not in its input: exits [`INTERNAL_ERROR`].
#[derive(Debug)]
pub struct InternalError(pub String);

impl std::fmt::Display for InternalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "internal error: {}; {REPORT_REQUEST}", self.0)
    }
}

impl std::error::Error for InternalError {}

/// The exit code as the process returns it.
pub fn code(c: u8) -> ExitCode {
    ExitCode::from(c)
}

/// Whether an operating system error is the machine's (exit [`MACHINE`]) rather than the
/// input's: no space, no quota, no permission, a read-only file system, a failing device.
fn machine_io(e: &std::io::Error) -> bool {
    use std::io::ErrorKind as K;
    matches!(
        e.kind(),
        K::StorageFull
            | K::QuotaExceeded
            | K::PermissionDenied
            | K::ReadOnlyFilesystem
            | K::FileTooLarge
    ) || e.raw_os_error() == Some(5) // EIO
}

/// Whether an error is a failure of the machine rather than of the input: some cause in its
/// chain is an operating system error of that kind (the libraries' I/O errors hold it as a
/// field, not a source), or an output set locked by another run.
pub fn is_machine_failure(e: &anyhow::Error) -> bool {
    use reach_core::OutputError;
    e.chain().any(|c| {
        if let Some(o) = c.downcast_ref::<OutputError>() {
            return matches!(o, OutputError::Busy { .. } | OutputError::TooMany { .. })
                || o.io_error().is_some_and(machine_io);
        }
        let io = c.downcast_ref::<std::io::Error>().or_else(|| {
            use reach_bench::report::ReportError;
            use reach_render::RenderError;
            let render =
                c.downcast_ref::<RenderError>()
                    .or(match c.downcast_ref::<ReportError>() {
                        // Transparent: the chain skips the render error inside.
                        Some(ReportError::Plot(r)) => Some(r),
                        _ => None,
                    });
            match render {
                Some(RenderError::Io { cause, .. }) => Some(cause),
                _ => match (
                    c.downcast_ref::<reach_core::PlanFileError>(),
                    c.downcast_ref::<reach_core::InputError>(),
                ) {
                    (Some(reach_core::PlanFileError::Io { cause, .. }), _)
                    | (_, Some(reach_core::InputError::Read { cause, .. })) => Some(cause),
                    _ => None,
                },
            }
        });
        io.is_some_and(machine_io)
    })
}

/// An input's error as the binary reports it: the plan, scenario or trajectory file's own
/// error (so that [`is_machine_failure`] sees an I/O cause), else the reading error.
pub fn input_error(e: reach_core::InputError) -> anyhow::Error {
    use reach_core::InputError as E;
    match e {
        E::Plan(e) => e.into(),
        E::Scenario(e) => e.into(),
        E::Trajectory(e) => e.into(),
        e => e.into(),
    }
}
