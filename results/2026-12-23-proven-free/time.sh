#!/usr/bin/env bash
# Issue 18's time cells, the binary before (BEFORE) and after (AFTER) the change, run in turns:
# one pass of scripts/time-pairs.sh per binary, alternating, PASSES times; quiet machine, one thread.
#   BEFORE=/tmp/silrrt-head AFTER=/tmp/silrrt-proven SETS="validation validation-hard" time.sh OUT
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
out=${1:?output folder}
for pass in $(seq 1 "${PASSES:-2}"); do
  for env in rigid snake; do
    for bin in BEFORE AFTER; do
      SILRRT=${!bin} PASSES=1 scripts/time-pairs.sh $env "$out/$bin-$pass" "$bin=assets/models/$env" | grep -v '^mean\|^ '
    done
  done
done
