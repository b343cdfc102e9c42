#!/usr/bin/env bash
# The ablation of docs/experiments/hard-sets.md for one environment: the
# sets it needs, one model per variant (data, mixture head, local points,
# both, both with the separate local block, then DAgger on both), and each
# model's evaluation on the validation sets. Every step is skipped when its output exists, so a killed run is
# resumed by running it again.
#
#   scripts/experiments/hard-ablation.sh ENV [OUT_DIR] [TRIALS]
#
# ENV is 2d, rigid, 3d or snake; models and records go to OUT_DIR
# (default data/ablation/ENV); TRIALS seeds per problem (default 1).
# Summarise with scripts/experiments/ablation.py (the last lines print the command).
set -euo pipefail
env=${1:?usage: scripts/experiments/hard-ablation.sh ENV [OUT_DIR] [TRIALS]}
out=${2:-data/ablation/$env}
trials=${3:-1}
silrrt=${SILRRT:-silrrt}
sets=data/sets
mkdir -p "$out"

SILRRT=$silrrt "$(dirname "$0")/../make-sets.sh" "$env" train train-hard validation validation-hard

# name components local-points local-attention
variants=("g 1 0 joint" "m4 4 0 joint" "l16 1 16 joint" "m4l16 4 16 joint" "m4l16s 4 16 separate")
for v in "${variants[@]}"; do
  read -r name k l how <<<"$v"
  [ -f "$out/$name/sampler.bpk" ] || "$silrrt" train --env "$env" --data "$sets/$env-train" \
    --also-data "$sets/$env-train-hard" --iterations 5000 --seed 0 --backend cpu \
    --components "$k" --local-points "$l" --local-attention "$how" --out "$out/$name"
done
[ -f "$out/m4l16-dagger/provenance.json" ] || "$silrrt" dagger --env "$env" --model "$out/m4l16" \
  --data "$sets/$env-train" --also-data "$sets/$env-train-hard" --out "$out/m4l16-dagger" \
  --rounds 3 --problems 300 --cap 500 --slow-samples 100 --expert-samples 10000 \
  --label-copies 4 --iterations 1000 --seed 0 --backend cpu

evaluate() { # name model-dir
  [ -f "$out/vh-$1.json" ] || "$silrrt" evaluate --set "$sets/$env-validation-hard" --model "$2" \
    --trials "$trials" --max-samples 500 --backend cpu --records "$out/vh-$1.json" > "$out/vh-$1.log"
  [ -f "$out/v-$1.json" ] || "$silrrt" evaluate --set "$sets/$env-validation" --model "$2" \
    --trials "$trials" --backend cpu --records "$out/v-$1.json" > "$out/v-$1.log"
}
evaluate paper "assets/models/$env-paper"
for name in g m4 l16 m4l16 m4l16s m4l16-dagger; do evaluate "$name" "$out/$name"; done

runs=""
for name in paper g m4 l16 m4l16 m4l16s m4l16-dagger; do runs="$runs $name=$out/vh-$name.json"; done
echo "summary: scripts/experiments/ablation.py $sets/$env-validation-hard$runs"
