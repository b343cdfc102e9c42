# Train the one-block snake model, then its validation runs (success), then the time pairs.
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-head}
O=${O:-/tmp/b1}; mkdir -p $O
$S train --env snake --data data/sets/snake-train --also-data data/sets/snake-train-hard \
  --iterations 15000 --seed 0 --backend cpu --components 1 --local-points 16 \
  --local-attention joint --decoder-blocks 1 --out out/snake-b1 > $O/train.log 2>&1
echo "$(date +%T) trained"
SILRRT=$S scripts/validate.sh snake out/snake-b1 b1 $O
echo "$(date +%T) validated"
export RAYON_NUM_THREADS=1
cell() { grep -A3 'birrt-star > 100' $1 | grep '^| sil' | awk -F'|' '{print $(NF-1)}'; }
for pass in 1 2; do
  for set in validation validation-hard; do
    x=""; [ ${set%-hard} != $set ] && x="--max-samples 500"
    for m in shipped b1; do
      M=assets/models/snake; [ $m = b1 ] && M=out/snake-b1
      $S evaluate --set data/sets/snake-$set --model $M --trials 3 --backend cpu $x > $O/time-$m-$set-$pass.log 2>&1
      echo "$(date +%T) snake $set $m pass $pass: $(cell $O/time-$m-$set-$pass.log) $(grep -o 'decoder [0-9.]* ms per call' $O/time-$m-$set-$pass.log)"
    done
  done
done
echo ALL DONE
