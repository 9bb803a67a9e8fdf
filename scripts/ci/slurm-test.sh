#!/usr/bin/env bash
# The job-array test, one line from .ci/run:  bash scripts/ci/slurm-test.sh
#
# Starts a one-node Slurm cluster on localhost (scripts/slurm/local-cluster.sh; installs
# slurm-wlm and munge first if missing, as root), submits a 4-task array of a small suite
# with scripts/slurm/bench.sbatch (reach takes its shard from the array's variables, --shard
# slurm), waits for it (bounded), merges the shards (scripts/slurm/merge.sh, that is `reach
# bench merge`) and compares bench.csv, bench.png and summary.md with a single-machine run of
# the same suite, byte for byte (but the summary's wall-time line; the suite is run with
# --no-timing and an expansion budget, so its rows do not depend on the machine). Then checks
# that merging refuses a missing shard (naming the array index to resubmit) and a shard
# there twice, that a stepped array is refused by reach itself, and that resubmitting one
# task of the array (--shard slurm/N@B) restores the study. Stops the daemons it started,
# also on failure. Needs root (to install the packages, and to start munged as the munge
# user and slurmd as root): as another user it fails at once (exit 1), saying so, before
# building or starting anything.
#
# Environment: REACH_BIN (default: build target/release/reach from this checkout);
# REACH_SLURM_TEST_TIMEOUT (seconds to wait for each array, default 300); REACH_SLURM_PORT
# (default 6827, away from a developer's cluster on Slurm's usual 6817).
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT=$PWD
T0=$SECONDS
TIMEOUT=${REACH_SLURM_TEST_TIMEOUT:-300}
SUITE=(--gen "0,8" --planners "greedy,greedy-recover" --max-expansions 50000 --no-timing)
MAPS=8 PLANNERS=2 TASKS=4
PASSED=0

say() { echo "slurm-test: $*"; }
ok() {
  PASSED=$((PASSED + 1))
  say "ok: $*"
}
fail() {
  say "FAILED: $*" >&2
  exit 1
}
lap() {
  say "$1: $((SECONDS - LAP)) s"
  LAP=$SECONDS
}
LAP=$SECONDS

[[ $(id -u) == 0 ]] ||
  fail "needs root: it installs slurm-wlm and munge with apt when missing, starts munged as the munge user and slurmd as root (run it as root, or in CI)"

if [[ -z ${REACH_BIN:-} ]]; then
  cargo build --release --locked --bin reach
  REACH_BIN=$ROOT/target/release/reach
  lap "release build"
fi
[[ -x $REACH_BIN ]] || fail "no reach binary at $REACH_BIN"

WORK=$(mktemp -d /tmp/reach-slurm-test.XXXXXX)
chmod 755 "$WORK" # munged (its own user) must reach its socket inside
export REACH_SLURM_DIR=$WORK/cluster
export REACH_SLURM_PORT=${REACH_SLURM_PORT:-6827}
export SLURM_CONF=$REACH_SLURM_DIR/slurm.conf
STUDY=$WORK/study
cleanup() {
  local rc=$?
  if [[ $rc != 0 ]]; then
    for f in "$STUDY"/logs/*.out "$REACH_SLURM_DIR"/slurmctld.log "$REACH_SLURM_DIR"/slurmd.log; do
      [[ -r $f ]] || continue
      echo "---- last lines of $f" >&2
      tail -20 "$f" >&2
    done
  fi
  scripts/slurm/local-cluster.sh stop || rc=1
  rm -rf "$WORK"
  exit "$rc"
}
trap cleanup EXIT

scripts/slurm/local-cluster.sh start
lap "install (if needed) and cluster start"

# Waits (bounded) until JOB has left the queue.
wait_job() {
  local deadline=$((SECONDS + TIMEOUT))
  while [[ -n $(timeout 10 squeue -h -j "$1" -o %i 2>/dev/null) ]]; do
    ((SECONDS < deadline)) || fail "job $1 still queued or running after $TIMEOUT s"
    sleep 0.5
  done
}
# "COUNT STATE EXIT" for each kind of end of JOB's tasks (finished jobs stay in scontrol for
# MinJobAge, 300 s).
job_states() {
  timeout 10 scontrol -o show job "$1" |
    sed -n 's/.* JobState=\([A-Z_]*\) .* ExitCode=\([0-9:]*\) .*/\1 \2/p' | sort | uniq -c | xargs
}

# Submits bench.sbatch with ARRAY and waits until the array has left the queue; then every
# task must have completed with exit 0.
run_array() {
  local array=$1 job states
  mkdir -p "$STUDY/logs"
  job=$(REACH_BIN=$REACH_BIN REACH_OUT=$STUDY timeout 30 sbatch --parsable --array="$array" --chdir="$WORK" \
    --output="$STUDY/logs/%x-%A_%a.out" scripts/slurm/bench.sbatch "${SUITE[@]}")
  job=${job%%;*}
  say "submitted array $array as job $job"
  wait_job "$job"
  states=$(job_states "$job")
  say "job $job: $states"
  [[ $states == "$2 COMPLETED 0:0" ]] ||
    fail "job $job: expected $2 tasks COMPLETED with exit 0"
}

