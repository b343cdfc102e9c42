#!/usr/bin/env bash
# The measurements a real GPU owes the docs (docs/learned-sampler.md, Backends):
# burn-wgpu's encoder, decoder per draw and a whole plan, and what
# `--backend auto`'s probe picks for planning and for training, beside the
# CPU, on the same machine. Writes everything under $OUT (default out/gpu).
#
#   OUT=out/gpu scripts/experiments/gpu-measure.sh
#
# Needs the Rust toolchain; builds the CLI and the model benches first
# (about 5 minutes on 16 cores).
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT="${OUT:-out/gpu}"
mkdir -p "$OUT"
{ date -u; nvidia-smi -L 2>/dev/null || echo "no nvidia-smi"; nproc; } > "$OUT/machine.txt"
cargo build --release --bin silrrt 2> "$OUT/build.log"
cargo bench --bench models --no-run 2>> "$OUT/build.log"
bin="${CARGO_TARGET_DIR:-target}/release/silrrt"
# What auto picks for planning, and the plan itself on each backend.
for b in auto cpu wgpu; do
  "$bin" plan --scene scenes/2d-forest.json --planner sil-rrt-star --backend "$b" --trials 20 \
    > "$OUT/plan-$b.txt" 2>&1 || true
done
# What auto picks for training (one iteration on a tiny set).
"$bin" generate --env 2d --set train --workspaces 2 --scenarios 3 --out "$OUT/tiny" > /dev/null
"$bin" demos --set "$OUT/tiny" --samples 300 > /dev/null 2>&1
"$bin" train --env 2d --data "$OUT/tiny" --out "$OUT/tiny-model" --iterations 1 --backend auto \
  > "$OUT/train-auto.txt" 2>&1 || true
# Encoder, decoder per draw and a whole plan on the CPU and on wgpu.
cargo bench --bench models -- 'model_2d_cpu|model_2d_wgpu' --measurement-time 3 \
  > "$OUT/bench-models.txt" 2>&1 || true
grep -h "backend auto" "$OUT"/*.txt || true
