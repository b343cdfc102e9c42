"""What the side-by-side summarisers (bench/ompl/summarize.py, bench/vamp/summarize.py) share:
the machine line, per-run rows grouped by (scene, planner), and their medians over solved runs.

A run row is one line of the runs CSV that bench/plan-runs.sh and the other planners' drivers
write: scene,planner,seed,solved,time_ms,cost,checks.
"""
import csv
import platform
import statistics
import subprocess

NAN = float("nan")


def read_runs(path, group=lambda scene: scene):
    """The rows of a runs CSV, and the rows by (group(scene), planner)."""
    rows = list(csv.DictReader(open(path)))
    by = {}
    for r in rows:
        by.setdefault((group(r["scene"]), r["planner"]), []).append(r)
    return rows, by


def solved(rows):
    """The runs that found a path."""
    return [r for r in rows if r["solved"] in ("1", "True", "true")]


def median(rows, field, kind=float):
    """The median of `field` over `rows`, NaN when there are none."""
    return statistics.median(kind(r[field]) for r in rows) if rows else NAN


def machine(tools):
    """`Machine: CPU, arch; commit C; TOOLS.` for the top of a results file."""
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    except OSError:
        commit = "?"
    return f"Machine: {cpu}, {platform.machine()}; commit {commit}; {tools}.\n"
