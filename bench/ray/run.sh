#!/usr/bin/env bash
# The benchmark sharded over Ray against one process: installs the silrrt
# package and ray with pip if they are missing, then runs compare.py on a
# local Ray cluster (the 2D test set's first 20 workspaces, generated into
# data/sets if missing). ADDRESS=ray://host:10001 uses a running cluster.
set -euo pipefail
cd "$(dirname "$0")/../.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/silrrt-target}"
python3 -c "import silrrt" 2>/dev/null || pip install ./python
python3 -c "import ray" 2>/dev/null || pip install ray
python3 bench/ray/compare.py ${ADDRESS:+--address "$ADDRESS"} "$@"
