//! The end-to-end tests of the `reach` binary, in one test binary (compiled and linked once,
//! not once per file). A module's tests are picked by its path: `cargo test --test all
//! errors::` runs tests/all/errors.rs.

mod auto_cli;
mod bench_cli;
mod bench_merge;
mod bench_progress;
mod bench_vary;
mod budgets;
mod cli;
mod cli_render;
mod doc_paths;
mod errors;
mod faults;
mod fuzz_corpus;
mod gen_cli;
mod input_caps;
mod internal_errors;
mod maps;
mod motion_cli;
mod objective_cli;
mod plan_interchange;
mod support;
mod view;
