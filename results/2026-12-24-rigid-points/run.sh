# Fine-tune the shipped rigid model briefly (1000 iterations at 1e-4) to read 4 (R4) or its own
# 8 (R8) nearest surface points, side by side; then their validation runs, then the time pairs
# next to the shipped model. With TEST_RUN=1 CAND=r4|r8: only the one test run of the chosen one.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
S=${SILRRT:-/tmp/silrrt-pts}
O=${O:-/tmp/rpts}; mkdir -p "$O"
train() { # name points
  RAYON_NUM_THREADS=1 $S train --env rigid --data data/sets/rigid-train \
    --also-data data/sets/rigid-train-hard --iterations 1000 --learning-rate 1e-4 --seed 0 --backend cpu \
    --init-model assets/models/rigid --local-points "$2" --out "out/rigid-$1" > "$O/train-$1.log" 2>&1
}
if [ -n "${TEST_RUN:-}" ]; then
  C=${CAND:?CAND=r4 or r8}
  SILRRT=$S scripts/validate.sh rigid "out/rigid-$C" "$C" "$O/test" test --update-provenance
  echo "$(date +%T) tested $C"
  SETS="test test-hard" SILRRT=$S scripts/time-pairs.sh rigid "$O/test/time" \
    shipped=assets/models/rigid "$C=out/rigid-$C"
  echo TEST DONE
  exit 0
fi
if [ -z "${SKIP_TRAIN:-}" ]; then
  train r4 4 & train r8 8 & wait
  echo "$(date +%T) trained"
fi
for c in r4 r8; do
  SILRRT=$S scripts/validate.sh rigid "out/rigid-$c" "$c" "$O"
  echo "$(date +%T) validated $c"
done
[ -n "${SUCCESS_ONLY:-}" ] && exit 0
SILRRT=$S scripts/time-pairs.sh rigid "$O/time" shipped=assets/models/rigid ${TIMED:-r4=out/rigid-r4 r8=out/rigid-r8}
echo ALL DONE
