# the rigid body's sets, regenerated on a fresh VM (a set is the same bytes wherever it is written)
S=$HOME/.cache/silrrt-target/release/silrrt
cd /work/main
date
for set in train train-hard validation validation-hard test test-hard; do
  [ -f data/sets/rigid-$set/manifest.json ] && continue
  $S generate --env rigid --set $set --out data/sets/rigid-$set
done
$S demos --set data/sets/rigid-train-hard &
$S demos --set data/sets/rigid-train
wait
for set in validation validation-hard test test-hard; do $S certify --set data/sets/rigid-$set; done
date
echo DATA DONE
