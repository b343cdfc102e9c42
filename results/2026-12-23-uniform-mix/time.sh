# The validation time cells, one thread, nothing beside it, two passes; in each, every value's run
# next to the default's (the same binary).
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-head}
export RAYON_NUM_THREADS=1
O=${O:-/tmp/umix-time}; mkdir -p $O
cell() { grep -A3 'birrt-star > 100' $1 | grep '^| sil' | awk -F'|' '{print $(NF-1)}'; }
for pass in 1 2; do
  for env in rigid snake; do
    for set in validation validation-hard; do
      x=""; [ ${set%-hard} != $set ] && x="--max-samples 500"
      for mix in 0.1 0.05 0.2; do
        $S evaluate --set data/sets/$env-$set --model assets/models/$env --trials 3 --backend cpu $x \
          --uniform-mix $mix > $O/mix-$mix-$env-$set-$pass.log 2>&1
        echo "$(date +%T) $env $set mix $mix pass $pass: $(cell $O/mix-$mix-$env-$set-$pass.log) $(grep -o 'decoder [0-9.]* ms per call' $O/mix-$mix-$env-$set-$pass.log)"
      done
    done
  done
done
echo TIME DONE
