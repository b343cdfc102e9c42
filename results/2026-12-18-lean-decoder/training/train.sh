S=$HOME/.cache/silrrt-target/release/silrrt
cd /work/main
date
$S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --out out/rigid-lean --iterations 15000 --seed 0 --components 4 --local-points 8 --local-attention newest --late-positions --decoder-blocks 1 --backend cpu > /tmp/train-rigid-lean.log 2>&1 &
$S train --env snake --data data/sets/snake-train --also-data data/sets/snake-train-hard --out out/snake-lean --iterations 15000 --seed 0 --components 1 --local-points 16 --local-attention newest --late-positions --decoder-blocks 1 --backend cpu > /tmp/train-snake-lean.log 2>&1 &
wait
date
