# The component-temperature probe (temperature.patch applied) on rigid validation and validation-hard.
set -e
cd /work/main
export SILRRT=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
O=${O:-/tmp/temperature}
for t in 1 0.5 2 4 1b; do
  SILRRT_COMPONENT_TEMP=${t%b} scripts/validate.sh rigid assets/models/rigid temp-$t $O
  echo "$(date +%T) T $t done"
done
