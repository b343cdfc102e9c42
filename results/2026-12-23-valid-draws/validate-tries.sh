# 3 and 30 free-draw tries against the default 10 (whose records are option/ and validation/).
set -e
cd /work/main
export SILRRT=${SILRRT:-/tmp/silrrt-test}
O=${O:-/tmp/tries}
for env in snake rigid; do
  for t in 30 3; do
    PLAN_ARGS="--free-draw-tries $t" scripts/validate.sh $env assets/models/$env tries-$t $O
    echo "$(date +%T) $env tries-$t done"
  done
done
echo ALL DONE
