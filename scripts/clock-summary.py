"""A clock run's tables from its records (`silrrt bench --time-limit-ms`).

    python3 scripts/clock-summary.py RUN_DIR > summary.csv
        one CSV line per set, env and planner with the targets' numbers
        (RUN_DIR holds test-hard/ and test/, or one of them)
    python3 scripts/clock-summary.py --buckets SET_DIR > buckets.md
        per env, SIL-Connect's and RRT-Connect's median time (ms) over the plans (problem and
        seed) whose RRT-Connect plan took a bucket's samples, and RRT-Connect's failed plans
        that SIL-Connect's plan of the same problem and seed solves
    python3 scripts/clock-summary.py --bound ENV_DIR...
        per run of both planners, what SIL-Connect's plans would cost if the network were
        free: the ratio of median times where RRT-Connect needs > 1000 samples, as run, with
        each plan's encoding and decoder calls taken out, and with each of its draws costing
        what RRT-Connect's draws cost on that problem (the ratio of samples)
"""
import csv
import glob
import os
import sys

ENVS = ["2d", "rigid", "3d", "snake"]
BUCKETS = [(0, 1000, "≤ 1000"), (1000, 3000, "1000–3000"), (3000, 10000, "3000–10 000"),
           (10000, 30000, "10 000–30 000"), (30000, float("inf"), "> 30 000")]


def first_ms(r):
    return float(r["time_ms"]) if r["solved"] == "1" else float("inf")


def median(v):
    v = sorted(v)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def records(set_dir, env):
    f = glob.glob(os.path.join(set_dir, env, "records-time-*.csv"))[0]
    return list(csv.DictReader(open(f)))


def per_problem(rows, planner):
    by = {}
    for r in rows:
        if r["planner"] == planner:
            by.setdefault((r["workspace"], r["scenario"]), []).append(r)
    return {
        k: (median([first_ms(r) for r in v]), median([int(r["samples"]) for r in v]), all(r["solved"] == "1" for r in v))
        for k, v in by.items()
    }


def both_planners(rows):
    """RRT-Connect's and SIL-Connect's plans, each by (workspace, scenario, seed)."""
    plans = {}
    for r in rows:
        plans.setdefault(r["planner"], {}).setdefault((r["workspace"], r["scenario"], r["seed"]), r)
    return plans["rrt-connect"], plans["sil-connect"]


def summary(run_dir):
    out = csv.writer(sys.stdout)
    out.writerow(["set", "env", "planner", "plans", "solved", "le_10ms", "le_100ms", "median_ms",
                  "problems", "ratio_of_medians", "hard_problems", "hard_ratio_of_medians"])
    # The sets the run has (a multi-query run is test-hard alone).
    for s in [s for s in ["test-hard", "test"] if os.path.isdir(os.path.join(run_dir, s))]:
        for env in ENVS:
            rows = records(os.path.join(run_dir, s), env)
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


def buckets(set_dir):
    fmt = lambda x: "∞" if x == float("inf") else f"{x:.3g}"
    print("| env | " + " | ".join(b[2] for b in BUCKETS) + " | RRT-Connect's failures that SIL-Connect solves |")
    print("|---" * (len(BUCKETS) + 2) + "|")
    for env in ENVS:
        ref, sil = both_planners(records(set_dir, env))
        cells = []
        for lo, hi, _ in BUCKETS:
            ks = [k for k, r in ref.items() if r["solved"] == "1" and lo < int(r["samples"]) <= hi and k in sil]
            cells.append(f"{fmt(median([first_ms(sil[k]) for k in ks]))} / {fmt(median([first_ms(ref[k]) for k in ks]))}"
                         if ks else "–")
        failed = [k for k, r in ref.items() if r["solved"] != "1" and k in sil]
        solved = sum(sil[k]["solved"] == "1" for k in failed)
        name = {"2d": "2D", "3d": "3D"}.get(env, env)
        print(f"| {name} | " + " | ".join(cells) + f" | {solved} of {len(failed)} |")


def bound(env_dirs):
    print("| run | problems | as run | network free | draws at RRT-Connect's cost |")
    print("|---|---|---|---|---|")
    for d in env_dirs:
        d = os.path.normpath(d)
        ref, sil = both_planners(records(os.path.dirname(d), os.path.basename(d)))
        ks = [k for k, r in ref.items() if r["solved"] == "1" and int(r["samples"]) > 1000 and k in sil]
        base = median([first_ms(ref[k]) for k in ks])
        as_run = median([first_ms(sil[k]) for k in ks])
        free = median([first_ms(sil[k]) - float(sil[k]["encode_ms"]) - float(sil[k]["decode_ms"]) for k in ks])
        per_draw = [first_ms(ref[k]) / int(ref[k]["samples"]) for k in ks]
        parity = median([int(sil[k]["samples"]) * c if sil[k]["solved"] == "1" else float("inf")
                         for k, c in zip(ks, per_draw)])
        print(f"| {d} | {len(ks)} | {as_run / base:.2f} | {free / base:.2f} | {parity / base:.2f} |")


if __name__ == "__main__":
    if sys.argv[1] == "--buckets":
        buckets(sys.argv[2])
    elif sys.argv[1] == "--bound":
        bound(sys.argv[2:])
    else:
        summary(sys.argv[1])
