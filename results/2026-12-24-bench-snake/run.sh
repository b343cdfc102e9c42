# The paper's Table 1 setting with every planner, after the snake's model of 2026-12-24
# (two context nodes, 30 000 iterations) shipped: the release build of 6af8f1b
# (/tmp/silrrt-ctx), the test sets, 3 seeds, both cores planning.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
start=$(date +%s)
${SILRRT:-/tmp/silrrt-ctx} bench --env all --set test \
  --planners rrt-star,birrt-star,sil-rrt-star-paper,sil-rrt-star,sil-rrt-star-wsil,mpnet-nr \
  --trials 3 --backend cpu --out results/2026-12-24-bench-snake
echo "wall $(( $(date +%s) - start )) s"