run_array "1-$TASKS" "$TASKS"
lap "4-task array"
SHARDS=$STUDY/shards
# Top level only: on Unix each output is a link into its set's hidden folder.
[[ $(find "$SHARDS" -maxdepth 1 -name 'bench.shard-*-of-4.ron' | wc -l) == "$TASKS" ]] ||
  fail "expected $TASKS shard manifests in $SHARDS"
grep -q -- "--shard slurm --jobs" "$STUDY"/logs/*.out || fail "the array's tasks did not run with --shard slurm"
ok "the 4-task array completed, one shard manifest per task, shards from the array's variables"

# The merge equals a single-machine run of the same suite.
same_as_single() {
  local dir=$1 f
  for f in bench.csv bench.png; do
    cmp "$WORK/single/$f" "$dir/$f" || fail "$dir/$f differs from the single-machine run's"
  done
  diff -u <(sed '$d' "$WORK/single/summary.md") <(sed '$d' "$dir/summary.md") ||
    fail "$dir/summary.md differs from the single-machine run's (the wall-time line aside)"
}
REACH_BIN=$REACH_BIN scripts/slurm/merge.sh "$STUDY"
"$REACH_BIN" bench "${SUITE[@]}" --out "$WORK/single" >/dev/null
[[ $(wc -l <"$WORK/single/bench.csv") == $((MAPS * PLANNERS + 1)) ]] || fail "single run: not $MAPS x $PLANNERS rows"
same_as_single "$STUDY"
ok "merged bench.csv, bench.png = the single-machine run's, summary.md too but for the wall time ($((MAPS * PLANNERS)) rows)"

# A missing shard: the merge names it and the array index to resubmit, and writes nothing.
mkdir "$WORK/away"
mv "$SHARDS/bench.shard-3-of-4.ron" "$WORK/away/"
if msg=$(REACH_BIN=$REACH_BIN scripts/slurm/merge.sh "$STUDY" "$WORK/x" 2>&1); then fail "merge accepted a study without shard 3"; fi
[[ $msg == "reach: error: shard 3 of 4 is missing from $SHARDS (Slurm array index 3 to resubmit)" ]] ||
  fail "merge said: $msg"
[[ ! -e $WORK/x ]] || fail "a refused merge wrote $WORK/x"
ok "merge refuses a missing shard: $msg"
mv "$WORK/away/bench.shard-3-of-4.ron" "$SHARDS/"
# A shard there twice (a copy of shard 2 in another folder).
mkdir "$WORK/copy"
cp "$SHARDS"/bench.shard-2-of-4.* "$WORK/copy/"
if msg=$("$REACH_BIN" bench merge "$SHARDS" "$WORK/copy" --out "$WORK/x" 2>&1); then fail "merge accepted shard 2 twice"; fi
# (The two are named in path order.)
[[ $msg == "reach: error: shard 2 of 4 is there twice: $WORK/copy/bench.shard-2-of-4.ron and $SHARDS/bench.shard-2-of-4.ron" ]] ||
  fail "merge said: $msg"
ok "merge refuses a shard there twice"
lap "merge checks"

# A stepped array, submitted straight to reach: every task refuses it (exit 2).
job=$(timeout 30 sbatch --parsable --array=0-4:2 --chdir="$WORK" --output="$STUDY/logs/stepped-%A_%a.out" \
  --wrap "$(printf '%q ' "$REACH_BIN" bench "${SUITE[@]}" --shard slurm --out "$WORK/stepped")")
job=${job%%;*}
wait_job "$job"
states=$(job_states "$job")
[[ $states == "3 FAILED 2:0" ]] || fail "stepped array job $job: $states, not 3 tasks FAILED with exit 2"
grep -q "the job array steps by 2 (SLURM_ARRAY_TASK_STEP=2" "$STUDY/logs/stepped-${job}_2.out" ||
  fail "stepped array task 2 said: $(cat "$STUDY/logs/stepped-${job}_2.out")"
[[ ! -e $WORK/stepped ]] || fail "a refused stepped task wrote $WORK/stepped"
ok "reach refuses a stepped array (--array=0-4:2): $(cat "$STUDY/logs/stepped-${job}_2.out")"

# Rerun only task 3 (its files removed): the one-task array takes the study's shape from
# array.env and passes it as --shard slurm/4@1.
rm "$SHARDS"/*shard-3-of-4.*
run_array 3 1
grep -q -- "--shard slurm/4@1 --jobs" "$STUDY"/logs/*_3.out || fail "the rerun did not run with --shard slurm/4@1"
REACH_BIN=$REACH_BIN scripts/slurm/merge.sh "$STUDY" "$WORK/rerun"
same_as_single "$WORK/rerun"
ok "resubmitting task 3 alone (--shard slurm/4@1) restores the study"
lap "stepped array and rerun"

say "$PASSED passed, 0 failed"
say "total $((SECONDS - T0)) s"
