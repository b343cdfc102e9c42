"""Whether a thread pool plans in parallel: the same plans one after another and on a pool.

    python3 bench/python/threads.py [--threads 2] [--plans 12] [--scene F] [--repeats 3]

Plans SCENE with anytime RRT* (3000 samples) for seeds 0..PLANS-1 in this thread, then on a
ThreadPoolExecutor of THREADS workers, REPEATS times, and prints the best time of each and their
ratio. The plans release the GIL, so on an otherwise idle machine the ratio approaches THREADS.
The costs must be the same both ways (checked; `python/tests/test_plan.py` checks it too).
"""

import argparse
import concurrent.futures
import time

import silrrt


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--plans", type=int, default=12)
    p.add_argument("--scene", default="scenes/rigid-warehouse.json")
    p.add_argument("--repeats", type=int, default=3)
    a = p.parse_args()
    scene = silrrt.Scene.load(a.scene)
    seeds = list(range(a.plans))

    def one(seed):
        return silrrt.plan(scene, "rrt-star", seed=seed, max_samples=3000, anytime=True).cost

    serial, parallel = [], []
    for _ in range(a.repeats):
        started = time.perf_counter()
        alone = [one(k) for k in seeds]
        serial.append(time.perf_counter() - started)
        with concurrent.futures.ThreadPoolExecutor(a.threads) as pool:
            started = time.perf_counter()
            pooled = list(pool.map(one, seeds))
            parallel.append(time.perf_counter() - started)
        assert pooled == alone, "a pool gave other plans"
    s, t = min(serial), min(parallel)
    print(f"{a.plans} plans of {a.scene}: {s:.3f} s one after another, {t:.3f} s on "
          f"{a.threads} threads ({s / t:.2f}x)")


if __name__ == "__main__":
    main()
