#!/usr/bin/env bash
# One model on a random set and its hard counterpart, as every model choice
# of docs/experiments/ is made: 3 seeds, one thread per run, the two runs side
# by side, the hard set at a cap of 500 samples, with per-plan records for
# scripts/experiments/ablation.py.
#
#   scripts/experiments/validate.sh ENV MODEL_DIR NAME OUT_DIR [SET [ARG ...]]
#
# SET defaults to validation (so validation and validation-hard); test gives
# test and test-hard. ARGs go to the random set's run alone, for example
# `--update-provenance` on a model's one test run. PLAN_ARGS (in the
# environment) go to both runs, for planning options such as `--fallback
# bridge`. Writes
# OUT_DIR/NAME-ENV-SET{,-hard}.{json,log}.
set -euo pipefail
env=${1:?usage: scripts/experiments/validate.sh ENV MODEL_DIR NAME OUT_DIR [SET]}
model=${2:?model folder}
name=${3:?run name}
out=${4:?output folder}
set=${5:-validation}
shift $(($# < 5 ? $# : 5))
silrrt=${SILRRT:-silrrt}
export RAYON_NUM_THREADS=1
mkdir -p "$out"
run() { # set-name extra-args...
  local s=$1
  shift
  # shellcheck disable=SC2086 # PLAN_ARGS is a list of words.
  "$silrrt" evaluate --set "data/sets/$env-$s" --model "$model" --trials 3 --backend cpu ${PLAN_ARGS:-} "$@" \
    --records "$out/$name-$env-$s.json" > "$out/$name-$env-$s.log" 2>&1
}
run "$set" "$@" &
run "$set-hard" --max-samples 500
wait
