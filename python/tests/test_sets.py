"""Problem sets: generation as the CLI does it, indexing, point clouds, demonstrations,
pickling, the benchmark's rows, and sharding them over an executor."""

import concurrent.futures
import multiprocessing
import pickle

import numpy as np
import pytest

import silrrt

TIMING = ("time_ms", "encode_ms", "decode_ms", "progress")


def without_timing(rows):
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows]


def test_a_set_lists_and_indexes_its_workspaces(small_set):
    s = small_set
    assert (s.env, s.name, len(s), s.scenarios, s.workspaces) == ("2d", "test", 3, 2, [0, 1, 2])
    w = s[1]
    assert w.index == 1 and len(w) == 2 and s[-1].index == 2
    scene = w[0]
    assert isinstance(scene, silrrt.Scene) and scene.to_json() == s.scene(1, 0).to_json()
    assert [x.to_json() for x in w.scenes()] == [w.scene(0).to_json(), w.scene(1).to_json()]
    with pytest.raises(IndexError):
        s[3]
    with pytest.raises(IndexError):
        w.scene(2)
    surface, interior = w.points()
    assert surface.ndim == 2 and surface.shape[1] == 2 and interior.shape[1] == 2
    assert len(surface) > 0


def test_demonstrations_are_arrays_that_pass_the_audit(small_set):
    demos = small_set[0].demos()
    assert {d["scenario"] for d in demos} == {0, 1}
    for d in demos:
        assert d["path"].shape[1] == 2 and np.allclose(d["path"][0], d["start"])
        scene = small_set[0].scene(d["scenario"])
        if d["attempt"] == 0:
            assert silrrt.validate(scene, d["path"]) is None


def test_generation_matches_the_same_seeds(tmp_path, small_set):
    again = silrrt.generate("2d", "test", str(tmp_path / "again"), workspaces=3, scenarios=2)
    assert again.scene(2, 1).to_json() == small_set.scene(2, 1).to_json()
    with pytest.raises(silrrt.SetError, match="set: expected one of"):
        silrrt.generate("2d", "nope", str(tmp_path / "x"))
    with pytest.raises(silrrt.SetError, match="env: expected one of"):
        silrrt.generate("4d", "test", str(tmp_path / "x"))
    with pytest.raises(OSError, match="manifest.json"):
        silrrt.ProblemSet(str(tmp_path / "nothing"))


def test_a_set_pickles_as_its_folder(small_set):
    p = pickle.loads(pickle.dumps(small_set))
    assert p.path == small_set.path and len(p) == 3


def test_bench_rows_and_their_shards_agree(small_set, tmp_path):
    sets = str(tmp_path / "sets")
    # `bench` opens {sets}/{env}-{set}: give it the small set there.
    import shutil

    shutil.copytree(small_set.path, f"{sets}/2d-test")
    planners = ["birrt-star", "rrt-connect", "sil-rrt-star", "no-such-planner"]
    rows = silrrt.bench("2d", "test", planners, seeds=[0, 1], sets=sets)
    assert len(rows) == 3 * 2 * 3 * 2
    assert [r["planner"] for r in rows[:12]] == ["birrt-star"] * 12
    assert {"samples", "cost", "collision_checks", "correct", "workspace", "scenario", "seed"} <= set(rows[0])
    assert all(r["correct"] for r in rows if r["solved"])
    # "spawn": a forked child inherits the parent's planning threads' locks
    # but not the threads (docs/python.md).
    spawn = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(2, mp_context=spawn) as pool:
        sharded = silrrt.bench("2d", "test", planners, seeds=[0, 1], sets=sets, executor=pool, shards=3)
    assert without_timing(sharded) == without_timing(rows)
    first = silrrt.bench("2d", "test", planners, seeds=[0, 1], sets=sets, workspaces=1)
    assert without_timing(first) == without_timing([r for r in rows if r["workspace"] == 0])
    _rows, absent = silrrt.bench_workspaces(f"{sets}/2d-test", planners, [0])
    assert [a for a, _ in absent] == ["no-such-planner"]
    assert absent[0][1].startswith("unknown planner `no-such-planner`")
    with pytest.raises(silrrt.PlanError, match="--draw max-widening"):
        silrrt.bench_workspaces(f"{sets}/2d-test", ["sil-rrt-star"], [0], draw=["max-widening=0.5"])
    # The draw options reach the planner through `bench` too: the paper's
    # single try plans otherwise than the default's free draws.
    with pytest.raises(silrrt.PlanError, match="--draw free-draw-tries"):
        silrrt.bench("2d", "test", ["sil-rrt-star"], seeds=[0], sets=sets, draw=["free-draw-tries=0"])
    paper = silrrt.bench("2d", "test", ["sil-rrt-star"], seeds=[0, 1], sets=sets, draws="paper")
    free = [r for r in rows if r["planner"] == "sil-rrt-star"]
    assert len(paper) == len(free)
    assert without_timing(paper) != without_timing(free)


def silrrt_binary():
    import os
    import pathlib

    path = os.environ.get("SILRRT_BIN") or os.path.join(
        os.environ.get("CARGO_TARGET_DIR", os.path.expanduser("~/.cache/silrrt-target")), "release", "silrrt"
    )
    if not pathlib.Path(path).is_file():
        if os.environ.get("CI"):
            raise AssertionError(f"no silrrt binary at {path} (CI builds it with cargo test)")
        pytest.skip(f"no silrrt binary at {path}")
    return path


def test_bench_rows_are_the_command_lines_records(small_set, tmp_path):
    import csv
    import shutil
    import subprocess

    sets = tmp_path / "sets"
    shutil.copytree(small_set.path, sets / "2d-test")
    planners = ["birrt-star", "sil-rrt-star"]
    subprocess.run(
        [silrrt_binary(), "bench", "--env", "2d", "--set", "test", "--planners", ",".join(planners),
         "--trials", "2", "--sets", str(sets), "--out", str(tmp_path / "out")],
        check=True, capture_output=True,
    )
    with open(tmp_path / "out" / "2d" / "records.csv") as f:
        cli = {(r["planner"], int(r["workspace"]), int(r["scenario"]), int(r["seed"])): r for r in csv.DictReader(f)}
    rows = silrrt.bench("2d", "test", planners, seeds=[0, 1], sets=str(sets))
    assert len(rows) == len(cli) == 3 * 2 * 2 * 2
    for r in rows:
        c = cli[(r["planner"], r["workspace"], r["scenario"], r["seed"])]
        assert (r["solved"], r["samples"], r["collision_checks"], r["nodes"]) == (
            c["solved"] == "1", int(c["samples"]), int(c["collision_checks"]), int(c["nodes"])
        )
        assert (r["cost"] is None and c["cost"] == "NaN") or abs(r["cost"] - float(c["cost"])) < 1e-9
