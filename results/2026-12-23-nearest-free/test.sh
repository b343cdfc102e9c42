#!/usr/bin/env bash
# The one run on the test sets of the free test from the nearest node (the release build of the
# code that makes it the default, /tmp/silrrt-nfinal): the shipped models on test (writing their
# provenance's test fields) and test-hard (cap 500), the paper-faithful models on test-hard, the
# headline bench, then issue 18's test cells against the binary before (time pairs, in turns).
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
export SILRRT=${SILRRT:-/tmp/silrrt-nfinal}
O=${O:-results/2026-12-23-nearest-free/test}
mkdir -p "$O"
for env in 2d rigid 3d snake; do
  RAYON_NUM_THREADS=1 scripts/validate.sh $env assets/models/$env shipped "$O" test --update-provenance
  RAYON_NUM_THREADS=1 $SILRRT evaluate --set data/sets/$env-test-hard --model assets/models/$env-paper \
    --trials 3 --backend cpu --max-samples 500 --records "$O/paper-$env-test-hard.json" \
    > "$O/paper-$env-test-hard.log" 2>&1
  echo "$(date +%T) $env done"
done
$SILRRT bench --env all --set test --planners sil-rrt-star-paper,sil-rrt-star --trials 3 --backend cpu \
  --out results/2026-12-23-nearest-free/bench > "$O/bench.log" 2>&1
echo "$(date +%T) bench done"
BEFORE=${BEFORE:-/tmp/silrrt-proven} AFTER=$SILRRT SETS="test test-hard" PASSES=2 \
  results/2026-12-23-proven-free/time.sh results/2026-12-23-nearest-free/time-test
echo "$(date +%T) TEST DONE"
