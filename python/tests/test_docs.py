"""The worked example of docs/python.md runs and gives what it says."""
import re

import pytest

from conftest import SOURCE_DIR

MARKER = "# example: run by python/tests/test_docs.py"


def examples():
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    return [b for b in blocks if b.startswith(MARKER)]


def test_the_worked_example_runs(tmp_path, monkeypatch, capsys):
    pytest.importorskip("matplotlib")
    blocks = examples()
    assert len(blocks) == 1
    monkeypatch.chdir(tmp_path)
    exec(compile(blocks[0], "docs/python.md", "exec"), {})
    out = capsys.readouterr().out
    assert "['N', 'a', 'phi', 't', 'traj', 'u', 'x']" in out
    # The figures the document quotes.
    assert "nUPE 3.9e-03" in out
    assert "nCPE 7.9e-03" in out
    assert "potential error 1.3e-02" in out
    assert (tmp_path / "python_example.png").stat().st_size > 10000
    assert (tmp_path / "model.json").exists()
