"""Issue 29, item 10: a run's results survive a double Ctrl-C, a reused folder keeps its
files until the new run has its own, and a full disk is one line naming the file."""

from __future__ import annotations

import json
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from hpct.cli import app

ROOT = Path(__file__).resolve().parents[1]
TWO_LEVEL = ROOT / "configs" / "two_level.yaml"
PENDULUM = ROOT / "configs" / "pendulum.yaml"
OLD = "from the previous run"
EVERYTHING = ("metrics.json", "trace.csv", "plot.png", "report.html", "run.json",
              "trace.npz", "diagram.svg", "video.gif")


def _env(**extra: str) -> dict[str, str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "PYTHONDONTWRITEBYTECODE": "1", **extra}
    env.pop("CI", None)
    return env


def _old_folder(path: Path, names: tuple[str, ...] = EVERYTHING) -> Path:
    path.mkdir()
    for name in names:
        (path / name).write_text(OLD)
    return path


def _hpct(*args: str) -> list[str]:
    return [sys.executable, "-m", "hpct", *args]


# ----------------------------------------------------------------------------- Ctrl-C


def test_a_double_ctrl_c_still_writes_the_results(tmp_path: Path) -> None:
    """The second Ctrl-C 0.2 s after the first used to end the command with exit 130,
    nothing written and no message, and the reused --out had been emptied at the start."""
    out = _old_folder(tmp_path / "out")
    proc = subprocess.Popen(
        _hpct("run", str(TWO_LEVEL), "--set", "timing.duration=2000", "--out", str(out)),
        stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
        env=_env(HPCT_PROGRESS_EVERY="0.2"))
    assert proc.stderr is not None
    line = proc.stderr.readline()
    while line.startswith("two_level: 0.0/"):  # until the run is under way
        line = proc.stderr.readline()
    assert "s sim" in line, line
    assert sorted(p.name for p in out.iterdir()) == sorted(EVERYTHING)  # nothing emptied
    assert all((out / name).read_text() == OLD for name in EVERYTHING)
    proc.send_signal(signal.SIGINT)
    time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr
    assert "Ctrl-C again" in stderr
    assert "interrupted at t = " in stdout
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "interrupted" and metrics["sim_time"] > 0
    assert (out / "trace.csv").read_text().startswith("t,")
    assert (out / "plot.png").read_bytes().startswith(b"\x89PNG")
    # a folder holds one run's files: the former report's are gone, no staging is left
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json", "plot.png", "trace.csv"]


def test_a_ctrl_c_within_the_grace_counts_as_the_first() -> None:
    """(Python's own SIGINT handler installed first: a pytest-xdist worker ignores it.)"""
    from hpct.cli.interrupts import one_press_in

    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        _press_twice_within_the_grace(one_press_in)
    finally:
        signal.signal(signal.SIGINT, before)


def _press_twice_within_the_grace(one_press_in: Any) -> None:
    with one_press_in(grace=0.5):
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1)  # the handler runs here
        os.kill(os.getpid(), signal.SIGINT)  # within the grace: noted, no exception
        time.sleep(0.01)
        time.sleep(0.6)
        with pytest.raises(KeyboardInterrupt):  # past it: stops at once
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


# ----------------------------------------------------------------------------- reused folders


