# The rule's time pairs (quiet machine, one thread, two passes, every candidate next to the
# shipped sampler in each pass), by scripts/time-pairs.sh, with the release build of
# reuse-probe-3.patch (which holds the three forms). The width-48 rigid model of
# 2026-12-23-rigid-w48-free rides along on the rigid sets (its own rule) when W48=1.
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-reuse3}
O=${O:-/tmp/reuse-time}
for env in rigid snake; do
  M=assets/models/$env
  extra=""
  [ $env = rigid ] && [ -n "${W48:-}" ] && extra="w48=out/rigid-w48"
  # shellcheck disable=SC2086 # extra is one word or none.
  SILRRT=$S scripts/time-pairs.sh $env $O k1=$M k3=$M,SILRRT_PROBE_REUSE=3 \
    c5=$M,SILRRT_PROBE_REUSE=5,SILRRT_PROBE_CONTINUE=1 \
    g3=$M,SILRRT_PROBE_REUSE=3,SILRRT_PROBE_GATE=2 g5=$M,SILRRT_PROBE_REUSE=5,SILRRT_PROBE_GATE=2 $extra
done
echo TIME DONE
