"""Input limits: everything that sizes a run's memory or time is checked against these
before anything is allocated (``hpct validate`` reports a breach like any config problem).

The values are far above any shipped config (the largest, a 60 s legged run, has 14,400
control ticks and a rollout of a few MB) and far below what would exhaust this machine.
"""

from __future__ import annotations

MAX_SEED = 2**63 - 1  # seeds are 0 .. 2^63-1 (a signed 64-bit integer: the sweep store's)
MAX_TICKS = 10_000_000  # control ticks per run (2.8 h at 1 kHz)
MAX_PHYSICS_STEPS = 200_000_000  # physics steps per run
MAX_ROLLOUT_BYTES = 2 * 1024**3  # the recorded time series of one run
MAX_EVENTS = 1_000_000  # disturbance events per run (random kicks included)
MAX_SWEEP_RUNS = 1_000_000  # runs of one sweep (points x seeds), counted from the axis specs
MAX_SWEEP_SEEDS = 100_000  # seeds per point


def size_text(n_bytes: float) -> str:
    """1536 -> '1.5 KiB'."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if n_bytes < 1024 or unit == "PiB":
            return f"{n_bytes:.3g} {unit}"
        n_bytes /= 1024
    return f"{n_bytes:.3g} PiB"  # pragma: no cover
