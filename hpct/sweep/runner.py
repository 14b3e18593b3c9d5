"""Drive a sweep: skip what the store already has, run the rest, record each as it lands."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hpct import __version__
from hpct.sweep.executors import LocalExecutor, RayExecutor, Task, die_hook
from hpct.sweep.plan import RunSpec, Sweep
from hpct.sweep.store import Store


@dataclass
class Report:
    """What one invocation did."""

    total: int
    skipped: int
    ran: int = 0
    ok: int = 0
    failed: int = 0
    stopped: bool = False  # --fail-fast stopped it early
    failures: list[tuple[RunSpec, str]] = field(default_factory=list)


Listener = Callable[[str, RunSpec, dict[str, Any] | None], None]  # ("start"|"done", ...)


def default_store(sweep: Sweep, root: str | Path = "runs") -> Path:
    return Path(root) / "sweeps" / f"{sweep.name}.sqlite"


def pending(sweep: Sweep, store: Store) -> list[RunSpec]:
    """Runs of the sweep with no ok row in the store (missing or failed), in plan order."""
    done = store.finished_ok([r.run_id for r in sweep.runs])
    return [r for r in sweep.runs if r.run_id not in done]


def run_sweep(sweep: Sweep, store_path: str | Path, executor: LocalExecutor | RayExecutor,
              *, fail_fast: bool = False, listener: Listener | None = None) -> Report:
    """Record the plan, then run every pending run; each result is committed on arrival."""
    with Store(store_path) as store:
        store.check_code_version(__version__)  # before the plan is saved into it
        store.save_plan(sweep.sweep_id, sweep.plan())
        todo = pending(sweep, store)
        report = Report(total=len(sweep.runs), skipped=len(sweep.runs) - len(todo))
        by_id = {r.run_id: r for r in todo}
        started: dict[str, float] = {}
        tasks: list[Task] = [
            {"run_id": r.run_id, "config": str(sweep.config), "text": sweep.config_text,
             "text_id": sweep.config_hash, "overrides": list(r.overrides),
             "seed": r.seed, "die": die_hook(r.point), "analysis": sweep.analysis}
            for r in todo
        ]

        def on_start(task: Task) -> None:
            started[task["run_id"]] = time.time()
            if listener is not None:
                listener("start", by_id[task["run_id"]], None)

        def on_done(task: Task, outcome: dict[str, Any]) -> bool:
            spec = by_id[task["run_id"]]
            store.record(
                run_id=spec.run_id, sweep_id=sweep.sweep_id, point_index=spec.point_index,
                seed_index=spec.seed_index, point=spec.point, seed=spec.seed,
                status=outcome["status"], run_status=outcome.get("run_status"),
                metrics=outcome.get("metrics"), wall_time=outcome.get("wall_time"),
                error=outcome.get("error"), detail=outcome.get("detail"),
                worker=outcome.get("worker"), started=started.get(spec.run_id),
            )
            report.ran += 1
            if outcome["status"] == "ok":
                report.ok += 1
            else:
                report.failed += 1
                report.failures.append((spec, outcome.get("error") or "failed"))
            if listener is not None:
                listener("done", spec, outcome)
            return not (fail_fast and outcome["status"] != "ok")

        if tasks:
            report.stopped = not executor.run(tasks, on_start, on_done)
        return report
