# Quiet time pairs, one thread, nothing beside: the replaced rigid model (8 local points) against
# the one with late positions, in the order old, late, late, old, on each set.
set -e
cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
export RAYON_NUM_THREADS=1
O=${O:-/tmp/lean/time}; mkdir -p $O
run() { # model tag set extra...
  local m=$1 tag=$2 set=$3; shift 3
  $S evaluate --set data/sets/rigid-$set --model $m --trials 3 --backend cpu "$@" --records $O/$set-$tag.json > $O/$set-$tag.log 2>&1
  echo "$(date +%T) $set $tag $(grep -A3 'birrt-star > 100' $O/$set-$tag.log | grep '^| sil' | awk -F'|' '{print $(NF-2)"|"$(NF-1)}') $(grep -o 'decoder [0-9.]* ms per call' $O/$set-$tag.log)"
}
date
for set in validation validation-hard test test-hard; do
  x=""; [ ${set%-hard} != $set ] && x="--max-samples 500"
  run /tmp/lean/rigid-old old-1 $set $x
  run assets/models/rigid late-1 $set $x
  run assets/models/rigid late-2 $set $x
  run /tmp/lean/rigid-old old-2 $set $x
done
echo TIME DONE
