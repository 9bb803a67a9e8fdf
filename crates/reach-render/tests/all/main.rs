//! reach-render's integration tests, one test binary (one link instead of one per file). A
//! module's tests are picked by its path: `cargo test -p reach-render --test all golden::`.

mod common;
mod diff;
mod ghosts;
mod golden;
mod render;
mod smooth;
mod smooth_golden;
