# the 2D sets, regenerated on a fresh VM (a set is the same bytes wherever it is written)
S=$HOME/.cache/silrrt-target/release/silrrt
cd /work/main
date
for set in train train-hard validation validation-hard test test-hard; do
  [ -f data/sets/2d-$set/manifest.json ] && continue
  $S generate --env 2d --set $set --out data/sets/2d-$set
done
$S demos --set data/sets/2d-train-hard &
$S demos --set data/sets/2d-train
wait
for set in validation validation-hard test test-hard; do $S certify --set data/sets/2d-$set; done
date
echo DATA DONE
