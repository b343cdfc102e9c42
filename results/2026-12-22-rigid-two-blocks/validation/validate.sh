# the candidate on the rigid body's validation sets (3 seeds, certified problems), one thread each, side by side
cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
O=/tmp/s/validation; mkdir -p $O
export RAYON_NUM_THREADS=1
date
$S evaluate --set data/sets/rigid-validation --model out/rigid-2b --trials 3 --backend cpu --records $O/2b-rigid-validation.json > $O/2b-rigid-validation.log 2>&1 &
$S evaluate --set data/sets/rigid-validation-hard --model out/rigid-2b --trials 3 --max-samples 500 --backend cpu --records $O/2b-rigid-validation-hard.json > $O/2b-rigid-validation-hard.log 2>&1
wait
date
echo VALIDATION 2b DONE
