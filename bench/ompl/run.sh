#!/usr/bin/env bash
# OMPL side by side: installs OMPL 1.5 (Debian's libompl-dev) if needed, builds
# ompl_bench.cpp, runs RRTstar, RRTConnect, InformedRRTstar and BITstar and
# silrrt's RRT* and RRT-Connect on the same scene files with SEEDS seeds each,
# and writes results/<date>-ompl/results.md (medians and the ratio ours /
# OMPL; RESULTS=DIR picks another folder).
# All four robots; every OMPL path is re-checked by silrrt's independent
# audit (`silrrt check SCENE --paths FILE`), so both sides plan under the
# same validity.
set -euo pipefail
cd "$(dirname "$0")/../.."
SEEDS="${SEEDS:-50}"
SCENES="${SCENES:-$(ls scenes/*.json)}"
OUT=bench/ompl/out
RESULTS="${RESULTS:-results/$(date +%F)-ompl}"
mkdir -p "$RESULTS"
mkdir -p "$OUT"
if ! ls /usr/include/ompl-1.5/ompl >/dev/null 2>&1 || ! ls /usr/include/nlohmann/json.hpp >/dev/null 2>&1; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libompl-dev nlohmann-json3-dev g++
fi
g++ -O2 -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 bench/ompl/ompl_bench.cpp -lompl -o "$OUT/ompl_bench"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/silrrt-target}"
cargo build --release -q
SILRRT="$CARGO_TARGET_DIR/release/silrrt"
CSV="$OUT/runs.csv"
echo "scene,planner,seed,solved,time_ms,cost,checks" > "$CSV"
AUDIT="$OUT/audit.txt"
: > "$AUDIT"
for s in $SCENES; do
  PATHS="$OUT/$(basename "$s" .json).paths.jsonl"
  rm -f "$PATHS"
  for p in RRTstar RRTConnect InformedRRTstar BITstar; do
    OMPL_PATHS="$PATHS" "$OUT/ompl_bench" "$s" "$p" "$SEEDS" >> "$CSV"
  done
  # The audit's verdict goes into results.md; an invalid OMPL path is
  # reported there, not hidden, and does not stop the run.
  "$SILRRT" check "$s" --paths "$PATHS" >> "$AUDIT" 2>&1 || true
  for p in rrt-star rrt-connect; do
    # One process plans every seed, as ompl_bench does, so neither side pays
    # process start-up per plan.
    bench/plan-runs.sh "$SILRRT" "$s" "$p" "$SEEDS" >> "$CSV"
  done
done
python3 bench/ompl/summarize.py "$CSV" "$AUDIT" > "$RESULTS/results.md.tmp"
mv "$RESULTS/results.md.tmp" "$RESULTS/results.md"
cat "$RESULTS/results.md"
