#!/usr/bin/env bash
# The public benchmark in one run: silrrt's planners on the public problems
# (OMPL.app's planar ones in scenes/omplapp/, imported first with
# scripts/import-omplapp.sh; the drawn maps in scenes/maps/), then OMPL's on
# the same files (bench/ompl/run.sh), then the figure. Writes RESULTS
# (default results/<date>-public): table.md, ompl/results.md, problems.png.
#   SEEDS=20 LIMIT_MS=2000 bench/public/run.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
SEEDS="${SEEDS:-20}"
LIMIT_MS="${LIMIT_MS:-2000}"
RESULTS="${RESULTS:-results/$(date +%F)-public}"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/silrrt-target}"
if ! ls scenes/omplapp/*.json >/dev/null 2>&1; then
  echo "scenes/omplapp/ is empty: run scripts/import-omplapp.sh PATH/TO/omplapp/resources/2D first" >&2
  exit 2
fi
cargo build --release -q
SILRRT="$CARGO_TARGET_DIR/release/silrrt"
SCENES="$(ls scenes/omplapp/*.json scenes/maps/*.json)"
RAYON_NUM_THREADS=1 "$SILRRT" bench --scenes scenes/omplapp,scenes/maps \
  --planners rrt-connect,birrt-star,sil-rrt-star,sil-connect --trials "$SEEDS" \
  --time-limit-ms "$LIMIT_MS" --backend cpu --out "$RESULTS"
SCENES="$SCENES" SEEDS="$SEEDS" RESULTS="$RESULTS/ompl" bench/ompl/run.sh
"$SILRRT" figure --scenes "$(echo $SCENES | tr ' ' ',')" --planners rrt-connect,sil-rrt-star \
  --max-samples 100000 --size 240 --backend cpu --out "$RESULTS/problems.png"
