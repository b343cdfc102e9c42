"""What a plan costs from Python, against the command line's in-process time per plan.

    python3 bench/python/overhead.py [SILRRT] [--trials N] [--scene F] [--planner P]

Plans SCENE with PLANNER for seeds 0..N-1 twice: once by `silrrt.plan` in this process, timing
each call from Python (argument conversion, the GIL release and the result object included), and
once by `SILRRT plan --trials N --json`, which times each plan inside the process as the
benchmark does. Prints both medians and their ratio (issue target: below 2). SILRRT defaults to
$CARGO_TARGET_DIR/release/silrrt.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import silrrt


def main():
    p = argparse.ArgumentParser()
    target = os.environ.get("CARGO_TARGET_DIR", os.path.expanduser("~/.cache/silrrt-target"))
    p.add_argument("silrrt", nargs="?", default=os.path.join(target, "release", "silrrt"))
    p.add_argument("--trials", type=int, default=2000)
    p.add_argument("--scene", default="scenes/2d-forest.json")
    p.add_argument("--planner", default="rrt-connect")
    a = p.parse_args()

    scene = silrrt.Scene.load(a.scene)
    for seed in range(50):  # warm-up, as the CLI's first trials are
        silrrt.plan(scene, a.planner, seed=seed)
    calls, inside = [], []
    for seed in range(a.trials):
        t = time.perf_counter()
        r = silrrt.plan(scene, a.planner, seed=seed, max_samples=100_000)
        calls.append((time.perf_counter() - t) * 1e3)
        inside.append(r.time_ms)
        assert r.solved

    out = subprocess.run(
        [a.silrrt, "plan", "--scene", a.scene, "--planner", a.planner, "--trials", str(a.trials),
         "--max-samples", "100000", "--json"],
        check=True, capture_output=True, text=True,
    ).stdout
    cli = [json.loads(line)["time_ms"] for line in out.splitlines()]

    py_call, py_inside, cli_median = (statistics.median(v) for v in (calls, inside, cli))
    print(f"| what | median ms per plan ({a.trials} plans of {a.scene}, {a.planner}) |")
    print("|---|---|")
    print(f"| `silrrt.plan` from Python, whole call | {py_call:.4f} |")
    print(f"| the same plans, timed inside the plan | {py_inside:.4f} |")
    print(f"| `silrrt plan --trials {a.trials}` (the CLI, in process) | {cli_median:.4f} |")
    print(f"\nPython call / CLI: {py_call / cli_median:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
