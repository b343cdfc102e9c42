# 3, 4 and 6 extension steps with the shipped rigid model, validation and validation-hard.
set -e
cd /work/main
export SILRRT=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
O=${O:-/tmp/steps}
for k in 3 4 6; do
  PLAN_ARGS="--extend-steps $k" scripts/validate.sh rigid assets/models/rigid steps-$k $O
  echo "$(date +%T) steps $k done"
done
