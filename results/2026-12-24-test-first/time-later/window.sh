cd /work/main
SETS=test PASSES=6 SILRRT=/tmp/silrrt-head scripts/time-pairs.sh rigid /tmp/window3 shipped=assets/models/rigid
SETS=test-hard PASSES=3 SILRRT=/tmp/silrrt-head scripts/time-pairs.sh snake /tmp/window3 shipped=assets/models/snake
echo WINDOW DONE
