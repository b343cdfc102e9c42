# The weighted candidates side by side (two cores, one each).
S=$HOME/.cache/silrrt-target/release/silrrt
cd /work/main
mkdir -p /tmp/wide
date
for b in 1 2; do
  name=rigid-weighted; [ $b = 2 ] && name=rigid-weighted-2b
  $S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-wide \
    --also-data data/sets/rigid-train-hard --set-weights 3,3,4 --out out/$name \
    --iterations 15000 --seed 0 --components 4 --local-points 8 --local-attention separate \
    --late-positions --decoder-blocks $b --backend cpu > /tmp/wide/train-$name.log 2>&1 &
done
wait
date
echo TRAIN DONE
