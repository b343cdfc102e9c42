# The probe's runs: success for 3 and 4 SIL-RRT* steps, then the time pairs
# (each candidate's run next to the default's, the same binary).
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-steps}
O=${O:-/tmp/steps}; mkdir -p $O
M=assets/models/snake
for k in ${CANDIDATES-3 4}; do
  SILRRT_PROBE_SIL_STEPS=$k SILRRT=$S scripts/validate.sh snake $M s$k $O
  echo "$(date +%T) validated s$k"
done
[ -n "${SUCCESS_ONLY:-}" ] && exit 0
export RAYON_NUM_THREADS=1
cell() { grep -A3 'birrt-star > 100' $1 | grep '^| sil' | awk -F'|' '{print $(NF-1)}'; }
for pass in 1 2; do
  for set in validation validation-hard; do
    x=""; [ ${set%-hard} != $set ] && x="--max-samples 500"
    for k in default ${TIMED:-3 4}; do
      if [ $k = default ]; then unset SILRRT_PROBE_SIL_STEPS; else export SILRRT_PROBE_SIL_STEPS=$k; fi
      $S evaluate --set data/sets/snake-$set --model $M --trials 3 --backend cpu $x > $O/time-$k-$set-$pass.log 2>&1
      echo "$(date +%T) snake $set $k pass $pass: $(cell $O/time-$k-$set-$pass.log) $(grep -o 'decoder [0-9.]* ms per call' $O/time-$k-$set-$pass.log)"
    done
  done
done
unset SILRRT_PROBE_SIL_STEPS
echo ALL DONE
