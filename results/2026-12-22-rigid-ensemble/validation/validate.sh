# The ensemble probe (ensemble-probe.patch applied, release build) on rigid validation and validation-hard.
set -e
cd /work/main
export SILRRT=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
O=${O:-/tmp/ens}
SILRRT_ENSEMBLE_PROBE=out/rigid-seed-1,out/rigid-seed-2 scripts/validate.sh rigid assets/models/rigid ens-012 $O
echo "$(date +%T) 0,1,2 done"
SILRRT_ENSEMBLE_PROBE=out/rigid-seed-2 scripts/validate.sh rigid assets/models/rigid ens-02 $O
echo "$(date +%T) 0,2 done"
