# Stall widening settings on rigid validation and validation-hard, the default first and last.
set -e
cd /work/main
export SILRRT=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
O=${O:-/tmp/widening}
for gw in 1.2,4 1.1,2 1.2,2 1.2,8 1.3,4 1.2,4b; do
  g=${gw%,*}; w=${gw#*,}; w=${w%b}
  PLAN_ARGS="--stall-growth $g --max-widening $w" scripts/validate.sh rigid assets/models/rigid g$g-c${gw#*,} $O
  echo "$(date +%T) $gw done"
done
