# The lean rigid recipe (2026-12-18's rigid-lean) with seeds 1 and 2, side by side (one core each).
S=$HOME/.cache/silrrt-target/release/silrrt
cd /work/main
mkdir -p /tmp/lean-seeds
date
for seed in 1 2; do
  $S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard \
    --out out/rigid-lean-seed-$seed --iterations 15000 --seed $seed --components 4 --local-points 8 \
    --local-attention newest --late-positions --decoder-blocks 1 --backend cpu \
    > /tmp/lean-seeds/train-rigid-lean-seed-$seed.log 2>&1 &
done
wait
date
echo TRAIN DONE
