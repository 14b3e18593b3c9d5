"""The legged robot walks (issue 11): the plant's stepping signals against Bullet, and
walking runs on the real pybullet plant. Full-length (60 s, 10 seeds) numbers are in
docs/results/walking.md; these runs are shortened."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import hpct
from hpct.backends.legged.body import BuiltinBody
from hpct.backends.legged.params import LeggedParams
from hpct.backends.legged.plant import LeggedPlant
from hpct.backends.legged.pose import Kinematics
from hpct.backends.legged.procedural import feet, stance_for_height
from hpct.backends.legged.sensing import load_excess
from hpct.experiment import Result, Streams
from tests.conftest import shared_run


def _kinematics(legs: int = 6) -> Kinematics:
    geom = BuiltinBody(legs=legs).geometry
    pitch, knee = stance_for_height(geom, 0.30)
    nominal = feet(geom, np.tile([0.0, pitch, knee], (legs, 1)))[:, :2]
    return Kinematics(geom, nominal)


def _stance_q(legs: int = 6) -> list[float]:
    geom = BuiltinBody(legs=legs).geometry
    pitch, knee = stance_for_height(geom, 0.30)
    return list(np.tile([0.0, pitch, knee], legs))


def test_foot_jacobian_matches_central_differences() -> None:
    kin = _kinematics()
    rng = np.random.default_rng(3)
    for leg in range(6):
        q = np.array(_stance_q()) + rng.uniform(-0.4, 0.4, 18)
        analytic = kin.foot_jacobian(list(q), leg)
        numeric = np.zeros((3, 3))
        for j in range(3):
            plus, minus = q.copy(), q.copy()
            plus[3 * leg + j] += 1e-6
            minus[3 * leg + j] -= 1e-6
            numeric[:, j] = (np.array(kin.foot(list(plus), leg))
                             - np.array(kin.foot(list(minus), leg))) / 2e-6
        np.testing.assert_allclose(analytic, numeric, atol=1e-7)


def test_one_pass_pose_is_the_two_pass_pose() -> None:
    """With the plane through the support feet (no footholds) the pose takes one pass
    over the feet: the same floats as the general two passes (plane rows a copy)."""
    rng = np.random.default_rng(5)
    for legs, support in [(4, (0, 1, 2, 3)), (6, (0, 2, 3, 5)), (12, tuple(range(12)))]:
        kin = _kinematics(legs)
        kin.set_support(support)
        for _ in range(20):
            q = list(np.array(_stance_q(legs)) + rng.uniform(-0.5, 0.5, 3 * legs))
            fast = kin.pose(q)
            kin._plane_rows = list(kin._rows)  # not the same object: the general passes
            assert kin.pose(q) == fast
            kin.set_support(support)


def test_plant_jacobian_entries_are_the_foot_blocks() -> None:
    """jacobian() (planned once per names) copies each foot row's entries from its leg's
    analytic block, zero for other legs' joints, for any order of names; torques written
    in any actuator order are clipped to each joint's own limit."""
    plant = LeggedPlant(LeggedParams(body={"legs": 4}), 1 / 240)
    plant.reset(0)
    try:
        for _ in range(30):
            plant.step()
        names = plant.body.joints
        q = list(plant.read([f"{n}.angle" for n in names]))
        rng = np.random.default_rng(2)
        feet_names = [f"leg{i}.foot.{a}" for i in range(4) for a in "xyz"]
        for _ in range(3):
            rows = list(rng.permutation(feet_names)[:7])
            wrt = list(rng.permutation(names)[:9])
            for _ in range(2):  # the second call takes the stored plan
                got = plant.jacobian(rows, wrt)
                want = np.zeros((len(rows), len(wrt)))
                for i, s in enumerate(rows):
                    leg, axis = int(s[3]), "xyz".index(s[-1])
                    for c, w in enumerate(wrt):
                        j = names.index(w)
                        if j // 3 == leg:
                            want[i, c] = plant.kin.foot_jacobian(q, leg)[axis, j % 3]
                np.testing.assert_array_equal(got, want)
        actuators = tuple(f"{n}.torque" for n in reversed(names))
        command = rng.uniform(-80.0, 80.0, len(actuators))
        for _ in range(2):
            plant.write(actuators, command)
            limit = plant.torque_limit[::-1]
            np.testing.assert_array_equal(plant.torque[::-1], np.clip(command, -limit, limit))
    finally:
        plant.close()


