# Train the 8-point snake model, then its validation runs (success), then the time pairs.
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-head}
O=${O:-/tmp/l8}; mkdir -p $O
$S train --env snake --data data/sets/snake-train --also-data data/sets/snake-train-hard \
  --iterations 15000 --seed 0 --backend cpu --components 1 --local-points 8 \
  --local-attention joint --out out/snake-l8 > $O/train.log 2>&1
echo "$(date +%T) trained"
SILRRT=$S scripts/validate.sh snake out/snake-l8 l8 $O
echo "$(date +%T) validated"
export RAYON_NUM_THREADS=1
cell() { grep -A3 'birrt-star > 100' $1 | grep '^| sil' | awk -F'|' '{print $(NF-1)}'; }
for pass in 1 2; do
  for set in validation validation-hard; do
    x=""; [ ${set%-hard} != $set ] && x="--max-samples 500"
    for m in shipped l8; do
      M=assets/models/snake; [ $m = l8 ] && M=out/snake-l8
      $S evaluate --set data/sets/snake-$set --model $M --trials 3 --backend cpu $x > $O/time-$m-$set-$pass.log 2>&1
      echo "$(date +%T) snake $set $m pass $pass: $(cell $O/time-$m-$set-$pass.log) $(grep -o 'decoder [0-9.]* ms per call' $O/time-$m-$set-$pass.log)"
    done
  done
done
echo ALL DONE
