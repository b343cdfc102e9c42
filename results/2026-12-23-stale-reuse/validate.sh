# Success runs: k = 2, 3, then k = 1 (the variable unset), all four envs; the second form:
# SILRRT=/tmp/silrrt-reuse2 KS="3 5" CONTINUE=1 PREFIX=c (its records named c3-…, c5-…).
# The third form: SILRRT=/tmp/silrrt-reuse3 KS="3 5" GATE=2 PREFIX=g (records g3-…, g5-…).
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-reuse}
O=${O:-/tmp/reuse}; mkdir -p $O
for k in ${KS:-2 3 1}; do
  for env in rigid snake 2d 3d; do
    if [ $k = 1 ]; then
      SILRRT=$S scripts/validate.sh $env assets/models/$env k1 $O
    else
      SILRRT_PROBE_GATE=${GATE:-} SILRRT_PROBE_CONTINUE=${CONTINUE:-0} SILRRT_PROBE_REUSE=$k SILRRT=$S scripts/validate.sh $env assets/models/$env ${PREFIX:-k}$k $O
    fi
    echo "$(date +%T) k=$k $env done"
  done
done
echo ALL DONE
