set -e
cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
date
for set in train train-hard; do
  $S generate --env rigid --set $set --out data/sets/rigid-$set
  date; $S demos --set data/sets/rigid-$set; date
done
echo DATA DONE
$S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --out out/rigid-l8 --iterations 15000 --seed 0 --components 4 --local-points 8 --local-attention separate --decoder-blocks 1 --backend cpu
date; echo TRAIN DONE
