"""A quiet, observable CLI (issue 29, items 17-20): no pybullet banner in any command's
output (a real engine message still shows), progress where work takes long, results as
aligned tables.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import CONFIGS, console_script

BANNER = re.compile(r"pybullet build time|argv\[0\]=")
SHORT = ["--set", "timing.duration=0.05"]


def _hpct(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parent.parent)}
    return subprocess.run([*console_script(), *args], capture_output=True, text=True,
                          cwd=cwd, env=env, timeout=300)


@pytest.mark.parametrize("args", [
    ["run", "quadruped", *SHORT, "--json"],
    ["run", "quadruped", *SHORT],
    ["run", "a1", *SHORT],
    ["sweep", "quadruped", *SHORT, "--grid", "levels.body.controllers.height.kp=1,2",
     "--workers", "2", "--store", "s.sqlite"],
    ["tune", str(CONFIGS / "quadruped.yaml"), *SHORT, "--param",
     "levels.body.controllers.height.kp=1:2", "--minimize", "plant.max_tilt_deg",
     "--no-claims", "--trials", "1", "--workers", "1", "--store", "t.sqlite"],
], ids=["run_json", "run", "run_urdf", "sweep_workers", "tune"])
def test_no_pybullet_banner_in_a_commands_output(args: list[str], tmp_path: Path) -> None:
    r = _hpct(args, tmp_path)
    assert r.returncode in (0, 1), r.stderr[-2000:]
    assert not BANNER.search(r.stderr), r.stderr[:2000]
    assert not BANNER.search(r.stdout), r.stdout[:2000]


def test_a_real_engine_message_still_shows(capfd: pytest.CaptureFixture[str]) -> None:
    """Only the banner lines are dropped: whatever else the engine prints reaches stderr,
    in order, also when it writes to stdout."""
    from hpct.backends.quiet import quiet_engine

    with quiet_engine():
        os.write(1, b"pybullet build time: Jan 29 2025 23:17:20\n")
        os.write(2, b"argv[0]=\n")
        os.write(2, b"b3Warning[examples/Importers/URDF.cpp,126]: no inertial data\n")
        os.write(1, b"error: cannot load mesh a1/trunk.obj\n")
    out, err = capfd.readouterr()
    assert out == ""
    assert err == ("b3Warning[examples/Importers/URDF.cpp,126]: no inertial data\n"
                   "error: cannot load mesh a1/trunk.obj\n")


def test_the_test_suite_imports_pybullet_quietly() -> None:
    """The suite's own runs (in this process) go through the same helper: importing the
    engine here prints nothing."""
    code = ("from hpct.backends.legged.world import pybullet_module, connect\n"
            "pybullet_module(); connect(False)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout == "" and not BANNER.search(r.stderr), r.stderr


# ----------------------------------------------------------------------------- item 20

from typer.testing import CliRunner  # noqa: E402

from hpct.cli import app  # noqa: E402

runner = CliRunner()


@pytest.mark.parametrize(("first", "second", "left"), [
    ("--out", "--report", {"trace.csv", "plot.png"}),
    ("--report", "--out", {"report.html", "trace.npz", "run.json", "diagram.svg"}),
])
def test_a_folder_holds_one_runs_files(tmp_path: Path, first: str, second: str,
                                       left: set[str]) -> None:
    d = tmp_path / "d"
    base = ["run", "two_level", "--set", "timing.duration=0.2", "--json"]
    extra = ["--no-report-video"]
    for flag in (first, second):
        r = runner.invoke(app, [*base, flag, str(d), *(extra if flag == "--report" else [])])
        assert r.exit_code in (0, 1), r.output
    assert not left & {p.name for p in d.iterdir()}, sorted(p.name for p in d.iterdir())


def test_plant_metrics_print_as_an_aligned_table() -> None:
    r = runner.invoke(app, ["run", "quadruped", "--set", "timing.duration=0.05"])
    assert r.exit_code in (0, 1), r.output
    assert " = " not in "".join(ln for ln in r.stdout.splitlines() if "max_" in ln)
    rows = [ln for ln in r.stdout.splitlines() if (re.match(r"^\S+\s{2,}\S", ln)
            and "legs_removed" in ln) or "mean_vx" in ln]
    assert rows and all(len(ln) <= 100 for ln in r.stdout.splitlines()), r.stdout
    names = r.stdout[r.stdout.index("plant"):]
    assert "fell" in names and "mean_vx" in names
