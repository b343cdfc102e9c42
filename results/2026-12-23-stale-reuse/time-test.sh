# Issue 18's cells on the test sets, one thread, nothing beside it, two passes: the new default
# (--mixture-draws 3 along the branch) next to one call per changed input (--mixture-draws 1,
# the sampler before it) and the opt-in --mixture-draws-anywhere (its one test run), the
# release build of this folder's commit.
set -e
cd /work/main
S=${SILRRT:-/tmp/silrrt-mixture}
O=${O:-/tmp/reuse-time-test}
for env in rigid snake; do
  M=assets/models/$env
  SETS="test test-hard" SILRRT=$S scripts/time-pairs.sh $env $O one=$M,--mixture-draws=1 \
    default=$M anywhere=$M,--mixture-draws-anywhere
done
echo TIME DONE
