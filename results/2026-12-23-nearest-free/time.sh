#!/usr/bin/env bash
# The rule's time pairs: the default and the probe (SILRRT_PROBE_NEAREST=1), the same binary, in
# pairs, one thread, two passes (SETS="test test-hard" for the test cells).
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
out=${1:?output folder}
for env in rigid snake; do
  SILRRT=${SILRRT:-silrrt} PASSES=${PASSES:-2} scripts/time-pairs.sh $env "$out" \
    "default=assets/models/$env" "nearest=assets/models/$env,SILRRT_PROBE_NEAREST=1"
done
