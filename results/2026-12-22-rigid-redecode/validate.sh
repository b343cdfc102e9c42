# The redecode probe (redecode.patch applied) on rigid validation and validation-hard, k = 1, 2, 3, 1.
set -e
cd /work/main
export SILRRT=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
O=${O:-/tmp/redecode}
for k in 1 2 3 1b; do
  SILRRT_REDECODE_EVERY=${k%b} scripts/validate.sh rigid assets/models/rigid every-$k $O
  echo "$(date +%T) k $k done"
done
