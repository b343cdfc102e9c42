# The two new lean seeds on rigid validation and validation-hard (scripts/validate.sh), one after the other.
set -e
cd /work/main
export SILRRT=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
O=${O:-/tmp/lean-seeds}
for seed in 1 2; do
  scripts/validate.sh rigid out/rigid-lean-seed-$seed lean-seed-$seed $O
  echo "$(date +%T) seed $seed done"
done
