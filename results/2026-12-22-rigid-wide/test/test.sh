# The chosen candidate's one run on the test sets (3 seeds; test-hard at cap
# 500), its provenance updated on this first run. M is its folder.
cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
M=${M:?the chosen model folder}
O=/tmp/wide/test; mkdir -p $O
export RAYON_NUM_THREADS=1
date
$S evaluate --set data/sets/rigid-test --model $M --trials 3 --backend cpu --update-provenance --records $O/rigid-test.json > $O/rigid-test.log 2>&1 &
$S evaluate --set data/sets/rigid-test-hard --max-samples 500 --model $M --trials 3 --backend cpu --records $O/rigid-test-hard.json > $O/rigid-test-hard.log 2>&1
wait
date
echo TEST DONE
