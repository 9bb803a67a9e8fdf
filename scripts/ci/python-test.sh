#!/usr/bin/env bash
# The Python module's checks, as a user meets the module: a fresh virtual environment,
# `pip wheel ./crates/reach-py` (maturin builds the wheel: PyO3, rust-numpy and the module,
# on the crates the root's release build compiled) and `pip install ./crates/reach-py`, the
# pytest suite against the `reach` binary of this checkout, the type stub against the built
# module, and examples/quickstart.ipynb executed (written executed to out/quickstart.ipynb, a
# CI artifact); and the source distribution (`maturin sdist`) holds everything a build
# reads: it installs into a second fresh environment.
# Run from anywhere; needs python3 (3.9+) with its venv module, and installs Debian's
# python3-venv when that is missing.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
export CARGO_TERM_COLOR=never PIP_DISABLE_PIP_VERSION_CHECK=1
manifest=crates/reach-py/Cargo.toml

# Wall-clock seconds of one step, printed once it ends.
timed() {
  local what=$1 start=$SECONDS
  shift
  "$@"
  echo "-- $what: $((SECONDS - start)) s"
}

# crates/reach-py is a member of the root workspace (one Cargo.lock, one set of profiles,
# one target/): the wheel's build reuses the crates the root's release build compiled,
# reach-core, reach-render and reach-bench among them, when their features are the same on
# both sides (checked below), and compiles only PyO3, rust-numpy and the module itself. Its
# fmt and clippy are the root's (`cargo fmt --all`, `cargo clippy --workspace` in .ci/run).

echo "== python: the crates the binary and the module both build have the same features (compiled once)"
# A crate whose features differ between the two builds is compiled twice, and with it every
# crate above it (serde's or nalgebra's: 90 s of CI; reach-core's: our crates again). The
# cure is a features-only dependency in the root Cargo.toml or in crates/reach-py/Cargo.toml
# (both hold a list).
tree() { cargo tree --locked -e normal,build --prefix none -f '{p} {f}' "$@"; }
ROOT_TREE=$(tree) PY_TREE=$(tree --manifest-path "$manifest") python3 - <<'PY'
import os, re, sys
def features(var):
    out = {}
    for line in os.environ[var].splitlines():
        line = re.sub(r" \(\*\)$", "", line.strip())  # (*): printed in full before
        m = re.match(r"(\S+ v\S+)(?: \([^)]*\))*(?: (\S+))?$", line.strip())
        if m:
            out.setdefault(m[1], set()).add(m[2] or "")
    return out
root, py = features("ROOT_TREE"), features("PY_TREE")
shared = sorted(set(root) & set(py))
if not shared:
    sys.exit("cargo tree printed no crate both builds compile")
drift = [n for n in shared if root[n] != py[n]]
for n in drift:
    print(f"{n}: the root builds it with {sorted(root[n])}, crates/reach-py with {sorted(py[n])}",
          file=sys.stderr)
if drift:
    sys.exit(1)
print(f"{len(shared)} crates both build, with the same features")
PY

# The reach binary the tests compare with: REACH_BIN when set (.ci/run's, built by its test
# stage), else the release build of this checkout.
if [ -z "${REACH_BIN:-}" ]; then
  echo "== python: the reach binary the tests compare with"
  cargo build --release --locked
  REACH_BIN=$root/target/release/reach
fi

tmp=$(mktemp -d "${TMPDIR:-/tmp}/reachbot-ci.XXXXXX")
# Steps run beside others: each in its own process group (pip, maturin and cargo stop
# together on any exit), its output printed when it is waited for.
declare -A bg_pid bg_start
beside() { # NAME COMMAND...
  local name=$1
  shift
  setsid "$@" >"$tmp/$name.log" 2>&1 &
  bg_pid[$name]=$! bg_start[$name]=$SECONDS
}
await() { # NAME LABEL WHAT-IT-RAN-BESIDE
  local rc=0
  wait "${bg_pid[$1]}" || rc=$?
  unset "bg_pid[$1]"
  cat "$tmp/$1.log"
  echo "-- $2: $((SECONDS - bg_start[$1])) s (beside $3)"
  [ "$rc" = 0 ] || {
    echo "$2 failed (exit $rc)"
    exit 1
  }
}
trap 'for p in "${bg_pid[@]}"; do kill -- -"$p" 2>/dev/null; done; rm -rf "$tmp"' EXIT

