# usage: test.sh NAME (out/2d-NAME); the candidate's one run on the 2D point's test sets
cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
O=/tmp/s/test; mkdir -p $O
export RAYON_NUM_THREADS=1
date
$S evaluate --set data/sets/2d-test --model out/2d-$1 --trials 3 --backend cpu --records $O/$1-2d-test.json > $O/$1-2d-test.log 2>&1 &
$S evaluate --set data/sets/2d-test-hard --model out/2d-$1 --trials 3 --max-samples 500 --backend cpu --records $O/$1-2d-test-hard.json > $O/$1-2d-test-hard.log 2>&1
wait
date
echo TEST $1 DONE
