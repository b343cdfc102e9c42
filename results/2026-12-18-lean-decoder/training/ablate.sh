S=$HOME/.cache/silrrt-target/release/silrrt
cd /work/main
date
$S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --out out/rigid-newest --iterations 15000 --seed 0 --components 4 --local-points 8 --local-attention newest --decoder-blocks 1 --backend cpu > /tmp/lean/train-rigid-newest.log 2>&1 &
$S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --out out/rigid-late --iterations 15000 --seed 0 --components 4 --local-points 8 --local-attention separate --late-positions --decoder-blocks 1 --backend cpu > /tmp/lean/train-rigid-late.log 2>&1 &
wait
date
export RAYON_NUM_THREADS=1
O=/tmp/lean/validation
for m in newest late; do
  $S evaluate --set data/sets/rigid-validation --model out/rigid-$m --trials 3 --backend cpu --records $O/rigid-$m-validation.json > $O/rigid-$m-validation.log 2>&1 &
  $S evaluate --set data/sets/rigid-validation-hard --model out/rigid-$m --trials 3 --backend cpu --max-samples 500 --records $O/rigid-$m-validation-hard.json > $O/rigid-$m-validation-hard.log 2>&1
  wait
done
date
echo ABLATION DONE
