"""Control-core speed: microseconds per hierarchy tick, and steps/s of a linear-plant run.

Run: python benchmarks/bench_core.py
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

import hpct
from hpct.control.bank import ControllerBank, Gains
from hpct.control.hierarchy import Hierarchy, Level
from hpct.control.linkage import StaticLinkage

ROOT = Path(__file__).resolve().parent.parent


def _gains(n: int, kp: float, ki: float = 0.0) -> Gains:
    full = lambda v: np.full(n, float(v))  # noqa: E731
    return Gains(full(kp), full(ki), full(0), full(0), full(-np.inf), full(np.inf),
                 full(np.inf), full(0))


def chain(levels: int) -> Hierarchy:
    """A chain of single P controllers, each perceiving its own signal."""
    out = []
    for i in range(levels):
        perception = np.zeros((1, levels))
        perception[0, i] = 1.0
        link = None if i == 0 else StaticLinkage(np.array([[1.0]]))
        out.append(Level(f"l{i}", ControllerBank(_gains(1, 2.0), 0.001), perception, link,
                         slice(i, i + 1)))
    return Hierarchy(out, np.array([0]))


def six_over_twelve() -> Hierarchy:
    rng = np.random.default_rng(0)
    top = Level("body", ControllerBank(_gains(6, 1.0), 1 / 240), rng.normal(size=(6, 24)), None,
                slice(0, 6))
    link = StaticLinkage(rng.choice([-1.0, 0.0, 1.0], size=(6, 12)))
    low = Level("joints", ControllerBank(_gains(12, 5.0, 2.0), 1 / 240),
                np.eye(12, 24, 12), link, slice(6, 18))
    return Hierarchy([top, low], np.arange(12))


def per_tick_us(h: Hierarchy, n_signals: int, ticks: int = 20000) -> float:
    signals = np.linspace(0.1, 0.9, n_signals)
    refs = np.zeros(h.levels[-1].span.stop)
    for _ in range(200):
        h.tick(signals, refs)
    best = np.inf
    for _ in range(3):
        start = time.perf_counter()
        for _ in range(ticks):
            h.tick(signals, refs)
        best = min(best, (time.perf_counter() - start) / ticks * 1e6)
    return float(best)


def linear_run_steps_per_s() -> tuple[float, int]:
    experiment = hpct.load(ROOT / "configs" / "two_level.yaml")
    experiment.run()  # warm up
    best = 0.0
    steps = 0
    for _ in range(3):
        result = experiment.run()
        steps = result.metrics["steps"]
        best = max(best, steps / result.metrics["wall_time"])
    return best, steps


def main() -> None:
    print(f"4-level chain of P controllers: {per_tick_us(chain(4), 4):8.2f} us/tick")
    print(f"6 over 12 through a 6x12 matrix: {per_tick_us(six_over_twelve(), 24):8.2f} us/tick")
    rate, steps = linear_run_steps_per_s()
    print(f"linear plant run (two_level.yaml, {steps} steps): {rate:10.0f} steps/s")


if __name__ == "__main__":
    main()
