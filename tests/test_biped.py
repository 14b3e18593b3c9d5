"""Planar biped (pymunk:biped2d): kinematics, contact forces, and the acceptance runs.

Every scenario runs the real physics. The acceptance runs are the shipped configs with
their own ``expect:`` claims; the splay-off run is the 2-joint config with the splay
controller's gain set to zero by an override, as a user would do with ``--set``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import hpct
from hpct.backends.base import Disturbance
from hpct.backends.pymunk_biped import (
    Biped2D,
    BipedParams,
    body_pose,
    describe,
    foot_centres,
    initial_angles,
    pose_jacobian,
)
from tests.conftest import CONFIGS, shared_run

SPLAY_OFF = "levels.body.controllers.splay.kp=0"


def _plant(dt: float = 0.001, **params: object) -> Biped2D:
    plant = Biped2D(BipedParams(**params), dt)  # type: ignore[arg-type]
    plant.reset(0)
    return plant


# ----------------------------------------------------------------- no physics needed


def test_interface_names() -> None:
    two = describe(BipedParams())
    three = describe(BipedParams(joints_per_leg=3))
    assert two.actuators == ("leg_l.hip.torque", "leg_l.knee.torque",
                             "leg_r.hip.torque", "leg_r.knee.torque")
    assert "leg_r.ankle.rate" in three.joint_rates and "leg_r.ankle.rate" not in two.signals
    for name in ("body.height", "body.pitch", "body.sway", "feet.splay_force"):
        assert name in two.signals
    assert set(two.all_metrics) >= {"fell", "splay_force_max", "splay_force_rms",
                                    "equalise_max_error_deg"}
    assert two.disturbances["impulse"] == {"body": 2}


def test_params_are_checked() -> None:
    with pytest.raises(ValueError, match="segment_lengths needs 3"):
        BipedParams(joints_per_leg=3, segment_lengths=(0.4, 0.4))
    with pytest.raises(ValueError, match="knee_limits"):
        BipedParams(knee_limits=(1.0, 0.5))


@pytest.mark.parametrize("joints", [2, 3])
def test_initial_posture_solves_the_stance(joints: int) -> None:
    p = BipedParams(joints_per_leg=joints, initial_height=0.6, initial_pitch=0.05,
                    initial_sway=0.02)
    height, pitch, sway = body_pose(p, initial_angles(p))
    assert (height, pitch, sway) == pytest.approx((0.6, 0.05, 0.02), abs=1e-9)


def test_pose_jacobian_matches_finite_steps() -> None:
    p = BipedParams(joints_per_leg=3)
    q = initial_angles(p)
    jac = pose_jacobian(p, q)
    dq = 1e-3 * np.array([1.0, -2.0, 1.5, -1.0, 2.0, 0.5])
    moved = np.array(body_pose(p, q + dq)) - np.array(body_pose(p, q))
    assert np.max(np.abs(jac @ dq)) > 1e-4
    assert moved == pytest.approx(jac @ dq, abs=5e-6)  # second order in |dq|


# ----------------------------------------------------------------- plant on pymunk


@pytest.mark.parametrize("joints", [2, 3])
def test_forward_kinematics_matches_the_world(joints: int) -> None:
    """body.* from the joint angles agree with the simulated body and feet positions."""
    plant = _plant(joints_per_leg=joints, initial_pitch=0.04, initial_sway=0.03,
                   lock_joints=True)
    for _ in range(300):
        plant.step()
    q = plant.read([f"{s}.angle" for s in plant.stems])
    for k, leg in enumerate("lr"):
        seg = plant.segments[leg][-1]
        world = seg.local_to_world((0.0, -plant.p.lengths()[-1] / 2.0))
        local = plant.torso.world_to_local(world)
        # equal up to the joints' constraint slack (micrometres)
        assert foot_centres(plant.p, q)[k] == pytest.approx(tuple(local), abs=2e-5)
    height, pitch, sway, y, angle = plant.read(
        ["body.height", "body.pitch", "body.sway", "body.y", "body.angle"])
    assert pitch == pytest.approx(angle, abs=1e-4)
    assert height == pytest.approx(y, abs=2e-3)  # the ground is y = 0; contact slop
    feet_mid = np.mean([s[-1].position.x for s in plant.segments.values()])
    assert abs(sway) > 0.02 and feet_mid < plant.torso.position.x


@pytest.mark.parametrize("joints", [2, 3])
def test_stands_passively_with_joints_locked(joints: int) -> None:
    plant = _plant(joints_per_leg=joints, lock_joints=True)
    for i in range(2000):
        plant.step()
        if i % 10 == 9:
            plant.after_tick()
    height, normal = plant.read(["body.height", "feet.normal_force"])
    assert not plant.metrics()["fell"]
    assert height == pytest.approx(0.65, abs=2e-3)
    # the contact impulses carry the whole weight
    assert normal == pytest.approx(plant.weight, rel=0.01)


def test_unlocked_and_unpowered_it_collapses() -> None:
    plant = _plant()
    for i in range(3000):
        plant.step()
        if i % 10 == 9:
            plant.after_tick()
    assert plant.metrics()["fell"]


def test_velocity_and_impulse_events_act_on_the_body() -> None:
    plant = _plant(lock_joints=True)
    plant.disturb(Disturbance("velocity", "body", np.array([0.3, 0.0])))
    assert plant.torso.velocity.x == pytest.approx(0.3)
    plant = _plant(lock_joints=True)
    plant.disturb(Disturbance("impulse", "body", np.array([1.0, 0.0])))
    assert plant.torso.velocity.x == pytest.approx(1.0 / plant.p.body_mass)


@pytest.mark.slow
def test_splay_sign_pushing_the_feet_apart_is_positive() -> None:
    """A torque bias along the feet-distance gradient (hips out, knees straightening),
    scaled to a force F, adds about +F of splay force while the hierarchy holds the body
    still (splay controller off)."""
    base = [SPLAY_OFF, "timing.duration=3.0", "disturbances=[]",
            "references.height.steps=[[3.0, 0.65]]", "references.pitch.steps=[[3.0, 0.0]]",
            "references.sway.steps=[[3.0, 0.0]]"]
    gradient = {"leg_l_hip": 0.57, "leg_l_knee": -0.33, "leg_r_hip": 0.57, "leg_r_knee": -0.33}
    push = 10.0  # N
    splay = {}
    for force in (0.0, push):
        joints = _joints_with_bias(gradient, force)
        result = hpct.load(CONFIGS / "biped2d.yaml", overrides=[*base, joints]).run()
        assert result.status == "ok" and not result.metrics["plant"]["fell"]
        column = list(result.rollout.controllers).index("splay")
        splay[force] = float(result.rollout.perception[-1, column])
    assert splay[push] - splay[0.0] == pytest.approx(push, rel=0.1)


def _joints_with_bias(gradient: dict[str, float], force: float) -> str:
    """An override replacing the `each` rate controllers by explicit ones with a bias."""
    rows = []
    for name, gain in gradient.items():
        leg, joint = name.rsplit("_", 1)
        stem = f"{leg}.{joint}"
        rows.append(f"{{name: {name}, perceive: {stem}.rate, actuator: {stem}.torque, "
                    f"bias: {gain * force}}}")
    return "levels.joints.controllers=[" + ", ".join(rows) + "]"


# ----------------------------------------------------------------- acceptance runs


@pytest.fixture
def two_joint() -> hpct.experiment.Result:
    return shared_run("biped2d.yaml")


@pytest.mark.slow
def test_two_joint_config_meets_its_claims(two_joint: hpct.experiment.Result) -> None:
    """Stands 30 s, settles after steps of height, pitch and sway, survives a 5 N s push,
    and keeps the steady splay force under 5 % of the weight."""
    failed = [e for e in two_joint.metrics["expectations"] if not e["passed"]]
    assert two_joint.status == "ok" and not failed, failed
    plant = two_joint.metrics["plant"]
    assert plant["fell"] is False
    assert plant["splay_force_max"] <= 0.05
    assert two_joint.metrics["sim_time"] == pytest.approx(30.0)


@pytest.mark.slow
def test_two_joint_tracks_each_reference_step(two_joint: hpct.experiment.Result) -> None:
    ro = two_joint.rollout
    names = list(ro.controllers)
    t = ro.time
    for name, at, target in (("height", 7.5, 0.70), ("pitch", 12.5, 0.1), ("sway", 17.5, 0.03)):
        k = int(np.searchsorted(t, at))
        assert ro.perception[k, names.index(name)] == pytest.approx(target, abs=0.002)


@pytest.mark.slow
def test_without_the_splay_controller_the_splay_force_stays() -> None:
    result = hpct.load(CONFIGS / "biped2d.yaml", overrides=[SPLAY_OFF]).run()
    plant = result.metrics["plant"]
    assert result.status == "ok" and plant["fell"] is False
    # measured 0.108 of the weight (feet drawn together) over 22-30 s
    assert plant["splay_force_max"] > 0.08
    assert plant["splay_force_rms"] > 0.08


@pytest.mark.slow
def test_three_joint_config_meets_its_claims() -> None:
    """Redundant legs: stands, settles, survives the push, and knee and ankle stay within
    2 deg of each other over the whole run."""
    result = shared_run("biped2d_3joint.yaml")
    failed = [e for e in result.metrics["expectations"] if not e["passed"]]
    assert result.status == "ok" and not failed, failed
    plant = result.metrics["plant"]
    assert plant["equalise_peak_error_deg"] <= 2.0
    ro = result.rollout
    names = list(ro.controllers)
    eq = ro.perception[:, [names.index("eq_l"), names.index("eq_r")]]
    assert math.degrees(float(np.max(np.abs(eq)))) <= 2.0
