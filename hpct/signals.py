"""Reference signals evaluated on the control-time grid (they are known in advance)."""

from __future__ import annotations

import numpy as np

from hpct.config.references import Move, MoveRef, Reference, SineRef, Steps, Waypoints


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
    if isinstance(ref, MoveRef):
        out = np.full(t.shape, ref.moves[0].from_)
        for move in ref.moves:  # each move holds its end value until the next begins
            later = t >= move.start
            out[later] = _move(move, t[later])
        return out
    raise TypeError(f"unknown reference {ref!r}")


def _move(m: Move, t: np.ndarray) -> np.ndarray:
    """Position along a move whose speed rises as a raised cosine over ``ease`` seconds,
    cruises, and falls the same way: distance = speed * (duration - ease)."""
    sign = 1.0 if m.to >= m.from_ else -1.0
    total, e, v = m.duration, m.ease, m.speed
    tau = np.clip(t - m.start, 0.0, total)
    if e == 0.0:
        distance = v * tau
    else:
        def ramp(x: np.ndarray) -> np.ndarray:  # distance after x s of easing in
            return 0.5 * v * (x - e / np.pi * np.sin(np.pi * x / e))

        slowing = np.clip(tau - (total - e), 0.0, e)  # time spent easing out
        distance = (ramp(np.minimum(tau, e)) + v * np.clip(tau - e, 0.0, total - 2 * e)
                    + ramp(np.full_like(tau, e)) - ramp(e - slowing))
    return m.from_ + sign * np.minimum(distance, abs(m.to - m.from_))
