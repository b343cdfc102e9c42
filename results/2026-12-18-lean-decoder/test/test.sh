cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
O=/tmp/lean/test; mkdir -p $O
export RAYON_NUM_THREADS=1
date
$S evaluate --set data/sets/rigid-test --model assets/models/rigid --trials 3 --backend cpu --update-provenance --records $O/rigid-test.json > $O/rigid-test.log 2>&1 &
$S evaluate --set data/sets/rigid-test-hard --max-samples 500 --model assets/models/rigid --trials 3 --backend cpu --records $O/rigid-test-hard.json > $O/rigid-test-hard.log 2>&1
wait
date
echo TEST DONE
