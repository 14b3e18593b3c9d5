"""The legged robot on pybullet (issue 4): kinematics, the linkage pattern, and the shipped
scenarios with their acceptance claims, in real physics.

Budget: 4 minutes on 2 shared cores for the whole file; it simulates about 530 s at
240 Hz (about 20 s of wall time on an idle machine; the four 22 s slope stands about
6 s). The acceptance runs are `slow`; runs of a shipped config as it is are shared with
tests/test_configs.py.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from hpct.backends.base import Disturbance, PlantError
from hpct.backends.legged.body import joint_names
from hpct.backends.legged.interface import BODY, describe
from hpct.backends.legged.params import LeggedParams
from hpct.backends.legged.plant import LeggedPlant
from hpct.backends.legged.procedural import feet, stance_for_height
from hpct.backends.registry import get_spec
from hpct.config.loader import load_config
from hpct.control.legged_pattern import legged
from hpct.control.patterns import ControllerInfo, PatternError, generate
from tests.conftest import CONFIGS, ROOT, shared_run

DEG = math.pi / 180.0


def _run(name: str, overrides: list[str] | None = None, seed: int | None = None) -> dict:
    return shared_run(name, overrides or [], seed).metrics


def _failed(metrics: dict) -> list[str]:
    return [f"{e['claim']} (value {e['value']})" for e in metrics["expectations"]
            if not e["passed"]]


def _infos(legs: int) -> tuple[list[ControllerInfo], list[ControllerInfo]]:
    upper = [ControllerInfo(s.split(".")[1], {s: 1.0}) for s in BODY]
    lower = [ControllerInfo(j.replace(".", "_"), {f"{j}.rate": 1.0})
             for j in joint_names(legs)]
    return upper, lower


def _standing_plant(legs: int) -> LeggedPlant:
    plant = LeggedPlant(LeggedParams(body={"legs": legs, "start_height": 0.30}), 1 / 240)
    plant.reset(0)
    return plant


# --------------------------------------------------------------------------- structure


def test_registered_and_engine_free_interface() -> None:
    spec = get_spec("pybullet", "legged")
    iface = describe(LeggedParams(body={"legs": 6}))
    assert spec.default_physics_dt == pytest.approx(1 / 240)
    assert iface.signals[:6] == BODY
    assert "leg5.knee.angle" in iface.signals and "leg5.knee.rate" in iface.signals
    assert len(iface.actuators) == 18 and iface.actuators[0] == "leg0.yaw.torque"
    assert set(iface.disturbances["remove_leg"]) == {f"leg{i}" for i in range(6)}
    for key in ("fell", "max_tilt_deg", "height_rms_error", "min_height", "final_height"):
        assert key in iface.all_metrics


@pytest.mark.parametrize("legs", [3, 5, 2, 14])
def test_leg_count_must_be_even_4_to_12(legs: int) -> None:
    with pytest.raises(ValidationError):
        LeggedParams(body={"legs": legs})


def test_forward_kinematics_matches_bullet() -> None:
    """The perceptions' kinematics agree with Bullet's own link poses to 1e-9 m."""
    plant = _standing_plant(4)
    c, r = plant.client, plant.robot
    rng = np.random.default_rng(3)
    q = rng.uniform(-0.5, 0.5, (4, 3))
    q[:, 2] -= 1.5
    for j in range(12):
        c.resetJointState(r, j, float(q.ravel()[j]))
    pos, orn = c.getBasePositionAndOrientation(r)
    rot = np.array(c.getMatrixFromQuaternion(orn)).reshape(3, 3)
    for leg, want in enumerate(feet(plant.body.geom, q)):
        state = c.getLinkState(r, 3 * leg + 2, computeForwardKinematics=True)
        link = np.array(c.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        world = np.array(state[4]) + link @ np.array([0.0, plant.body.geom.shin_length, 0.0])
        np.testing.assert_allclose(rot.T @ (world - np.array(pos)), want, atol=1e-9)
    plant.close()


@pytest.mark.parametrize("body", ["builtin4", "builtin6_errors", "a1"])
def test_one_pass_over_the_legs_gives_the_per_leg_floats(body: str) -> None:
    """Issue 30: the feet and foot jacobians computed once per tick for every leg
    (``legs_at``) and the pose fitted from them (``pose_from``) are the per-leg
    kinematics' floats bit for bit, over support sets of 1 to all legs (fewer than three:
    the plane through every attached foot) and with a leg removed."""
    from hpct.backends.legged.body import BuiltinBody
    from hpct.backends.legged.body_urdf import UrdfBody

    params = {"builtin4": BuiltinBody(legs=4), "a1": UrdfBody(urdf="a1"),
              "builtin6_errors": BuiltinBody(legs=6, kinematic_errors=[(0.1, -0.05)] * 6)}
    kin, stand, jpl = params[body].stance()
    legs = len(stand) // jpl
    rng = np.random.default_rng(0)
    for trial in range(60):
        if trial == 30:
            present = np.ones(legs, dtype=bool)
            present[1] = False
            kin.set_present(present)
        q = tuple((np.array(stand) + rng.normal(0.0, 0.3, len(stand))).tolist())
        feet_, jac = kin.legs_at(q)
        assert jac is not None
        blocks = np.array(jac).reshape(legs, 3, jpl)
        for leg in range(legs):
            assert tuple(feet_[3 * leg:3 * leg + 3]) == tuple(kin.foot(q, leg))
            assert np.array_equal(blocks[leg], kin.foot_jacobian(q, leg))
        size = int(rng.integers(1, len(kin.legs) + 1))
        kin.set_support(sorted(rng.choice(kin.legs, size, replace=False).tolist()))
        assert kin.pose_from(feet_) == kin.pose(q)


def test_contacts_are_read_once_per_tick() -> None:
    """Issue 30: a sensing tick asks Bullet for the robot's contact points once (the
    feet's loads and the base's contact for the fall check from the same points)."""
    plant = _standing_plant(4)
    plant._want_stepping = True
    calls = []
    contacts = plant._contacts

    def counted(*args: object, **kw: object) -> object:
        calls.append(args)
        return contacts(*args, **kw)

    plant._contacts = counted
    for _ in range(24):
        plant.step()
        plant.after_tick()
    assert len(calls) == 24 and all(len(a) == 1 for a in calls)
    assert plant.contact == [True] * 4 and min(plant.load) > 1.0
    plant.close()



def test_the_base_on_the_ground_is_the_bases_contact_and_no_foots_load() -> None:
    """The robot upside down, its base on the ground and its feet in the air: the contact
    is the base's (for the fall check), not load on a foot (the built-in body's foot rule
    maps the base's index -1 to the last leg)."""
    plant = _standing_plant(4)
    plant._want_stepping = True
    assert plant._link_leg[0] is None
    upside_down = plant.client.getQuaternionFromEuler((math.pi, 0.0, 0.0))
    plant.client.resetBasePositionAndOrientation(plant.robot, (0.0, 0.0, 0.06), upside_down)
    for _ in range(24):
        plant.step()
        plant.read(("body.height",))
        plant.after_tick()
    assert plant._base_contact
    assert max(plant.load) == 0.0
    plant.close()

