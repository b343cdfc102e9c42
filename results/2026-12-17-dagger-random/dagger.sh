set -e
cd /work/main
B=/tmp/exp20/silrrt
date -u
$B dagger --env rigid --model assets/models/rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --plan-on data --rounds 3 --problems 800 --cap 200 --slow-samples 50 --expert-samples 10000 --label-copies 4 --iterations 1500 --seed 0 --backend cpu --out /tmp/exp20/rigid-dagger-random
date -u
RAYON_NUM_THREADS=1 $B evaluate --set data/sets/rigid-validation --model /tmp/exp20/rigid-dagger-random --trials 3 --backend cpu --records /tmp/exp20/v.json > /tmp/exp20/v.log 2>&1
RAYON_NUM_THREADS=1 $B evaluate --set data/sets/rigid-validation-hard --model /tmp/exp20/rigid-dagger-random --trials 3 --max-samples 500 --backend cpu --records /tmp/exp20/vh.json > /tmp/exp20/vh.log 2>&1
date -u
echo done
