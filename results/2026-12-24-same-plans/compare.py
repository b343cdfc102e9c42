"""Compare two `silrrt bench` output folders plan by plan, every field but the times.

Usage: compare.py OLD_DIR NEW_DIR > summary.csv
Prints one line per (env, planner): plans in each, and how many differ.
"""
import csv
import sys

FIELDS = ["solved", "samples", "cost", "collision_checks", "nodes", "decodes", "reused_draws", "correct"]


def load(d, env):
    out = {}
    with open(f"{d}/{env}/records.csv") as f:
        for r in csv.DictReader(f):
            out[(r["planner"], r["workspace"], r["scenario"], r["seed"])] = tuple(r[c] for c in FIELDS)
    return out


old_dir, new_dir = sys.argv[1], sys.argv[2]
print("env,planner,plans_before,plans_after,differ")
for env in ["2d", "rigid", "3d", "snake"]:
    a, b = load(old_dir, env), load(new_dir, env)
    for p in sorted({k[0] for k in a} | {k[0] for k in b}):
        ka = {k for k in a if k[0] == p}
        kb = {k for k in b if k[0] == p}
        differ = sum(1 for k in ka | kb if a.get(k) != b.get(k))
        print(f"{env},{p},{len(ka)},{len(kb)},{differ}")
