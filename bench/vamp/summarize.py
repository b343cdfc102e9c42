"""Summarises bench/vamp/out/runs.csv: per scene (the test-set problems
pooled) and planner, success and the median time to the first solution and
cost; then our RRT-Connect's median time over VAMP's RRTC's; then the audit.

    python3 bench/vamp/summarize.py RUNS_CSV AUDIT_TXT SEEDS
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from runs_summary import machine, median, read_runs, solved  # noqa: E402


def group(scene):
    # Problems of a set (data/sets/3d-test/ws-NNNN/scene-MM.json) pool into one row.
    return "3d-test, first workspaces" if "/ws-" in scene else scene


rows, by = read_runs(sys.argv[1], group)
problems = {}
for r in rows:
    problems.setdefault(group(r["scene"]), set()).add(r["scene"])
try:
    import importlib.metadata as md
    vamp_version = md.version("vamp-planner")
except Exception:
    vamp_version = "?"
print(machine(f"vamp-planner {vamp_version}"))
print("| scene | problems | planner | solved | median time ms | median cost |")
print("|---|---|---|---|---|---|")
med = {}
for (scene, planner), rs in sorted(by.items()):
    ok = solved(rs)
    t, c = median(ok, "time_ms"), median(ok, "cost")
    med[(scene, planner)] = t
    print(f"| {scene} | {len(problems[scene])} | {planner} | {len(ok)}/{len(rs)} | {t:.4g} | {c:.2f} |")
print("\n| scene | our RRT-Connect / VAMP RRTC, median time | the same with --straight-line-first |")
print("|---|---|---|")
for scene in sorted(problems):
    a = med.get((scene, "silrrt-rrt-connect"), float("nan"))
    line = med.get((scene, "silrrt-rrt-connect-line"), float("nan"))
    b = med.get((scene, "vamp-rrtc"), float("nan"))
    print(f"| {scene} | {a / b:.2f}× | {line / b:.2f}× |")
# The audit: per scene, `silrrt check` lists each invalid path by its line
# in the paths file, where the first SEEDS lines are RRTC's solutions and the
# rest AORRTC's (every run solved; an unsolved run writes no line, which
# the counts below would then misattribute, so they say so).
seeds = int(sys.argv[3])
audit = open(sys.argv[2]).read().splitlines()
invalid = {}
scene_of_block = None
for line in audit:
    if " ok (" in line:
        scene_of_block = group(line.split(":")[0])
    elif ": line " in line:
        k = int(line.split(": line ")[1].split(":")[0])
        planner = "vamp-rrtc" if k <= seeds else "vamp-aorrtc"
        invalid.setdefault((scene_of_block, planner), []).append(line)
all_solved = all(r["solved"] == "1" for r in rows if r["planner"].startswith("vamp-"))
print("\nEvery VAMP solution path re-checked by silrrt's independent audit "
      "(`silrrt check SCENE --paths FILE`: the exact segment test for the 3D point)"
      + ("" if all_solved else " (some VAMP runs failed, so the split by planner below is approximate)")
      + ":\n")
print("| scene | planner | paths | rejected by the audit |")
print("|---|---|---|---|")
for (scene, planner), rs in sorted(by.items()):
    if not planner.startswith("vamp-"):
        continue
    solved = sum(r["solved"] == "1" for r in rs)
    print(f"| {scene} | {planner} | {solved} | {len(invalid.get((scene, planner), []))} |")
print("\nThe rejections, as the audit gives them:\n")
print("```")
for key in sorted(invalid):
    for line in invalid[key]:
        print(line)
print("```")
