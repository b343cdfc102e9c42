#!/usr/bin/env bash
# The validation sets with the binary that hands a learned draw's proofs to the plan's checker,
# to compare with the previous default's records (results/2026-12-23-stale-reuse/validation-2/c3-*).
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
out=${OUT:-/tmp/proven-val}
for e in rigid snake 2d 3d; do
  SILRRT=${SILRRT:-silrrt} scripts/validate.sh $e assets/models/$e p "$out"
done
for e in rigid snake 2d 3d; do
  for s in validation validation-hard; do
    echo "$e $s: $(python3 scripts/same_records.py \
      results/2026-12-23-stale-reuse/validation-2/c3-$e-$s.records.json.gz "$out/p-$e-$s.json" \
      --ignore collision_checks)"
  done
done
