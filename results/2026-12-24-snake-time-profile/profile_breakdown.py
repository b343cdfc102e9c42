#!/usr/bin/env python3
"""Shares of a plan's profile samples by what they fall under, per planner.

Reads `perf script -F ip,sym --no-demangle` output of a `perf record
--call-graph dwarf` run of `silrrt evaluate` (one stack per blank-line
separated block, innermost frame first) and prints, for SIL-RRT* and
BiRRT*, the share of their samples in each part. A sample counts in the
first part of the list whose test its stack passes.
"""
import collections
import sys


def stacks(path):
    cur = []
    for line in open(path):
        line = line.strip()
        if not line:
            if cur:
                yield cur
            cur = []
            continue
        parts = line.split(None, 1)
        cur.append(parts[1] if len(parts) > 1 else "?")
    if cur:
        yield cur


def planner(stack):
    for frame in stack:
        if "plan_sil_rrt_star" in frame or "SilRrtStar" in frame:
            return "sil-rrt-star"
        if "BiRrtStar" in frame:
            return "birrt-star"
        if "RrtStar" in frame:
            return "rrt-star"
    return None


def has(stack, *names):
    return any(n in f for f in stack for n in names)


DECODER = ("CpuDecoder", "cpu_kernels", "row_block", "tile<", "mul_add", "decode_with")
PARTS = [
    ("decoder (products, norms, GELU, softmax)", lambda s: has(s, "LearnedSampler") and has(s, *DECODER)),
    ("nearest surface points", lambda s: has(s, "LearnedSampler") and has(s, "push_nearest", "CloudGrid")),
    ("normal draws (Box-Muller)", lambda s: has(s, "LearnedSampler") and has(s, "standard_normal")),
    ("free draws' own tests", lambda s: has(s, "LearnedSampler") and has(s, "reachable", "CollisionChecker")),
    ("rest of the sampler", lambda s: has(s, "LearnedSampler")),
    ("tree collision checks", lambda s: has(s, "CollisionChecker")),
    ("tree nearest-node searches", lambda s: has(s, "KdTree")),
    ("rest", lambda s: True),
]

counts = collections.defaultdict(collections.Counter)
for stack in stacks(sys.argv[1]):
    p = planner(stack)
    if p not in ("sil-rrt-star", "birrt-star"):
        continue
    for name, test in PARTS:
        if test(stack):
            counts[p][name] += 1
            break
for p, c in counts.items():
    total = sum(c.values())
    print(f"{p}: {total} samples")
    for name, _ in PARTS:
        print(f"  {name:42s} {100 * c[name] / total:5.1f}%")
