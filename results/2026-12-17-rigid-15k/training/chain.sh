set -e
cd /work/main
B=/tmp/exp19/silrrt
date -u
$B train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --out /tmp/exp19/rigid-d1-15k --iterations 15000 --seed 0 --components 4 --local-points 16 --local-attention separate --decoder-blocks 1 --backend cpu
date -u
$B dagger --env rigid --model /tmp/exp19/rigid-d1-15k --data data/sets/rigid-train-hard --also-data data/sets/rigid-train --plan-on data --rounds 3 --problems 800 --cap 500 --slow-samples 100 --expert-samples 10000 --label-copies 4 --iterations 1500 --seed 0 --backend cpu --out /tmp/exp19/rigid-d1-15k-dagger
date -u
