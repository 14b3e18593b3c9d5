"""The control core on its own (numpy only): banks, linkages, drives, the tick."""

from __future__ import annotations

import numpy as np
import pytest

from hpct.control.bank import ControllerBank, Gains
from hpct.control.hierarchy import EntryDrive, Hierarchy, Level, ParamDrive, RoleSwitch
from hpct.control.linkage import (
    JacobianLinkage,
    Noise,
    NoiseSpec,
    PartialJacobianLinkage,
    StaticLinkage,
)


def gains(n: int = 1, **kw: float) -> Gains:
    base = {"kp": 0.0, "ki": 0.0, "kd": 0.0, "d_filter": 0.0, "low": -np.inf, "high": np.inf,
            "i_limit": np.inf, "bias": 0.0}
    base.update(kw)
    return Gains(**{k: np.full(n, v, dtype=float) for k, v in base.items()})


def test_proportional_and_limits() -> None:
    bank = ControllerBank(gains(kp=2.0, low=-1.0, high=3.0), 0.01)
    assert bank.update(np.array([1.0]), np.array([0.0]))[0] == 2.0
    assert bank.update(np.array([5.0]), np.array([0.0]))[0] == 3.0
    assert bank.update(np.array([-5.0]), np.array([0.0]))[0] == -1.0


def test_integral_clamp_and_anti_windup() -> None:
    bank = ControllerBank(gains(ki=1.0, i_limit=0.5), 0.1)
    for _ in range(100):
        out = bank.update(np.array([1.0]), np.array([0.0]))
    assert out[0] == pytest.approx(0.5)
    sat = ControllerBank(gains(kp=1.0, ki=1.0, high=1.0), 0.1)
    for _ in range(100):
        sat.update(np.array([2.0]), np.array([0.0]))
    assert sat.integral[0] == pytest.approx(0.0)  # frozen while saturated


def test_reference_feedforward_adds_to_the_loop() -> None:
    """``feedforward`` passes the reference on at once; the integral corrects the rest."""
    bank = ControllerBank(gains(ki=1.0, feedforward=1.0), 0.1)
    assert bank.update(np.array([0.25]), np.array([0.0]))[0] == pytest.approx(0.25 + 0.025)
    plain = ControllerBank(gains(ki=1.0), 0.1)
    assert plain.update(np.array([0.25]), np.array([0.0]))[0] == pytest.approx(0.025)
    bank.reset()
    out = 0.0
    for _ in range(200):  # a plant that does 80 % of what it is told
        out = bank.update(np.array([0.25]), np.array([0.8 * out]))[0]
    assert 0.8 * out == pytest.approx(0.25, abs=1e-3)


def test_derivative_acts_on_measurement_not_reference() -> None:
    bank = ControllerBank(gains(kd=1.0), 0.1)
    bank.update(np.array([0.0]), np.array([0.0]))
    assert bank.update(np.array([10.0]), np.array([0.0]))[0] == 0.0  # reference step: no kick
    assert bank.update(np.array([10.0]), np.array([1.0]))[0] == pytest.approx(-10.0)


def test_perception_filter_is_a_first_order_lag() -> None:
    """``p_filter``: the controller acts on ``y_p += dt / (T + dt) (y - y_p)``, starting at
    the first reading; the error, and a derivative, are taken from the filtered value."""
    dt, tau = 0.01, 0.04
    beta = dt / (tau + dt)
    bank = ControllerBank(gains(kp=1.0, p_filter=tau), dt)
    assert bank.update(np.array([0.0]), np.array([0.0]))[0] == 0.0
    for k in range(1, 30):  # a unit step of the perception: 1 - (1 - beta)^k
        out = bank.update(np.array([0.0]), np.array([1.0]))[0]
        assert out == pytest.approx(-(1.0 - (1.0 - beta) ** k))
    bank.reset()  # starts again at the first reading
    assert bank.update(np.array([0.0]), np.array([1.0]))[0] == -1.0
    damped = ControllerBank(gains(kd=1.0, p_filter=tau), dt)
    damped.update(np.array([0.0]), np.array([0.0]))
    assert damped.update(np.array([0.0]), np.array([1.0]))[0] == pytest.approx(-beta / dt)


def test_perception_filter_averages_noise_and_off_changes_nothing() -> None:
    """White noise through the filter keeps sqrt(beta / (2 - beta)) of its deviation; a
    p_filter of 0 is the unfiltered controller to the last bit."""
    noise = np.random.default_rng(0).normal(size=(20000, 1))
    dt, tau = 1 / 240, 0.02
    beta = dt / (tau + dt)
    filtered = ControllerBank(gains(kp=1.0, p_filter=tau), dt)
    plain, off = (ControllerBank(gains(kp=1.0, ki=3.0, **kw), dt)
                  for kw in ({}, {"p_filter": 0.0}))
    out = np.array([filtered.update(np.zeros(1), y)[0] for y in noise])
    assert np.std(out[100:]) == pytest.approx(np.sqrt(beta / (2 - beta)), rel=0.05)
    for y in noise[:500]:
        assert plain.update(np.ones(1), y)[0] == off.update(np.ones(1), y)[0]


def test_bias_rate_integrates() -> None:
    bank = ControllerBank(gains(), 0.5)
    bank.bias_rate = np.array([2.0])
    bank.update(np.zeros(1), np.zeros(1))
    assert bank.update(np.zeros(1), np.zeros(1))[0] == pytest.approx(2.0)


