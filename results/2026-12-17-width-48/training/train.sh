cd /work/main
/tmp/silrrt-w train --env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --out /tmp/w48/rigid-w48 --iterations 15000 --seed 0 --components 4 --local-points 16 --local-attention separate --decoder-blocks 1 --width 48 --backend cpu
echo "exit $?"
