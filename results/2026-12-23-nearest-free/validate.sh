#!/usr/bin/env bash
# The probe's validation runs: the four envs with SILRRT_PROBE_NEAREST=1 (n-*), then rigid's
# validation with it unset (u-*), whose records must equal the default's
# (results/2026-12-23-proven-free/validation/p-*).
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
out=${OUT:-/tmp/nearest-val}
for e in rigid snake 2d 3d; do
  SILRRT_PROBE_NEAREST=1 SILRRT=${SILRRT:-silrrt} scripts/validate.sh $e assets/models/$e n "$out"
done
SILRRT=${SILRRT:-silrrt} scripts/validate.sh rigid assets/models/rigid u "$out"
for s in validation validation-hard; do
  python3 scripts/same_records.py results/2026-12-23-proven-free/validation/p-rigid-$s.records.json.gz \
    "$out/u-rigid-$s.json"
done
for e in rigid snake 2d 3d; do
  for s in validation validation-hard; do
    python3 scripts/ablation.py data/sets/$e-$s \
      default=results/2026-12-23-proven-free/validation/p-$e-$s.records.json.gz \
      nearest="$out/n-$e-$s.json"
  done
done