def test_noise_is_seeded_and_replaces_k_entries() -> None:
    matrix = np.ones((6, 12))
    a = StaticLinkage(matrix, Noise(NoiseSpec(replace=3), matrix.shape,
                                    np.random.default_rng(7))).matrix
    b = StaticLinkage(matrix, Noise(NoiseSpec(replace=3), matrix.shape,
                                    np.random.default_rng(7))).matrix
    assert np.array_equal(a, b)
    assert int(np.sum(a != 1.0)) == 3
    assert np.all(np.abs(a) <= 1.0)


def test_jacobian_linkage_updates_every_n_and_freezes() -> None:
    calls = []

    def jac(base, joints):  # a state-dependent matrix: changes on every call
        calls.append(1)
        return np.full((len(base), len(joints)), float(len(calls)))

    link = JacobianLinkage(jac, ["p"], np.array([[2.0]]), ["q"], every=3)
    for tick in range(7):
        link.update(tick)
    assert len(calls) == 3 and link.matrix[0, 0] == 6.0
    frozen = JacobianLinkage(jac, ["p"], np.array([[1.0]]), ["q"], frozen=True)
    for tick in range(5):
        frozen.update(tick)
    assert frozen.evaluations == 1


def _two_levels() -> Hierarchy:
    top = Level("top", ControllerBank(gains(2, kp=1.0), 0.1), np.eye(2, 3), None, slice(0, 2))
    bottom = Level("bottom", ControllerBank(gains(2, kp=1.0), 0.1), np.eye(2, 3, 1),
                   StaticLinkage(np.array([[1.0, 1.0], [1.0, -1.0]])), slice(2, 4))
    return Hierarchy([top, bottom], np.array([1, 0]))


def test_tick_goes_through_the_linkage_transposed() -> None:
    h = _two_levels()
    own = np.array([1.0, 2.0, 0.0, 0.0])
    out = h.tick(np.zeros(3), own)
    # top outputs (1, 2); lower refs = L.T @ o = (1 + 2, 1 - 2)
    assert h.references[2:].tolist() == [3.0, -1.0]
    assert out.tolist() == [-1.0, 3.0]  # actuator order picks bottom index 1 then 0


def test_drive_sets_a_lower_parameter() -> None:
    h = _two_levels()
    h.levels[1].drives["kp"] = ParamDrive(np.array([[0.0, 0.0], [0.0, 0.0]]),
                                          np.array([[0.0, 0.0], [1.0, 0.0]]),
                                          np.array([False, True]))
    h.tick(np.zeros(3), np.array([3.0, 0.0, 0.0, 0.0]))
    # lower refs (3, 3); second lower kp set to top output 0 (= 3): output 9
    assert h.outputs[3] == pytest.approx(9.0)


def test_entry_drive_rewrites_a_linkage_two_levels_down() -> None:
    banks = [ControllerBank(gains(1, kp=1.0), 0.1) for _ in range(2)]
    levels = [
        Level("switch", banks[0], np.zeros((1, 1)), None, slice(0, 1)),
        Level("mid", banks[1], np.zeros((1, 1)), StaticLinkage(np.zeros((1, 1))), slice(1, 2)),
        Level("low", ControllerBank(gains(1, kp=1.0), 0.1), np.zeros((1, 1)),
              StaticLinkage(np.array([[1.0]])), slice(2, 3)),
    ]
    levels[2].entry_drives.append(EntryDrive(0, 0, 0, gain=-1.0, mode="set"))
    h = Hierarchy(levels, np.array([0]))
    own = np.array([1.0, 5.0, 0.0])
    h.tick(np.zeros(1), own)
    assert h.linkage_matrix(2)[0, 0] == -1.0  # switch output 1 * gain -1
    assert h.references[2] == pytest.approx(-5.0)  # mid output 5 through the rewritten entry


def test_any_linkage_object_is_updated_every_tick() -> None:
    """The tick asks every linkage to update (wrappers such as a pseudo-inverse included)."""

    class Counting(StaticLinkage):
        calls = 0

        def update(self, tick: int) -> None:
            Counting.calls += 1

    h = _two_levels()
    h.levels[1].linkage = Counting(np.eye(2))
    for _ in range(3):
        h.tick(np.zeros(3), np.zeros(4))
    assert Counting.calls == 3


def test_a_role_switch_scales_each_column_by_its_legs_stance_exactly() -> None:
    """The factor filled in place gives the formula's floats (support rows times ``s``,
    the others times ``1 - s``, ``s`` 1 for a column of no leg), also when the outputs
    two levels up change size."""
    rng = np.random.default_rng(2)
    for case in range(40):
        n_up, n_low, n_two = (int(x) for x in rng.integers(1, 20, size=3))
        stance = rng.integers(-1, n_two, size=n_low)
        support = rng.random((n_up, 1)) < 0.5
        switch = RoleSwitch(stance, support)
        for size in (n_two, n_two + 2):
            matrix, two_up = rng.normal(size=(n_up, n_low)), rng.random(size)
            s = np.append(two_up, 1.0)[np.where(stance < 0, size, stance)][None, :]
            want = matrix * np.where(support, s, 1.0 - s)
            assert np.array_equal(switch.apply(matrix, two_up), want), case


def test_a_partial_linkage_fills_scattered_and_consecutive_rows() -> None:
    def part(rows: int, value: float) -> JacobianLinkage:
        return JacobianLinkage(lambda _b, _j: np.full((rows, 3), value), ["x"] * rows,
                               np.eye(rows), ["a", "b", "c"])

    link = PartialJacobianLinkage(np.zeros((5, 3)), [0, 3], part(2, 1.0), ([1, 2], part(2, 2.0)))
    link.update(0)
    np.testing.assert_array_equal(link.matrix[:, 0], [1.0, 2.0, 2.0, 1.0, 0.0])
