"""The arm plant and the backhoe claims of issue 5, on real pymunk physics.

Each config run happens once per session (tests.conftest.shared_run, shared with
tests/test_configs.py) and is checked by several tests; the runs are `slow`.
"""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

import hpct
from hpct.backends.pymunk_arm import Arm, ArmParams, forward, task_jacobian
from hpct.baselines import backhoe as baseline
from tests.conftest import CONFIGS, shared_run

FROZEN = "levels.joint_rate.linkage.frozen=true"


def _run(config: str, *overrides: str) -> dict:
    result = shared_run(config, overrides)
    assert result.status == "ok", result.reason
    return result.metrics


def _plant(config: str, *overrides: str) -> dict:
    return _run(config, *overrides)["plant"]


def _finite_difference(q: np.ndarray, lengths: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    cols = []
    for j in range(q.size):
        step = np.zeros_like(q)
        step[j] = eps
        cols.append((forward(q + step, lengths, (0.0, 1.5))
                     - forward(q - step, lengths, (0.0, 1.5))) / (2 * eps))
    return np.column_stack(cols)


# ----------------------------------------------------------------------------- plant


@pytest.mark.parametrize("n", [3, 4, 6, 8])
def test_jacobian_matches_finite_differences(n: int) -> None:
    rng = np.random.default_rng(n)
    params = ArmParams(n=n)
    lengths = params.link_lengths()
    for _ in range(5):
        q = rng.uniform(-2.0, 2.0, n)
        assert np.allclose(task_jacobian(q, lengths), _finite_difference(q, lengths),
                           atol=1e-7)


def test_plant_signals_and_jacobian_agree_with_the_kinematics() -> None:
    initial = (20.0, -70.0, -40.0, 30.0)
    arm = Arm(ArmParams(n=4, initial_deg=initial), 0.001)
    arm.reset(0)
    iface = arm.interface
    q = np.radians(initial)
    kin = arm.read(("bucket.reach", "bucket.lift", "bucket.tilt"))
    assert np.allclose(kin, forward(q, arm.lengths, arm.base), atol=1e-9)
    assert np.allclose(arm.read(("a1", "a2", "a3", "a4")), q, atol=1e-9)
    # the simulated tip (end of the bucket body) is where the kinematics say
    assert np.allclose(arm._tip_world(), kin[:2], atol=1e-9)
    J = arm.jacobian(iface.kinematics, iface.joints)
    fd = _finite_difference(q, arm.lengths)
    assert np.allclose(J[:3], fd, atol=1e-6)
    assert np.allclose(J[3:7], np.eye(4)) and np.allclose(J[7:], np.eye(4))
    assert iface.joint_rates == ("joint1.rate", "joint2.rate", "joint3.rate", "joint4.rate")


def test_torque_clip_joint_limits_and_gravity() -> None:
    params = ArmParams(n=3, torque_limits=(10.0, 10.0, 10.0))
    arm = Arm(params, 0.001)
    arm.reset(0)
    arm.write(("joint1.torque", "joint2.effort"), np.array([1e6, -5.0]))
    assert np.allclose(arm.torques(), [10.0, -10.0, 0.0])
    for _ in range(3000):  # far too weak to hold the arm: it falls onto its boom limit
        arm.step()
        arm.after_tick()
    angles = arm.read(("joint1.angle",))
    assert angles[0] == pytest.approx(np.radians(-30.0), abs=0.02)


def test_viscous_joint_damping_is_linear() -> None:
    params = ArmParams(n=3, joint_damping=(0.0, 0.0, 50.0), initial_deg=(0.0, 0.0, 0.0))
    arm = Arm(params, 0.0005)
    arm.reset(0)
    arm.space.gravity = (0.0, 0.0)
    for _ in range(8000):
        arm.write(("joint3.torque",), np.array([5.0]))
        arm.step()
    # a free arm under a steady torque: the bucket joint's rate settles at torque/damping
    assert arm.read(("joint3.rate",))[0] == pytest.approx(5.0 / 50.0, rel=0.05)


def test_disturbances_and_render() -> None:
    from hpct.backends.base import Disturbance

    arm = Arm(ArmParams(n=3), 0.001)
    arm.reset(0)
    before = arm.read(("bucket.lift",))[0]
    arm.disturb(Disturbance("force", "bucket", np.array([0.0, -2000.0])))
    for _ in range(200):
        arm.step()
    free = Arm(ArmParams(n=3), 0.001)
    free.reset(0)
    for _ in range(200):
        free.step()
    # a held downward push on the tip makes the (falling) arm drop further
    assert arm.read(("bucket.lift",))[0] < free.read(("bucket.lift",))[0] < before
    frame = arm.render()
    assert frame.shape == (320, 320, 3) and frame.dtype == np.uint8 and (frame < 100).any()


def test_params_are_checked() -> None:
    with pytest.raises(ValidationError, match="lengths has 2 entries"):
        ArmParams(n=3, lengths=(1.0, 1.0))
    with pytest.raises(ValidationError, match="low < high"):
        ArmParams(n=3, joint_limits_deg=((10.0, -10.0), (0.0, 1.0), (0.0, 1.0)))
    with pytest.raises(ValidationError):
        ArmParams(n=9)


# ----------------------------------------------------------------------------- acceptance


@pytest.mark.slow
def test_backhoe_traverse_tracks_the_line() -> None:
    """Acceptance 1: 2 m at 0.25 m/s, within 1 cm of the line and 1 deg of tilt."""
    metrics = _run("backhoe.yaml")
    assert all(e["passed"] for e in metrics["expectations"])
    plant = metrics["plant"]
    assert plant["path_max_deviation"] <= 0.01
    assert plant["tilt_max_error_deg"] <= 1.0
    assert plant["tip_travel"] >= 2.0  # it really went the 2 m


@pytest.mark.slow
def test_jacobian_noise_30_percent() -> None:
    """Acceptance 2: every entry off by up to +-30 %: within 3 cm."""
    metrics = _run("backhoe_noisy.yaml")
    assert all(e["passed"] for e in metrics["expectations"])
    assert metrics["plant"]["path_max_deviation"] <= 0.03
    # the noise is really there: the run differs from the clean one
    assert metrics["plant"]["path_max_deviation"] != _plant("backhoe.yaml")["path_max_deviation"]


@pytest.mark.slow
def test_dipper_through_vertical_live_and_frozen() -> None:
    """Acceptance 3: d lift/d dipper changes sign; live J tracks as in 1, frozen is worse."""
    live = _plant("backhoe_vertical_dipper.yaml")
    frozen = _plant("backhoe_vertical_dipper.yaml", FROZEN)
    assert live["dlift_djoint2_min"] < -1.0 < 0.4 < live["dlift_djoint2_max"]
    assert live["path_max_deviation"] <= 0.01
    assert live["tilt_max_error_deg"] <= 1.0
    assert frozen["path_max_deviation"] > 2.0 * live["path_max_deviation"]


@pytest.mark.slow
def test_strokes() -> None:
    metrics = _run("backhoe_strokes.yaml")
    assert all(e["passed"] for e in metrics["expectations"])
    plant = metrics["plant"]
    assert plant["path_max_deviation"] <= 0.01 and plant["tilt_max_error_deg"] <= 1.0


@pytest.mark.slow
@pytest.mark.parametrize("config", ["backhoe4.yaml", "arm6.yaml"])
def test_redundant_arms_track_and_equalise(config: str) -> None:
    """Acceptance 4: 4 and 6 joints track as in 1; every equalised pair within 1 deg."""
    metrics = _run(config)
    assert all(e["passed"] for e in metrics["expectations"])
    plant = metrics["plant"]
    assert plant["path_max_deviation"] <= 0.01
    assert plant["tilt_max_error_deg"] <= 1.0
    assert plant["equalise_max_error_deg"] <= 1.0


# ----------------------------------------------------------------------------- baseline


@pytest.mark.slow
def test_compare_rows_come_from_runs() -> None:
    """Acceptance 5: the table's numbers are those of real runs of both controllers."""
    rows = baseline.compare(quick=True)
    by = {(r["scenario"], r["controller"]): r for r in rows}
    assert {c for _, c in by} == {"HPCT", "resolved rate"}
    hpct_row = by[("backhoe", "HPCT")]
    clean = _run("backhoe.yaml")
    assert hpct_row["path dev mm"] == 1000.0 * clean["plant"]["path_max_deviation"]
    assert hpct_row["tilt err deg"] == clean["plant"]["tilt_max_error_deg"]
    rr_row = by[("backhoe", "resolved rate")]
    overrides, result = baseline.run(baseline.SCENARIOS[0], "resolved rate")
    assert rr_row["overrides"] == "; ".join(overrides)
    assert rr_row["path dev mm"] == 1000.0 * result.metrics["plant"]["path_max_deviation"]
    assert rr_row["path dev mm"] != hpct_row["path dev mm"]
    assert all(r["status"] == "ok" for r in rows)
    # the baseline is a working controller, not a straw man: it tracks the traverse too
    assert rr_row["path dev mm"] < 10.0 and rr_row["reach final mm"] < 5.0


@pytest.mark.parametrize("scenario", baseline.SCENARIOS, ids=lambda s: s.name)
def test_resolved_rate_gains_reach_every_scenario(scenario: baseline.Scenario) -> None:
    """The full ``hpct compare backhoe`` gives the baseline's gains to each top-level
    controller, also of configs that extend another (read resolved, not as written)."""
    path = baseline.CONFIGS / scenario.config
    top = hpct.load(path).resolved.levels[0]
    overrides = baseline.rr_overrides(path)
    assert len(overrides) == 2 * len(top.controllers)
    loaded = hpct.load(path, overrides=overrides).resolved.levels[0]
    for c in loaded.controllers:
        kp, ki = baseline.RR_GAINS[c.name if c.name in baseline.RR_GAINS else "equalise"]
        assert (c.kp, c.ki) == (kp, ki), c.name


# ----------------------------------------------------------------------------- issue 18


@pytest.mark.parametrize("config,k", [("backhoe4.yaml", 1.0), ("backhoe4_k_half.yaml", 0.5),
                                      ("backhoe4_k2.yaml", 2.0)])
def test_equaliser_k_configs_start_matching(config: str, k: float) -> None:
    """Each k config starts with the bucket where backhoe4's is, its equaliser satisfied."""
    import hpct

    exp = hpct.load(CONFIGS / config)
    params = exp.resolved.params
    q = np.radians(np.array(params.initial_deg))
    reach, lift, tilt = forward(q, params.link_lengths(), params.base)
    assert (reach, lift) == pytest.approx((2.3, 0.5), abs=1e-3)  # backhoe4: 2 decimals
    assert np.degrees(tilt) == pytest.approx(-60.0, abs=0.02)
    assert q[2] == pytest.approx(k * q[1], abs=1e-4)
    spec = next(c for lv in exp.resolved.levels for c in lv.controllers
                if c.name == "equalise23")
    assert spec.perception == {"a3": 1.0, "a2": -k}


@pytest.mark.slow
def test_equalisers_at_k_half_and_2_track() -> None:
    """k = 0.5 meets backhoe4's claims; k = 2 tracks, but misses 1 cm and 1 deg."""
    half, two, one = (_plant(c) for c in ("backhoe4_k_half.yaml", "backhoe4_k2.yaml",
                                          "backhoe4.yaml"))
    print(f"\nk 0.5 / 1 / 2: path {half['path_max_deviation'] * 1e3:.1f} / "
          f"{one['path_max_deviation'] * 1e3:.1f} / {two['path_max_deviation'] * 1e3:.1f} mm, "
          f"tilt {half['tilt_max_error_deg']:.2f} / {one['tilt_max_error_deg']:.2f} / "
          f"{two['tilt_max_error_deg']:.2f} deg")
    assert half["path_max_deviation"] <= 0.01 and half["equalise_max_error_deg"] <= 1.0
    assert two["path_max_deviation"] > 0.01 and two["tilt_max_error_deg"] > 1.0
    assert two["equalise_max_error_deg"] <= 0.5


def test_without_the_equaliser_the_arm_diverges() -> None:
    """backhoe4_no_equaliser run past its 2.6 s: it diverges at 3.0 s, before the traverse."""
    import hpct

    path = CONFIGS / "backhoe4_no_equaliser.yaml"
    stopped = hpct.load(path, overrides=["timing.duration=3.2", "expect=[]"]).run()
    assert stopped.status == "diverged"
    assert 2.9 < stopped.metrics["diverged_at"] < 3.1
    assert "joint rate" in (stopped.reason or "")
    # the equaliser off is the only difference from backhoe4
    on, off = hpct.load(CONFIGS / "backhoe4.yaml"), hpct.load(path)
    gains = {c.name: (c.kp, c.ki) for lv in off.resolved.levels for c in lv.controllers}
    assert gains.pop("equalise23") == (0.0, 0.0)
    assert gains == {c.name: (c.kp, c.ki) for lv in on.resolved.levels for c in lv.controllers
                     if c.name != "equalise23"}
    assert off.resolved.params == on.resolved.params
