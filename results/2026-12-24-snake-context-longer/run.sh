# Train the two-context-node snake model on for 15 000 iterations, at a constant rate (L) and
# annealed (A), side by side; then their validation runs, then the time pairs next to the shipped
# model. With TEST_RUN=1: only the one test run of the chosen candidate (L, see README.md).
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
S=${SILRRT:-/tmp/silrrt-ctx}
O=${O:-/tmp/ctxl}; mkdir -p "$O"
train() { # name schedule
  RAYON_NUM_THREADS=1 $S train --env snake --data data/sets/snake-train \
    --also-data data/sets/snake-train-hard --iterations 15000 --seed 0 --backend cpu \
    --init-model out/snake-c2 --lr-schedule "$2" --out "out/snake-c2-$1" > "$O/train-$1.log" 2>&1
}
if [ -n "${TEST_RUN:-}" ]; then
  SILRRT=$S scripts/validate.sh snake out/snake-c2-l c2l "$O/test" test --update-provenance
  echo "$(date +%T) tested c2l"
  SETS="test test-hard" SILRRT=$S scripts/time-pairs.sh snake "$O/test/time" \
    shipped=assets/models/snake l=out/snake-c2-l
  echo TEST DONE
  exit 0
fi
if [ -z "${SKIP_TRAIN:-}" ]; then
  train l constant & train a cosine & wait
  echo "$(date +%T) trained"
fi
for c in l a; do
  SILRRT=$S scripts/validate.sh snake "out/snake-c2-$c" "c2$c" "$O"
  echo "$(date +%T) validated c2$c"
done
[ -n "${SUCCESS_ONLY:-}" ] && exit 0
SILRRT=$S scripts/time-pairs.sh snake "$O/time" shipped=assets/models/snake ${TIMED:-l=out/snake-c2-l a=out/snake-c2-a}
echo ALL DONE
