"""pybullet:urdf (issue 15): robots from URDF files, the generated ``kinematic`` linkage,
and validation that reads the XML without the engine."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from hpct.backends.legged.body import BuiltinBody, joint_names
from hpct.backends.legged.body_urdf import UrdfBody
from hpct.backends.legged.interface import describe as legged_describe
from hpct.backends.legged.params import LeggedParams, UrdfParams
from hpct.backends.legged.procedural import robot_urdf
from hpct.backends.legged.urdf_model import SHIPPED, data_dir, resolve
from hpct.cli import app
from hpct.control.kinematic_pattern import kinematic
from hpct.control.legged_pattern import ROWS, legged
from hpct.control.patterns import ControllerInfo
from tests.conftest import console_script

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = ROOT / "configs"
MODELS = ("a1", "laikago", "aliengo", "mini_cheetah")
LOCATED = re.compile(r"^[^:\n]+:\d+:\d+: ")

needs_data = pytest.mark.skipif(data_dir() is None, reason="pybullet_data not installed")


def _body_rows() -> list[ControllerInfo]:
    return [ControllerInfo(r, {f"body.{r}": 1.0}) for r in ROWS]


def _joint_rows(names: tuple[str, ...]) -> list[ControllerInfo]:
    return [ControllerInfo(n.replace(".", "_"), {f"{n}.rate": 1.0}) for n in names]


@pytest.mark.parametrize("legs", [4, 6, 8])
def test_generated_linkage_is_the_hand_written_one(legs: int) -> None:
    """On the built-in robot the pattern computed from its kinematics at the standing pose
    equals the paper's hand-written `legged` pattern, entry for entry: with knees (the
    default rows coordinated: height and pitch) and without (no row coordinated)."""
    iface = legged_describe(LeggedParams(body={"legs": legs}))
    up, lo = _body_rows(), _joint_rows(joint_names(legs))
    assert np.array_equal(kinematic(up, lo, {}, iface), legged(up, lo, {"knees": True}))
    assert np.array_equal(kinematic(up, lo, {"coordinated": []}, iface),
                          legged(up, lo, {"knees": False}))
    # the pattern follows the controllers' order, not the plant's
    assert np.array_equal(kinematic(up[::-1], lo[::-1], {}, iface),
                          legged(up[::-1], lo[::-1], {"knees": True}))


def test_rates_are_the_inverse_kinematics() -> None:
    """With every row coordinated and `values: rates`, the pattern's row k moves body
    degree of freedom k at unit rate and leaves the other five still."""
    iface = legged_describe(LeggedParams())
    up, lo = _body_rows(), _joint_rows(joint_names(4))
    rates = kinematic(up, lo, {"coordinated": list(ROWS), "values": "rates",
                               "threshold": 0.0}, iface)
    kin, q0, _ = iface.stance()  # type: ignore[misc]
    h = 1e-6
    for k in range(6):
        plus = np.asarray(kin.pose((np.asarray(q0) + h * rates[k]).tolist()))
        minus = np.asarray(kin.pose((np.asarray(q0) - h * rates[k]).tolist()))
        assert np.allclose((plus - minus) / (2 * h), np.eye(6)[k], atol=1e-5)


def test_chains_read_from_a_urdf_match_the_built_in_kinematics(tmp_path: Path) -> None:
    """The built-in robot's own URDF, loaded as a user's robot, has the built-in robot's
    feet and body pose (the chain kinematics read from the XML are the analytic ones)."""
    p = LeggedParams()
    path = tmp_path / "mine.urdf"
    path.write_text(robot_urdf(BuiltinBody().geometry))
    mine = UrdfBody(urdf=str(path), roles=("yaw", "pitch", "knee"),
                    stand=tuple(legged_describe(p).stance()[1][:3]))  # type: ignore[misc]
    kin, q0, jpl = mine.stance()
    builtin, bq0, _ = legged_describe(p).stance()  # type: ignore[misc]
    assert jpl == 3 and np.allclose(q0, bq0)
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = (np.asarray(q0) + rng.uniform(-0.2, 0.2, len(q0))).tolist()
        for leg in range(4):
            assert np.allclose(kin.foot(q, leg), builtin.foot(q, leg), atol=1e-12)
            assert np.allclose(kin.foot_jacobian(q, leg), builtin.foot_jacobian(q, leg),
                               atol=1e-12)
        assert np.allclose(kin.pose(q), builtin.pose(q), atol=1e-12)


@needs_data
@pytest.mark.parametrize("model", MODELS)
def test_kinematics_match_bullet(model: str) -> None:
    """Each shipped model's feet from the XML chains are where Bullet puts the foot links
    (in the body frame, at the rest pose and at a random pose)."""
    from hpct.backends.legged.plant import UrdfPlant

    plant = UrdfPlant(UrdfParams(body={"urdf": model}), 1 / 240)
    plant.reset(0)
    c, r = plant.client, plant.robot
    rng = np.random.default_rng(1)
    q = (np.asarray(plant.body.rest) + rng.uniform(-0.1, 0.1, plant.n_joints)).tolist()
    for j, angle in zip(plant.jids, q, strict=True):
        c.resetJointState(r, j, angle, 0.0)
    pos, orn = c.getBasePositionAndOrientation(r)
    # the base link frame (Bullet reports the inertial frame)
    inertial = c.getDynamicsInfo(r, -1)[3:5]
    inv_pos, inv_orn = c.invertTransform(*inertial)
    link_pos, link_orn = c.multiplyTransforms(pos, orn, inv_pos, inv_orn)
    world = np.array(c.getMatrixFromQuaternion(link_orn)).reshape(3, 3)
    from hpct.backends.legged.urdf_model import rpy_matrix

    urdf_body = plant.params.body
    assert isinstance(urdf_body, UrdfBody)
    body = world @ rpy_matrix(urdf_body.rotation()).T
    for link, leg in plant.body._foot_links.items():  # type: ignore[attr-defined]
        foot = np.array(c.getLinkState(r, link, computeForwardKinematics=1)[4])
        # the foot link's frame origin (getLinkState [4] is its world frame position)
        assert np.allclose(body.T @ (foot - link_pos), plant.kin.foot(q, leg), atol=1e-6)
    plant.close()


@needs_data
def test_shipped_models_are_found_and_numbered() -> None:
    for model in MODELS:
        p = UrdfBody(urdf=model)
        assert p.urdf == resolve(model) and p.urdf.endswith(SHIPPED[model])
        robot = p.robot()
        assert p.n_legs() == len(robot.legs) == 4
        kin, q0, _ = p.stance()
        feet = np.array([kin.foot(q0, leg) for leg in range(4)])
        # front pair first, left before right; feet below the body
        assert feet[0, 0] > 0 > feet[2, 0] and feet[0, 1] > 0 > feet[1, 1]
        assert (feet[:, 2] < -0.2).all()


def _config(tmp_path: Path, urdf: str, extra: str = "") -> Path:
    text = (CONFIGS / "a1.yaml").read_text().replace(
        "    body: {urdf: a1}\n", f"    body:\n      urdf: {urdf}\n{extra}")
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    return path


def _users_robot(folder: Path) -> Path:
    """A config beside its own URDF (the built-in robot's, written out), in ``folder``."""
    folder.mkdir()
    (folder / "mine.urdf").write_text(robot_urdf(BuiltinBody().geometry))
    cfg = _config(folder, "mine.urdf", "      roles: [yaw, pitch, knee]\n"
                  "      stand: [0.0, -0.125, -1.446]\n      rest: [0.0, 0.125, -1.696]\n")
    text = cfg.read_text().replace('"leg*.abduct.rate"', '"leg*.yaw.rate"').replace(
        '"leg*.hip.rate"', '"leg*.pitch.rate"').replace("height: 0.27", "height: 0.30")
    cfg.write_text(text)
    return cfg


def _broken(tmp_path: Path, kind: str) -> Path:
    if kind == "missing":
        return _config(tmp_path, "nothere.urdf")
    if kind == "bad xml":
        (tmp_path / "bad.urdf").write_text('<robot name="x"><link name="a">\n<joint>\n'
                                            "</robot>\n")
        return _config(tmp_path, "bad.urdf")
    if kind == "unknown joint":
        return _config(tmp_path, "a1", "      joint_roles: {FL_hip_jiont: abduct}\n")
    text = Path(resolve("a1")).read_text()
    for joint in ("FL_upper_joint", "FL_lower_joint"):
        text = text.replace(f'<joint name="{joint}" type="revolute">',
                            f'<joint name="{joint}" type="fixed">')
    (tmp_path / "short.urdf").write_text(text)
    (tmp_path / "meshes").symlink_to(Path(resolve("a1")).parent / "meshes")  # as Bullet needs
    return _config(tmp_path, "short.urdf")


@needs_data
@pytest.mark.parametrize("kind", ["missing", "bad xml", "unknown joint", "short leg"])
def test_each_urdf_mistake_is_one_located_error(tmp_path: Path, kind: str) -> None:
    path = _broken(tmp_path, kind)
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and LOCATED.match(lines[0]), result.output
    line, col = (int(x) for x in lines[0].split(":")[1:3])
    text = path.read_text().splitlines()[line - 1]
    want = {"unknown joint": "joint_roles"}.get(kind, "urdf")
    assert text[col - 1:].startswith(want), (lines[0], text)
    expected = {"missing": "not found", "bad xml": "not valid XML (mismatched tag: line 3",
                "unknown joint": "did you mean 'FL_hip_joint'",
                "short leg": "has 1 movable joint (FL_hip_joint); a leg needs at least two"}
    assert expected[kind] in lines[0]


@needs_data
def test_validate_is_engine_free_and_quick(tmp_path: Path) -> None:
    """Validating the URDF configs (and a user's URDF config in another folder) imports
    no physics engine (nor pybullet_data) and takes under 0.2 s per file."""
    cfg = _users_robot(tmp_path / "elsewhere")
    files = [str(CONFIGS / f"{m}.yaml") for m in MODELS] + [str(cfg)]
    script = (
        "import json, sys, time\n"
        "from hpct.config.loader import load_config\n"
        "times = []\n"
        "for f in sys.argv[1:]:\n"
        "    t = time.perf_counter(); load_config(f); times.append(time.perf_counter() - t)\n"
        "engines = sorted(m for m in sys.modules\n"
        "                 if m.split('.')[0] in ('pymunk', 'pybullet', 'pybullet_data',\n"
        "                                        'gymnasium', 'Box2D', 'mujoco', 'pygame'))\n"
        "print(json.dumps({'times': times, 'engines': engines}))\n"
    )
    proc = subprocess.run([sys.executable, "-c", script, *files], capture_output=True,
                          text=True, timeout=60, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    report = json.loads(proc.stdout.strip().splitlines()[-1])
    assert report["engines"] == []
    # the first file pays for importing hpct's own modules; each one after it for itself
    assert max(report["times"][1:]) < 0.2, report["times"]


@needs_data
def test_a_users_urdf_runs_from_any_directory(tmp_path: Path) -> None:
    """A config beside its own URDF runs from another working directory (the path is
    relative to the config): the built-in robot's URDF, loaded as a user's robot."""
    cfg = _users_robot(tmp_path / "robot")
    text = cfg.read_text().replace("timing: {duration: 8.0}", "timing: {duration: 0.5}")
    text = text.split("expect:")[0] + "expect:\n  - {metric: status, eq: ok}\n"
    cfg.write_text(text)
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    proc = subprocess.run([*console_script(), "run", str(cfg), "--json"],
                          capture_output=True, text=True, timeout=120, cwd=elsewhere)
    assert proc.returncode == 0, proc.stderr[-2000:]
    metrics = json.loads(proc.stdout)
    assert metrics["status"] == "ok" and not metrics["plant"]["fell"]
    assert math.isfinite(metrics["plant"]["final_height"])


def test_geometry_of_the_built_in_robot_is_refused(tmp_path: Path) -> None:
    """A URDF body has no built-in dimensions: one located line says the URDF gives them."""
    path = _config(tmp_path, "a1", "      thigh_length: 0.3\n")
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and LOCATED.match(lines[0]), result.output
    assert lines[0].endswith("plant.params.body.thigh_length: a URDF body has no parameter "
                             "'thigh_length' (the URDF gives its geometry)"), lines[0]
    # a dump of validated parameters validates again (sweeps and reports do that)
    p = UrdfParams()
    assert UrdfParams.model_validate(p.model_dump()) == p

