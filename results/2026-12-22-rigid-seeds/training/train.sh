# The shipped rigid recipe with seeds 1 and 2, side by side (one core each).
S=$HOME/.cache/silrrt-target/release/silrrt
cd /work/main
mkdir -p /tmp/seeds
date
for seed in 1 2; do
  $S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard \
    --out out/rigid-seed-$seed --iterations 15000 --seed $seed --components 4 --local-points 8 \
    --local-attention separate --late-positions --decoder-blocks 1 --backend cpu \
    > /tmp/seeds/train-rigid-seed-$seed.log 2>&1 &
done
wait
date
echo TRAIN DONE
