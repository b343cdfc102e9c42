#!/usr/bin/env python3
"""Whether two `silrrt evaluate --records` files hold the same plans.

Usage: scripts/experiments/same_records.py A.json[.gz] B.json[.gz] [--ignore FIELD]...

Plans are matched by (planner, workspace, scenario, seed) and compared in
every field but the times (time_ms, encode_ms, decode_ms and the timed
progress), which is how results/ checks that a rebuilt or patched binary
plans as the shipped one did. `--ignore FIELD` leaves another field out
(`collision_checks`, for a change that only saves checks). Prints the counts
and the first differing plans; exits 1 if any plan differs or is missing
from B.
"""
import argparse
import sys

from ablation import load_records

TIMED = {"time_ms", "encode_ms", "decode_ms", "progress"}


def keyed(records):
    return {(r["planner"], r["workspace"], r["scenario"], r["seed"]): r for r in records}


def main():
    args = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    args.add_argument("a")
    args.add_argument("b")
    args.add_argument("--ignore", action="append", default=[], metavar="FIELD")
    opts = args.parse_args()
    ignored = TIMED | set(opts.ignore)
    a, b = keyed(load_records(opts.a)), keyed(load_records(opts.b))
    differ = [k for k, r in a.items() if k not in b or any(r[f] != b[k].get(f) for f in r if f not in ignored)]
    print(f"{len(a)} plans in A, {len(b)} in B, {len(differ)} differ or are missing from B")
    for k in differ[:10]:
        print("  ", k)
    sys.exit(1 if differ else 0)


if __name__ == "__main__":
    main()
