#!/usr/bin/env bash
# One CSV line per run (scene,silrrt-LABEL,seed,solved,time_ms,cost,checks)
# of `silrrt plan` on SCENE with SEEDS seeds, all in one process (so no run
# pays process start-up), each to its first solution: the rows the OMPL and
# VAMP side-by-side scripts compare against.
#
#   bench/plan-runs.sh SILRRT SCENE PLANNER SEEDS [LABEL [PLAN FLAGS...]]
#
# LABEL (default PLANNER) names the rows; the flags go to `silrrt plan`.
set -euo pipefail
silrrt=${1:?usage: bench/plan-runs.sh SILRRT SCENE PLANNER SEEDS [LABEL [PLAN FLAGS...]]}
scene=$2
planner=$3
seeds=$4
label=${5:-$planner}
shift $(($# < 5 ? $# : 5))
"$silrrt" plan --scene "$scene" --planner "$planner" --seed 0 --trials "$seeds" --max-samples 100000 --json "$@" |
  python3 -c "
import json, sys
for k, line in enumerate(sys.stdin):
    d = json.loads(line)
    cost = d['cost'] if d['cost'] is not None else 'nan'
    print('%s,silrrt-%s,%d,%d,%s,%s,%d' % (sys.argv[1], sys.argv[2], k, d['solved'], d['time_ms'], cost, d['collision_checks']))" "$scene" "$label"