def test_lifting_a_foot_leaves_the_body_perceptions_where_they_were() -> None:
    """Surge and sway are measured from the estimated centroid of all feet, so a support
    set that drops a leg in its nominal place perceives the same pose."""
    kin = _kinematics()
    q = _stance_q()
    full = kin.pose(q)
    for support in [(0, 1, 2, 3, 4), (1, 2, 4), (0, 3, 4)]:
        kin.set_support(support)
        np.testing.assert_allclose(kin.pose(q)[1:], full[1:], atol=1e-12)
    kin.set_support((0, 1, 2, 3, 4, 5))
    assert kin.pose(q) == full


def test_footholds_keep_a_lifted_foot_in_the_plane_where_it_was() -> None:
    """plane: footholds: a foot leaving the support set stays in the plane where it was
    last down, so lifting it moves nothing; the support plane (the default) jumps."""
    q = _stance_q()
    q[1] -= 0.1  # leg 0 stands 2-3 cm lower than the others (a hollow)
    lifted = list(q)
    lifted[1] += 0.5  # then it lifts
    kin = _kinematics()
    kin.use_footholds()
    before = kin.pose(q)
    kin.hold_footholds(q, [True] * 6)
    kin.set_support((1, 2, 3, 4, 5))
    np.testing.assert_allclose(kin.pose(lifted)[:3], before[:3], atol=1e-12)
    plain = _kinematics()
    assert plain.pose(q)[:3] == before[:3]  # all six down: the same plane either way
    plain.set_support((1, 2, 3, 4, 5))
    assert abs(plain.pose(lifted)[1] - before[1]) > math.radians(0.5)  # 0.84 deg


def test_a_settling_foothold_moves_the_plane_over_the_settling_time() -> None:
    """foothold_blend: a foot that touches down somewhere new (2-3 cm lower) moves the
    plane from where it was last down to where it stands over the settling time, not in
    one tick; lifted before then, it stays in the plane where it counted (no jump)."""
    q = _stance_q()
    low = list(q)
    low[1] -= 0.1  # leg 0 lands 2-3 cm lower than where it was last down
    lifted = list(low)
    lifted[1] += 0.5
    instant, kin = _kinematics(), _kinematics()
    instant.use_footholds()
    kin.use_footholds(settle=0.2)
    for k in (instant, kin):
        k.hold_footholds(q, [True] * 6, 0.0)
    level, new = kin.pose(q)[1], None
    instant.hold_footholds(low, [True] * 6, 1.0)
    new = instant.pose(low)[1]
    assert abs(new - level) > math.radians(0.5)  # the instant plane jumps by 0.84 deg
    kin.hold_footholds(low, [False] + [True] * 5, 0.5)  # lifted, then down again at 1 s
    pitches = []
    for t in (1.0, 1.05, 1.1, 1.2, 1.3):
        kin.hold_footholds(low, [True] * 6, t)
        pitches.append(kin.pose(low)[1])
    assert pitches[0] == pytest.approx(level, abs=1e-12)  # touching: where it was
    assert pitches[2] == pytest.approx(0.5 * (level + new), abs=1e-4)  # half way at 0.1 s
    assert pitches[3] == pytest.approx(new, abs=1e-12) == pitches[4]  # settled
    # back where it was, lifted half settled: held where it last counted
    kin.hold_footholds(low, [False] + [True] * 5, 1.4)
    kin.hold_footholds(q, [True] * 6, 1.5)
    kin.hold_footholds(q, [True] * 6, 1.6)
    half = kin.pose(q)[1]
    assert half == pytest.approx(0.5 * (level + new), abs=1e-4)
    kin.hold_footholds(lifted, [False] + [True] * 5, 1.61)
    kin.set_support((1, 2, 3, 4, 5))
    assert kin.pose(lifted)[1] == pytest.approx(half, abs=1e-12)


