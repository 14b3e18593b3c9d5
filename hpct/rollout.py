"""A run's time series: every perception, reference and output, and the actuators."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np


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

    @classmethod
    def allocate(cls, ticks: int, dt: float, levels: list[tuple[str, list[str]]],
                 actuators: list[str]) -> Rollout:
        names = [c for _, cs in levels for c in cs]
        n = len(names)
        return cls(np.arange(ticks) * dt, names, levels, np.full((ticks, n), np.nan),
                   np.full((ticks, n), np.nan), np.full((ticks, n), np.nan), list(actuators),
                   np.full((ticks, len(actuators)), np.nan))

    def truncate(self, ticks: int) -> None:
        """Keep the first ``ticks`` rows (a diverged run)."""
        for name in ("time", "perception", "reference", "output", "command"):
            setattr(self, name, getattr(self, name)[:ticks])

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
        return cols

    def to_csv(self, path: str | Path) -> None:
        cols = self.columns()
        with open(path, "w", newline="") as fh:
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
