#!/usr/bin/env bash
# The same plans timed with the binary before (BEFORE) and after (AFTER), in turns, one thread,
# with per-plan records, so that scripts/../paired.py can compare each SIL-RRT* plan with itself.
#   BEFORE=... AFTER=... paired.sh OUT ENV-SET[:CAP]...
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
out=${1:?output folder}
shift
export RAYON_NUM_THREADS=1
mkdir -p "$out"
for pass in $(seq 1 "${PASSES:-2}"); do
  for spec in "$@"; do
    set=${spec%%:*}
    cap=()
    [ "$set" != "$spec" ] && cap=(--max-samples "${spec#*:}")
    for bin in BEFORE AFTER; do
      "${!bin}" evaluate --set "data/sets/$set" --model "assets/models/${set%%-*}" --trials 3 \
        --backend cpu "${cap[@]}" --records "$out/$bin-$set-$pass.json" > "$out/$bin-$set-$pass.log" 2>&1
      echo "$(date +%T) $bin $set pass $pass"
    done
  done
done
