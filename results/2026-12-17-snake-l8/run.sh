set -e
cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
date
for set in train train-hard; do
  nice -n 5 $S generate --env snake --set $set --out data/sets/snake-$set
  nice -n 5 $S demos --set data/sets/snake-$set; date
done
for set in validation validation-hard; do
  $S generate --env snake --set $set --out data/sets/snake-$set
  RAYON_NUM_THREADS=1 nice -n 5 $S certify --set data/sets/snake-$set; date
done
echo DATA DONE
$S train --env snake --data data/sets/snake-train --also-data data/sets/snake-train-hard --iterations 15000 --seed 0 --backend cpu --components 1 --local-points 8 --local-attention joint --out out/snake-l8
date; echo TRAIN DONE
for set in validation validation-hard; do
  x=""; [ $set = validation-hard ] && x="--max-samples 500"
  $S evaluate --set data/sets/snake-$set --model out/snake-l8 --trials 3 --backend cpu $x --records /tmp/w/snake-l8/$set.json > /tmp/w/snake-l8/$set.log 2>&1
  $S evaluate --set data/sets/snake-$set --model assets/models/snake --trials 3 --backend cpu $x --records /tmp/w/snake-l8/$set-shipped.json > /tmp/w/snake-l8/$set-shipped.log 2>&1
  date
done
echo EVAL DONE
