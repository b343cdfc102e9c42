# Fine-tune the shipped snake model (G8) with its first causal decoder block alone: B1, 1000
# iterations at 1e-4 (G8's own recipe), and B3, 3000 at 1e-4, side by side; then their
# validation runs, then the time pairs next to the shipped model. With TEST_RUN=1 CAND=b1|b3:
# only the one test run of the chosen candidate.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
S=${SILRRT:-/tmp/silrrt-blocks}
O=${O:-/tmp/blocks}; mkdir -p "$O"
train() { # name iterations
  RAYON_NUM_THREADS=1 $S train --env snake --data data/sets/snake-train \
    --also-data data/sets/snake-train-hard --iterations "$2" --learning-rate 1e-4 --seed 0 \
    --backend cpu --init-model assets/models/snake --decoder-blocks 1 --out "out/snake-$1" \
    > "$O/train-$1.log" 2>&1
}
if [ -n "${TEST_RUN:-}" ]; then
  C=${CAND:?CAND=b1 or b3}
  SILRRT=$S scripts/validate.sh snake "out/snake-$C" "$C" "$O/test" test --update-provenance
  echo "$(date +%T) tested $C"
  SETS="test test-hard" SILRRT=$S scripts/time-pairs.sh snake "$O/test/time" \
    shipped=assets/models/snake "$C=out/snake-$C"
  echo TEST DONE
  exit 0
fi
if [ -z "${SKIP_TRAIN:-}" ]; then
  train b1 1000 & train b3 3000 & wait
  echo "$(date +%T) trained"
fi
for c in b1 b3; do
  SILRRT=$S scripts/validate.sh snake "out/snake-$c" "$c" "$O"
  echo "$(date +%T) validated $c"
done
[ -n "${SUCCESS_ONLY:-}" ] && exit 0
SILRRT=$S scripts/time-pairs.sh snake "$O/time" shipped=assets/models/snake ${TIMED:-b1=out/snake-b1 b3=out/snake-b3}
echo ALL DONE
