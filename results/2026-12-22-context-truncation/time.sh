# Quiet time runs: ENV validation alone, one thread, nothing beside it, for each k in KS.
set -e
cd /work/main
S=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
ENV=${ENV:-rigid}
O=${O:-/tmp/ctx/time}; mkdir -p $O
export RAYON_NUM_THREADS=1
for k in ${KS:-5 3 5b}; do
  SILRRT_CONTEXT_NODES=${k%b} $S evaluate --set data/sets/$ENV-${SET:-validation} --model assets/models/$ENV --trials 3 --backend cpu ${MAXS:+--max-samples $MAXS} --records $O/$ENV-${SET:-validation}-$k-${PASS:-1}.json > $O/$ENV-${SET:-validation}-$k-${PASS:-1}.log 2>&1
  echo "$(date +%T) $ENV ${SET:-validation} k $k $(grep -A4 'birrt-star > 100' $O/$ENV-${SET:-validation}-$k-${PASS:-1}.log | grep '^| sil' | awk -F'|' '{print $(NF-2)"|"$(NF-1)}') $(grep -o 'decoder [0-9.]* ms per call' $O/$ENV-${SET:-validation}-$k-${PASS:-1}.log)"
done
