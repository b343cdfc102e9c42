# Round 3 (README.md): the shipped snake model's gentle 8-point fine-tuning longer (H3: 3000
# iterations at 1e-4) and shorter (HS: 1000 at 3e-5), from the model before it (out/snake-c2-l),
# side by side; their validation runs; the time pairs next to G8 (assets/models/snake).
# With TEST_RUN=1 CAND=h3|hs: only the one test run of the chosen candidate.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
S=${SILRRT:-/tmp/silrrt-pts}
O=${O:-/tmp/pts3}; mkdir -p "$O"
train() { # name iterations rate
  RAYON_NUM_THREADS=1 $S train --env snake --data data/sets/snake-train \
    --also-data data/sets/snake-train-hard --iterations "$2" --learning-rate "$3" --seed 0 \
    --backend cpu --init-model out/snake-c2-l --local-points 8 --out "out/snake-$1" > "$O/train-$1.log" 2>&1
}
if [ -n "${TEST_RUN:-}" ]; then
  C=${CAND:?CAND=h3 or hs}
  SILRRT=$S scripts/validate.sh snake "out/snake-$C" "$C" "$O/test" test --update-provenance
  echo "$(date +%T) tested $C"
  SETS="test test-hard" SILRRT=$S scripts/time-pairs.sh snake "$O/test/time" \
    shipped=assets/models/snake "$C=out/snake-$C"
  echo TEST DONE
  exit 0
fi
if [ -z "${SKIP_TRAIN:-}" ]; then
  train h3 3000 1e-4 & train hs 1000 3e-5 & wait
  echo "$(date +%T) trained"
fi
for c in h3 hs; do
  SILRRT=$S scripts/validate.sh snake "out/snake-$c" "$c" "$O"
  echo "$(date +%T) validated $c"
done
[ -n "${SUCCESS_ONLY:-}" ] && exit 0
SILRRT=$S scripts/time-pairs.sh snake "$O/time" shipped=assets/models/snake ${TIMED:-h3=out/snake-h3 hs=out/snake-hs}
echo ALL DONE
