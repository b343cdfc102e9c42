# Quiet time pairs on test-hard, one thread, nothing beside: the shipped rigid
# model against the candidate M, in the order shipped, new, new, shipped.
set -e
cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
M=${M:?the candidate folder}
export RAYON_NUM_THREADS=1
O=/tmp/wide/time; mkdir -p $O
run() { # model tag
  $S evaluate --set data/sets/rigid-test-hard --max-samples 500 --model $1 --trials 3 --backend cpu --records $O/test-hard-$2.json > $O/test-hard-$2.log 2>&1
  echo "$(date +%T) test-hard $2 $(grep -A3 'birrt-star > 100' $O/test-hard-$2.log | grep '^| sil' | awk -F'|' '{print $(NF-2)"|"$(NF-1)}') $(grep -o 'decoder [0-9.]* ms per call' $O/test-hard-$2.log)"
}
date
run assets/models/rigid shipped-1
run $M new-1
run $M new-2
run assets/models/rigid shipped-2
echo TIME DONE
