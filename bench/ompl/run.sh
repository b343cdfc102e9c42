#!/usr/bin/env bash
# OMPL side by side: installs OMPL 1.5 (Debian's libompl-dev) if needed, builds
# ompl_bench.cpp, runs RRTstar, RRTConnect, InformedRRTstar and BITstar and
# silrrt's RRT* and RRT-Connect on the same scene files with SEEDS seeds each,
# and writes bench/ompl/results.md (medians and the ratio ours / OMPL).
# Point robots only: see results.md for what is compared and what is not.
set -euo pipefail
cd "$(dirname "$0")/../.."
SEEDS="${SEEDS:-50}"
SCENES="${SCENES:-scenes/2d-forest.json scenes/2d-two-rooms.json scenes/3d-clutter.json scenes/3d-window.json}"
OUT=bench/ompl/out
mkdir -p "$OUT"
if ! ls /usr/include/ompl-1.5/ompl >/dev/null 2>&1 || ! ls /usr/include/nlohmann/json.hpp >/dev/null 2>&1; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libompl-dev nlohmann-json3-dev g++
fi
g++ -O2 -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 bench/ompl/ompl_bench.cpp -lompl -o "$OUT/ompl_bench"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/silrrt-target}"
cargo build --release -q
SILRRT="$CARGO_TARGET_DIR/release/silrrt"
CSV="$OUT/runs.csv"
echo "scene,planner,seed,solved,time_ms,cost" > "$CSV"
for s in $SCENES; do
  for p in RRTstar RRTConnect InformedRRTstar BITstar; do
    "$OUT/ompl_bench" "$s" "$p" "$SEEDS" >> "$CSV"
  done
  for p in rrt-star rrt-connect; do
    # One process plans every seed, as ompl_bench does, so neither side pays
    # process start-up per plan.
    "$SILRRT" plan --scene "$s" --planner "$p" --seed 0 --trials "$SEEDS" --max-samples 100000 --json |
      python3 -c "
import json, sys
for k, line in enumerate(sys.stdin):
    d = json.loads(line)
    print('$s,silrrt-$p,%d,%d,%s,%s' % (k, d['solved'], d['time_ms'], d['cost'] if d['cost'] is not None else 'nan'))" >> "$CSV"
  done
done
python3 bench/ompl/summarize.py "$CSV" > bench/ompl/results.md
cat bench/ompl/results.md
