# The rigid body's sets for this experiment: the shipped model's train,
# train-hard, validation and validation-hard sets (checksum 1620d44… for
# train + train-hard), and the train-wide set (1000 layouts x 5 scenarios,
# base seed 5) with its RRT* demonstrations.
cd /work/main
export SILRRT=$HOME/.cache/silrrt-target/release/silrrt
scripts/make-sets.sh rigid train train-hard validation validation-hard test test-hard train-wide
