"""Shared helpers for the test suite."""

from __future__ import annotations

import fcntl
import hashlib
import os
import pickle
import shutil
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"
_RUNS: dict[tuple[str, tuple[str, ...], int], Any] = {}
_SHARED: Path | None = None  # under xdist: a folder the session's workers share


@pytest.hookimpl(tryfirst=True)
def pytest_configure(config: pytest.Config) -> None:
    """pytest's closing summary line is printed at every quietness a user may add:
    ``-q`` on top of the ``-q`` in ``addopts`` would otherwise drop it (CI reads it)."""
    if config.option.verbose < -1:
        config.option.verbose = -1


@pytest.fixture(scope="session", autouse=True)
def _shared_runs_folder(tmp_path_factory: pytest.TempPathFactory) -> None:
    """Each xdist worker's base temp is a child of the session's: its parent is shared
    (and cleaned up with pytest's other temporary folders)."""
    global _SHARED
    if os.environ.get("PYTEST_XDIST_WORKER"):
        _SHARED = tmp_path_factory.getbasetemp().parent / "shared-runs"


@pytest.fixture
def configs_dir() -> Path:
    return CONFIGS


def console_script() -> list[str]:
    """The installed ``hpct`` command (or the CLI run through this interpreter)."""
    script = Path(sys.executable).with_name("hpct")
    if script.exists():
        return [str(script)]
    found = shutil.which("hpct")
    return [found] if found else [sys.executable, "-m", "hpct"]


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
        _RUNS[key] = _run_once_across_workers(key, experiment.run)
    return _RUNS[key]


def _run_once_across_workers(key: tuple[Any, ...], run: Any) -> Any:
    """Under xdist, the first worker to ask simulates the run while the others wait on a
    file lock, then every worker reads the pickled result: one simulation per session."""
    if _SHARED is None:
        return run()
    _SHARED.mkdir(exist_ok=True)
    stem = _SHARED / hashlib.sha1(repr(key).encode()).hexdigest()
    with open(stem.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        done = stem.with_suffix(".pickle")
        if done.exists():
            with open(done, "rb") as f:
                return pickle.load(f)
        result = run()
        tmp = stem.with_suffix(".tmp")
        with open(tmp, "wb") as f:
            pickle.dump(result, f)
        tmp.replace(done)
        return result
