cd /work/main
BEFORE=/tmp/silrrt-head AFTER=/tmp/silrrt-proven ENVS=rigid SETS=test PASSES=6 bash results/2026-12-23-proven-free/time.sh /tmp/proven-long
BEFORE=/tmp/silrrt-head AFTER=/tmp/silrrt-proven ENVS=snake SETS=test-hard PASSES=4 bash results/2026-12-23-proven-free/time.sh /tmp/proven-long
echo LONG DONE
