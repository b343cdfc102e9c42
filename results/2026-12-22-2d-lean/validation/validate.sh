# usage: validate.sh NAME (out/2d-NAME); the shipped model as NAME=shipped
cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
O=/tmp/s/validation; mkdir -p $O
export RAYON_NUM_THREADS=1
M=out/2d-$1; [ "$1" = shipped ] && M=assets/models/2d
date
$S evaluate --set data/sets/2d-validation --model $M --trials 3 --backend cpu --records $O/$1-2d-validation.json > $O/$1-2d-validation.log 2>&1
$S evaluate --set data/sets/2d-validation-hard --model $M --trials 3 --max-samples 500 --backend cpu --records $O/$1-2d-validation-hard.json > $O/$1-2d-validation-hard.log 2>&1
date
echo VALIDATION $1 DONE
