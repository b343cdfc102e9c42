#!/usr/bin/env bash
# Issue 18's time cells, the binary before (BEFORE) and after (AFTER) the change, run in turns:
# one pass of scripts/time-pairs.sh per binary, alternating, PASSES times; quiet machine, one thread.
#   BEFORE=/tmp/silrrt-head AFTER=/tmp/silrrt-proven SETS="validation validation-hard" time.sh OUT
# ENVS (default "rigid snake") picks the envs.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
out=${1:?output folder}
[ -z "${ANYWHERE:-}" ] && for pass in $(seq 1 "${PASSES:-2}"); do
  for env in ${ENVS:-rigid snake}; do
    for bin in BEFORE AFTER; do
      SILRRT=${!bin} PASSES=1 scripts/time-pairs.sh $env "$out/$bin-$pass" "$bin=assets/models/$env" | grep -v '^mean\|^ '
    done
  done
done
# The README's rows, after the change: the default and --mixture-draws-anywhere, one binary, in
# pairs (run as: ANYWHERE=1 AFTER=... SETS="test test-hard" time.sh OUT).
if [ -n "${ANYWHERE:-}" ]; then
  for env in rigid snake; do
    SILRRT=$AFTER PASSES=${PASSES:-2} scripts/time-pairs.sh $env "$out/anywhere" \
      "default=assets/models/$env" "anywhere=assets/models/$env,--mixture-draws-anywhere"
  done
fi
