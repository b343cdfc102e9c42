# Train the width-48 rigid model, then its validation runs (success).
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-head}
O=${O:-/tmp/w48}; mkdir -p $O
$S train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard \
  --iterations 15000 --seed 0 --backend cpu --components 4 --local-points 8 \
  --local-attention separate --late-positions --decoder-blocks 1 --width 48 \
  --out out/rigid-w48 > $O/train.log 2>&1
echo "$(date +%T) trained"
SILRRT=$S scripts/validate.sh rigid out/rigid-w48 w48 $O
echo "$(date +%T) validated"
echo ALL DONE