def test_load_excess_is_the_load_a_linear_spread_does_not_explain() -> None:
    """No total and no moment: the loads minus it keep their total and centre of
    pressure; on three feet it is zero."""
    xy = np.array([[0.25, 0.27], [0.25, -0.27], [0.0, 0.27], [0.0, -0.27],
                   [-0.25, 0.27], [-0.25, -0.27]])
    load = np.array([40.0, 5.0, 5.0, 40.0, 40.0, 1.0])
    e = load_excess(xy, load)
    assert abs(e.sum()) < 1e-9 and np.abs(e @ xy).max() < 1e-9
    assert e[2] < -20.0 and e[3] > 20.0  # the middle pair shares most unevenly
    np.testing.assert_array_equal(load_excess(xy[:3], load[:3]), np.zeros(3))
    even = np.full(6, 22.0) + 10.0 * xy[:, 0]  # a linear spread: nothing in excess
    assert np.abs(load_excess(xy, even)).max() < 1e-9


def _standing_plant(legs: int, seconds: float) -> tuple[LeggedPlant, hpct.Experiment]:
    exp = hpct.load("configs/quadruped.yaml",
                    overrides=[f"plant.params.body.legs={legs}",
                               "plant.params.sensing.stance=sensed"])
    plant = exp.build_plant()
    streams = Streams.from_seed(0)
    plant.reset(streams.plant)
    hierarchy = exp.build_hierarchy(plant, streams.noise)
    own = exp.reference_table(np.arange(0.0, seconds, exp.resolved.control_dt))
    actuators = tuple(exp.actuators)
    for k in range(own.shape[0]):
        plant.write(actuators, hierarchy.tick(plant.read(exp.base_signals), own[k]))
        plant.step()
        plant.after_tick()
    return plant, exp  # type: ignore[return-value]


def test_feet_contacts_and_loads_of_a_standing_robot() -> None:
    plant, _ = _standing_plant(6, 3.0)
    try:
        n = 6
        names = ([f"leg{i}.foot.{a}" for i in range(n) for a in "xyz"]
                 + [f"leg{i}.contact" for i in range(n)] + [f"leg{i}.load" for i in range(n)])
        values = plant.read(names)
        foot, contact, load = values[:3 * n].reshape(n, 3), values[3 * n:4 * n], values[4 * n:]
        # the perceived foot centres are where Bullet has them, in the body frame
        c, r = plant.client, plant.robot
        pos, orn = c.getBasePositionAndOrientation(r)
        rot = np.array(c.getMatrixFromQuaternion(orn)).reshape(3, 3)
        for leg in range(n):
            state = c.getLinkState(r, 3 * leg + 2, computeForwardKinematics=True)
            link_rot = np.array(c.getMatrixFromQuaternion(state[5])).reshape(3, 3)
            world = np.array(state[4]) + link_rot @ [0.0, plant.body.geom.shin_length, 0.0]
            np.testing.assert_allclose(rot.T @ (world - pos), foot[leg], atol=1e-6)
        assert (contact == 1.0).all()
        weight = plant.params.body.total_mass() * 9.81
        assert load.sum() == pytest.approx(weight, rel=0.03)
        # the load the statics leave open (six feet down): its own total and moment nil
        excess = plant.read([f"leg{i}.load_excess" for i in range(n)])
        np.testing.assert_allclose(excess, load_excess(foot[:, :2], load), atol=1e-9)
        assert abs(excess.sum()) < 1e-6 and np.abs(excess @ foot[:, :2]).max() < 1e-6
        # standing still: the odometry reads no motion
        ground = plant.read(("body.ground_vx", "body.ground_vy", "body.ground_yaw_rate"))
        assert np.abs(ground).max() < 0.01
    finally:
        plant.close()


def _walk(config: str, *overrides: str) -> dict[str, Any]:
    """A shortened run (24 s, window [10, 24)) of a walking config with overrides."""
    result = hpct.load(config, overrides=["timing.duration=24", *overrides]).run()
    assert result.status == "ok"
    return dict(result.metrics)


def _shipped(name: str) -> dict[str, Any]:
    """The shipped config's full run (30 s, window [10, 30)), shared with test_configs."""
    result = shared_run(name)
    assert result.status == "ok"
    return dict(result.metrics)


