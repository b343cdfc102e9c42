# The tree-target probe (tree-target.patch applied, release build): the shipped rigid and snake
# models with the learned draws' target the other tree's root (unset), newest or nearest node.
set -e
cd /work/main
export SILRRT=${SILRRT:-/tmp/silrrt-tt}
O=${O:-/tmp/tt}
for env in rigid snake; do
  for t in root newest nearest; do
    if [ $t = root ]; then unset SILRRT_TREE_TARGET; else export SILRRT_TREE_TARGET=$t; fi
    scripts/validate.sh $env assets/models/$env $t $O
    echo "$(date +%T) $env $t done"
  done
done
echo ALL DONE
