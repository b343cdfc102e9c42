"""silrrt from Python: planners, problem sets, the learned sampler and the benchmark.

The planning, loading and checking are Rust (``silrrt._silrrt``); this file
adds :func:`bench`, which can shard a benchmark over any
``concurrent.futures`` executor or a Ray cluster. See ``docs/python.md``.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version
from typing import Any, Iterable, Optional, Sequence

from silrrt._silrrt import (
    MODELS_DIR,
    ConfigError,
    Model,
    ModelError,
    PlanError,
    PlanResult,
    ProblemSet,
    Scene,
    SceneError,
    SetError,
    Workspace,
    bench_workspaces,
    demos,
    generate,
    open_or_generate,
    plan,
    plan_options,
    planners,
    validate,
)

try:
    __version__ = version("silrrt")
except PackageNotFoundError:  # imported from a source tree, not installed
    __version__ = "unknown"

__all__ = [
    "MODELS_DIR",
    "ConfigError",
    "Model",
    "ModelError",
    "PlanError",
    "PlanResult",
    "ProblemSet",
    "Scene",
    "SceneError",
    "SetError",
    "Workspace",
    "bench",
    "bench_workspaces",
    "demos",
    "generate",
    "open_or_generate",
    "plan",
    "plan_options",
    "planners",
    "validate",
]

# The benchmark's default line-up, as `silrrt bench` runs it.
DEFAULT_PLANNERS = (
    "rrt-star",
    "birrt-star",
    "sil-rrt-star-paper",
    "sil-rrt-star-wsil",
    "sil-rrt-star",
    "mpnet-nr",
)


def bench(
    env: str,
    set: str,
    planners: Sequence[str] = DEFAULT_PLANNERS,
    seeds: Iterable[int] = (0, 1, 2),
    executor: Any = None,
    workspaces: Optional[int] = None,
    sets: str = "data/sets",
    models: Optional[str] = None,
    backend: str = "cpu",
    shards: Optional[int] = None,
    **draws: Any,
) -> list:
    """The rows of ``silrrt bench --env ENV --set SET`` (one dict per plan).

    ``draws`` are the learned draws, passed on to :func:`bench_workspaces`:
    ``draws`` (``"default"`` or ``"paper"``) and ``draw`` (a list of
    ``"KEY=VALUE"`` changes to the preset), as ``silrrt bench --draws
    --draw`` takes them.

    The set is read from ``{sets}/{env}-{set}`` and generated there first if
    missing. ``workspaces`` keeps the first N. Without an ``executor`` every
    plan runs here, in parallel over this machine's cores. With one, the
    workspaces are split into ``shards`` (default: 4 per worker, or 8) and
    each shard runs as one task. An executor is a ``concurrent.futures``
    executor (anything with ``submit``) or the ``ray`` module after
    ``ray.init(...)``. The rows come back in the benchmark's order whatever
    ran them: by planner (in the order given), then workspace, scenario and
    seed. Planners that cannot run (no model) are left out, as ``silrrt
    bench`` leaves them out of its table; :func:`bench_workspaces` says why.
    """
    planners = list(planners)
    seeds = [int(s) for s in seeds]
    problem_set = open_or_generate(env, set, f"{sets}/{env}-{set}")
    chosen = problem_set.workspaces
    if workspaces is not None:
        chosen = chosen[:workspaces]
    args = (problem_set.path, planners, seeds)
    kwargs = {"models": models, "backend": backend, **draws}
    if executor is None:
        rows, _absent = bench_workspaces(*args, workspaces=chosen, **kwargs)
    else:
        n = shards or max(1, 4 * _workers(executor))
        parts = [chosen[i::n] for i in range(n)]
        parts = [sorted(p) for p in parts if p]
        results = _map(executor, [(args, dict(kwargs, workspaces=p)) for p in parts])
        rows = [r for rs, _absent in results for r in rs]
    order = {p: i for i, p in enumerate(planners)}
    rows.sort(key=lambda r: (order.get(r["planner"], len(order)), r["workspace"], r["scenario"], r["seed"]))
    return rows


def _run_shard(args, kwargs):
    """One shard of a benchmark, on whichever worker runs it."""
    import silrrt

    return silrrt.bench_workspaces(*args, **kwargs)


def _workers(executor) -> int:
    n = getattr(executor, "_max_workers", None)
    if n:
        return int(n)
    if hasattr(executor, "cluster_resources"):
        return max(1, int(executor.cluster_resources().get("CPU", 1)))
    return 2


def _map(executor, tasks):
    if hasattr(executor, "submit"):
        futures = [executor.submit(_run_shard, a, k) for a, k in tasks]
        return [f.result() for f in futures]
    if hasattr(executor, "remote") and hasattr(executor, "get"):
        remote = executor.remote(_run_shard)
        return executor.get([remote.remote(a, k) for a, k in tasks])
    raise TypeError(
        "executor: expected a concurrent.futures executor (with submit) or the ray module, got "
        + type(executor).__name__
    )
