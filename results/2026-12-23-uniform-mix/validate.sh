# Success of each value on the validation sets, all four envs (the binary of 9076d51's parent code).
set -e
cd /work/main
export SILRRT=${SILRRT:-/tmp/silrrt-head}
O=${O:-/tmp/umix}
for mix in 0.05 0.2; do
  for env in rigid snake 2d 3d; do
    PLAN_ARGS="--uniform-mix $mix" scripts/validate.sh $env assets/models/$env mix-$mix $O
    echo "$(date +%T) $env mix $mix done"
  done
done
echo ALL DONE
