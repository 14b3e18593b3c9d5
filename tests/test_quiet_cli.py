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


@pytest.mark.parametrize("config,env,says", [
    ("two_level.yaml", {"DISPLAY": ":0"}, "the linear:point_mass plant has no window"),
    ("backhoe.yaml", {"DISPLAY": ":0"}, "the pymunk:arm plant has no window"),
    ("quadruped.yaml", {"DISPLAY": ""}, "no display to open a window on"),
    # Bullet ends the whole process (exit 1, nothing printed) on a display it cannot open
    ("quadruped.yaml", {"DISPLAY": ":97"}, "no X server on display :97"),
], ids=["linear", "pymunk_arm", "bullet_no_display", "bullet_display_gone"])
def test_gui_that_cannot_open_a_window_says_so(config: str, env: dict[str, str],
                                                says: str, tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    """Issue 29 item 20: --gui with no display, or on a plant without a window, ran
    without a word."""
    for key, value in env.items():
        monkeypatch.setenv(key, value)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    if Path("/tmp/.X11-unix/X97").exists():
        pytest.skip("an X server runs on display :97")
    r = _hpct(["run", str(CONFIGS / config), *SHORT, "--gui", "-q"], tmp_path)
    assert r.returncode in (0, 1), r.stderr[-2000:]
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"--gui:1:1: {says}"), r.stderr
    assert lines[0].endswith("the run goes on without it")
    assert "sim 0.05 s" in r.stdout  # it ran


@pytest.mark.parametrize("as_json", [False, True], ids=["table", "json"])
def test_a_claim_after_a_shortened_runs_end_is_not_evaluated(as_json: bool,
                                                             tmp_path: Path) -> None:
    """It printed `FAIL ... (value -)` for a claim over [2.0, end) of a 0.5 s run."""
    import json

    cmd = ["run", str(CONFIGS / "hexapod.yaml"), "--set", "timing.duration=0.5", "-q",
           "--report", str(tmp_path / "r")] + (["--json"] if as_json else [])
    r = _hpct(cmd, tmp_path)
    assert r.returncode == 1, r.stderr[-2000:]  # the run does not show its claims hold
    metrics = json.loads((tmp_path / "r" / "metrics.json").read_text())
    windowed = [e for e in metrics["expectations"] if " over [" in e["claim"]]
    assert windowed and all(e.get("evaluated") is False and e["value"] is None
                            for e in windowed)
    whole = [e for e in metrics["expectations"] if " over [" not in e["claim"]]
    assert all("evaluated" not in e for e in whole)  # unchanged where they were evaluated
    page = (tmp_path / "r" / "report.html").read_text()
    assert page.count("not evaluated: the run ends at 0.5 s") == len(windowed)
    if not as_json:
        lines = [ln for ln in r.stdout.splitlines() if " over [" in ln]
        assert lines and all(ln.lstrip().startswith("n/a") for ln in lines)
        assert "not evaluated: the run ends at 0.5 s" in " ".join(r.stdout.split())
        assert "FAIL" not in "".join(lines)
