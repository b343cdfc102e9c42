#!/usr/bin/env bash
# Imports OMPL.app's five planar problems into scenes/omplapp/ (not tracked):
#   scripts/import-omplapp.sh PATH/TO/omplapp/resources/2D
# OMPL.app is distributed under the Rice University Software Distribution
# License, which does not permit redistribution, so silrrt ships the importer
# and not the imported scenes. Get OMPL.app from https://github.com/ompl/omplapp.
set -euo pipefail
cd "$(dirname "$0")/.."
SRC="${1:?usage: scripts/import-omplapp.sh PATH/TO/omplapp/resources/2D}"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/silrrt-target}"
cargo build --release -q
mkdir -p scenes/omplapp
for p in BugTrap_planar Maze_planar RandomPolygons_planar UniqueSolutionMaze Barriers; do
  "$CARGO_TARGET_DIR/release/silrrt" import omplapp "$SRC/$p.cfg" --out "scenes/omplapp/$p.json"
done
