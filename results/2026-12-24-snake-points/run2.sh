# Fine-tune the shipped snake model to read 8 (G8) and 4 (G4) nearest surface points instead of
# 16, 1000 iterations at 1e-4 each, side by side; then their validation runs, then the time pairs next
# to the shipped model. With TEST_RUN=1 CAND=g8|g4: only the one test run of the chosen candidate.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
S=${SILRRT:-/tmp/silrrt-pts}
O=${O:-/tmp/pts2}; mkdir -p "$O"
train() { # name points
  RAYON_NUM_THREADS=1 $S train --env snake --data data/sets/snake-train \
    --also-data data/sets/snake-train-hard --iterations 1000 --learning-rate 1e-4 --seed 0 --backend cpu \
    --init-model assets/models/snake --local-points "$2" --out "out/snake-$1" > "$O/train-$1.log" 2>&1
}
if [ -n "${TEST_RUN:-}" ]; then
  C=${CAND:?CAND=g8 or g4}
  SILRRT=$S scripts/validate.sh snake "out/snake-$C" "$C" "$O/test" test --update-provenance
  echo "$(date +%T) tested $C"
  SETS="test test-hard" SILRRT=$S scripts/time-pairs.sh snake "$O/test/time" \
    shipped=assets/models/snake "$C=out/snake-$C"
  echo TEST DONE
  exit 0
fi
if [ -z "${SKIP_TRAIN:-}" ]; then
  train g8 8 & train g4 4 & wait
  echo "$(date +%T) trained"
fi
for c in g8 g4; do
  SILRRT=$S scripts/validate.sh snake "out/snake-$c" "$c" "$O"
  echo "$(date +%T) validated $c"
done
[ -n "${SUCCESS_ONLY:-}" ] && exit 0
SILRRT=$S scripts/time-pairs.sh snake "$O/time" shipped=assets/models/snake ${TIMED:-g8=out/snake-g8 g4=out/snake-g4}
echo ALL DONE
