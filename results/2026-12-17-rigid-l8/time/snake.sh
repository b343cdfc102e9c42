set -e
cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
export RAYON_NUM_THREADS=1
O=/tmp/w/snake-time; mkdir -p $O
date
for i in 1 2; do for set in test test-hard; do
  x=""; [ $set = test-hard ] && x="--max-samples 500"
  $S evaluate --set data/sets/snake-$set --model assets/models/snake --trials 3 --backend cpu $x --records $O/$set-$i.json > $O/$set-$i.log 2>&1
  echo "$(date +%T) $set $i $(grep -A3 'birrt-star > 100' $O/$set-$i.log | grep '^| sil' | awk -F'|' '{print $(NF-2)"|"$(NF-1)}') $(grep -o 'decoder [0-9.]* ms per call' $O/$set-$i.log)"
done; done
echo SNAKE DONE
