set -e
cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
while ! grep -q "DATA DONE" /tmp/w/data.log; do sleep 20; done
export RAYON_NUM_THREADS=1
for set in test-hard test validation validation-hard; do
  date; $S generate --env rigid --set $set --out data/sets/rigid-$set
  $S certify --set data/sets/rigid-$set; date
done
echo SETS DONE
