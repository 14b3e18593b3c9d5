"""The legged robot's yaw gyro (``plant.params.gyro``): a heading a real robot has, the
body's yaw rate integrated as a strapdown gyro's is, with the gyro's bias and noise.

The gyro measures the body's true rate of turn about the vertical (the change of the
simulator's heading between two readings, so the integral of the true rate is exact)
plus a constant ``bias`` and white noise of density ``noise``. ``body.gyro_yaw_rate`` is
that measured rate (the mean over the interval since the last reading);
``body.gyro_heading`` its integral from 0 at the start of the run (the heading relative
to the start, as a gyro integrating from power on knows it), which drifts by the bias
(``bias`` deg/s: 1.2 deg a minute at the default 0.02) and wanders by the noise's
random walk (``noise`` x sqrt(t)). The noise is drawn from its own stream of the run's
seed: the same seed gives the same readings, and nothing else the seed draws changes.

Defaults: a consumer MEMS gyro (the kind on a small robot's IMU board) after its
start-up bias calibration keeps an in-run bias of about 0.01-0.05 deg/s (tens of degrees
an hour) and a rate noise density of about 0.01 deg/s/sqrt(Hz); the defaults sit inside
that, so a heading controller tuned on this plant meets the drift a real one would.
Bias 0 and noise 0 give the true heading change.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

GYRO_STREAM = 0x6779  # the gyro noise's stream of the run's seed
TWO_PI = 2.0 * math.pi


class GyroParams(BaseModel):
    """``plant.params.gyro``."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    bias: float = Field(
        0.02, ge=-10.0, le=10.0, description="constant bias of the yaw rate, deg/s "
        "(positive: body.gyro_heading drifts counter-clockwise)",
    )
    noise: float = Field(
        0.01, ge=0.0, le=10.0, description="white noise density of the yaw rate, "
        "deg/s/sqrt(Hz) (body.gyro_heading wanders by noise x sqrt(t))",
    )


class Gyro:
    """One run's gyro state: started by :meth:`start`, read once per refresh."""

    def __init__(self, params: GyroParams) -> None:
        self.params = params
        self._bias = math.radians(params.bias)
        self._noise = math.radians(params.noise)
        self.start(0)

    def start(self, seed: int) -> None:
        """Power on: heading 0, nothing measured yet; the noise drawn afresh from ``seed``."""
        self._rng = np.random.default_rng([seed, GYRO_STREAM])
        self._last: tuple[float, float] | None = None  # (time, true heading) last read
        self.rate = 0.0
        self.heading = 0.0

    def read(self, time: float, true_heading: float) -> tuple[float, float]:
        """(yaw rate, heading) measured at ``time`` given the simulator's heading then
        (rad/s, rad); the same as the last reading when no time has passed."""
        last = self._last
        if last is None:
            self._last = (time, true_heading)
            return self.rate, self.heading
        dt = time - last[0]
        if dt <= 0.0:
            return self.rate, self.heading
        turned = (true_heading - last[1] + math.pi) % TWO_PI - math.pi
        rate = turned / dt + self._bias
        if self._noise > 0.0:
            rate += self._noise / math.sqrt(dt) * float(self._rng.standard_normal())
        self._last = (time, true_heading)
        self.rate = rate
        self.heading += rate * dt
        return self.rate, self.heading
