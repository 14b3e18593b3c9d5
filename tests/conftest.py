"""Shared helpers for the test suite."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"


@pytest.fixture
def configs_dir() -> Path:
    return CONFIGS


def console_script() -> list[str]:
    """The installed ``hpct`` command (or the CLI run through this interpreter)."""
    script = Path(sys.executable).with_name("hpct")
    if script.exists():
        return [str(script)]
    found = shutil.which("hpct")
    return [found] if found else [sys.executable, "-c", "from hpct.cli import app; app()"]
