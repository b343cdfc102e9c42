# The paper's Table 1 setting with every planner, after the snake model reading 8 points
# (2026-12-24-snake-points, G8) shipped: the release build of 4ffef13
# (/tmp/silrrt-pts), the test sets, 3 seeds, both cores planning.
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
start=$(date +%s)
${SILRRT:-/tmp/silrrt-pts} bench --env all --set test \
  --planners rrt-star,birrt-star,sil-rrt-star-paper,sil-rrt-star,sil-rrt-star-wsil,mpnet-nr \
  --trials 3 --backend cpu --out results/2026-12-24-bench-snake-points
echo "wall $(( $(date +%s) - start )) s"
