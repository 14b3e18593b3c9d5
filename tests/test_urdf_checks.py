"""A URDF's sizes, numbers, names and mesh files are checked when the file is read
(issue 29, items 3, 9 and 11): each problem is one located line naming the URDF file and
the element's line, exit 2, at ``hpct validate`` time; a file Bullet still cannot load at
run start is one located line too, never a ``pybullet.error`` traceback."""

from __future__ import annotations

import re
import shutil
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hpct.backends.legged.urdf_model import UrdfError, data_dir, load, resolve
from hpct.cli import app

ROOT = Path(__file__).resolve().parents[1]
LOCATED = re.compile(r"^[^:\n]+:\d+:\d+: plant\.params\.body\.(urdf|feet): URDF file ")

pytestmark = pytest.mark.skipif(data_dir() is None, reason="pybullet_data not installed")


def _a1(folder: Path, text: str | None = None, meshes: bool = True) -> Path:
    """a1.urdf (or ``text``) copied into ``folder``, its meshes beside it if asked."""
    folder.mkdir(parents=True, exist_ok=True)
    source = Path(resolve("a1"))
    path = folder / "a1.urdf"
    path.write_text(source.read_text() if text is None else text)
    if meshes:
        (folder / "meshes").symlink_to(source.parent / "meshes")
    return path


def _config(folder: Path, urdf: str, extra: str = "") -> Path:
    text = (ROOT / "configs" / "a1.yaml").read_text().replace(
        "    body: {urdf: a1}\n", f"    body:\n      urdf: {urdf}\n{extra}")
    path = folder / "robot.yaml"
    path.write_text(text)
    return path


def _refused(config: Path, *, command: str = "validate", extra: tuple[str, ...] = ()
             ) -> str:
    """The one located line ``hpct COMMAND`` prints for ``config`` (exit 2)."""
    result = CliRunner().invoke(app, [command, str(config), *extra])
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert result.exit_code == 2, result.output
    assert len(lines) == 1 and LOCATED.match(lines[0]), result.output
    assert "Traceback" not in result.output
    return lines[0]


def _line_of(path: Path, needle: str, nth: int = 0) -> int:
    found = [k + 1 for k, ln in enumerate(path.read_text().splitlines()) if needle in ln]
    return found[nth]


# ---------------------------------------------------------------- item 9: the numbers

A1 = Path(resolve("a1")).read_text() if data_dir() else ""
EDITS = {  # case -> (what is changed, into what, the text the one line must hold)
    "every mass zero": (re.compile(r'mass value="[^"]*"'), 'mass value="0"',
                        "base link 'trunk' has mass 0"),
    "base mass zero": ('<mass value="4.713"/>', '<mass value="0"/>',
                       "base link 'trunk' has mass 0"),
    "nan mass": ('<mass value="0.696"/>', '<mass value="nan"/>',
                 "mass value='nan' is not a finite number"),
    "negative mass": ('<mass value="1.013"/>', '<mass value="-1.013"/>',
                      "mass -1.013 is negative"),
    "nan effort": ('effort="20"', 'effort="NaN"', "effort='NaN' is not a finite number"),
    "negative effort": ('effort="55"', 'effort="-55"', "limit effort=-55; a driven joint"),
    "zero effort": ('effort="55"', 'effort="0"', "limit effort=0; a driven joint"),
    "infinite limit": ('upper="0.802851455917"', 'upper="inf"',
                       "upper='inf' is not a finite number"),
    "lower above upper": ('lower="-0.802851455917"', 'lower="0.9"',
                          "limit lower=0.9 is above upper=0.802851"),
    "negative velocity": ('velocity="52.4"', 'velocity="-1"',
                          "limit velocity=-1 is negative"),
    "negative inertia": ('ixx="0.01683993"', 'ixx="-0.01683993"',
                         "inertia ixx=-0.0168399 is negative"),
    "nan inertia": ('iyz="2.5134e-05"', 'iyz="nan"', "inertia iyz='nan' is not a finite"),
    "negative box": ('<box size="0.267 0.194 0.114"/>', '<box size="0.267 -0.194 0.114"/>',
                     "box size='0.267 -0.194 0.114' is not 3 finite numbers, none neg"),
    "nan sphere": ('<sphere radius="0.02"/>', '<sphere radius="nan"/>',
                   "sphere radius='nan' is not 1 finite number"),
    "nan visual origin": ('<origin rpy="0 0 0" xyz="0 0 0"/>',
                          '<origin rpy="0 0 0" xyz="0 nan 0"/>',
                          "origin xyz='0 nan 0' is not 3 finite numbers"),
    "link named twice": ('<link name="FR_hip">', '<link name="FL_hip">',
                         "link 'FL_hip' is named twice"),
    "joint named twice": ('<joint name="FR_hip_joint" type="revolute">',
                          '<joint name="FL_hip_joint" type="revolute">',
                          "joint 'FL_hip_joint' is named twice"),
    "a link with two parents": ('<child link="FR_hip"/>', '<child link="FL_hip"/>',
                                "link 'FL_hip' is the child of joint 'FL_hip_joint' and "
                                "of joint 'FR_hip_joint'"),
}


