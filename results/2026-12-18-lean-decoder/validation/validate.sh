cd /work/main
S=$HOME/.cache/silrrt-target/release/silrrt
O=/tmp/lean/validation; mkdir -p $O
export RAYON_NUM_THREADS=1
v() { # env set extra
  $S evaluate --set data/sets/$1-$2 --model out/$1-lean --trials 3 --backend cpu $3 --records $O/$1-$2.json > $O/$1-$2.log 2>&1
  echo "$(date +%T) $1 $2 done"
}
date
(v rigid validation; v rigid validation-hard "--max-samples 500") &
(while [ ! -f out/snake-lean/model.json ] || pgrep -f "silrrt train --env snake" >/dev/null; do sleep 5; done; v snake validation; v snake validation-hard "--max-samples 500") &
wait
date
echo VALIDATION DONE
