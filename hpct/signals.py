"""Reference signals evaluated on the control-time grid (they are known in advance)."""

from __future__ import annotations

import numpy as np

from hpct.config.models import Reference, SineRef, Steps, Waypoints


def evaluate(ref: Reference, t: np.ndarray) -> np.ndarray:
    """Values of a reference at times ``t``."""
    if isinstance(ref, int | float):
        return np.full(t.shape, float(ref))
    if isinstance(ref, Steps):
        times = np.array([p[0] for p in ref.steps])
        values = np.array([ref.initial] + [p[1] for p in ref.steps])
        # small tolerance so a step at t lands on the tick at t despite rounding
        return values[np.searchsorted(times, t + 1e-9, side="right")]
    if isinstance(ref, Waypoints):
        times = np.array([p[0] for p in ref.waypoints])
        values = np.array([p[1] for p in ref.waypoints])
        return np.interp(t, times, values)
    if isinstance(ref, SineRef):
        s = ref.sine
        phase = 2 * np.pi * (t - s.start) / s.period + s.phase
        wave = s.offset + s.amplitude * np.sin(phase)
        return np.where(t >= s.start, wave, s.offset + s.amplitude * np.sin(s.phase))
    raise TypeError(f"unknown reference {ref!r}")
