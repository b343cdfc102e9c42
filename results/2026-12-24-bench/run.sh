# The paper's Table 1 setting with every planner and the current defaults (the release build
# of 5f8c2ce, /tmp/silrrt-bench): the test sets, 3 seeds, both cores planning.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
start=$(date +%s)
${SILRRT:-/tmp/silrrt-bench} bench --env all --set test \
  --planners rrt-star,birrt-star,sil-rrt-star-paper,sil-rrt-star,sil-rrt-star-wsil,mpnet-nr \
  --trials 3 --backend cpu --out results/2026-12-24-bench
echo "wall $(( $(date +%s) - start )) s"
