# The chosen candidate's one run on the test sets (3 seeds; test-hard at cap
# 500), its provenance updated on this first run. M is its folder.
cd /work/main
export SILRRT=$HOME/.cache/silrrt-target/release/silrrt
M=${M:?the chosen model folder}
date
scripts/validate.sh rigid "$M" weighted-2b /tmp/wide/test test --update-provenance
date
echo TEST DONE
