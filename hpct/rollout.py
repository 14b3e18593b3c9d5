"""A run's time series: every perception, reference and output, the actuators, and the
plant signals recorded for the task metrics (``interface.records``)."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

_SERIES = ("time", "perception", "reference", "output", "command", "recorded")


@dataclass
class Rollout:
    time: np.ndarray  # (n,)
    controllers: list[str]
    levels: list[tuple[str, list[str]]]  # level name -> its controllers, top first
    perception: np.ndarray  # (n, n_controllers)
    reference: np.ndarray
    output: np.ndarray
    actuators: list[str]
    command: np.ndarray  # (n, n_actuators)
    records: list[str] = field(default_factory=list)  # plant signals read every tick
    recorded: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))  # (n, n_records)
    # (n, 3 n_controllers): perception, reference and output side by side, when allocated
    # so (they are views of it): a tick's row is then written in one call
    controller_block: np.ndarray | None = None

    @classmethod
    def allocate(cls, ticks: int, dt: float, levels: list[tuple[str, list[str]]],
                 actuators: list[str], records: list[str] | None = None) -> Rollout:
        names = [c for _, cs in levels for c in cs]
        n = len(names)
        records = list(records or [])
        block = np.full((ticks, 3 * n), np.nan)
        return cls(np.arange(ticks) * dt, names, levels, block[:, :n], block[:, n:2 * n],
                   block[:, 2 * n:], list(actuators),
                   np.full((ticks, len(actuators)), np.nan), records,
                   np.full((ticks, len(records)), np.nan), block)

    def truncate(self, ticks: int) -> None:
        """Keep the first ``ticks`` rows (a diverged run)."""
        for name in _SERIES:
            setattr(self, name, getattr(self, name)[:ticks])
        if self.controller_block is not None:
            self.controller_block = self.controller_block[:ticks]

    def index(self, controller: str) -> int:
        return self.controllers.index(controller)

    def columns(self) -> dict[str, np.ndarray]:
        cols: dict[str, np.ndarray] = {"t": self.time}
        for i, name in enumerate(self.controllers):
            cols[f"{name}.perception"] = self.perception[:, i]
            cols[f"{name}.reference"] = self.reference[:, i]
            cols[f"{name}.output"] = self.output[:, i]
        for j, name in enumerate(self.actuators):
            cols[name] = self.command[:, j]
        for j, name in enumerate(self.records):
            cols.setdefault(name, self.recorded[:, j])
        return cols

    def to_csv(self, path: str | Path) -> None:
        """Write every column (atomically: the file is complete or not there)."""
        from hpct.atomic import atomic_path

        cols = self.columns()
        with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(cols)
            writer.writerows(zip(*(np.asarray(c).tolist() for c in cols.values()), strict=True))

    def to_pandas(self) -> Any:
        try:
            import pandas as pd
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas needs pandas: pip install 'hpct[data]'") from exc
        return pd.DataFrame(self.columns())

    def to_parquet(self, path: str | Path) -> None:
        self.to_pandas().to_parquet(path)
