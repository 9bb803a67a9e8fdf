#!/usr/bin/env bash
# One task of a `reach bench` job array: array task I of N runs block I of the suite and
# writes it, with its manifest, to $REACH_OUT/shards/. See docs/cluster.md.
#
#   mkdir -p study/logs
#   REACH_BIN=$PWD/target/release/reach REACH_OUT=$PWD/study \
#     sbatch --array=1-100 --output='study/logs/%x-%A_%a.out' scripts/slurm/bench.sbatch \
#       --gen 0,100000 --planners greedy,greedy-recover --max-seconds 10
#   scripts/slurm/merge.sh study        # reach bench merge study/shards --out study
#
# The arguments are `reach bench`'s (suite, planners, constraints, budget), without --shard,
# --out or --jobs: this script sets those. Environment (sbatch passes the submitting shell's):
#   REACH_BIN        the reach binary (default: `reach` on PATH)
#   REACH_OUT        the study's folder (default: ./reach-bench in the submit folder)
#   REACH_SHARDS     how many shards the study has (default: the first array's task count)
#   REACH_SHARD_BASE the array index of shard 1 (default: the first array's lowest index)
# The first task to start records N, the base and the arguments in $REACH_OUT/array.env; a
# later submission into the same folder (to rerun failed tasks: sbatch --array=17,203 ...)
# takes N and the base from there, and must pass the same arguments. reach reads the array
# variables itself (--shard slurm) when this array is the study's; otherwise (a rerun, or a
# study submitted in parts) it is told the study's shape (--shard slurm/N@B).
#
#SBATCH --job-name=reach-bench
#SBATCH --array=1-4
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=1536M
#SBATCH --time=01:00:00
#SBATCH --output=reach-bench-%A_%a.out
set -euo pipefail

fail() {
  echo "bench.sbatch: $*" >&2
  exit 2
}

[[ -n ${SLURM_ARRAY_TASK_ID:-} ]] || fail "not a job-array task (submit with sbatch --array=1-N)"
for a in "$@"; do
  case $a in
  --shard | --shard=* | --out | --out=* | --jobs | --jobs=*)
    fail "\`$a\`: bench.sbatch sets --shard, --out and --jobs itself"
    ;;
  esac
done
BIN=${REACH_BIN:-reach}
command -v "$BIN" >/dev/null || fail "no reach binary \`$BIN\` (set REACH_BIN)"
OUT=${REACH_OUT:-${SLURM_SUBMIT_DIR:-$PWD}/reach-bench}
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
ARGS=$(printf '%q ' "$@")

# The array's shape: from array.env when an earlier task recorded it, else from this array.
ARRAY_ENV=$OUT/array.env
if [[ ! -e $ARRAY_ENV ]]; then
  [[ ${SLURM_ARRAY_TASK_STEP:-1} == 1 ]] ||
    fail "the array's step is ${SLURM_ARRAY_TASK_STEP}; use consecutive indices (--array=1-N)"
  tmp=$ARRAY_ENV.$SLURM_JOB_ID.tmp
  {
    printf 'shards=%q\n' "${REACH_SHARDS:-$SLURM_ARRAY_TASK_COUNT}"
    printf 'base=%q\n' "${REACH_SHARD_BASE:-$SLURM_ARRAY_TASK_MIN}"
    printf 'args=(%s)\n' "$ARGS"
    printf 'first_job=%q\n' "${SLURM_ARRAY_JOB_ID}"
  } >"$tmp"
  # A hard link appears whole or not at all: of tasks starting together, one wins.
  ln "$tmp" "$ARRAY_ENV" 2>/dev/null || true
  rm -f "$tmp"
fi
shards='' base='' args=() first_job=''
# shellcheck disable=SC1090
source "$ARRAY_ENV"
[[ $(printf '%q ' "${args[@]}") == "$ARGS" ]] ||
  fail "$ARRAY_ENV was written for the arguments \`${args[*]}\` (job $first_job), not \`$*\`; use another REACH_OUT"
[[ -z ${REACH_SHARDS:-} || $REACH_SHARDS == "$shards" ]] ||
  fail "REACH_SHARDS=$REACH_SHARDS but $ARRAY_ENV says $shards shards"
SHARD=$((SLURM_ARRAY_TASK_ID - base + 1))
((SHARD >= 1 && SHARD <= shards)) ||
  fail "array index $SLURM_ARRAY_TASK_ID is outside shards 1..$shards (index $base is shard 1)"

DIR=$OUT/shards
mkdir -p "$DIR"
JOBS=${SLURM_CPUS_PER_TASK:-1}
if [[ $shards == "$SLURM_ARRAY_TASK_COUNT" && $base == "$SLURM_ARRAY_TASK_MIN" &&
  ${SLURM_ARRAY_TASK_STEP:-1} == 1 &&
  ${SLURM_ARRAY_TASK_MAX:-$SLURM_ARRAY_TASK_MIN} -ge $SLURM_ARRAY_TASK_MIN &&
  $((${SLURM_ARRAY_TASK_MAX:-0} - SLURM_ARRAY_TASK_MIN + 1)) == "$SLURM_ARRAY_TASK_COUNT" ]]; then
  SHARD_SPEC=slurm
else
  SHARD_SPEC=slurm/$shards@$base
fi

echo "bench.sbatch: shard $SHARD/$shards (job ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}) on $(hostname) with $JOBS cpus at $(date -u +%FT%TZ)"
echo "bench.sbatch: $BIN bench $* --shard $SHARD_SPEC --jobs $JOBS --out $DIR"
start=$SECONDS
rc=0
"$BIN" bench "$@" --shard "$SHARD_SPEC" --jobs "$JOBS" --out "$DIR" || rc=$?
echo "bench.sbatch: shard $SHARD/$shards exit $rc after $((SECONDS - start)) s"
exit "$rc"
