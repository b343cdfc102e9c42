#!/usr/bin/env bash
# The four envs' validation runs with the change (t-*), each compared with the previous
# default's records in every field but the times.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
out=${OUT:-/tmp/testfirst-val}
ref=results/2026-12-23-nearest-free/validation
for e in rigid snake 2d 3d; do
  SILRRT=${SILRRT:-silrrt} scripts/validate.sh $e assets/models/$e t "$out"
done
for e in rigid snake 2d 3d; do
  for s in validation validation-hard; do
    echo "$e $s"
    python3 scripts/same_records.py $ref/n-$e-$s.records.json.gz "$out/t-$e-$s.json"
  done
done
