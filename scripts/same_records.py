#!/usr/bin/env python3
"""Whether two `silrrt evaluate --records` files hold the same plans.

Usage: scripts/same_records.py A.json[.gz] B.json[.gz]

Plans are matched by (planner, workspace, scenario, seed) and compared in
every field but the times (time_ms, encode_ms, decode_ms and the timed
progress), which is how results/ checks that a rebuilt or patched binary
plans as the shipped one did. Prints the counts and the first differing
plans; exits 1 if any plan differs or is missing from B.
"""
import sys

from ablation import load_records

TIMED = {"time_ms", "encode_ms", "decode_ms", "progress"}


def keyed(records):
    return {(r["planner"], r["workspace"], r["scenario"], r["seed"]): r for r in records}


def main():
    a, b = (keyed(load_records(p)) for p in sys.argv[1:3])
    differ = [k for k, r in a.items() if k not in b or any(r[f] != b[k].get(f) for f in r if f not in TIMED)]
    print(f"{len(a)} plans in A, {len(b)} in B, {len(differ)} differ or are missing from B")
    for k in differ[:10]:
        print("  ", k)
    sys.exit(1 if differ else 0)


if __name__ == "__main__":
    main()
