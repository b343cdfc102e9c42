# Both candidates side by side (two cores, one each), on the release build of
# the commit named in the README.
S=$HOME/.cache/silrrt-target/release/silrrt
cd /work/main
mkdir -p /tmp/wide
date
$S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard \
  --also-data data/sets/rigid-train-wide --out out/rigid-wide --iterations 15000 --seed 0 \
  --components 4 --local-points 8 --local-attention separate --late-positions --decoder-blocks 1 \
  --backend cpu > /tmp/wide/train-rigid-wide.log 2>&1 &
$S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard \
  --also-data data/sets/rigid-train-wide --out out/rigid-wide-2b --iterations 15000 --seed 0 \
  --components 4 --local-points 8 --local-attention separate --late-positions --decoder-blocks 2 \
  --backend cpu > /tmp/wide/train-rigid-wide-2b.log 2>&1 &
wait
date
echo TRAIN DONE
