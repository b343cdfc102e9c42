"""Summarise ompl/out/runs.csv: per scene and planner, success and the
median time to first solution and cost; then ours / OMPL for RRT* against
RRTstar and RRT-Connect against RRTConnect."""
import csv, statistics, sys, platform, subprocess

rows = list(csv.DictReader(open(sys.argv[1])))
by = {}
for r in rows:
    by.setdefault((r["scene"], r["planner"]), []).append(r)
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
try:
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
except OSError:
    commit = "?"
print(f"Machine: {cpu}, {platform.machine()}; commit {commit}; OMPL 1.5.2 (Debian libompl-dev), g++ -O2.\n")
print("| scene | planner | solved | median time ms | median cost | median collision checks |")
print("|---|---|---|---|---|---|")
med = {}
for (scene, planner), rs in sorted(by.items()):
    ok = [r for r in rs if r["solved"] in ("1", "True", "true")]
    t = statistics.median(float(r["time_ms"]) for r in ok) if ok else float("nan")
    c = statistics.median(float(r["cost"]) for r in ok) if ok else float("nan")
    k = statistics.median(int(r["checks"]) for r in ok) if ok else float("nan")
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
