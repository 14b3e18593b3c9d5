"""Issue 26 item 4: a linkage's ``velocity_rows``, the joint rates that move a legged body
at a unit velocity over feet that stay where they are (resolved rate from each leg's foot
jacobian), evaluated by the plant every tick; and the config checks that locate a misuse."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hpct
from hpct.backends.base import PlantError
from hpct.backends.legged.body_rates import TWISTS, resolved_rates, unit_foot_velocities
from hpct.backends.legged.params import LeggedParams
from hpct.backends.legged.plant import LeggedPlant
from hpct.config.errors import ConfigError
from tests.conftest import CONFIGS

GROUND = ("body.ground_vx", "body.ground_vy", "body.ground_yaw_rate")


def _plant(legs: int) -> LeggedPlant:
    plant = LeggedPlant(LeggedParams(body={"legs": legs, "start_height": 0.30}), 1 / 240)
    plant.reset(0)
    return plant


@pytest.mark.parametrize("legs", [4, 6])
def test_the_rows_move_every_foot_as_the_body_motion_needs(legs: int) -> None:
    """Undamped, each leg's rates through its foot jacobian give the foot velocity of the
    perception's unit motion exactly, -(v + w x r): -1 m/s along x (y, z) for a unit
    surge (sway, height), (y, -x, 0) for a unit turn about the body's origin, (-z, 0, x)
    for a unit pitch (nose down), (0, z, -y) for a unit roll (left side up)."""
    plant = _plant(legs)
    try:
        joints = list(plant.body.joints)
        names = [*GROUND, "body.height", "body.pitch", "body.roll", "body.yaw",
                 "body.gyro_yaw_rate"]
        rates = plant.body_rates(names, joints, 0.0)
        assert rates.shape == (len(names), 3 * legs)
        jac = plant._jacobians()
        feet = np.reshape(plant.kin.legs_at(plant._list[6:6 + 3 * legs], False)[0], (legs, 3))
        for leg in range(legs):
            moved = jac[leg] @ rates[:, 3 * leg:3 * leg + 3].T  # (3 axes, motions)
            x, y, z = feet[leg]
            want = np.array([[-1, 0, y, 0, -z, 0, y, y], [0, -1, -x, 0, 0, z, -x, -x],
                             [0, 0, 0, -1, x, -y, 0, 0]], dtype=float)
            np.testing.assert_allclose(moved, want, atol=1e-9)
        # turning, a corner foot also moves along its leg (pitch and knee turn); a middle
        # foot, beside its hip, only swings (about the hip and about the centre alike)
        if legs == 6:
            assert np.abs(rates[2, 1:3]).max() > 0.1
            assert np.abs(rates[2, 7:9]).max() < 1e-9
        with pytest.raises(PlantError, match=r"'body\.tilt' is not one of"):
            plant.body_rates(["body.tilt"], joints, 0.05)
    finally:
        plant.close()


def test_damping_bounds_the_rates_near_a_stretched_leg() -> None:
    """Near a singular pose the undamped rates grow without bound; with the default
    0.05 m of damping they stay bounded, and where the leg is well conditioned the damped
    motion is within a few per cent of the asked one."""
    stretched = np.array([[[0.0, 0.0, 0.0], [0.2, 1e-4, 1e-5], [0.0, 0.3, 0.1]]])
    u = np.array([[[1.0, 0.0, 0.0]]])
    wild = resolved_rates(stretched + np.eye(3) * 1e-4, u, 0.0)
    tame = resolved_rates(stretched + np.eye(3) * 1e-4, u, 0.05)
    assert np.abs(wild).max() > 100 * np.abs(tame).max()
    good = np.array([[[0.0, 0.3, 0.1], [0.128, 0.0, 0.0], [0.0, 0.13, 0.26]]])
    moved = good[0] @ resolved_rates(good, u, 0.05)[0, 0]
    assert moved == pytest.approx([1.0, 0.0, 0.0], abs=0.05)


def test_unit_velocities_per_twist() -> None:
    feet = np.array([[0.2, 0.3, -0.3], [-0.2, -0.3, -0.3]])
    v = unit_foot_velocities(feet, np.array([TWISTS[n] for n in GROUND]))
    np.testing.assert_allclose(v[0], [[-1, 0, 0], [-1, 0, 0]])
    np.testing.assert_allclose(v[1], [[0, -1, 0], [0, -1, 0]])
    np.testing.assert_allclose(v[2], [[0.3, -0.2, 0], [-0.3, 0.2, 0]])


@pytest.mark.parametrize(("override", "message"), [
    ("levels.joints.linkage.velocity_rows=leg0.foot.*",
     "'leg0.foot.*' matches controllers 'leg0_foot_x', 'leg0_foot_y', 'leg0_foot_z', "
     "which do not perceive one of "
     "body.ground_vx"),
    ("levels.joints.linkage.velocity_rows=body.nothing*", "matches no controller of level"),
])
def test_a_misused_velocity_rows_is_one_located_line(override: str, message: str) -> None:
    with pytest.raises(ConfigError) as info:
        hpct.load(CONFIGS / "quadruped_walk.yaml", overrides=[override])
    (problem,) = info.value.problems
    assert message in problem.message
    assert problem.path == "levels.joints.linkage.velocity_rows"


def test_velocity_rows_need_a_legged_robot(tmp_path: Path) -> None:
    """The backhoe's joints are no legs: a located line in the file that sets it."""
    path = tmp_path / "arm.yaml"
    path.write_text(f"extends: {CONFIGS / 'backhoe.yaml'}\nlevels:\n  - name: joint_rate\n"
                    "    linkage: {kind: pattern, pattern: legged, velocity_rows: '*'}\n")
    with pytest.raises(ConfigError) as info:
        hpct.load(path)
    found = [p for p in info.value.problems if p.path.endswith("velocity_rows")]
    assert found and found[0].file == str(path) and found[0].line == 4, info.value.problems
    assert "legged robot" in found[0].message


