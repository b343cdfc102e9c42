"""The benchmark on a Ray cluster against the same benchmark in one process, row by row.

    python3 bench/ray/compare.py [--address ADDR] [--workspaces 20] [--seeds 3]

Runs `silrrt.bench("2d", "test", ...)` on the first WORKSPACES workspaces of the 2D test set
twice: in this process, and sharded over the Ray cluster at ADDR (default: a local cluster
started here). Checks that both give the same rows for the same seeds (every column but the
timings), prints the wall times, and exits non-zero on any difference.
"""

import argparse
import sys
import time

import ray

import silrrt

TIMING = ("time_ms", "encode_ms", "decode_ms", "progress")
PLANNERS = ["rrt-star", "birrt-star", "rrt-connect", "sil-rrt-star"]


def strip(rows):
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--address", default=None, help="a running cluster (ray://host:10001 or auto)")
    p.add_argument("--workspaces", type=int, default=20)
    p.add_argument("--seeds", type=int, default=3)
    a = p.parse_args()
    seeds = list(range(a.seeds))

    started = time.perf_counter()
    here = silrrt.bench("2d", "test", PLANNERS, seeds, workspaces=a.workspaces)
    here_s = time.perf_counter() - started

    ray.init(address=a.address)
    cpus = int(ray.cluster_resources().get("CPU", 1))
    started = time.perf_counter()
    on_ray = silrrt.bench("2d", "test", PLANNERS, seeds, workspaces=a.workspaces, executor=ray)
    ray_s = time.perf_counter() - started
    ray.shutdown()

    same = strip(here) == strip(on_ray)
    print(f"{len(here)} plans ({a.workspaces} workspaces x 10 scenarios x {len(PLANNERS)} planners "
          f"x {len(seeds)} seeds)")
    print(f"one process: {here_s:.1f} s; Ray ({cpus} CPUs): {ray_s:.1f} s")
    if not same:
        diff = next(i for i, (x, y) in enumerate(zip(strip(here), strip(on_ray))) if x != y) \
            if len(here) == len(on_ray) else min(len(here), len(on_ray))
        print(f"DIFFERENT from row {diff}: {here[diff] if diff < len(here) else None} vs "
              f"{on_ray[diff] if diff < len(on_ray) else None}")
        return 1
    print("the merged Ray rows equal the single-process rows, row by row")
    return 0


if __name__ == "__main__":
    sys.exit(main())
