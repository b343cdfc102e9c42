"""Shared fixtures: the repository's shipped scenes and a small generated set."""

import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENES = sorted((ROOT / "scenes").glob("*.json"))


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def small_set(tmp_path_factory):
    """Three workspaces of two 2D test scenarios each, with demonstrations."""
    import silrrt

    out = tmp_path_factory.mktemp("sets") / "2d-test"
    s = silrrt.generate("2d", "test", str(out), workspaces=3, scenarios=2)
    silrrt.demos(str(out), samples=300)
    return s
