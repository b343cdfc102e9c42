# B (the shipped recipe from fresh weights, cosine rate) beside A1 then A2 (the shipped model
# annealed for 3000 iterations from 1e-4 and from 3e-4); each validated as soon as it is done.
S=${SILRRT:-/tmp/silrrt-exp}  # a copy of the release build, so that rebuilds do not touch it
O=${O:-/tmp/cosine}
cd /work/main
mkdir -p $O
D="--env rigid --data data/sets/rigid-train --also-data data/sets/rigid-train-hard --seed 0 --backend cpu"
date
(
  $S train $D --out out/rigid-cosine --iterations 15000 --components 4 --local-points 8 \
    --local-attention separate --late-positions --decoder-blocks 1 --lr-schedule cosine \
    > $O/train-rigid-cosine.log 2>&1
  echo "$(date +%T) B trained"
  SILRRT=$S scripts/validate.sh rigid out/rigid-cosine cosine $O
  echo "$(date +%T) B validated"
) &
for a in "a1 1e-4" "a2 3e-4"; do
  set -- $a
  $S train $D --out out/rigid-anneal-$1 --iterations 3000 --init-model assets/models/rigid \
    --lr-schedule cosine --learning-rate $2 > $O/train-rigid-anneal-$1.log 2>&1
  echo "$(date +%T) $1 trained"
  SILRRT=$S scripts/validate.sh rigid out/rigid-anneal-$1 anneal-$1 $O
  echo "$(date +%T) $1 validated"
done
wait
date
echo ALL DONE
