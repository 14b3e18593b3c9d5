"""docs/python.md: every example runs, in order; docs/api.md is current (issue 28)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
GUIDE = ROOT / "docs" / "python.md"


def examples() -> list[str]:
    return re.findall(r"```python\n(.*?)```", GUIDE.read_text(), flags=re.S)


def test_every_example_of_the_python_guide_runs(tmp_path: Path, monkeypatch) -> None:
    pytest.importorskip("gymnasium")
    pytest.importorskip("control")
    monkeypatch.chdir(tmp_path)
    blocks = examples()
    assert len(blocks) >= 8
    namespace: dict = {"__name__": "docs_python"}
    for i, code in enumerate(blocks):
        exec(compile(code, f"docs/python.md example {i + 1}", "exec"), namespace)
    assert (tmp_path / "chase.yaml").exists()


def test_the_api_reference_is_current() -> None:
    done = subprocess.run([sys.executable, str(ROOT / "docs/scripts/api_reference.py"),
                           "--check"], capture_output=True, text=True, check=False,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stdout + done.stderr
