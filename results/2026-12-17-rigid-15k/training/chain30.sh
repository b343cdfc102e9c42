set -e
cd /work/main
B=/tmp/exp19/silrrt
date -u
$B train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --out /tmp/exp19/rigid-d1-30k --iterations 30000 --seed 0 --components 4 --local-points 16 --local-attention separate --decoder-blocks 1 --backend cpu
date -u
for s in validation-hard validation; do
  cap=""; [ $s = validation-hard ] && cap="--max-samples 500"
  RAYON_NUM_THREADS=1 $B evaluate --set data/sets/rigid-$s --model /tmp/exp19/rigid-d1-30k --trials 3 $cap --backend cpu --records /tmp/exp19/30k-$s.json > /tmp/exp19/30k-$s.log 2>&1
done
date -u