def _claims_of_a_straight_walk(metrics: dict, command: float, tol: float,
                               tilt: float = 5.0) -> None:
    p = metrics["plant"]
    assert p["fell"] is False
    assert p["mean_vx"] == pytest.approx(command, rel=tol)
    assert p["lateral_drift"] < 0.05 * p["distance"]
    assert p["max_rel_tilt_deg"] < tilt
    assert p["steps"] > 0 and p["cost_of_transport"] > 0
    assert p["touchdown_error"] is not None and p["touchdown_error"] < 0.05


@pytest.mark.slow
def test_hexapod_tripod_walks_at_the_commanded_speed() -> None:
    """Acceptance 2 asks 0.25 m/s; this is the 0.1 m/s the shipped config commands."""
    metrics = _shipped("hexapod_walk.yaml")
    _claims_of_a_straight_walk(metrics, 0.1, 0.15)
    # the speed is controlled from the stance feet: odometry agrees with the truth
    odometry = metrics["controllers"]["vx"]["final_perception"]
    assert odometry == pytest.approx(0.1, abs=0.05)


@pytest.mark.slow
def test_quadruped_trot_walks_at_the_commanded_speed() -> None:
    """A trot rocks on its diagonals: the tilt bound is the config's 10 deg."""
    _claims_of_a_straight_walk(_shipped("quadruped_trot.yaml"), 0.1, 0.15, tilt=10.0)


@pytest.mark.slow
def test_quadruped_wave_walks_at_the_commanded_speed() -> None:
    """The crawl: the body is shifted toward the feet that stay down before each lift."""
    _claims_of_a_straight_walk(_shipped("quadruped_walk.yaml"), 0.1, 0.15)


def _mean_vx(result: Result, start: float, stop: float) -> float:
    """True forward speed of the body over [start, stop), from the recorded track."""
    from hpct.backends.legged.metrics import walking_metrics

    r = result.rollout
    cols = {name: r.recorded[:, r.records.index(name)]
            for name in ("body.x", "body.y", "body.heading")}
    m = (r.time >= start) & (r.time < stop)
    out = walking_metrics(r.time[m], cols["body.x"][m], cols["body.y"][m],
                          cols["body.heading"][m], float(r.time[1] - r.time[0]))
    value = out["mean_vx"]
    assert value is not None
    return value


@pytest.mark.slow
def test_quadruped_wave_follows_a_change_within_3_s_and_stands_still_when_told_0() -> None:
    """Issue 11, acceptance 5, shortened: 0.1 m/s from 2 s, 0 from 12 s. Followed: the
    speed averaged over one gait cycle (1.6 s; within a cycle the crawl's body shifts move
    the body to and fro) within 0.02 m/s of the command for 3 s, from at most 3 s after
    each change."""
    result = hpct.load("configs/quadruped_walk.yaml", overrides=[
        "timing.duration=22", "references.vx.steps=[[2.0, 0.1], [12.0, 0.0]]"]).run()
    assert result.status == "ok" and result.metrics["plant"]["fell"] is False
    assert _mean_vx(result, 5.0, 12.0) == pytest.approx(0.1, rel=0.15)
    assert abs(_mean_vx(result, 15.0, 22.0)) < 0.01
    t, mean = _forward_speed(result, window=1.6)
    for change, command in ((2.0, 0.1), (12.0, 0.0)):
        settled = [a for a in np.arange(change, change + 3.0, 0.05)
                   if (np.abs(mean[(t >= a) & (t <= a + 3.0)] - command) < 0.02).all()]
        assert settled, f"not settled within 3 s of the change at {change} s"


@pytest.mark.slow
@pytest.mark.parametrize(("axis", "command"), [("vx", -0.1), ("vy", 0.05)],
                         ids=["backwards", "crab"])
