"""Perceptual input functions beyond a weighted sum of signals.

:class:`RateBlend` is a complementary filter: a controller that perceives a rate (a joint's
rate sensor) corrects it at low frequencies with the rate of change of a second signal (the
joint's encoder angle),

    y' = y + LP_T(dx/dt - y),    dx/dt = (x_k - x_(k-1)) / dt,

so the perception follows the rate sensor above 1/T and the encoder below. A rate sensor's
noise, integrated by the loops it closes, makes the joint wander without bound; the
encoder's noise does not accumulate (its difference has no slow part). Controllers of the
level without a blend keep their perception as it is.
"""

from __future__ import annotations

import numpy as np


class RateBlend:
    """``rows`` (n, n_base): each controller's second signal as weights of the base signals
    (a zero row for a controller without a blend); ``tau`` (n,) the blends' time constants,
    s (0: none); ``dt`` the control tick, s."""

    def __init__(self, rows: np.ndarray, tau: np.ndarray, dt: float) -> None:
        self.rows = rows
        self.dt = dt
        self._beta = np.where(tau > 0, dt / (np.maximum(tau, 0.0) + dt), 0.0)
        self._previous = np.zeros(rows.shape[0])
        self._correction = np.zeros(rows.shape[0])
        self._started = False

    def reset(self) -> None:
        self._correction[:] = 0.0
        self._started = False

    def perceive(self, y: np.ndarray, signals: np.ndarray) -> np.ndarray:
        """This tick's perceptions of the level, given the weighted sums ``y`` and the
        base signals (at the first tick the second signal's rate is taken to be ``y``)."""
        x = self.rows @ signals
        rate = (x - self._previous) / self.dt if self._started else y
        self._previous = x
        self._started = True
        self._correction += self._beta * ((rate - y) - self._correction)
        return y + self._correction
