"""The Python snippets of the README and docs/python.md run as written."""

import pathlib
import re

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
DOCS = [REPO / "README.md", REPO / "docs" / "python.md"]


def snippets(path):
    return re.findall(r"```python\n(.*?)```", path.read_text(), flags=re.S)


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_documented_python_runs(path, tmp_path, monkeypatch):
    found = snippets(path)
    assert found, f"{path} has no python snippet"
    monkeypatch.chdir(tmp_path)
    for code in found:
        exec(compile(code, str(path), "exec"), {})