def test_quadruped_wave_walks_backwards_and_sideways(axis: str, command: float) -> None:
    """Issue 11, acceptance 4: within 20 % of the command, no fall. Backwards, the crawl's
    order is mirrored (front legs first: the steps run from the trailing legs)."""
    p = _walk("configs/quadruped_walk.yaml", "references.vx.steps=[[2.0, 0.0]]",
              f"references.{axis}={{steps: [[2.0, {command}]]}}")["plant"]
    assert p["fell"] is False
    assert p[f"mean_{axis}"] == pytest.approx(command, rel=0.2)


@pytest.mark.slow
def test_octopod_ripple_walks_at_the_commanded_speed() -> None:
    _claims_of_a_straight_walk(_shipped("octopod_walk.yaml"), 0.1, 0.15)


@pytest.mark.slow
@pytest.mark.parametrize("legs", [4, 12])  # 6 is the shipped run; 8 and 10 in the doc
def test_the_same_walking_config_walks_with_any_number_of_legs(legs: int) -> None:
    """Issue 11 asks 1 m in 60 s of walking; here 16 s (14 s of walking), pro rata."""
    result = hpct.load("configs/hexapod_walk.yaml", overrides=[
        "timing.duration=16", "metrics.plant_window=[2.0, null]",
        f"plant.params.body.legs={legs}"]).run()
    p = result.metrics["plant"]
    assert p["fell"] is False
    assert p["distance"] > 1.0 * 14.0 / 58.0


def test_walking_config_numbers_follow_the_hierarchy() -> None:
    """The gait level is generated: 3 stride channels and 4 per leg, and the joints'
    linkage takes its foot rows from the plant's jacobian."""
    from hpct.config.loader import load_config

    _, resolved = load_config("configs/hexapod_walk.yaml")
    gait, body, joints = resolved.levels[1], resolved.levels[2], resolved.levels[3]
    assert gait.gait is not None and len(gait.controllers) == 3 + 4 * 6
    assert len(body.controllers) == 6 + 18 and len(joints.controllers) == 18
    assert joints.jacobian_rows == list(range(6, 24))
    assert joints.matrix is not None and not joints.matrix[6:].any()
    assert math.isclose(float(np.abs(joints.matrix[:6]).max()), 1.0)


@pytest.mark.slow
def test_hexapod_tripod_walks_at_a_quarter_metre_per_second() -> None:
    """Issue 11's 0.25 m/s, now by the general hexapod_walk (the command ramped over 4 s):
    its claims, and the load-weighted odometry agrees with the truth."""
    metrics = _walk("configs/hexapod_walk.yaml",
                    "references.vx={waypoints: [[2.0, 0.0], [6.0, 0.25]]}")
    _claims_of_a_straight_walk(metrics, 0.25, 0.05)
    odometry = metrics["controllers"]["vx"]["final_perception"]
    assert odometry == pytest.approx(0.25, abs=0.03)


