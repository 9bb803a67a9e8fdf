#!/usr/bin/env bash
# The lint gates that build into target/debug (check and doc builds): clippy of the
# workspace, its docs with warnings denied, then crates/reach-py's own lint
# (scripts/ci/python-test.sh lint). .ci/run runs this beside `cargo build --release`, whose
# build directory (target/release) cargo locks apart from target/debug; each step prints its
# seconds.
set -euo pipefail
cd "$(dirname "$0")/../.."
export CARGO_TERM_COLOR=never

timed() { # WHAT COMMAND...
  local what=$1 start=$SECONDS
  shift
  "$@"
  echo "-- $what: $((SECONDS - start)) s"
}

echo "== clippy"
timed clippy cargo clippy --workspace --all-targets --locked -- -D warnings -D clippy::incompatible_msrv
echo "== doc"
RUSTDOCFLAGS="-D warnings" timed doc cargo doc --workspace --no-deps --locked
echo "== python lint: fmt, clippy, lock and features of crates/reach-py"
timed "python lint" bash scripts/ci/python-test.sh lint
