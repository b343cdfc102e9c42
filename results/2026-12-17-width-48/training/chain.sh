cd /work/main
while ! grep -q "^exit" /tmp/w48/train.log; do sleep 10; done
B=/tmp/silrrt-new
M=/tmp/w48/rigid-w48
$B evaluate --set data/sets/rigid-validation --model $M --trials 3 --backend cpu --records /tmp/w48/v-w48.json > /tmp/w48/v-w48.log 2>&1
$B evaluate --set data/sets/rigid-validation-hard --model $M --trials 3 --max-samples 500 --backend cpu --records /tmp/w48/vh-w48.json > /tmp/w48/vh-w48.log 2>&1
echo "validation done $(date +%T)"
for pair in 1 2; do
 if [ $pair = 1 ]; then order="shipped w48"; else order="w48 shipped"; fi
 for m in $order; do
  if [ $m = shipped ]; then MM=assets/models/rigid; else MM=$M; fi
  RAYON_NUM_THREADS=1 $B evaluate --set data/sets/rigid-validation --model $MM --trials 3 --backend cpu --records /tmp/w48/t-v-$m-$pair.json > /tmp/w48/t-v-$m-$pair.log 2>&1
  RAYON_NUM_THREADS=1 $B evaluate --set data/sets/rigid-validation-hard --model $MM --trials 3 --max-samples 500 --backend cpu --records /tmp/w48/t-vh-$m-$pair.json > /tmp/w48/t-vh-$m-$pair.log 2>&1
  echo "time $m $pair $(date +%T)"
 done
done
echo finished
