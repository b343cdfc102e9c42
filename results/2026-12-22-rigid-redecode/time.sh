# Quiet time runs: rigid validation alone, one thread, nothing beside it, k = 1, 2, 3, 1.
set -e
cd /work/main
S=${SILRRT:-$HOME/.cache/silrrt-target/release/silrrt}
O=${O:-/tmp/redecode/time}; mkdir -p $O
export RAYON_NUM_THREADS=1
for k in 1 2 3 1b; do
  SILRRT_REDECODE_EVERY=${k%b} $S evaluate --set data/sets/rigid-validation --model assets/models/rigid --trials 3 --backend cpu --records $O/every-$k.json > $O/every-$k.log 2>&1
  echo "$(date +%T) k $k $(grep -A4 'birrt-star > 100' $O/every-$k.log | grep '^| sil' | awk -F'|' '{print $(NF-2)"|"$(NF-1)}') $(grep -o 'decoder [0-9.]* ms per call' $O/every-$k.log)"
done
