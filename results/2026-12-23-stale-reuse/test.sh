# The one run on the test sets with the second form at k = 3 (the default since this folder's
# commit): the shipped models on test (writing their provenance's test fields) and test-hard
# (cap 500), the paper-faithful models on test-hard, then the headline bench.
set -e
cd /work/main
export SILRRT=${SILRRT:-/tmp/silrrt-mixture}
export RAYON_NUM_THREADS=1
O=${O:-results/2026-12-23-stale-reuse/test}
mkdir -p $O
for env in 2d rigid 3d snake; do
  scripts/validate.sh $env assets/models/$env shipped $O test --update-provenance
  $SILRRT evaluate --set data/sets/$env-test-hard --model assets/models/$env-paper --trials 3 --backend cpu \
    --max-samples 500 --records $O/paper-$env-test-hard.json > $O/paper-$env-test-hard.log 2>&1
  echo "$(date +%T) $env done"
done
unset RAYON_NUM_THREADS
$SILRRT bench --env all --set test --planners sil-rrt-star-paper,sil-rrt-star --trials 3 --backend cpu \
  --out results/2026-12-23-stale-reuse/bench > $O/bench.log 2>&1
echo "$(date +%T) TEST DONE"