# A fresh virtual environment at $1. Debian's own python3 has no venv module (nor
# ensurepip) until python3-venv is installed.
new_venv() {
  if ! python3 -m venv "$1" 2>/dev/null; then
    echo "python3 -m venv failed: installing Debian's python3-venv"
    rm -rf "$1"
    apt-get update -qq && apt-get install -y -qq python3-venv >/dev/null
    python3 -m venv "$1"
  fi
}
venv=$tmp/venv
new_venv "$venv"
py=$venv/bin/python
"$py" --version

echo "== python: pip wheel ./crates/reach-py builds one abi3 wheel (the test tools install beside it)"
# What a user building a wheel to install elsewhere runs. maturin compiles the module here
# (one core most of the time: reach-core), while pip downloads and unpacks the test tools
# into the venv beside it (network and one core); `pip install ./crates/reach-py` below then
# finds target/ up to date and costs the packaging only.
beside tools "$py" -m pip install --quiet -r crates/reach-py/tests/requirements.txt
timed "pip wheel ./crates/reach-py" "$py" -m pip wheel --no-deps --quiet -w "$tmp/wheel" ./crates/reach-py
await tools "test tools" "pip wheel"
wheel=$(echo "$tmp"/wheel/reachbot-*-abi3-*.whl)
[ -f "$wheel" ] || {
  echo "pip wheel wrote no abi3 wheel: $(ls "$tmp/wheel")"
  exit 1
}
# Listed once into a file: `zipfile -l | grep -q` fails under pipefail whenever grep stops
# reading before the listing is written (a broken pipe; seen with the machine loaded).
"$py" -m zipfile -l "$wheel" >"$tmp/wheel.txt"
grep -q "reachbot/_native" "$tmp/wheel.txt" || {
  echo "$wheel lacks the native module"
  exit 1
}
# The licence texts the manifests declare ("MIT OR Apache-2.0"), in the wheel's .dist-info.
for licence in LICENSE-MIT LICENSE-APACHE; do
  grep -q "\.dist-info/licenses/$licence " "$tmp/wheel.txt" || {
    echo "$wheel lacks $licence"
    exit 1
  }
done
echo "wheel: $(basename "$wheel")"

echo "== python: pip install ./crates/reach-py"
timed "pip install ./crates/reach-py" "$py" -m pip install ./crates/reach-py

echo "== python: the source distribution builds and installs on its own"
(cd crates/reach-py && "$venv/bin/maturin" sdist --out "$tmp/sdist")
sdist=$(echo "$tmp"/sdist/reachbot-*.tar.gz)
# What the build reads outside Rust sources: the bundled font (include_bytes!), the lock.
tar tzf "$sdist" >"$tmp/sdist.txt"
for needed in crates/reach-render/fonts/DejaVuSans.ttf crates/reach-py/Cargo.toml Cargo.lock; do
  grep -qx "reachbot-[^/]*/$needed" "$tmp/sdist.txt" || {
    echo "$sdist lacks $needed"
    exit 1
  }
done
new_venv "$tmp/venv-sdist"
# Built in a temporary folder from the sdist's own files, into this checkout's target/: its
# crates sit at the same paths relative to its workspace root as here, so cargo takes them
# for the crates the wheel's build compiled and compiles nothing, once it has found every
# file each crate's build read (rustc's dep-info: sources, include_bytes! data such as the
# bundled font, build scripts' inputs) in the sdist, with its manifests and lock accepted.
# A file missing from it makes cargo compile that crate from the sdist, and fail.
timed "pip install the sdist" env CARGO_TARGET_DIR="$root/target" \
  "$tmp/venv-sdist/bin/python" -m pip install --quiet "$sdist"

echo "== python: the type stub matches the module"
"$py" -m mypy.stubtest reachbot
"$py" -m mypy --strict --no-incremental -p reachbot

echo "== python: pytest"
# From the folder of the tests, so that `import reachbot` finds the installed module only.
export REACH_BIN
(cd crates/reach-py && timed pytest "$py" -m pytest -p no:cacheprovider)

echo "== python: examples/quickstart.ipynb"
timed notebook "$py" scripts/ci/execute_notebook.py examples/quickstart.ipynb out/quickstart.ipynb \
  --animations 2

echo "== python: the module from the source distribution"
# Away from the checkout, so that nothing but the installed module is imported.
(cd "$tmp" && "$tmp/venv-sdist/bin/python" - "$root/scenarios/cluttered.ron" <<'PY'
import sys, reachbot
plan = reachbot.Scenario.load(sys.argv[1]).plan(planner="greedy")
plan.check()
frame = plan.frame(0)  # text drawn with the bundled font
print(f"from the sdist: {plan.actions} actions, frame {frame.shape}, {reachbot.__file__}")
PY
)
