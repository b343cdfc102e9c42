#!/usr/bin/env python3
"""Each SIL-RRT* plan timed by two binaries that make the same plans: the median per-plan time
ratio (AFTER / BEFORE), on all solved plans and on the time cell's problems (both planners solve,
uniform BiRRT* needs more than 100 samples), and the cell itself for each run.

Usage: paired.py BEFORE.json[.gz] AFTER.json[.gz]
"""
import gzip
import json
import statistics as st
import sys


def load(path):
    with (gzip.open(path, "rt") if path.endswith(".gz") else open(path)) as f:
        return {(r["planner"], r["workspace"], r["scenario"], r["seed"]): r for r in json.load(f)}


def cell_keys(runs):
    """The SIL-RRT* keys of the cell's problems (the same in both runs: the plans are)."""
    return [
        k for k, r in runs.items()
        if k[0] == "sil-rrt-star" and r["solved"]
        and runs[("birrt-star",) + k[1:]]["solved"]
        and runs[("birrt-star",) + k[1:]]["samples"] > 100
    ]


def main():
    before, after = load(sys.argv[1]), load(sys.argv[2])
    cell = cell_keys(before)
    solved = [k for k, r in before.items() if k[0] == "sil-rrt-star" and r["solved"]]
    for name, keys in (("solved SIL-RRT* plans", solved), ("cell problems", cell)):
        ratio = st.median(after[k]["time_ms"] / before[k]["time_ms"] for k in keys)
        checks = sum(after[k]["collision_checks"] for k in keys) / sum(before[k]["collision_checks"] for k in keys)
        print(f"{name}: {len(keys)}, median time ratio {ratio:.3f}, checks ratio {checks:.3f}")
    for name, runs in (("before", before), ("after", after)):
        sil = st.median(runs[k]["time_ms"] for k in cell)
        bi = st.median(runs[("birrt-star",) + k[1:]]["time_ms"] for k in cell)
        print(f"cell {name}: {sil / bi:.3f}x ({sil:.3f} / {bi:.3f} ms)")


if __name__ == "__main__":
    main()
