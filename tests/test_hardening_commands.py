"""Command-line inputs refused before the work (issue 29, items 15, 16 and 19): a tune
option or output place is checked before the first trial; `hpct results` checks its output
places before reading; an unknown executor is refused with --dry-run too; a study with no
feasible trial is a result (exit 1), not bad input.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hpct.cli import app
from tests.conftest import CONFIGS

pytest.importorskip("optuna")

runner = CliRunner()
LOCATED = re.compile(r"^\S.*:\d+:\d+: \S")
TUNE = ["tune", str(CONFIGS / "pendulum.yaml"), "--param",
        "levels.lean.controllers.lean.kp=4:9", "--minimize", "controllers.bob_x.rms_error",
        "--set", "timing.duration=0.2", "--set", "disturbances=[]", "--no-claims",
        "--trials", "1", "-q"]


def refused(args: list[str], where: str) -> str:
    r = runner.invoke(app, args)
    assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert r.exit_code == 2 and len(lines) == 1 and LOCATED.match(lines[0]), r.stderr
    assert lines[0].startswith(where), lines[0]
    return lines[0]


@pytest.mark.parametrize(("extra", "where"), [
    (["--sampler-seed", "-1"], "--sampler-seed:1:1: "),
    (["--sampler-seed", str(2**32)], "--sampler-seed:1:1: "),
    (["--write-best", "FILE/inside/a/file.yaml"], "--write-best:1:1: "),
    (["--write-best", "DIR.yaml"], "--write-best:1:1: "),
])
def test_tune_options_are_checked_before_the_study(tmp_path: Path, extra: list[str],
                                                    where: str) -> None:
    (tmp_path / "FILE").write_text("x")
    (tmp_path / "DIR.yaml").mkdir()
    extra = [str(tmp_path / e) if e.startswith(("FILE", "DIR")) else e for e in extra]
    store = tmp_path / "t.sqlite"
    refused([*TUNE, "--store", str(store), *extra], where)
    assert not store.exists()  # nothing ran


@pytest.fixture(scope="module")
def sweep_store(tmp_path_factory: pytest.TempPathFactory) -> Path:
    store = tmp_path_factory.mktemp("cmd") / "s.sqlite"
    r = runner.invoke(app, ["sweep", str(CONFIGS / "two_level.yaml"), "--grid",
                            "levels.velocity.defaults.kp=2,4", "--set", "timing.duration=0.2",
                            "--workers", "1", "-q", "--store", str(store)])
    assert r.exit_code == 0, r.output
    return store


@pytest.mark.parametrize(("extra", "where"), [
    (["--export", "FILE/x.csv"], "--export:1:1: "),
    (["--export", "DIR.csv"], "--export:1:1: "),
    (["--plot", "controllers.x.rms_error", "--out", "FILE/p.png"], "--out:1:1: "),
    (["--plot", "controllers.x.rms_error", "--out", "DIR.png"], "--out:1:1: "),
])
def test_results_outputs_are_checked_first(sweep_store: Path, tmp_path: Path,
                                           extra: list[str], where: str) -> None:
    (tmp_path / "FILE").write_text("x")
    (tmp_path / "DIR.csv").mkdir()
    (tmp_path / "DIR.png").mkdir()
    extra = [str(tmp_path / e) if e.startswith(("FILE", "DIR")) else e for e in extra]
    refused(["results", str(sweep_store), *extra], where)


def test_an_unknown_executor_is_refused_with_dry_run_too(tmp_path: Path) -> None:
    for dry in ([], ["--dry-run"]):
        refused(["sweep", str(CONFIGS / "two_level.yaml"), "--grid",
                 "levels.velocity.defaults.kp=2,4", "--executor", "dask", *dry, "--store",
                 str(tmp_path / "s.sqlite")], "--executor:1:1: ")


def test_a_study_without_a_feasible_trial_exits_1(tmp_path: Path) -> None:
    """Every trial infeasible (a claim no run can hold): exit 1, as docs/tune.md says, with
    --write-best too (nothing written)."""
    best = tmp_path / "best.yaml"
    r = runner.invoke(app, [*TUNE[:-4], "--claims", "--set",
                            "expect=[{metric: status, eq: diverged}]", "--trials", "1", "-q",
                            "--store", str(tmp_path / "t.sqlite"), "--write-best", str(best)])
    assert r.exit_code == 1, r.output
    assert "no feasible trial" in r.output and not best.exists()


def test_ctrl_c_while_the_command_starts_is_exit_130_in_one_line(
        monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    """Ctrl-C before the command has started (importing the CLI takes most of a second)
    ends with exit 130 and one line, not a KeyboardInterrupt traceback and exit -2."""
    import hpct.__main__ as entry

    def interrupted() -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(entry, "one_blas_thread", interrupted)
    with pytest.raises(SystemExit) as exc:
        entry.main()
    assert exc.value.code == 130
    err = capsys.readouterr().err
    assert err.strip() == "hpct: interrupted before the command started"
    assert "Traceback" not in err
