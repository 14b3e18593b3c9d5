"""Perceptual input functions beyond a weighted sum: the rate blend (``rate_of``)."""

from __future__ import annotations

import numpy as np
import pytest

import hpct
from hpct.control.perception import RateBlend
from tests.conftest import CONFIGS

QUADRUPED = CONFIGS / "quadruped.yaml"


def test_the_blend_follows_the_encoder_slowly_and_the_rate_sensor_fast() -> None:
    """A rate sensor off by a constant bias: the blended rate loses the bias with the blend's
    time constant (the encoder's rate has none) but passes a fast change at once."""
    dt, tau = 0.01, 0.05
    blend = RateBlend(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([tau, 0.0]), dt)
    angle, bias = 0.0, 0.3
    for k in range(400):  # the joint turns at 1 rad/s; its rate sensor says 1.3
        angle += dt
        out = blend.perceive(np.array([1.0 + bias, 5.0]), np.array([0.0, angle]))
        if k == 1:
            assert out[0] == pytest.approx(1.0 + bias - bias * dt / (tau + dt))
    assert out[0] == pytest.approx(1.0, abs=1e-9)
    assert out[1] == 5.0  # a controller without a blend perceives its own signal
    step = blend.perceive(np.array([3.0 + bias, 5.0]), np.array([0.0, angle + 3.0 * dt]))
    assert step[0] == pytest.approx(3.0, abs=1e-9)  # a jump to 3 rad/s passes at once
    blend.reset()  # the first tick after a reset takes the rate sensor as it is
    assert blend.perceive(np.array([7.0, 0.0]), np.array([0.0, 9.0]))[0] == 7.0


def test_a_rate_sensors_noise_no_longer_accumulates() -> None:
    """Integrated, white rate noise is a random walk; through the blend with an encoder
    (whose own noise is white) the integral stays within a few encoder errors."""
    rng = np.random.default_rng(1)
    dt, n = 1 / 240, 24000
    blend = RateBlend(np.array([[0.0, 1.0]]), np.array([0.01]), dt)
    plain, blended = 0.0, 0.0
    for _ in range(n):  # the joint is still
        rate = 1.5 * rng.standard_normal()
        angle = 0.01 * rng.standard_normal()
        plain += rate * dt
        blended += blend.perceive(np.array([rate]), np.array([0.0, angle]))[0] * dt
    assert abs(plain) > 0.1 > 0.03 > abs(blended)


def test_rate_of_needs_a_signal_and_a_blend() -> None:
    """``rate_of`` names a readable signal and needs ``rate_blend``: one located line."""
    from hpct.config.errors import ConfigError

    with pytest.raises(ConfigError, match=r"rate_of: the plant has no signal 'leg0\.yaw\.angel'"):
        hpct.load(QUADRUPED, ["levels.joints.controllers.0.rate_of='{stem}.angel'",
                              "levels.joints.defaults.rate_blend=0.01"])
    with pytest.raises(ConfigError, match=r"rate_of needs rate_blend"):
        hpct.load(QUADRUPED, ["levels.joints.defaults.rate_blend=null"])
    with pytest.raises(ConfigError, match=r"rate_blend: Input should be greater than 0"):
        hpct.load(QUADRUPED, ["levels.joints.controllers.0.rate_of='{stem}.angle'",
                              "levels.joints.defaults.rate_blend=0"])