def test_the_plain_float_rates_are_the_arrays_rates() -> None:
    """The three-joint fast path gives the array construction's numbers (to rounding)."""
    from hpct.backends.legged.body_rates import resolved_rates3

    rng = np.random.default_rng(3)
    jac, feet = rng.normal(size=(6, 3, 3)), rng.normal(size=(6, 3))
    twists = np.array([TWISTS[n] for n in (*GROUND, "body.pitch", "body.roll")])
    for damping in (0.0, 0.05):
        want = resolved_rates(jac, unit_foot_velocities(feet, twists), damping)
        got = resolved_rates3(jac.reshape(-1).tolist(), feet.reshape(-1).tolist(),
                              twists.tolist(), damping)
        np.testing.assert_allclose(np.array(got), want.reshape(len(twists), -1),
                                   rtol=1e-9, atol=1e-12)


def test_the_written_out_unit_twist_rates_are_the_plain_float_rates_bit_for_bit() -> None:
    """:func:`unit_rates` (written out leg by leg, zero terms left out, joints placed in
    the asked order, some left out) gives :func:`resolved_rates3`'s floats exactly."""
    from hpct.backends.legged.body_rates import resolved_rates3, unit_rates

    rng = np.random.default_rng(4)
    for case in range(200):
        legs = int(rng.integers(1, 7))
        axes = [int(a) for a in rng.permutation(6)[:int(rng.integers(1, 7))]]
        jac, feet = rng.normal(size=9 * legs).tolist(), rng.normal(size=3 * legs).tolist()
        cols = rng.permutation(3 * legs)[:int(rng.integers(1, 3 * legs + 1))]
        place = [-1] * (3 * legs)
        for m, col in enumerate(cols):
            place[col] = int(m)
        damping = (0.0, 0.05)[case % 2]
        want = np.array(resolved_rates3(jac, feet, np.eye(6)[axes].tolist(), damping))
        got = unit_rates(axes, place)(jac, feet, damping * damping)
        assert np.array_equal(np.reshape(got, (len(axes), len(cols))), want[:, cols]), case