def _edit(text: str, old: str | re.Pattern[str], new: str) -> str:
    if isinstance(old, re.Pattern):
        return old.sub(new, text)
    assert old in text, old
    return text.replace(old, new, 1)


@pytest.mark.parametrize("case", sorted(EDITS))
def test_each_bad_number_or_name_is_one_line_at_its_element(tmp_path: Path,
                                                            case: str) -> None:
    """Masses, inertias, efforts, limits, velocities, sizes and origins finite and in
    their physical range, link and joint names unique: refused by ``hpct validate`` in
    one line naming the URDF file, the element's line and the element."""
    old, new, message = EDITS[case]
    urdf = _a1(tmp_path, _edit(A1, old, new))
    line = _refused(_config(tmp_path, "a1.urdf"))
    assert message in line, line
    anchor = new if not isinstance(old, re.Pattern) else "<mass"
    if case == "every mass zero" or case == "base mass zero":
        anchor = '<mass value="0"/>'
    if case == "a link with two parents":
        anchor = '<joint name="FL_hip_joint"'
    nth = 1 if case.endswith("named twice") else 0
    assert f"URDF file {urdf}:{_line_of(urdf, anchor, nth)}: " in line, line


def test_a_foot_named_twice_is_refused(tmp_path: Path) -> None:
    line = _refused(_config(tmp_path, "a1", "      feet: [FL_toe, FR_toe, FL_toe, RR_toe]\n"))
    assert "foot link 'FL_toe' is named twice" in line, line


def test_the_shipped_models_pass_every_check() -> None:
    for model in ("a1", "laikago", "aliengo", "mini_cheetah"):
        assert len(load(resolve(model)).legs) == 4


# ------------------------------------------------------- item 3: sizes, linear reading

def _spider(legs: int, joints: int = 2, spine: bool = False) -> str:
    """A robot of ``legs`` legs of ``joints`` revolute joints; with ``spine`` leg i hangs
    from the i-th link of a chain of fixed joints from the base (a deep tree)."""
    parts = ['<robot name="spider">', '<link name="base"><inertial><mass value="1"/>'
             '</inertial></link>']
    for i in range(legs):
        parent = "base"
        if spine:
            parts.append(f'<link name="s{i}"/>')
            parts.append(f'<joint name="s{i}" type="fixed"><parent link='
                         f'"{f"s{i - 1}" if i else "base"}"/><child link="s{i}"/></joint>')
            parent = f"s{i}"
        for k in range(joints):
            parts.append(f'<link name="l{i}_{k}"/>')
            parts.append(f'<joint name="j{i}_{k}" type="revolute"><parent link="{parent}"/>'
                         f'<child link="l{i}_{k}"/><axis xyz="0 1 0"/></joint>')
            parent = f"l{i}_{k}"
    return "\n".join([*parts, "</robot>"])


