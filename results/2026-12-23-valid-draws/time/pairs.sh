# Issue 18's time cells with free learned draws (the default since c882578): one thread, nothing
# beside it, the rigid body's and the snake's test and test-hard sets (cap 500), two passes.
# The cell: SIL-RRT*'s median time to the first solution over uniform BiRRT*'s, on problems both
# solve where BiRRT* needs more than 100 samples (both planners in the same run).
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-step}
export RAYON_NUM_THREADS=1
O=${O:-/tmp/time}; mkdir -p $O
for pass in 1 2; do
  for env in rigid snake; do
    for set in test test-hard; do
      x=""; [ ${set%-hard} != $set ] && x="--max-samples 500"
      $S evaluate --set data/sets/$env-$set --model assets/models/$env --trials 3 --backend cpu $x \
        > $O/$env-$set-$pass.log 2>&1
      echo "$(date +%T) $env $set pass $pass: $(grep -A3 'birrt-star > 100' $O/$env-$set-$pass.log | grep '^| sil' | awk -F'|' '{print $(NF-2)"|"$(NF-1)}') $(grep -o 'decoder [0-9.]* ms per call' $O/$env-$set-$pass.log)"
    done
  done
done
echo TIME DONE
