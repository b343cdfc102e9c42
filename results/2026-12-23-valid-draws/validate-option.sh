# The option (--free-draw-tries) on the validation sets: rigid with the default (10), to compare
# with the probe's learned-10 records; 2D and 3D with 10 tries and with 1.
set -e
cd /work/main
export SILRRT=${SILRRT:-/tmp/silrrt-fd}
O=${O:-/tmp/fd}
scripts/validate.sh rigid assets/models/rigid tries-10 $O; echo "$(date +%T) rigid tries-10 done"
for env in 2d 3d; do
  scripts/validate.sh $env assets/models/$env tries-10 $O; echo "$(date +%T) $env tries-10 done"
  PLAN_ARGS="--free-draw-tries 1" scripts/validate.sh $env assets/models/$env tries-1 $O; echo "$(date +%T) $env tries-1 done"
done
echo ALL DONE
