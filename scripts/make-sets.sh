#!/usr/bin/env bash
# The problem sets of one environment, as the experiments use them: each set
# generated unless it exists, RRT* demonstrations on the train sets, and
# solvability certificates on the others. Every step resumes where it was
# killed, and a set is the same bytes wherever the same build makes it. The
# demonstrations of a build since the bucketed nearest-neighbour search differ
# from those the shipped models were trained on in a few paths with a repeated
# waypoint (docs/experiments/speed.md), so their checksums differ too.
#
#   scripts/make-sets.sh ENV [SET ...]
#
# ENV is 2d, rigid, 3d or snake; SETs default to train, train-hard,
# validation, validation-hard, test and test-hard. Sets go to data/sets/ENV-SET.
set -euo pipefail
env=${1:?usage: scripts/make-sets.sh ENV [SET ...]}
shift
sets=("$@")
[ ${#sets[@]} -gt 0 ] || sets=(train train-hard validation validation-hard test test-hard)
silrrt=${SILRRT:-silrrt}
for set in "${sets[@]}"; do
  dir=data/sets/$env-$set
  [ -f "$dir/manifest.json" ] || "$silrrt" generate --env "$env" --set "$set" --out "$dir"
  case $set in
    train*) "$silrrt" demos --set "$dir" ;;
    *) "$silrrt" certify --set "$dir" ;;
  esac
done
