# The free-first-step probe (free-motion.patch applied, release build), 10 tries, rigid and snake.
set -e
cd /work/main
export SILRRT=${SILRRT:-/tmp/silrrt-fm}
O=${O:-/tmp/motion}
for env in snake rigid; do
  SILRRT_FREE_MOTION=1 scripts/validate.sh $env assets/models/$env motion-10 $O
  echo "$(date +%T) $env motion-10 done"
done
echo ALL DONE