@pytest.mark.parametrize("option", ["--out", "--report"])
def test_a_reused_folder_keeps_its_files_until_the_new_ones_exist(
        option: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """While the run runs, the folder is as the previous run left it; after it, it holds
    this run's files only."""
    from hpct.experiment import Experiment

    out = _old_folder(tmp_path / "out")
    seen: list[dict[str, str]] = []
    real = Experiment.run

    def watched(self: Experiment, *args: object, **kwargs: object) -> object:
        seen.append({p.name: p.read_text() for p in out.iterdir() if p.is_file()})
        return real(self, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(Experiment, "run", watched)
    result = CliRunner().invoke(app, ["run", str(TWO_LEVEL), "--set", "timing.duration=1",
                                      option, str(out)])
    assert result.exit_code == 1, result.output  # the shortened run fails a claim
    assert seen == [dict.fromkeys(EVERYTHING, OLD)]
    written = {"--out": ["metrics.json", "plot.png", "trace.csv"],
               "--report": ["diagram.svg", "metrics.json", "report.html", "run.json",
                            "trace.npz"]}[option]
    assert sorted(p.name for p in out.iterdir()) == written
    assert json.loads((out / "metrics.json").read_text())["sim_time"] == pytest.approx(1.0)


def test_a_refused_run_leaves_the_folder_as_it_was(tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    """A plant that cannot be built (exit 2) used to leave the reused --out emptied."""
    from hpct.backends.base import PlantError
    from hpct.backends.linear import LinearPlant

    def refused(self: LinearPlant, *args: object, **kwargs: object) -> None:
        raise PlantError("cannot build this plant")

    monkeypatch.setattr(LinearPlant, "__init__", refused)
    out = _old_folder(tmp_path / "out")
    result = CliRunner().invoke(app, ["run", str(TWO_LEVEL), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert {p.name: p.read_text() for p in out.iterdir()} == dict.fromkeys(EVERYTHING, OLD)


# ----------------------------------------------------------------------------- full disk


def _limited(size: int) -> None:
    resource.setrlimit(resource.RLIMIT_FSIZE, (size, size))  # writes past it fail (EFBIG)


@pytest.mark.parametrize("config,option,limit,failing,kept", [
    # trace.csv (~440 kB) does not fit; metrics.json and plot.png do
    (TWO_LEVEL, "--out", 100_000, ["trace.csv"], ["metrics.json", "plot.png"]),
    # trace.npz (~770 kB) does not fit
    (TWO_LEVEL, "--report", 100_000, ["trace.npz"],
     ["diagram.svg", "metrics.json", "report.html", "run.json"]),
    # nothing fits: the folder keeps the previous run's files
    (PENDULUM, "--out", 200, ["metrics.json", "trace.csv", "plot.png"], None),
], ids=["trace_too_big", "report_too_big", "nothing_fits"])
def test_a_full_disk_is_one_line_naming_the_file(config: Path, option: str, limit: int,
                                                 failing: list[str], kept: list[str] | None,
                                                 tmp_path: Path) -> None:
    """It said `--out:1:1: cannot write None: No space left on device` and lost the trace."""
    out = _old_folder(tmp_path / "out")
    args = _hpct("run", str(config), option, str(out), "--no-report-video")
    proc = subprocess.run(args, capture_output=True, text=True, env=_env(), timeout=300,
                          preexec_fn=lambda: _limited(limit))
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    line = lines[0]
    assert line.startswith(f"{option}:1:1: cannot write ")
    assert "None" not in line and "File too large" in line
    for name in failing:
        assert str(out / name) in line
    names = sorted(p.name for p in out.iterdir())
    if kept is None:
        assert "nothing written" in line
        assert names == sorted(EVERYTHING) and all(
            (out / n).read_bytes() == OLD.encode() for n in names)
    else:
        assert names == sorted(kept)  # what was written is kept, nothing of the old run
        assert all((out / n).read_bytes() != OLD.encode() for n in names)
        said = line.split("(written: ")[1]
        assert all(str(out / n) in said for n in kept)


def test_a_video_that_cannot_be_written_is_one_line_and_the_run_is_kept(
        tmp_path: Path) -> None:
    """A full disk while the GIF was written ended in an OSError traceback from inside the
    run, the run's results lost."""
    video = tmp_path / "v.gif"
    video.write_text(OLD)
    args = _hpct("run", str(PENDULUM), "--set", "timing.duration=2", "--set",
                 "disturbances=[]", "-q", "--video", str(video))
    proc = subprocess.run(args, capture_output=True, text=True, env=_env(), timeout=300,
                          preexec_fn=lambda: _limited(20_000))
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    assert lines[0].startswith(f"--video:1:1: cannot write {video}")
    assert "File too large" in lines[0]
    assert video.read_text() == OLD  # written whole or not at all: the old file stays
    assert "pendulum: " in proc.stdout and " sim 2.00 s" in proc.stdout  # the run, kept
    assert sorted(p.name for p in tmp_path.iterdir()) == ["v.gif"]  # no temporary file
