"""Shared helpers for the test suite."""

from __future__ import annotations

import shutil
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"
_RUNS: dict[tuple[str, tuple[str, ...], int], Any] = {}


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


def shared_run(config: str | Path, overrides: Sequence[str] = (), seed: int | None = None
               ) -> Any:
    """The :class:`hpct.experiment.Result` of a run, simulated once per test session:
    tests that check the same run (same file, overrides and seed) share it, so they must
    not modify it. ``config`` is a file name in configs/ or a path."""
    import hpct

    path = Path(config) if Path(config).is_absolute() else CONFIGS / config
    experiment = hpct.load(path, overrides=list(overrides), seed=seed)
    key = (str(path), tuple(overrides), experiment.seed)
    if key not in _RUNS:
        _RUNS[key] = experiment.run()
    return _RUNS[key]
