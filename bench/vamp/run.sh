#!/usr/bin/env bash
# VAMP side by side: installs vamp-planner with pip if it is missing, then
# runs VAMP's RRT-Connect and AORRTC (sphere robot at a tiny radius) and
# silrrt's RRT-Connect (also with --straight-line-first) and RRT* on the 3D scenes (scenes/3d-*.json) and on
# the first WORKSPACES workspaces of the 3D test set, SEEDS runs each, every
# run to its first solution. Every VAMP path is audited by silrrt's
# validator. Writes results/<date>-vamp/results.md (RESULTS=DIR for another).
set -euo pipefail
cd "$(dirname "$0")/../.."
SEEDS="${SEEDS:-50}"
WORKSPACES="${WORKSPACES:-5}"
OUT=bench/vamp/out
RESULTS="${RESULTS:-results/$(date +%F)-vamp}"
mkdir -p "$OUT" "$RESULTS"
python3 -c "import vamp" 2>/dev/null || pip install vamp-planner
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/silrrt-target}"
cargo build --release -q --bin silrrt
SILRRT="$CARGO_TARGET_DIR/release/silrrt"
SET=data/sets/3d-test
[ -f "$SET/manifest.json" ] || "$SILRRT" generate --env 3d --set test --out "$SET"
SCENES="$(ls scenes/3d-*.json)"
for w in $(seq 0 $((WORKSPACES - 1))); do
  SCENES="$SCENES $(ls "$SET"/ws-$(printf %04d "$w")/scene-*.json)"
done
CSV="$OUT/runs.csv"
echo "scene,planner,seed,solved,time_ms,cost,checks" > "$CSV"
AUDIT="$OUT/audit.txt"
: > "$AUDIT"
for s in $SCENES; do
  PATHS="$OUT/paths.jsonl"
  rm -f "$PATHS"
  for p in rrtc aorrtc; do
    python3 bench/vamp/vamp_plan.py "$s" "$p" "$SEEDS" "$PATHS" >> "$CSV"
  done
  # An invalid VAMP path is reported in results.md, not hidden.
  if [ -f "$PATHS" ]; then "$SILRRT" check "$s" --paths "$PATHS" >> "$AUDIT" 2>&1 || true; fi
  for p in rrt-connect rrt-star; do
    # One process plans every seed, as VAMP's loop does.
    bench/plan-runs.sh "$SILRRT" "$s" "$p" "$SEEDS" >> "$CSV"
  done
  # Our RRT-Connect with VAMP's first move: the straight line before the search.
  bench/plan-runs.sh "$SILRRT" "$s" rrt-connect "$SEEDS" rrt-connect-line --straight-line-first >> "$CSV"
done
python3 bench/vamp/summarize.py "$CSV" "$AUDIT" "$SEEDS" > "$RESULTS/results.md.tmp"
mv "$RESULTS/results.md.tmp" "$RESULTS/results.md"
gzip -9 -c "$CSV" > "$RESULTS/runs.csv.gz"
cat "$RESULTS/results.md"
