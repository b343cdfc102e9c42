# Train the two snake models with fewer context nodes side by side (one core each), then their
# validation runs (success), then the time pairs next to the shipped model (scripts/time-pairs.sh).
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
S=${SILRRT:-/tmp/silrrt-ctx}
O=${O:-/tmp/ctx}; mkdir -p "$O"
train() { # context nodes
  RAYON_NUM_THREADS=1 $S train --env snake --data data/sets/snake-train \
    --also-data data/sets/snake-train-hard --iterations 15000 --seed 0 --backend cpu \
    --components 1 --local-points 16 --local-attention joint --context-nodes "$1" \
    --out "out/snake-c$1" > "$O/train-c$1.log" 2>&1
}
if [ -z "${SKIP_TRAIN:-}" ]; then
  train 2 & train 3 & wait
  echo "$(date +%T) trained"
fi
for c in 2 3; do
  SILRRT=$S scripts/validate.sh snake "out/snake-c$c" "c$c" "$O"
  echo "$(date +%T) validated c$c"
done
[ -n "${SUCCESS_ONLY:-}" ] && exit 0
SILRRT=$S scripts/time-pairs.sh snake "$O/time" shipped=assets/models/snake ${TIMED:-c2=out/snake-c2 c3=out/snake-c3}
echo ALL DONE
