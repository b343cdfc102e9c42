"""The clock run by RRT-Connect's samples: per env, SIL-Connect's and RRT-Connect's median time
(ms) over the plans (problem and seed) whose RRT-Connect plan took a bucket's samples, and
RRT-Connect's failed plans that SIL-Connect's plan of the same problem and seed solves.

    python3 scripts/clock-buckets.py RUN_DIR/test-hard
"""
import csv
import glob
import os
import sys

EDGES = [(0, 1000, "≤ 1000"), (1000, 3000, "1000–3000"), (3000, 10000, "3000–10 000"),
         (10000, 30000, "10 000–30 000"), (30000, float("inf"), "> 30 000")]


def median(v):
    v = sorted(v)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def first_ms(r):
    return float(r["time_ms"]) if r["solved"] == "1" else float("inf")


def fmt(x):
    return "–" if x != x else ("∞" if x == float("inf") else f"{x:.3g}")


print("| env | " + " | ".join(e[2] for e in EDGES) + " | RRT-Connect's failures that SIL-Connect solves |")
print("|---" * (len(EDGES) + 2) + "|")
for env in ["2d", "rigid", "3d", "snake"]:
    f = glob.glob(os.path.join(sys.argv[1], env, "records-time-*.csv"))[0]
    rows = list(csv.DictReader(open(f)))
    plans = {}
    for r in rows:
        plans.setdefault(r["planner"], {}).setdefault((r["workspace"], r["scenario"], r["seed"]), r)
    ref, sil = plans["rrt-connect"], plans["sil-connect"]
    cells = []
    for lo, hi, _ in EDGES:
        ks = [k for k, r in ref.items() if r["solved"] == "1" and lo < int(r["samples"]) <= hi and k in sil]
        if not ks:
            cells.append("–")
            continue
        cells.append(f"{fmt(median([first_ms(sil[k]) for k in ks]))} / {fmt(median([first_ms(ref[k]) for k in ks]))}")
    failed = [k for k, r in ref.items() if r["solved"] != "1" and k in sil]
    solved = sum(sil[k]["solved"] == "1" for k in failed)
    name = {"2d": "2D", "3d": "3D"}.get(env, env)
    print(f"| {name} | " + " | ".join(cells) + f" | {solved} of {len(failed)} |")
