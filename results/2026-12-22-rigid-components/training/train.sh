# The shipped rigid recipe with --components 2 and 8, side by side, then both on the validation sets.
S=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
O=${O:-/tmp/comp}
cd /work/main
mkdir -p $O
date
for k in 2 8; do
  $S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --out out/rigid-m$k --iterations 15000 --seed 0 --components $k --local-points 8 --local-attention separate --late-positions --decoder-blocks 1 --backend cpu > $O/train-rigid-m$k.log 2>&1 &
done
wait
date
echo TRAIN DONE
for k in 2 8; do
  SILRRT=$S scripts/validate.sh rigid out/rigid-m$k m$k $O
  echo "$(date +%T) m$k validated"
done
