# The context-truncation probe (context.patch applied) on rigid validation and validation-hard, k = 5, 4, 3, 2, 1, 5.
set -e
cd /work/main
export SILRRT=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
ENV=${ENV:-rigid}
MODEL=${MODEL:-assets/models/$ENV}
O=${O:-/tmp/ctx}
for k in ${KS:-5 4 3 2 1 5b}; do
  SILRRT_CONTEXT_NODES=${k%b} scripts/validate.sh $ENV $MODEL context-$k $O
  echo "$(date +%T) $ENV k $k done"
done
