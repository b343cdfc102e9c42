S=$HOME/.cache/silrrt-target/release/silrrt
cd /work/main
date
$S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --out out/rigid-aug --iterations 15000 --seed 0 --components 4 --local-points 8 --local-attention separate --late-positions --decoder-blocks 1 --augment-symmetry --backend cpu > /tmp/s/train-rigid-aug.log 2>&1
date
echo TRAIN DONE
