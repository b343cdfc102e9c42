# Quiet time pairs: the shipped (old) model against l8 on rigid validation, validation-hard,
# and then (after the test run) on test and test-hard. One thread, nothing beside.
set -e
cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
export RAYON_NUM_THREADS=1
O=/tmp/w/time; mkdir -p $O
run() { # model tag set extra...
  local m=$1 tag=$2 set=$3; shift 3
  $S evaluate --set data/sets/rigid-$set --model $m --trials 3 --backend cpu "$@" --records $O/$set-$tag.json > $O/$set-$tag.log 2>&1
  echo "$(date +%T) $set $tag"; grep "birrt-star >" -A3 $O/$set-$tag.log | grep "^| sil" | awk -F'|' '{print $(NF-1)}'
}
date
for set in validation validation-hard test test-hard; do
  x=""; [ ${set%-hard} != $set ] && x="--max-samples 500"
  run /tmp/w/rigid-old old-1 $set $x
  run assets/models/rigid l8-1 $set $x
  run assets/models/rigid l8-2 $set $x
  run /tmp/w/rigid-old old-2 $set $x
done
echo TIME DONE
