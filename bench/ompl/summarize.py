"""Summarise bench/ompl/out/runs.csv: per scene and planner, success and the
median time to first solution and cost; then ours / OMPL for RRT* against
RRTstar and RRT-Connect against RRTConnect."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from runs_summary import machine, median, read_runs, solved  # noqa: E402

rows, by = read_runs(sys.argv[1])
print(machine("OMPL 1.5.2 (Debian libompl-dev), g++ -O2"))
print("| scene | planner | solved | median time ms | median cost | median collision checks |")
print("|---|---|---|---|---|---|")
med = {}
for (scene, planner), rs in sorted(by.items()):
    ok = solved(rs)
    t, c, k = median(ok, "time_ms"), median(ok, "cost"), median(ok, "checks", int)
    med[(scene, planner)] = t
    print(f"| {scene} | {planner} | {len(ok)}/{len(rs)} | {t:.3f} | {c:.2f} | {k:.0f} |")
print("\n| scene | ours / OMPL, RRT* vs RRTstar | ours / OMPL, RRT-Connect vs RRTConnect |")
print("|---|---|---|")
for scene in sorted({s for s, _ in by}):
    a = med.get((scene, "silrrt-rrt-star"), float("nan")) / med.get((scene, "RRTstar"), float("nan"))
    b = med.get((scene, "silrrt-rrt-connect"), float("nan")) / med.get((scene, "RRTConnect"), float("nan"))
    print(f"| {scene} | {a:.2f}× | {b:.2f}× |")
if len(sys.argv) > 2:
    print("\nEvery OMPL solution path re-checked by silrrt's independent audit "
          "(`silrrt check SCENE --paths FILE`, the planners' motion resolution):\n")
    print("```")
    print("".join(l for l in open(sys.argv[2]) if " ok (" not in l and not l.startswith("error:")), end="")
    print("```")
