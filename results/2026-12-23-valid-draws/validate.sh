# The valid-draws probe (valid-draws.patch applied, release build): the shipped rigid and snake
# models unchanged (off), with learned draws tried up to 10 times (learned-10), and with learned
# and uniform draws tried up to 10 times (both-10).
set -e
cd /work/main
export SILRRT=${SILRRT:-/tmp/silrrt-vd}
O=${O:-/tmp/vd}
for env in rigid snake; do
  unset SILRRT_VALID_TRIES SILRRT_VALID_UNIFORM
  scripts/validate.sh $env assets/models/$env off $O; echo "$(date +%T) $env off done"
  SILRRT_VALID_TRIES=10 scripts/validate.sh $env assets/models/$env learned-10 $O; echo "$(date +%T) $env learned-10 done"
  SILRRT_VALID_TRIES=10 SILRRT_VALID_UNIFORM=10 scripts/validate.sh $env assets/models/$env both-10 $O; echo "$(date +%T) $env both-10 done"
done
echo ALL DONE
