# The four bridge settings on the shipped rigid model, validation and validation-hard
# (scripts/validate.sh: 3 seeds, one thread per run, the hard set at cap 500).
set -e
cd /work/main
export SILRRT=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
O=${O:-/tmp/br/validation}
for sigma in 2 3; do
  for mix in 0.1 0.3; do
    PLAN_ARGS="--fallback bridge --bridge-sigma $sigma --uniform-mix $mix" \
      scripts/validate.sh rigid assets/models/rigid bridge-s$sigma-m$mix $O
    echo "$(date +%T) sigma $sigma mix $mix done"
  done
done
