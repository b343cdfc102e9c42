# The validation time cells, one thread, nothing beside it, two passes; in each, the run with the
# variable set next to the one without (the same binary).
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-end}
export RAYON_NUM_THREADS=1
O=${O:-/tmp/step-end-time}; mkdir -p $O
cell() { grep -A3 'birrt-star > 100' $1 | grep '^| sil' | awk -F'|' '{print $(NF-1)}'; }
for pass in 1 2; do
  for env in rigid snake; do
    for set in validation validation-hard; do
      x=""; [ ${set%-hard} != $set ] && x="--max-samples 500"
      for v in end off; do
        if [ $v = end ]; then export SILRRT_STEP_END=1; else unset SILRRT_STEP_END; fi
        $S evaluate --set data/sets/$env-$set --model assets/models/$env --trials 3 --backend cpu $x \
          > $O/$v-$env-$set-$pass.log 2>&1
        echo "$(date +%T) $env $set $v pass $pass: $(cell $O/$v-$env-$set-$pass.log) $(grep -o 'decoder [0-9.]* ms per call' $O/$v-$env-$set-$pass.log)"
      done
    done
  done
done
unset SILRRT_STEP_END
echo TIME DONE
