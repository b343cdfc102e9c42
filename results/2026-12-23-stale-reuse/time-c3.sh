# The second form at k = 3 as well, which time.sh left out although the rule names it: the
# same pairs (quiet machine, one thread, two passes), k = 1, continue k = 3 and continue k = 5.
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-reuse3}
O=${O:-/tmp/reuse-time-c3}
for env in rigid snake; do
  M=assets/models/$env
  SILRRT=$S scripts/time-pairs.sh $env $O k1=$M \
    c3=$M,SILRRT_PROBE_REUSE=3,SILRRT_PROBE_CONTINUE=1 \
    c5=$M,SILRRT_PROBE_REUSE=5,SILRRT_PROBE_CONTINUE=1
done
echo TIME DONE
