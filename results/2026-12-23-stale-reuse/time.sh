# The rule's time pairs (quiet machine, one thread, two passes, every candidate next to the
# shipped sampler in each pass), by scripts/time-pairs.sh; the width-48 rigid model of
# 2026-12-23-rigid-w48-free rides along on the rigid sets (its own rule).
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-reuse2}
O=${O:-/tmp/reuse-time}
SILRRT=$S scripts/time-pairs.sh rigid $O k1=assets/models/rigid \
  c3=assets/models/rigid,SILRRT_PROBE_REUSE=3,SILRRT_PROBE_CONTINUE=1 \
  c5=assets/models/rigid,SILRRT_PROBE_REUSE=5,SILRRT_PROBE_CONTINUE=1 \
  k3=assets/models/rigid,SILRRT_PROBE_REUSE=3 ${W48:+w48=out/rigid-w48}
SILRRT=$S scripts/time-pairs.sh snake $O k1=assets/models/snake \
  c3=assets/models/snake,SILRRT_PROBE_REUSE=3,SILRRT_PROBE_CONTINUE=1 \
  c5=assets/models/snake,SILRRT_PROBE_REUSE=5,SILRRT_PROBE_CONTINUE=1 \
  k3=assets/models/snake,SILRRT_PROBE_REUSE=3
echo TIME DONE
