"""A study made ready to run from the options of ``hpct tune``: the target resolved (a tune
file or a config, by path or packaged name), the options checked, the :class:`Tune` built
and the executor made, every problem placed before the first trial."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hpct.sweep.errors import SweepError, option, placed, whole_file
from hpct.sweep.source import packaged_file
from hpct.tune.spec import Tune, build, is_tune_file


@dataclass(frozen=True)
class Launch:
    """What :func:`hpct.tune.study.run_study` needs."""

    tune: Tune
    store: Path
    executor: Any
    workers: int


def prepare(target: Path | None, *, workers: int | None = None, executor: str = "local",
            address: str | None = None, store: Path | None = None,
            run_timeout: float | None = None, top: int = 10, write_best: Path | None = None,
            **spec: Any) -> Launch:
    """Check the options and build the study (``spec``: :func:`hpct.tune.spec.build`'s
    keywords); a SweepError without a place of its own is placed at the target."""
    from hpct.sweep.executors import make_executor
    from hpct.tune import study as study_mod

    study_mod.import_optuna()
    if target is None:
        raise SweepError("give a tune file or CONFIG", "CONFIG:1:1")
    target = packaged_file(target, "tunes", "configs")
    with placed(whole_file(target)):
        config, tune_file = (None, target) if is_tune_file(target) else (target, None)
        _check(spec.get("timeout"), run_timeout, workers, top, write_best)
        tn = build(config, tune_file=tune_file, **spec)
        n_workers = workers if workers is not None else 1
        with placed(option("--executor")):
            ex = make_executor(executor, n_workers, address=address, timeout=run_timeout)
    return Launch(tn, store or study_mod.default_store(tn), ex, n_workers)


def _check(timeout: float | None, run_timeout: float | None, workers: int | None, top: int,
           write_best: Path | None) -> None:
    for flag, value in (("--timeout", timeout), ("--run-timeout", run_timeout)):
        if value is not None and not 0 < value < float("inf"):
            raise SweepError(f"must be a positive number of seconds, got {value}",
                             option(flag))
    if workers is not None and workers < 1:
        raise SweepError(f"must be >= 1, got {workers}", option("--workers"))
    if top < 1:
        raise SweepError(f"must be >= 1, got {top}", option("--top"))
    if write_best is not None and write_best.suffix not in (".yaml", ".yml"):
        raise SweepError("a config file ends in .yaml", option("--write-best"))
