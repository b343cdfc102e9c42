"""One line per set, env and planner from a clock run's records: the targets' numbers.

    python3 scripts/clock-summary.py RUN_DIR > summary.csv   (RUN_DIR holds test-hard/ and test/)
"""
import csv
import glob
import os
import sys


def first_ms(r):
    return float(r["time_ms"]) if r["solved"] == "1" else float("inf")


def median(v):
    v = sorted(v)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def per_problem(rows, planner):
    by = {}
    for r in rows:
        if r["planner"] == planner:
            by.setdefault((r["workspace"], r["scenario"]), []).append(r)
    return {
        k: (median([first_ms(r) for r in v]), median([int(r["samples"]) for r in v]), all(r["solved"] == "1" for r in v))
        for k, v in by.items()
    }


out = csv.writer(sys.stdout)
out.writerow(["set", "env", "planner", "plans", "solved", "le_10ms", "le_100ms", "median_ms",
              "problems", "ratio_of_medians", "hard_problems", "hard_ratio_of_medians"])
for s in ["test-hard", "test"]:
    for env in ["2d", "rigid", "3d", "snake"]:
        f = glob.glob(os.path.join(sys.argv[1], s, env, "records-time-*.csv"))[0]
        rows = list(csv.DictReader(open(f)))
        ref = per_problem(rows, "rrt-connect")
        keys = [k for k, v in ref.items() if v[2]]
        hard = [k for k in keys if ref[k][1] > 1000]
        for p in ["rrt-connect", "sil-connect"]:
            mine = [r for r in rows if r["planner"] == p]
            pp = per_problem(rows, p)
            ratio = lambda ks: median([pp[k][0] for k in ks]) / median([ref[k][0] for k in ks]) if ks else float("nan")
            n = len(mine)
            out.writerow([s, env, p, n, f"{sum(r['solved'] == '1' for r in mine) / n:.4f}",
                          f"{sum(first_ms(r) <= 10 for r in mine) / n:.4f}",
                          f"{sum(first_ms(r) <= 100 for r in mine) / n:.4f}",
                          f"{median([first_ms(r) for r in mine]):.4g}",
                          len(keys), f"{ratio(keys):.3f}", len(hard), f"{ratio(hard):.3f}"])
