# The probe on the validation sets (success): the variable set, the shipped models, all four envs;
# then rigid and snake with it unset, to check the records equal the reference's.
set -e
cd /work/main
export SILRRT=${SILRRT:-/tmp/silrrt-end}
O=${O:-/tmp/step-end}
for env in rigid snake 2d 3d; do
  SILRRT_STEP_END=1 scripts/validate.sh $env assets/models/$env end $O; echo "$(date +%T) $env end done"
done
for env in rigid snake; do
  scripts/validate.sh $env assets/models/$env unset $O; echo "$(date +%T) $env unset done"
done
echo ALL DONE
