"""Scenes: loading, round trips, checks, pickling, and errors with the loader's messages."""

import json
import pickle

import numpy as np
import pytest

import silrrt
from conftest import SCENES


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.stem)
def test_dict_json_and_pickle_round_trips(path):
    s = silrrt.Scene.load(str(path))
    again = silrrt.Scene.from_dict(s.to_dict())
    assert again.to_json() == s.to_json()
    assert silrrt.Scene.from_json(s.to_json()).to_dict() == s.to_dict()
    p = pickle.loads(pickle.dumps(s))
    assert p.to_json() == s.to_json() and p.name == s.name
    assert s.to_dict()["robot"]["kind"] == json.loads(path.read_text())["robot"]["kind"]


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.stem)
def test_shapes_and_checks(path):
    s = silrrt.Scene.load(str(path))
    assert s.start.shape == (s.dims,) and s.goal.shape == (s.dims,)
    assert s.start.dtype == np.float64
    assert s.bounds.shape == (2, 3 if s.env == "3d" else 2)
    assert s.check(s.start) and s.check(list(s.goal))
    outside = np.array(s.start)
    outside[0] = s.bounds[1][0] + 5.0
    assert not s.check(outside)
    assert not s.check_motion(s.start, outside)


def test_a_motion_through_a_wall_is_invalid():
    wall = {
        "version": 1,
        "name": "wall",
        "robot": {"kind": "point2d"},
        "bounds": {"min": [0, 0], "max": [10, 10]},
        "obstacles": [{"box": {"center": [5, 5], "half_extents": [0.5, 5]}}],
        "start": [1, 5],
        "goal": [9, 5],
    }
    s = silrrt.Scene.from_dict(wall)
    assert s.check([1, 5]) and not s.check([5, 5])
    assert not s.check_motion([1, 5], [9, 5])
    assert s.check_motion([1, 5], [1, 9])
    assert silrrt.validate(s, [[1, 5], [9, 5]]).startswith("edge 0")


def test_a_polygon_blocks_points_and_motions_and_a_bad_one_is_named():
    scene = {
        "version": 1,
        "name": "triangle",
        "robot": {"kind": "point2d"},
        "bounds": {"min": [0, 0], "max": [10, 10]},
        "obstacles": [{"polygon": {"vertices": [[3, 2], [7, 2], [5, 8]]}}],
        "start": [1, 5],
        "goal": [9, 5],
    }
    s = silrrt.Scene.from_dict(scene)
    assert not s.check([5, 4]) and s.check([3.5, 7])
    assert not s.check_motion([1, 5], [9, 5])
    assert s.check_motion([1, 9], [9, 9])
    assert s.to_dict()["obstacles"][0]["polygon"]["vertices"] == [[3, 2], [7, 2], [5, 8]]
    scene["obstacles"][0]["polygon"]["vertices"] = [[3, 2], [5, 8], [7, 2]]
    with pytest.raises(silrrt.SceneError, match=r"obstacles\[0\]\.polygon\.vertices: .*counter-clockwise"):
        silrrt.Scene.from_dict(scene)


def test_errors_carry_the_loaders_message(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"version": 1, "name": "x", "robot": {"kind": "point2d"},'
                   ' "bounds": {"min": [0, 0], "max": [10, 10]},'
                   ' "obstacles": [{"ball": {"center": [5, 5], "radius": -1}}],'
                   ' "start": [1, 1], "goal": [9, 9]}')
    with pytest.raises(silrrt.SceneError) as e:
        silrrt.Scene.load(str(bad))
    # The Rust loader's message, unchanged: the file, the JSON path, the problem.
    assert str(e.value) == f"{bad}: obstacles[0].ball.radius: must be > 0, got -1"
    with pytest.raises(silrrt.SceneError, match="line 1"):
        silrrt.Scene.from_json("{ not json")
    with pytest.raises(OSError, match="missing.json"):
        silrrt.Scene.load(str(tmp_path / "missing.json"))
    blocked = json.loads(bad.read_text())
    blocked["obstacles"][0]["ball"]["radius"] = 2.0
    blocked["start"] = [5, 5]
    with pytest.raises(silrrt.SceneError, match="start"):
        silrrt.Scene.from_dict(blocked, name="blocked")


def test_configurations_of_the_wrong_shape_or_not_finite_are_errors():
    s = silrrt.Scene.load(str(SCENES[0]))
    with pytest.raises(silrrt.ConfigError, match="expected 2 coordinates"):
        s.check([1.0, 2.0, 3.0])
    with pytest.raises(silrrt.ConfigError, match=r"config\[1\]: expected a finite number"):
        s.check([1.0, float("nan")])
    with pytest.raises(silrrt.ConfigError, match=r"path\[1\]"):
        silrrt.validate(s, [[1.0, 1.0], [1.0]])