# --------------------------------------------------------------------------- pattern


@pytest.mark.parametrize("legs", [4, 6, 8, 10, 12])
def test_pattern_is_uniform_orthogonal_and_signed(legs: int) -> None:
    upper, lower = _infos(legs)
    m = legged(upper, lower, {})
    assert m.shape == (6, 3 * legs)
    assert set(np.unique(m)) <= {-1.0, 0.0, 1.0}
    gram = m @ m.T  # every body controller uses its own direction in joint space
    np.testing.assert_allclose(gram, np.diag(np.diag(gram)))
    height, pitch, roll, yaw, surge, sway = m
    assert np.all(height[1::3] == -1) and np.all(height[2::3] == 1)  # thighs down, knees open
    assert np.all(yaw[0::3] == -1) and np.all(sway[2::3] == np.tile([-1, 1], legs // 2))
    assert pitch[1] == 1 and pitch[-2] == -1  # front legs shorten to pitch nose down
    assert roll[1] == -1 and roll[4] == 1 and surge[0] == 1 and surge[3] == -1


def test_pattern_follows_names_not_order() -> None:
    upper, lower = _infos(6)
    base = legged(upper, lower, {})
    rng = np.random.default_rng(0)
    up_order, low_order = rng.permutation(6), rng.permutation(18)
    shuffled = legged([upper[i] for i in up_order], [lower[j] for j in low_order], {})
    np.testing.assert_array_equal(shuffled, base[np.ix_(up_order, low_order)])
    assert generate("legged", upper, lower, {}).shape == (6, 18)
    with pytest.raises(PatternError):
        legged([ControllerInfo("spin", {"body.spin": 1.0})], lower, {})


def test_a_load_row_moves_its_own_leg_as_height_does() -> None:
    """A controller perceiving leg<i>.load_excess drives leg i alone, with the height
    row's entries (positive output lengthens the leg, to take more load)."""
    upper, lower = _infos(6)
    rows = [*upper, ControllerInfo("leg3_load_excess", {"leg3.load_excess": 1.0})]
    m = legged(rows, lower, {})
    np.testing.assert_array_equal(m[:6], legged(upper, lower, {}))
    load, height = m[6], m[0]
    np.testing.assert_array_equal(load[9:12], height[9:12])
    assert not np.delete(load, range(9, 12)).any()


@pytest.mark.parametrize("legs", [4, 6, 8])
def test_pattern_moves_each_perception_its_own_way(legs: int) -> None:
    """d(perception)/d(joints) @ pattern.T at the stance: each body controller's output
    moves its own perception the right way (positive diagonal) and dominates its row."""
    plant = _standing_plant(legs)
    pitch, knee = stance_for_height(plant.body.geom, 0.30)
    for leg in range(legs):
        plant.client.resetJointState(plant.robot, 3 * leg + 1, pitch)
        plant.client.resetJointState(plant.robot, 3 * leg + 2, knee)
    plant._fresh = False
    gain = plant.jacobian(BODY, joint_names(legs)) @ legged(*_infos(legs), {}).T
    plant.close()
    diag = np.diag(gain)
    assert np.all(diag > 0.05), diag
    off = np.abs(gain - np.diag(diag))
    assert np.all(off.max(axis=0) < diag), gain


# --------------------------------------------------------------------------- plant events


def test_remove_leg_detaches_it() -> None:
    plant = _standing_plant(4)
    plant.write(plant.interface.actuators, np.full(12, 5.0))
    plant.disturb(Disturbance("remove_leg", "leg0", np.zeros(0)))
    assert plant._torque_list[:3] == [0.0, 0.0, 0.0] and plant._torque_list[3] == 5.0
    mass = plant.client.getDynamicsInfo(plant.robot, 2)[0]
    assert mass < 1e-3
    for _ in range(240):
        plant.step()
    plant.after_tick()
    assert not plant.client.getContactPoints(plant.robot, -1, 2)  # the shin touches nothing
    assert plant.metrics()["legs_removed"] == 1
    plant.disturb(Disturbance("remove_leg", "leg0", np.zeros(0)))  # again: no-op
    with pytest.raises(PlantError):
        plant.disturb(Disturbance("remove_leg", "leg7", np.zeros(0)))
    plant.close()


def test_velocity_kick_changes_body_velocity() -> None:
    plant = _standing_plant(4)
    plant.disturb(Disturbance("velocity", "body", np.array([1.0, 0.0, 0.0])))
    assert plant.read(("body.vx",))[0] == pytest.approx(1.0, abs=1e-6)
    plant.close()


def test_rough_terrain_is_seeded() -> None:
    params = LeggedParams(terrain={"kind": "rough"}, body={"start_height": 0.30})
    a, b, c = (LeggedPlant(params, 1 / 240) for _ in range(3))
    a.reset(1)
    b.reset(1)
    c.reset(2)
    assert np.array_equal(a.terrain.heights, b.terrain.heights)
    assert not np.array_equal(a.terrain.heights, c.terrain.heights)
    assert np.abs(a.terrain.heights).max() <= 0.04
    # the sensed height uses the ground right under the body
    x, y, z = a.read(("body.x", "body.y", "body.z"))
    ground = a.terrain.height_at(x, y, z - 0.05)  # cast from just under the body
    assert abs(ground) <= 0.04
    assert a.read(("body.height",))[0] == pytest.approx(z - ground)
    for p in (a, b, c):
        p.close()


# --------------------------------------------------------------------------- acceptance


@pytest.mark.slow
def test_quadruped_rises_and_holds() -> None:
    """1: up from 0.18 m within 2 s, then height RMS <= 5 mm, pitch and roll within 1 deg."""
    m = _run("quadruped.yaml")
    assert not _failed(m), _failed(m)
    assert m["controllers"]["height"]["settling_time"] < 2.0
    assert m["plant"]["height_rms_error"] <= 0.005
    after_rise = {e["metric"]: e["value"] for e in m["expectations"] if "over [2.0" in e["claim"]}
    assert after_rise["controllers.pitch.max_abs_error"] <= DEG
    assert after_rise["controllers.roll.max_abs_error"] <= DEG


@pytest.mark.slow
@pytest.mark.parametrize("legs", [6, 8, 10, 12])
def test_more_legs_same_claims(legs: int) -> None:
    """4: the quadruped config with legs=6, 8, 10 (and 12) meets the same claims."""
    m = _run("quadruped.yaml", [f"plant.params.body.legs={legs}", "timing.duration=5.0"])
    assert not _failed(m), _failed(m)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_rough_ground(seed: int) -> None:
    """2: +-4 cm rough ground (three terrains): tilt relative to the feet within 3 deg,
    no fall."""
    m = _run("quadruped_rough.yaml", seed=seed)
    assert not _failed(m), _failed(m)
    assert m["plant"]["max_rel_tilt_deg"] <= 3.0


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_random_kicks(seed: int) -> None:
    """3: 1 m/s kicks every 3 s for 30 s (two kick sequences): no fall."""
    m = _run("quadruped_push.yaml", seed=seed)
    assert not _failed(m), _failed(m)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["quadruped_leg_loss.yaml", "hexapod_leg_loss.yaml"])
def test_leg_loss(name: str) -> None:
    """5: after remove_leg, no fall and height within 3 cm of target for 20 s."""
    m = _run(name)
    assert not _failed(m), _failed(m)
    assert m["plant"]["legs_removed"] == 1 and m["sim_time"] >= 23.0 - 1e-9


@pytest.mark.slow
def test_noisy_linkage_stands_in_18_of_20_seeds() -> None:
    """6: three random linkage entries (a new draw per seed): it stands in >= 18 of 20."""
    stood = [not _failed(_run("quadruped_noisy_linkage.yaml", seed=s)) for s in range(20)]
    assert sum(stood) >= 18, [s for s, ok in enumerate(stood) if not ok]


@pytest.mark.slow
def test_hexapod_and_octopod_configs() -> None:
    for name in ("hexapod.yaml", "octopod.yaml"):
        m = _run(name)
        assert not _failed(m), (name, _failed(m))


def test_configs_exist() -> None:
    for name in ("quadruped", "quadruped_rough", "quadruped_push", "hexapod", "octopod",
                 "hexapod_leg_loss", "quadruped_leg_loss", "quadruped_noisy_linkage"):
        path: Path = CONFIGS / f"{name}.yaml"
        assert path.exists()
        # each states claims, written out or inherited from the config it extends
        assert load_config(path)[0].expect, name


@pytest.mark.slow
def test_stairs_terrain_is_ready() -> None:
    """The stair field for the walking issue: it builds, the robot stands in front of it,
    and the sensed height counts from the tread below the body."""
    m = _run("quadruped.yaml", ["plant.params.terrain={kind: stairs}", "timing.duration=3.0"])
    assert not _failed(m), _failed(m)
    plant = LeggedPlant(LeggedParams(
        terrain={"kind": "stairs", "start": 0.8, "riser": 0.04, "tread": 0.3},
        body={"start_height": 0.30}), 1 / 240)
    plant.reset(0)
    plant.disturb(Disturbance("displace", "body", np.array([1.25, 0.0, 0.2])))
    x, z = plant.read(("body.x", "body.z"))
    assert x == pytest.approx(1.25)
    assert plant.read(("body.height",))[0] == pytest.approx(z - 2 * 0.04)  # second tread
    plant.close()


def test_stairs_up_and_down_surfaces() -> None:
    """The stair surface (what body.height and the spawn use) matches the built boxes: up,
    five 4 cm risers from x 0.8 m every 0.3 m to a landing of stairs_landing; down, from a
    landing at 0.2 m behind the start to the ground."""
    from hpct.backends.legged.terrain import Stairs

    up = Stairs(start=0.8, riser=0.04, tread=0.3, count=5, width=2.0, landing=1.0)
    assert [up.height(x, 0.0) for x in (0.0, 0.79, 0.81, 1.15, 2.05, 2.99, 3.01)] \
        == pytest.approx([0.0, 0.0, 0.04, 0.08, 0.2, 0.2, 0.0])
    assert up.height(1.0, 1.5) == 0.0  # beside the flight
    down = Stairs(start=0.8, riser=0.04, tread=0.3, count=5, width=2.0, direction="down")
    assert [down.height(x, 0.0) for x in (-1.0, 0.0, 0.79, 0.81, 1.15, 1.75, 2.05)] \
        == pytest.approx([0.2, 0.2, 0.2, 0.16, 0.12, 0.04, 0.0])
    plant = LeggedPlant(LeggedParams(terrain={"kind": "stairs", "direction": "down"},
                                     body={"start_height": 0.30}), 1 / 240)
    plant.reset(0)
    try:  # it stands on the landing; the ray from above meets the box where the sum says
        for x in (0.0, 0.95, 1.55, 2.3):
            hit = plant.client.rayTest((x, 0.5, 1.0), (x, 0.5, -1.0))[0]
            assert hit[3][2] == pytest.approx(down.height(x, 0.5), abs=1e-6)
        assert plant.read(("body.z",))[0] > 0.2
    finally:
        plant.close()


def test_slope_up_and_down_surfaces() -> None:
    """The slope's surface (what body.height and the spawn use) matches the built boxes:
    up 15 deg from x -1 m over 2 m to a 2 m landing, the robot's start on the slope; down
    10 deg from a landing (from 3 m behind the start) at 0.8 m over 3 m to the ground."""
    from hpct.backends.legged.terrain import Slope

    up = {"kind": "slope", "angle_deg": 15.0, "run_in": -1.0, "length": 2.0}
    down = {"kind": "slope", "angle_deg": -10.0}
    t15, t10 = math.tan(15 * DEG), math.tan(10 * DEG)
    for terrain, xs, want in (
            (up, (-1.5, -0.5, 0.0, 0.99, 1.01, 2.9, 3.1),
             (0.0, 0.5 * t15, t15, 1.99 * t15, 2 * t15, 2 * t15, 0.0)),
            (down, (-3.1, -2.9, 0.0, 0.79, 2.3, 3.79, 3.81),
             (0.0, 3 * t10, 3 * t10, 3 * t10, 1.5 * t10, 0.01 * t10, 0.0))):
        slope = Slope.model_validate(terrain)
        assert [slope.height(x, 0.5) for x in xs] == pytest.approx(want)
        assert slope.height(0.0, 1.5) == 0.0  # beside it
        plant = LeggedPlant(LeggedParams(terrain=terrain, body={"start_height": 0.30}),
                            1 / 240)
        plant.reset(0)
        try:  # the ray from above meets the boxes where the sum says
            for x in xs:
                hit = plant.client.rayTest((x, 0.5, 2.0), (x, 0.5, -1.0))[0]
                assert hit[3][2] == pytest.approx(slope.height(x, 0.5), abs=1e-6)
            z, height = plant.read(("body.z", "body.height"))
            assert height == pytest.approx(z - slope.height(0.0, 0.0))
        finally:
            plant.close()


SLOPE_15 = "plant.params.terrain={kind: slope, angle_deg: %s, run_in: -1.0}"


@pytest.mark.parametrize(("config", "angle", "start_yaw"), [
    ("quadruped.yaml", 15, 0.0), ("hexapod.yaml", 15, 0.0), ("quadruped.yaml", -15, 0.0),
    ("quadruped.yaml", 15, math.pi / 2)])
def test_stands_on_a_15_degree_slope(config: str, angle: int, start_yaw: float) -> None:
    """Issue 26, acceptance 5: the standing configs on a 15 deg slope (facing up, down,
    across it) hold their height to 5 mm RMS and slide less than 5 cm in 20 s. The body
    stands tilted with the slope (level relative to its feet)."""
    m = _run(config, [SLOPE_15 % angle, "timing.duration=22.0",
                      f"plant.params.world.start_yaw={start_yaw}"])
    assert not _failed(m), _failed(m)
    p = m["plant"]
    assert not p["fell"] and p["max_world_tilt_deg"] == pytest.approx(15.0, abs=0.5)
    assert p["height_rms_error"] <= 0.005
    assert p["distance"] / math.cos(15 * DEG) < 0.05  # along the slope, from 2 s to 22 s


# ----------------------------------------------------------------------------- issue 18

TWIST = "disturbances=[{kind: velocity, target: body.angular, at: 3.0, value: [0.0, 0.0, 3.0]}]"


def test_kinematic_errors_scale_the_model_not_the_robot() -> None:
    from hpct.backends.legged.body import BuiltinBody
    from hpct.backends.legged.pose import Kinematics

    errors = ((0.1, -0.2), (0.0, 0.0), (-0.1, 0.05), (0.2, 0.2))
    geom = BuiltinBody(kinematic_errors=errors).geometry
    assert geom == BuiltinBody().geometry  # the links built are the real ones
    nominal = np.zeros((4, 2))
    kin, exact = Kinematics(geom, nominal, errors), Kinematics(geom, nominal)
    q = [0.1, -0.3, -1.2] * 4
    for leg, (e1, e2) in enumerate(errors):
        wrong = BuiltinBody(thigh_length=0.16 * (1 + e1), shin_length=0.26 * (1 + e2))
        want = feet(wrong.geometry, np.array([q[:3]] * 4))[leg]
        assert kin.foot(q, leg) == pytest.approx(tuple(want), abs=1e-12)
    assert kin.foot(q, 1) == exact.foot(q, 1)
    assert kin.pose(q) != exact.pose(q)
    with pytest.raises(ValidationError, match="one \\(thigh, shin\\) pair per leg"):
        BuiltinBody(kinematic_errors=((0.1, 0.1),))
    with pytest.raises(ValidationError, match="above -1"):
        BuiltinBody(kinematic_errors=((-1.0, 0.0),) * 4)


def test_zero_kinematic_errors_change_nothing() -> None:
    import hpct

    short = ["timing.duration=1.0"]
    a = hpct.load(CONFIGS / "quadruped.yaml", overrides=short).run()
    b = hpct.load(CONFIGS / "quadruped.yaml", overrides=[
        *short, "plant.params.body.kinematic_errors=[[0, 0], [0, 0], [0, 0], [0, 0]]"]).run()
    assert np.array_equal(a.rollout.perception, b.rollout.perception)


@pytest.mark.slow
def test_compare_legged_rows_come_from_runs(record_property) -> None:
    """`hpct compare legged --quick`: every number is the run's; with every link 10 %
    longer in the model the IK stance is 25 mm low and HPCT's is not; with mixed errors
    both tilt about 5 deg (both perceive or place the body through the same model)."""
    import json

    from typer.testing import CliRunner

    from hpct.baselines import legged as baseline
    from hpct.baselines import markdown_table
    from hpct.cli import app

    cli = CliRunner().invoke(app, ["compare", "legged", "--quick", "--json"])
    assert cli.exit_code == 0, cli.stdout
    rows = {(r["model"], r["controller"]): r for r in json.loads(cli.stdout)}
    print("\n" + markdown_table(list(rows.values())))
    record_property("table", list(rows.values()))
    assert set(rows) == {(m, c) for m in ("exact", "longer 10%", "mixed 10%")
                         for c in ("HPCT rates", "IK angles")}
    again = baseline.run("IK angles", baseline.Case("longer", 0.1))
    assert again == rows[("longer 10%", "IK angles")]
    assert not any(r["fell"] for r in rows.values())
    ik, hpct_ = rows[("longer 10%", "IK angles")], rows[("longer 10%", "HPCT rates")]
    assert ik["height rms mm"] > 20.0 and hpct_["height rms mm"] < 0.01
    for name in ("HPCT rates", "IK angles"):
        assert rows[("mixed 10%", name)]["world tilt deg"] > 4.0
        assert rows[("exact", name)]["world tilt deg"] < 0.5


def test_ik_references_of_the_exact_model_are_the_config_s() -> None:
    import hpct
    from hpct.baselines import legged as baseline

    refs = baseline.ik_references(baseline.Case("longer", 0.0))
    shipped = hpct.load(CONFIGS / "quadruped_ik.yaml").model.references
    for name, value in refs.items():
        assert shipped[name] == pytest.approx(value, abs=1e-12), name


@pytest.mark.slow
def test_repeated_row_against_the_shipped_linkage() -> None:
    """quadruped.yaml under quadruped_repeated_row's twist turns back; the repeated row
    leaves the twist and turns it into roll (15 roll + 8 yaw = 0)."""
    shipped = _run("quadruped.yaml", [TWIST])["controllers"]
    repeated = _run("quadruped_repeated_row.yaml")["controllers"]
    assert shipped["yaw"]["final_error"] < 1e-4 and shipped["roll"]["final_error"] < 1e-5
    ratio = repeated["roll"]["final_error"] / repeated["yaw"]["final_error"]
    assert ratio == pytest.approx(8.0 / 15.0, rel=0.05)


@pytest.mark.slow
def test_legs_sweep_holds_the_claims_on_4_to_12_legs(tmp_path: Path) -> None:
    from hpct.sweep.executors import LocalExecutor
    from hpct.sweep.plan import build
    from hpct.sweep.runner import run_sweep
    from hpct.sweep.store import Store

    store = tmp_path / "legs.sqlite"
    report = run_sweep(build(sweep_file=ROOT / "sweeps" / "legs.yaml"), store, LocalExecutor(2))
    with Store(store, create=False) as st:
        rows = {r.point["plant.params.body.legs"]: r.metrics for r in st.runs()}
    assert report.ok == 5 and sorted(rows) == [4, 6, 8, 10, 12]
    for legs, m in rows.items():
        failed = [e["claim"] for e in m["expectations"] if not e["passed"]]
        assert m["passed"], (legs, failed)
