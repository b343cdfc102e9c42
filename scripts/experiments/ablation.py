#!/usr/bin/env python3
"""Summarise `silrrt evaluate --records` files of several models on one set.

Usage: scripts/experiments/ablation.py [--birrt RECORDS.json] SET_DIR NAME=RECORDS.json [NAME=RECORDS.json ...]

A records file may be gzipped (`.json.gz`, as results/ keeps them).

With --birrt, uniform BiRRT*'s plans come from that file for every model
instead of from each model's own: a run with `evaluate --extend-steps N`
gives BiRRT* the same N steps, and this compares it with the protocol's
one-step BiRRT* of a default run.

For each model, over the set's certified problems (`silrrt certify`): the
success of SIL-RRT* and of uniform BiRRT*, the share of BiRRT*'s failures
SIL-RRT* removes, the median samples of both on the plans both solve, and
SIL-RRT*'s success per hard-set family (workspace index % 4: wall, bug trap,
maze, pockets; docs/protocol.md section 2). Prints Markdown tables.
"""
import gzip
import json
import math
import os
import sys

FAMILIES = ["wall", "bug trap", "maze", "pockets"]


def load_records(path):
    """The plan records of an `evaluate --records` file, plain or gzipped."""
    with (gzip.open if path.endswith(".gz") else open)(path, "rt") as f:
        return json.load(f)


def certified(set_dir):
    ok = set()
    for ws in sorted(os.listdir(set_dir)):
        path = os.path.join(set_dir, ws, "certificates.json")
        if not ws.startswith("ws-") or not os.path.exists(path):
            continue
        i = int(ws.split("-")[1])
        for c in json.load(open(path))["scenarios"]:
            if c["certified"]:
                ok.add((i, c["scenario"]))
    return ok


def by_planner(records, ok):
    out = {}
    for r in records:
        if (r["workspace"], r["scenario"]) in ok:
            out.setdefault(r["planner"], {})[(r["workspace"], r["scenario"], r["seed"])] = r
    return out


def median(values):
    """The nearest-rank median, as silrrt's own tables compute it."""
    s = sorted(values)
    return s[max(math.ceil(0.5 * len(s)), 1) - 1] if s else float("nan")


def rate(rs):
    return 100.0 * sum(r["solved"] for r in rs) / max(len(rs), 1)


def main():
    args = sys.argv[1:]
    baseline = None
    if args[:1] == ["--birrt"]:
        baseline, args = args[1], args[2:]
    set_dir, runs = args[0], [a.split("=", 1) for a in args[1:]]
    ok = certified(set_dir)
    fixed_bi = by_planner(load_records(baseline), ok)["birrt-star"] if baseline is not None else None
    print("| model | plans | SIL-RRT* | BiRRT* | BiRRT*'s failures removed | both solved | median samples SIL-RRT* / BiRRT* |")
    print("|---|---|---|---|---|---|---|")
    fam_rows = []
    for name, path in runs:
        p = by_planner(load_records(path), ok)
        sil = p["sil-rrt-star"]
        bi = fixed_bi if fixed_bi is not None else p["birrt-star"]
        keys = [k for k in sil if k in bi]
        f_sil = sum(not sil[k]["solved"] for k in keys)
        f_bi = sum(not bi[k]["solved"] for k in keys)
        both = [k for k in keys if sil[k]["solved"] and bi[k]["solved"]]
        med = lambda d: median([d[k]["samples"] for k in both])
        removed = 100.0 * (1 - f_sil / f_bi) if f_bi else float("nan")
        print(f"| {name} | {len(keys)} | {rate([sil[k] for k in keys]):.2f}% | {rate([bi[k] for k in keys]):.2f}% "
              f"| {removed:.1f}% | {len(both)} | {med(sil):.0f} / {med(bi):.0f} |")
        fam_rows.append((name, [rate([sil[k] for k in keys if k[0] % 4 == f]) for f in range(4)],
                         [rate([bi[k] for k in keys if k[0] % 4 == f]) for f in range(4)]))
    print()
    print("| model | " + " | ".join(FAMILIES) + " |")
    print("|---|" + "---|" * len(FAMILIES))
    for name, s, b in fam_rows:
        print(f"| {name} | " + " | ".join(f"{x:.1f}% ({y:.1f}%)" for x, y in zip(s, b)) + " |")
    print("\n(per family: SIL-RRT* (BiRRT*) success over certified problems)")


if __name__ == "__main__":
    main()
