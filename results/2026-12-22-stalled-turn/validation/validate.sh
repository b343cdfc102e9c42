# The stalled-turn probe (stalled-turn.patch applied, release build) with F = 2, 4, 8.
set -e
cd /work/main
export SILRRT=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
O=${O:-/tmp/turn}
for f in 2 4 8; do
  SILRRT_STALLED_TURN=$f scripts/validate.sh rigid assets/models/rigid turn-$f $O
  echo "$(date +%T) F $f done"
done
