S=$HOME/.cache/silrrt-target/release/silrrt
cd /work/main
date
$S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --out out/rigid-2b --iterations 15000 --seed 0 --components 4 --local-points 8 --local-attention separate --late-positions --decoder-blocks 2 --backend cpu > /tmp/s/train-rigid-2b.log 2>&1
date
echo TRAIN DONE
