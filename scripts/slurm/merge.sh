#!/usr/bin/env bash
# Merges the shards of a bench.sbatch study into the whole suite's files:
#
#   scripts/slurm/merge.sh STUDY [OUT]     (default OUT: STUDY)
#
# STUDY is the REACH_OUT folder; its shards/ holds each task's files and manifest. This is
# `reach bench merge STUDY/shards --out OUT`, which writes OUT/bench.csv, summary.md and
# bench.png, the files a single-machine run of the suite writes, or refuses naming a missing
# shard (and the array index to resubmit), a shard there twice, or one of another suite.
# REACH_BIN: the reach binary (default: `reach` on PATH). Exit codes are reach's: 0 merged,
# 2 refused (nothing written), 4 merged but some plan failed the checker (a bug).
set -euo pipefail
[[ $# == 1 || $# == 2 ]] || {
  echo "usage: $0 STUDY [OUT]" >&2
  exit 2
}
STUDY=${1%/}
exec "${REACH_BIN:-reach}" bench merge "$STUDY/shards" --out "${2:-$STUDY}"
