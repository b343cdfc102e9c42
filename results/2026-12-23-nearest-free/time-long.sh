#!/usr/bin/env bash
# The two cells issue 18 missed, timed longer: the binary before (the free test from the newest
# node, 5cc0361's build) and after (f168f9d's), in turns, one thread, nothing beside them.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
out=${1:?output folder}
export BEFORE=${BEFORE:-/tmp/silrrt-proven} AFTER=${AFTER:-/tmp/silrrt-nfinal}
ENVS=rigid SETS=test PASSES=6 results/2026-12-23-proven-free/time.sh "$out"
ENVS=snake SETS=test-hard PASSES=4 results/2026-12-23-proven-free/time.sh "$out"
