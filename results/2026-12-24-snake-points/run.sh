# Fine-tune the shipped snake model to read 8 (P8) and 4 (P4) nearest surface points instead of
# 16, 15 000 iterations each, side by side; then their validation runs, then the time pairs next
# to the shipped model. With TEST_RUN=1 CAND=p8|p4: only the one test run of the chosen candidate.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
S=${SILRRT:-/tmp/silrrt-pts}
O=${O:-/tmp/pts}; mkdir -p "$O"
train() { # name points
  RAYON_NUM_THREADS=1 $S train --env snake --data data/sets/snake-train \
    --also-data data/sets/snake-train-hard --iterations 15000 --seed 0 --backend cpu \
    --init-model assets/models/snake --local-points "$2" --out "out/snake-$1" > "$O/train-$1.log" 2>&1
}
if [ -n "${TEST_RUN:-}" ]; then
  C=${CAND:?CAND=p8 or p4}
  SILRRT=$S scripts/validate.sh snake "out/snake-$C" "$C" "$O/test" test --update-provenance
  echo "$(date +%T) tested $C"
  SETS="test test-hard" SILRRT=$S scripts/time-pairs.sh snake "$O/test/time" \
    shipped=assets/models/snake "$C=out/snake-$C"
  echo TEST DONE
  exit 0
fi
if [ -z "${SKIP_TRAIN:-}" ]; then
  train p8 8 & train p4 4 & wait
  echo "$(date +%T) trained"
fi
for c in p8 p4; do
  SILRRT=$S scripts/validate.sh snake "out/snake-$c" "$c" "$O"
  echo "$(date +%T) validated $c"
done
[ -n "${SUCCESS_ONLY:-}" ] && exit 0
SILRRT=$S scripts/time-pairs.sh snake "$O/time" shipped=assets/models/snake ${TIMED:-p8=out/snake-p8 p4=out/snake-p4}
echo ALL DONE
