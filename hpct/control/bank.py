"""A level's controllers as one vectorised PID bank.

Per controller: ``o = clip(kp e + ki I + kd d + bias + ff r, low, high)`` with ``e = r - y``,
``I`` the integral of e (clamped so ``|ki I| <= i_limit``, and frozen while the output is
saturated in the direction e pushes), and ``d`` the derivative of ``-y`` (on the
measurement, so reference steps do not kick) through a first-order filter of time constant
``d_filter``. ``bias`` moves at ``bias_rate`` per second, which a higher controller may drive.
``ff`` (``feedforward``) passes the reference on directly, a reference feed-forward.

A controller with ``p_filter > 0`` controls a low-passed perception: ``y`` goes through a
first-order filter of that time constant (``y_p += dt / (p_filter + dt) (y - y_p)``,
starting at the first ``y``) before the error and the derivative are taken from it, a
perceptual input function that integrates (it averages sensor noise out, and adds lag).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Gains:
    kp: np.ndarray
    ki: np.ndarray
    kd: np.ndarray
    d_filter: np.ndarray
    low: np.ndarray
    high: np.ndarray
    i_limit: np.ndarray
    bias: np.ndarray
    feedforward: np.ndarray | None = None  # multiplies the reference, added to the output
    p_filter: np.ndarray | None = None  # perception low-pass time constants, s (0: none)

    @property
    def size(self) -> int:
        return int(self.kp.shape[0])


class ControllerBank:
    def __init__(self, gains: Gains, dt: float) -> None:
        self.gains = gains
        self.dt = dt
        n = gains.size
        self.integral = np.zeros(n)
        self.bias = gains.bias.copy()
        self._bias_rate = np.zeros(n)
        self._bias_moving = False
        self._y_filtered = np.zeros(n)
        self._started = False
        self._alpha = dt / (gains.d_filter + dt)  # 1: no filtering
        self._has_p = gains.p_filter is not None and bool(np.any(gains.p_filter > 0))
        self._beta = dt / (gains.p_filter + dt) if self._has_p else np.ones(n)  # type: ignore[operator]
        self._y_perceived = np.zeros(n)
        self._p_started = False
        self._has_d = bool(np.any(gains.kd != 0))
        self._has_i = bool(np.any(gains.ki != 0))
        self._has_bias = bool(np.any(gains.bias != 0))
        self._has_ff = gains.feedforward is not None and bool(np.any(gains.feedforward != 0))
        self._limited = bool(np.any(np.isfinite(gains.low)) or np.any(np.isfinite(gains.high)))
        with np.errstate(divide="ignore"):
            self._i_cap = np.where(gains.ki != 0, gains.i_limit / np.abs(gains.ki), np.inf)
        self._i_capped = bool(np.any(np.isfinite(self._i_cap)))

    @property
    def bias_rate(self) -> np.ndarray:
        return self._bias_rate

    @bias_rate.setter
    def bias_rate(self, value: np.ndarray) -> None:
        self._bias_rate = np.asarray(value, dtype=float)
        self._bias_moving = bool(self._bias_rate.any())
        if self._bias_moving:
            self._has_bias = True

    def reset(self) -> None:
        self.integral[:] = 0.0
        self.bias[:] = self.gains.bias
        self.bias_rate = np.zeros(self.gains.size)
        self._has_bias = bool(np.any(self.gains.bias != 0))
        self._started = False
        self._p_started = False

    def _perceive(self, y: np.ndarray) -> np.ndarray:
        """The filtered perception this tick (the first ``y`` as it is)."""
        if not self._p_started:
            self._y_perceived[:] = y
            self._p_started = True
        else:
            self._y_perceived += self._beta * (y - self._y_perceived)
        return self._y_perceived.copy()

    def update(self, r: np.ndarray, y: np.ndarray, kp: np.ndarray | None = None,
               ki: np.ndarray | None = None, kd: np.ndarray | None = None,
               offset: np.ndarray | None = None) -> np.ndarray:
        """One tick; ``kp``/``ki``/``kd`` override the configured gains for this tick and
        ``offset`` is added to the bias for this tick only."""
        g = self.gains
        if self._has_p:
            y = self._perceive(y)
        e = r - y
        u = (g.kp if kp is None else kp) * e
        if self._bias_moving:
            self.bias += self._bias_rate * self.dt
        if self._has_bias:
            u += self.bias
        if offset is not None:
            u += offset
        if self._has_ff:
            u += g.feedforward * r
        if self._has_d or kd is not None:
            if not self._started:
                self._y_filtered[:] = y
            previous = self._y_filtered.copy()
            self._y_filtered += self._alpha * (y - self._y_filtered)
            u -= (g.kd if kd is None else kd) * (self._y_filtered - previous) / self.dt
        self._started = True
        if self._has_i or ki is not None:
            ki = g.ki if ki is None else ki
            trial = self.integral + e * self.dt
            if self._i_capped:
                trial = np.minimum(np.maximum(trial, -self._i_cap), self._i_cap)
            u_new = u + ki * trial
            if not self._limited:
                self.integral = trial
                return u_new
            out = np.minimum(np.maximum(u_new, g.low), g.high)
            if (out != u_new).any():  # conditional integration: freeze while pushing a limit
                push = e * ki
                hold = ((u_new > g.high) & (push > 0)) | ((u_new < g.low) & (push < 0))
                trial = np.where(hold, self.integral, trial)
                out = np.minimum(np.maximum(u + ki * trial, g.low), g.high)
            self.integral = trial
            return out
        if self._limited:
            return np.minimum(np.maximum(u, g.low), g.high)
        return u