def _forward_speed(result: Any, window: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """True forward velocity in the heading frame (per tick) and its trailing mean over
    ``window`` s."""
    ro = result.rollout
    rec = {n: ro.recorded[:, i] for i, n in enumerate(ro.records)}
    h = np.unwrap(rec["body.heading"])
    mid = 0.5 * (h[1:] + h[:-1])
    dt = float(ro.time[1] - ro.time[0])
    v = (np.cos(mid) * np.diff(rec["body.x"]) + np.sin(mid) * np.diff(rec["body.y"])) / dt
    w = round(window / dt)
    return ro.time[1:], np.convolve(v, np.ones(w) / w, mode="full")[:v.size]


@pytest.mark.slow
def test_hexapod_follows_a_change_of_command_within_three_seconds() -> None:
    """Acceptance 5, shortened: told 0 it stands still; 0 -> 0.1 m/s at 5 s is followed
    (trailing 1 s mean of the true speed within 0.02 m/s of the command for 3 s) within
    3 s. The 60 s sequence 0, 0.1, 0, -0.1 is in docs/results/walking.md."""
    result = hpct.load("configs/hexapod_walk.yaml", overrides=[
        "timing.duration=11.5", "references.vx={steps: [[0, 0.0], [5, 0.1]]}"]).run()
    assert result.status == "ok" and result.metrics["plant"]["fell"] is False
    t, mean = _forward_speed(result)
    assert np.abs(mean[(t >= 3.0) & (t < 5.0)]).max() < 0.01
    settled = [a for a in np.arange(5.0, 8.0, 0.05)
               if (np.abs(mean[(t >= a) & (t <= a + 3.0)] - 0.1) < 0.02).all()]
    assert settled, "not settled within 3 s of the change"

# issue 11, acceptance 3 (top speeds): tests/test_walking_speed.py (issue 26)


# issue 12: turning. The shipped turning configs run 15 s (window [6, 15)); the 60 s
# numbers, both ways round, are in docs/results/walking.md.
TURNS = [("hexapod_turn.yaml", 1.3, 60.0), ("quadruped_turn.yaml", 0.7, 30.0)]


def _claims_of_a_turn_in_place(p: dict, command: float, least_deg: float) -> None:
    rate = p["mean_yaw_rate_deg"]
    assert p["fell"] is False
    assert abs(rate) >= least_deg and math.copysign(1.0, rate) == math.copysign(1.0, command)
    assert rate == pytest.approx(math.degrees(command), rel=0.2)
    assert p["centroid_drift"] <= 0.25 * BuiltinBody().length  # about one turn


@pytest.mark.slow
@pytest.mark.parametrize(("config", "command", "least", "way"), [
    pytest.param(*TURNS[0], 1.0, id="hexapod-anticlockwise"),
    pytest.param(*TURNS[0], -1.0, id="hexapod-clockwise"),
    pytest.param(*TURNS[1], 1.0, id="quadruped-anticlockwise"),
    pytest.param(*TURNS[1], -1.0, id="quadruped-clockwise")])
def test_turns_in_place_both_ways(config: str, command: float, least: float,
                                  way: float) -> None:
    if way > 0:
        metrics = _shipped(config)
    else:
        result = hpct.load(f"configs/{config}", overrides=[
            f"references.yaw_rate.steps=[[2.0, {-command}]]"]).run()
        metrics = dict(result.metrics)
    _claims_of_a_turn_in_place(metrics["plant"], way * command, least)


@pytest.mark.slow
def test_hexapod_walks_an_arc_of_radius_vx_over_yaw_rate() -> None:
    p = _shipped("hexapod_arc.yaml")["plant"]
    assert p["fell"] is False
    assert p["turn_radius"] == pytest.approx(0.2 / 0.4, rel=0.15)  # issue 26: 15 %
    assert p["mean_vx"] > 0 and p["mean_yaw_rate_deg"] > 0


@pytest.mark.slow
def test_hexapod_turns_in_place_at_the_goal_rate() -> None:
    """Issues 12 and 26: 150 deg/s (a hand-written IK controller reaches 204), the command
    ramped over 4 s, 30 s (window [6, 30)); the body within 0.1 m of its mean position."""
    result = hpct.load("configs/hexapod_turn.yaml", overrides=[
        "references.yaw_rate={waypoints: [[2.0, 0.0], [6.0, 2.62]]}",
        "timing.duration=30"]).run()
    p = result.metrics["plant"]
    assert p["fell"] is False
    assert p["mean_yaw_rate_deg"] >= 150.0 * 0.99  # the command is 150.1 deg/s
    assert p["centroid_drift"] <= 0.1
    assert p["max_rel_tilt_deg"] <= 5.0


# issue 12: rough ground and stairs. The shipped 30 s runs (seed 0) are shared with
# test_configs; the 60 s numbers over seeds 0-9 are in docs/walking.md.
# the rough configs' own mean_vx with terrain: flat (60 s), the stricter of the two flat
# references (hexapod_walk and quadruped_trot at the same command walk 0.107 and 0.100)
FLAT_SPEED = {"hexapod_walk_rough.yaml": 0.113, "quadruped_walk_rough.yaml": 0.102}


@pytest.mark.slow
@pytest.mark.parametrize("config", sorted(FLAT_SPEED))
def test_walks_on_rough_ground_at_seventy_percent_of_its_flat_speed(config: str) -> None:
    """+-4 cm ground: no fall, and at least 70 % of mean_vx on flat ground at the same
    command (the rough configs themselves on flat ground, 60 s)."""
    p = _shipped(config)["plant"]
    assert p["fell"] is False
    assert p["mean_vx"] >= 0.7 * FLAT_SPEED[config]
    assert p["steps"] > 0 and p["touchdown_error"] is not None


@pytest.mark.slow
@pytest.mark.parametrize("config", ["hexapod_stairs_up.yaml", "hexapod_stairs_down.yaml"])
def test_hexapod_walks_up_and_down_five_four_centimetre_steps(config: str) -> None:
    p = _shipped(config)["plant"]
    sign = 1.0 if config.endswith("up.yaml") else -1.0
    assert p["fell"] is False
    assert p["stairs_cleared"] == 5
    assert sign * p["climbed"] == pytest.approx(5 * 0.04, abs=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("config", ["quadruped_stairs_up.yaml", "quadruped_stairs_down.yaml"])
def test_quadruped_crawls_up_and_down_five_four_centimetre_steps(config: str) -> None:
    """The crawl, one leg at a time, the general quadruped_walk's 0.6 s cycle with 11 cm
    steps (up a 45 s run, down 30 s)."""
    p = _shipped(config)["plant"]
    sign = 1.0 if config.endswith("up.yaml") else -1.0
    assert p["fell"] is False
    assert p["stairs_cleared"] == 5
    assert sign * p["climbed"] == pytest.approx(5 * 0.04, abs=0.02)


@pytest.mark.slow
@pytest.mark.parametrize("config", ["hexapod_stairs_up.yaml", "hexapod_stairs_down.yaml"])
def test_hexapod_walks_up_and_down_five_eight_centimetre_steps(config: str) -> None:
    """Issue 12's goal: 8 cm risers (about 0.2 leg lengths), by the 4 cm configs with
    `--set plant.params.terrain.riser=0.08` (issue 26: no config of its own), 40 s."""
    result = hpct.load(f"configs/{config}", overrides=[
        "plant.params.terrain.riser=0.08", "timing.duration=40"]).run()
    p = result.metrics["plant"]
    sign = 1.0 if "_up" in config else -1.0
    assert p["fell"] is False
    assert p["stairs_cleared"] == 5
    assert sign * p["climbed"] == pytest.approx(5 * 0.08, abs=0.04)


@pytest.mark.slow
@pytest.mark.parametrize(("config", "seed"), [("hexapod_walk_rough.yaml", 1),
                                              ("quadruped_walk_rough.yaml", 5)],
                         ids=["hexapod_seed1", "quadruped_seed5"])
def test_the_seeds_that_stalled_on_rough_ground_walk(config: str, seed: int) -> None:
    """Issue 12's speed claim on every seed (met, docs/walking.md): the seeds that stalled
    before session 5 (the hexapod's at 12 s, the session-3 quadruped's from the start)
    walk at 70 % of the flat speed over [10, 20) s, without a fall."""
    result = hpct.load(f"configs/{config}", overrides=["timing.duration=20"],
                       seed=seed).run()
    p = result.metrics["plant"]
    assert p["fell"] is False
    assert p["mean_vx"] >= 0.7 * FLAT_SPEED[config]


@pytest.mark.slow
@pytest.mark.parametrize(("config", "seed", "duration"),
                         [("hexapod_walk_rough.yaml", 8, 20.0),
                          ("quadruped_walk_rough.yaml", 2, 60.0)],
                         ids=["hexapod_seed8", "quadruped_seed2"])
def test_rough_ground_claims_on_every_seed(config: str, seed: int, duration: float) -> None:
    """Issue 12 asks the claims of the shipped runs (seed 0, 30 s) on seeds 0-9 over 60 s
    (met, docs/walking.md has all ten): the two seeds that broke the tilt claim with
    pitch and roll kp 15 (hexapod seed 8, 5.42 deg, peaking at 14.9 s, so 20 s show it;
    quadruped seed 2, 5.04 deg)."""
    result = hpct.load(f"configs/{config}", overrides=[f"timing.duration={duration}"],
                       seed=seed).run()
    p = result.metrics["plant"]
    assert p["fell"] is False
    assert p["mean_vx"] >= 0.7 * FLAT_SPEED[config]
    assert p["max_rel_tilt_deg"] <= 5.0
