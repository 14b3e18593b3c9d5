"""hpct ships py.typed: `mypy hpct` (strictness in pyproject's [tool.mypy]) must pass."""

from __future__ import annotations

import subprocess
import sys

import pytest

from tests.conftest import ROOT


@pytest.mark.slow
def test_mypy_is_clean_on_the_package() -> None:
    proc = subprocess.run([sys.executable, "-m", "mypy", "hpct"], capture_output=True,
                          text=True, timeout=600, cwd=ROOT)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-2000:]
    assert "Success: no issues found" in proc.stdout
