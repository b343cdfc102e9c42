S=$HOME/.cache/silrrt-target/release/silrrt
cd /work/main
date
$S train --env 2d --data data/sets/2d-train --also-data data/sets/2d-train-hard --out out/2d-a --iterations 15000 --seed 0 --components 4 --local-points 8 --local-attention separate --late-positions --decoder-blocks 1 --backend cpu > /tmp/s/train-2d-a.log 2>&1 &
$S train --env 2d --data data/sets/2d-train --also-data data/sets/2d-train-hard --out out/2d-b --iterations 5000 --seed 0 --components 4 --local-points 16 --local-attention separate --late-positions --backend cpu > /tmp/s/train-2d-b.log 2>&1 &
wait
date
echo TRAIN DONE
