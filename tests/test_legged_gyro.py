"""The legged plant's yaw gyro (issue 26, item 5): ``body.gyro_heading`` is the true yaw
rate integrated plus the gyro's bias and noise, seeded; with neither it is the true
heading change."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hpct.backends.base import Disturbance
from hpct.backends.legged.gyro import Gyro, GyroParams
from hpct.backends.legged.params import LeggedParams
from hpct.backends.legged.plant import LeggedPlant

DT = 1 / 240
GYRO = ("body.heading", "body.gyro_heading", "body.gyro_yaw_rate")


def _spin(gyro: dict, seed: int = 0, ticks: int = 720) -> np.ndarray:
    """(true heading change, gyro heading, gyro rate) each tick of a robot twisted about
    the vertical at 0.05 s."""
    plant = LeggedPlant(LeggedParams(body={"start_height": 0.30}, gyro=gyro), DT)
    plant.reset(seed)
    try:
        h0 = plant.read(GYRO)[0]
        out = []
        for k in range(ticks):
            if k == 12:
                plant.disturb(Disturbance("velocity", "body.angular", np.array([0, 0, 8.0])))
            plant.step()
            out.append(plant.read(GYRO).copy())
    finally:
        plant.close()
    rows = np.array(out)
    rows[:, 0] = np.unwrap(np.r_[h0, rows[:, 0]])[1:] - h0
    return rows


def test_without_bias_and_noise_it_is_the_true_heading_change() -> None:
    rows = _spin({"bias": 0.0, "noise": 0.0})
    assert abs(rows[-1, 0]) > math.radians(10)  # it turned
    assert np.max(np.abs(rows[:, 1] - rows[:, 0])) < 1e-12
    rate = np.diff(np.r_[0.0, rows[:, 0]]) / DT
    assert np.max(np.abs(rows[:, 2] - rate)) < 1e-9


def test_the_default_gyro_drifts_by_its_bias_and_is_seeded() -> None:
    """Default bias 0.02 deg/s and noise 0.01 deg/s/sqrt(Hz): after 3 s the heading is off
    by 0.06 deg plus a random walk of 0.017 deg (one sigma); the same seed reads the same,
    another seed otherwise, and the true motion is the same whatever the gyro."""
    a, b, c = _spin({}, seed=1), _spin({}, seed=1), _spin({}, seed=2)
    exact = _spin({"bias": 0.0, "noise": 0.0}, seed=1)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(a[:, 0], exact[:, 0])
    assert not np.array_equal(a[:, 1], c[:, 1])
    off = math.degrees(a[-1, 1] - a[-1, 0])
    assert off == pytest.approx(0.06, abs=5 * 0.017)


def test_drift_and_random_walk_over_seeds() -> None:
    """The gyro alone on a still body over 100 s at 240 Hz, 200 seeds: the heading's mean
    error is bias x t, its spread noise x sqrt(t)."""
    params = GyroParams(bias=0.05, noise=0.02)
    ends = []
    for seed in range(200):
        gyro = Gyro(params)
        gyro.start(seed)
        for k in range(0, 24001, 10):  # read every tenth tick
            heading = gyro.read(k * DT, 1.0)[1]
        ends.append(math.degrees(heading))
    assert np.mean(ends) == pytest.approx(0.05 * 100, abs=3 * 0.2 / math.sqrt(200))
    assert np.std(ends) == pytest.approx(0.02 * 10, rel=0.15)


def test_heading_wraps_through_pi() -> None:
    """A body turning at 1 rad/s through +-pi: the gyro counts on (no jump of 2 pi)."""
    gyro = Gyro(GyroParams(bias=0.0, noise=0.0))
    for k in range(1000):
        t = k * 0.01
        true = (t + math.pi) % (2 * math.pi) - math.pi
        rate, heading = gyro.read(t, true)
    assert heading == pytest.approx(9.99) and rate == pytest.approx(1.0)


def test_gyro_parameters_are_validated() -> None:
    with pytest.raises(ValueError, match="noise"):
        LeggedParams(gyro={"noise": -1.0})
    with pytest.raises(ValueError, match="drift"):
        LeggedParams(gyro={"drift": 0.1})