@pytest.mark.parametrize(("legs", "spine", "message"), [
    (13, False, "13 legs found, at most 12 are used"),
    (600, False, "600 legs found, at most 12 are used"),
    (1000, True, "1000 legs found, at most 12 are used"),
    (20_000, False, "more than 20,000 XML elements"),
])
def test_a_urdf_with_too_many_legs_is_refused_fast(tmp_path: Path, legs: int, spine: bool,
                                                   message: str) -> None:
    """The leg count and the file's size are checked before anything else, and the walk
    over the links is linear: thousands of legs are refused in well under a second of
    work (20,000 legs had not validated after 300 s)."""
    (tmp_path / "spider.urdf").write_text(_spider(legs, spine=spine))
    started = time.perf_counter()
    with pytest.raises(UrdfError, match=message):
        load(str(tmp_path / "spider.urdf"))
    assert time.perf_counter() - started < 3.0
    line = _refused(_config(tmp_path, "spider.urdf"))
    assert message in line and "spider.urdf" in line, line


def test_a_huge_file_is_refused_before_it_is_read(tmp_path: Path) -> None:
    path = tmp_path / "huge.urdf"
    with path.open("w") as fh:
        fh.write('<robot name="x"><!--')
        fh.write("x" * (17 * 2**20))
        fh.write("--></robot>")
    line = _refused(_config(tmp_path, "huge.urdf"))
    assert "bytes; at most 16,777,216 are read" in line, line


# ------------------------------------------------------------ item 11: mesh files

def test_a_copied_urdf_without_its_meshes_is_refused(tmp_path: Path) -> None:
    """docs/urdf.md's own-robot steps with a1.urdf copied but not its meshes/ folder."""
    urdf = _a1(tmp_path, meshes=False)
    line = _refused(_config(tmp_path, "a1.urdf"))
    assert "mesh file 'meshes/trunk.obj' not found" in line, line
    assert f"URDF file {urdf}:{_line_of(urdf, 'meshes/trunk.obj')}: link 'trunk'" in line


@pytest.mark.parametrize(("name", "found"), [
    ("package://a1pkg/meshes/{}", True),  # ROS style: the package's folder is above
    ("../meshes/{}", True),
    ("meshes/{}", True),  # also where Bullet looks: a folder above the URDF's
    ("package://other/meshes/{}", False),
    ("../../nowhere/{}", False),
    ("meshes/{}.png", False),  # not a mesh type Bullet reads
])
def test_mesh_paths_are_resolved_as_bullet_resolves_them(tmp_path: Path, name: str,
                                                         found: bool) -> None:
    """A ROS-style package (meshes in ``a1pkg/meshes``, the URDF in ``a1pkg/urdf``):
    what validate accepts Bullet loads, and what it refuses Bullet cannot load."""
    import pybullet

    shutil.copytree(Path(resolve("a1")).parent / "meshes", tmp_path / "a1pkg" / "meshes")
    text = re.sub(r'filename="meshes/([^"]*)"',
                  lambda m: f'filename="{name.format(m.group(1))}"', A1)
    urdf = _a1(tmp_path / "a1pkg" / "urdf", text, meshes=False)
    if found:
        load(str(urdf))
    else:
        with pytest.raises(UrdfError, match="mesh "):
            load(str(urdf))
    client = pybullet.connect(pybullet.DIRECT)
    try:
        if found:
            pybullet.loadURDF(str(urdf), physicsClientId=client)
        elif not name.endswith(".png"):  # Bullet only warns of an unknown suffix
            with pytest.raises(pybullet.error):
                pybullet.loadURDF(str(urdf), physicsClientId=client)
    finally:
        pybullet.disconnect(client)


def test_a_urdf_bullet_cannot_load_at_run_start_is_one_line(tmp_path: Path) -> None:
    """Meshes removed after the file was checked (a long-lived process that read it
    before): the run ends in one located line, exit 2, not a pybullet.error traceback."""
    urdf = _a1(tmp_path)
    config = _config(tmp_path, "a1.urdf")
    assert CliRunner().invoke(app, ["validate", str(config)]).exit_code == 0
    (tmp_path / "meshes").unlink()
    line = _refused(config, command="run", extra=("--set", "timing.duration=0.1", "--json"))
    assert f"URDF file {urdf}: Bullet cannot load it" in line, line
