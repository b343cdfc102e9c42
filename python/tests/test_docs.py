"""docs/python.md's worked example runs as written."""

import re

from conftest import ROOT


def test_the_worked_example_runs(tmp_path, monkeypatch):
    doc = (ROOT / "docs" / "python.md").read_text()
    example = re.findall(r"```python\n(.*?)```", doc, re.S)[0]
    monkeypatch.chdir(tmp_path)
    exec(compile(example, "docs/python.md", "exec"), {})
    assert (tmp_path / "data" / "sets" / "2d-test" / "manifest.json").is_file()
