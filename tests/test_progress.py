"""Issue 29, item 18: long work shows its progress (hpct/progress.py): a bar with the time
left in a terminal, plain lines at most every few seconds when piped or in CI, nothing with
-q; `hpct run`, `sweep`, `tune` and `compare` all use it."""

from __future__ import annotations

import io
import os
import re
import subprocess
import sys
import types
from pathlib import Path
from typing import Any

import pytest
from rich.console import Console

from hpct import progress
from hpct.progress import Progress

ROOT = Path(__file__).resolve().parents[1]
TWO_LEVEL = ROOT / "configs" / "two_level.yaml"
PLAIN = re.compile(r"^\S.*: [\d.]+/(at most )?[\d.]+ \S.* \(\d+%\), .* elapsed(, ETA .*)?"
                   r"(; .*)?$")


class Clock:
    def __init__(self) -> None:
        self.now = 1000.0

    def __call__(self) -> float:
        return self.now


def _console(terminal: bool) -> tuple[Console, io.StringIO]:
    sink = io.StringIO()
    return Console(file=sink, force_terminal=terminal, width=120), sink


def test_piped_progress_is_a_plain_line_every_few_seconds(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("CI", raising=False)
    monkeypatch.delenv("HPCT_PROGRESS_EVERY", raising=False)
    clock = Clock()
    monkeypatch.setattr(progress.time, "monotonic", clock)
    console, sink = _console(terminal=False)
    with Progress(console, "job", 100, "runs") as bar:
        for _ in range(100):  # a step every 0.5 s: 50 s in all
            clock.now += 0.5
            bar.advance(1)
    lines = sink.getvalue().splitlines()
    assert all(PLAIN.match(line) for line in lines), lines
    assert len(lines) == 10  # one every 5 s (the last at the end)
    assert lines[0] == "job: 10/100 runs (10%), 5 s elapsed, ETA 45 s"
    assert lines[-1] == "job: 100/100 runs (100%), 50 s elapsed"


def test_work_done_sooner_than_the_interval_prints_nothing_when_piped(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("CI", raising=False)
    monkeypatch.delenv("HPCT_PROGRESS_EVERY", raising=False)
    clock = Clock()
    monkeypatch.setattr(progress.time, "monotonic", clock)
    console, sink = _console(terminal=False)
    with Progress(console, "job", 10, "runs") as bar:
        for _ in range(10):
            clock.now += 0.3
            bar.advance(1)
    assert sink.getvalue() == ""


@pytest.mark.parametrize("terminal", [True, False])
def test_quiet_prints_no_progress_but_what_it_is_told_to_say(
        terminal: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HPCT_PROGRESS_EVERY", "0")
    console, sink = _console(terminal)
    with Progress(console, "job", 3, "runs", quiet=True) as bar:
        for _ in range(3):
            bar.advance(1)
        bar.say("failed: point 2")
    assert sink.getvalue() == "failed: point 2\n"


def test_a_terminal_gets_a_bar_with_the_time_left(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("CI", raising=False)
    console, sink = _console(terminal=True)
    with Progress(console, "job", 4, "runs") as bar:
        for _ in range(4):
            bar.advance(1, note="1 failed")
    text = sink.getvalue()
    assert "ETA" in text and "4/4 runs" in text and "1 failed" in text
    assert "\x1b[" in text  # drawn, not printed as lines


def test_ci_gets_plain_lines_even_on_a_terminal(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CI", "true")
    monkeypatch.setenv("HPCT_PROGRESS_EVERY", "0")
    console, sink = _console(terminal=True)
    with Progress(console, "job", 2, "runs") as bar:
        bar.advance(1)
        bar.advance(1)
    lines = sink.getvalue().splitlines()
    assert lines and all(PLAIN.match(line) for line in lines), lines


def test_a_bound_ends_at_what_was_done(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HPCT_PROGRESS_EVERY", "0")
    monkeypatch.delenv("CI", raising=False)
    console, sink = _console(terminal=False)
    with Progress(console, "walk", 10, "runs", at_most=True) as bar:
        bar.advance(1)
        bar.advance(1)
    lines = sink.getvalue().splitlines()
    assert lines[0].startswith("walk: 1/at most 10 runs")
    assert lines[-1].startswith("walk: 2/2 runs (100%)")


# ----------------------------------------------------------------------------- commands


def _piped(*args: str, every: str = "0.2") -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "HPCT_PROGRESS_EVERY": every}
    env.pop("CI", None)
    return subprocess.run([sys.executable, "-m", "hpct", *args], capture_output=True,
                          text=True, env=env, timeout=300, cwd=ROOT)


def _progress_lines(stderr: str, unit: str) -> list[str]:
    return [line for line in stderr.splitlines() if PLAIN.match(line) and unit in line]


def test_a_piped_run_prints_progress_lines_and_q_silences_them() -> None:
    """`hpct run` showed nothing at all when stderr was not a terminal."""
    args = ("run", str(TWO_LEVEL), "--set", "timing.duration=60")
    shown = _piped(*args)
    lines = _progress_lines(shown.stderr, "s sim")
    assert len(lines) >= 2, shown.stderr
    assert lines[-1].startswith("two_level: 60.0/60.0 s sim (100%)")
    assert any("ETA" in line for line in lines)
    quiet = _piped(*args, "-q")
    assert quiet.returncode == shown.returncode == 0, quiet.stderr
    assert quiet.stderr == ""
    assert quiet.stdout == shown.stdout.replace(_wall(shown.stdout), _wall(quiet.stdout))


def _wall(stdout: str) -> str:
    found = re.search(r"wall \d+\.\d+ s", stdout)
    return found.group(0) if found else ""


def test_a_piped_tune_and_sweep_print_progress_lines(tmp_path: Path) -> None:
    """`hpct tune` showed no progress for minutes (only a line per finished trial)."""
    tune = _piped("tune", str(TWO_LEVEL), "-p", "levels.position.controllers.x.kp=0.5:3",
                  "--minimize", "controllers.x.rms_error", "--trials", "2", "--set",
                  "timing.duration=5", "--store", str(tmp_path / "t.sqlite"), every="0")
    lines = _progress_lines(tune.stderr, "trials")
    assert lines and lines[-1].startswith("study two_level: 2.0/2.0 trials (100%)"), \
        tune.stderr
    sweep = _piped("sweep", str(TWO_LEVEL), "--grid", "levels.velocity.defaults.kp=2,4,8",
                   "--set", "timing.duration=2", "--workers", "1", "--store",
                   str(tmp_path / "s.sqlite"), every="0")
    lines = _progress_lines(sweep.stderr, "runs")
    assert lines and lines[-1].startswith("two_level: 3/3 runs (100%)"), sweep.stderr
    quiet = _piped("sweep", str(TWO_LEVEL), "--grid", "levels.velocity.defaults.kp=3",
                   "--set", "timing.duration=2", "--workers", "1", "--store",
                   str(tmp_path / "q.sqlite"), "-q", every="0")
    assert _progress_lines(quiet.stderr, "runs") == [], quiet.stderr


def test_compare_shows_progress_over_its_runs(monkeypatch: pytest.MonkeyPatch,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    """`hpct compare` showed nothing for minutes; each module reports its runs (a stand-in
    module here: the real comparisons take from 15 s to minutes)."""
    import hpct.baselines
    from hpct.cli.compare import compare

    def fake_compare(quick: bool = False, step: Any = None) -> list[dict[str, object]]:
        rows: list[dict[str, object]] = []
        for i in range(3):
            rows.append({"controller": f"c{i}", "value": float(i)})
            step()
        return rows

    module = types.SimpleNamespace(TITLE="stand-in", compare=fake_compare,
                                   runs=lambda quick=False: 3)
    monkeypatch.setattr(hpct.baselines, "available", lambda: ["standin"])
    monkeypatch.setattr(hpct.baselines, "load_topic", lambda topic: module)
    monkeypatch.setenv("HPCT_PROGRESS_EVERY", "0")
    monkeypatch.delenv("CI", raising=False)
    compare("standin", as_json=True)
    lines = _progress_lines(capsys.readouterr().err, "runs")
    assert lines[-1].startswith("compare standin: 3/3 runs (100%)")


@pytest.mark.parametrize("topic", ["backhoe", "legged", "pendulum"])
def test_every_comparison_counts_its_runs(topic: str) -> None:
    from hpct.baselines import load_topic

    module = load_topic(topic)
    assert module.runs(quick=True) >= 2
    assert module.runs(quick=False) >= module.runs(quick=True)
