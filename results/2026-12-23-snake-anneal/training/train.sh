# S1 and S2 (the shipped snake model annealed 3000 iterations from 1e-4 and from 3e-4), side by
# side, then both on the validation sets.
S=${SILRRT:-/tmp/silrrt-exp}  # a copy of the release build, so that rebuilds do not touch it
O=${O:-/tmp/snake-anneal}
cd /work/main
mkdir -p $O
D="--env snake --data data/sets/snake-train --also-data data/sets/snake-train-hard --seed 0 --backend cpu"
date
for a in "s1 1e-4" "s2 3e-4"; do
  set -- $a
  $S train $D --out out/snake-anneal-$1 --iterations 3000 --init-model assets/models/snake \
    --lr-schedule cosine --learning-rate $2 > $O/train-snake-anneal-$1.log 2>&1 &
done
wait
echo "$(date +%T) trained"
for s in s1 s2; do
  SILRRT=$S scripts/validate.sh snake out/snake-anneal-$s anneal-$s $O
  echo "$(date +%T) $s validated"
done
date
echo ALL DONE
