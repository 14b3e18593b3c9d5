"""A sweep made ready to run from the options of ``hpct sweep``: the target resolved (a
config or a sweep file, by path or packaged name), the options checked, the plan built, the
executor made and the store asked what is left to run, every problem placed before the
first run; and a stored sweep read back for ``hpct results``."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hpct.sweep.errors import SweepError, option, placed, whole_file
from hpct.sweep.files import is_sweep_file
from hpct.sweep.plan import RunSpec, Sweep, build
from hpct.sweep.source import packaged_file


@dataclass(frozen=True)
class Launch:
    """What :func:`hpct.sweep.runner.run_sweep` needs (no executor for a dry run)."""

    sweep: Sweep
    store: Path
    executor: Any
    todo: list[RunSpec]


def prepare(target: Path | None, *, file: Path | None = None, executor: str = "local",
            workers: int | None = None, address: str | None = None,
            timeout: float | None = None, store: Path | None = None, dry_run: bool = False,
            **plan: Any) -> Launch:
    """Check the options and plan the sweep (``plan``: :func:`hpct.sweep.plan.build`'s
    keywords); a SweepError without a place of its own is placed at the target. A dry run
    creates nothing (no store, no executor)."""
    from hpct import __version__
    from hpct.sweep.executors import make_executor
    from hpct.sweep.runner import default_store, pending
    from hpct.sweep.store import Store

    if target is not None:
        with placed(whole_file(target)):
            target = packaged_file(target, "sweeps", "configs")
    with placed(whole_file(target if target is not None else file)):
        config, file = _config_or_file(target, file)
        if timeout is not None and not 0 < timeout < float("inf"):
            raise SweepError(f"must be a positive number of seconds, got {timeout}",
                             option("--timeout"))
        if workers is not None and workers < 1:
            raise SweepError(f"must be >= 1, got {workers}", option("--workers"))
        sw = build(config, sweep_file=file, **plan)
        store_path = store or default_store(sw)
        n_workers = workers if workers is not None else (
            None if executor == "ray" and address else os.cpu_count() or 1)
        with placed(option("--executor")):
            ex = None if dry_run else make_executor(executor, n_workers, address=address,
                                                    timeout=timeout)
        if dry_run and not store_path.exists():
            return Launch(sw, store_path, ex, list(sw.runs))
        with placed(whole_file(store_path)), Store(store_path, create=not dry_run) as st:
            st.check_code_version(__version__)
            return Launch(sw, store_path, ex, pending(sw, st))


def _config_or_file(target: Path | None, file: Path | None) -> tuple[Path | None, Path | None]:
    """The positional target as the config or the sweep file."""
    if target is not None and is_sweep_file(target):
        if file is not None:
            raise SweepError("give the sweep file once (positionally or with --file)",
                             option("--file"))
        return None, target
    if target is None and file is None:
        raise SweepError("give CONFIG, or a sweep file (positional or --file)", "CONFIG:1:1")
    return target, file


def load(store_path: Path, sweep_id: str | None) -> tuple[dict[str, Any], list[Any]]:
    """A stored sweep's plan (the given one, or the store's latest) and its runs' rows."""
    from hpct.sweep.store import Store

    with Store(store_path, create=False) as st:
        _, plan = st.plan(sweep_id)
        rows = st.runs([r[0] for r in plan["runs"]])
    return plan, rows


def chosen_metrics(plan: dict[str, Any], rows: list[Any], given: list[str]) -> list[str]:
    """The metrics to show: those given, else the sweep's own, else every one reported."""
    from hpct.sweep import summary

    return list(given) or list(plan.get("metrics") or []) or summary.default_metrics(rows)
