"""`hpct tune` (issue 19): located errors before the first trial, resume after a kill,
reproducibility with one worker, the written config reproduces the trial's runs, Ray gives
the local metrics, the results table and plots.

The studies here are tiny: the pendulum config shortened to 3 s (its windowed claims need
24 s, so they are off: --no-claims), one or two gains, a rod of 0.8 m and of 1.2 m as the
variants. The shipped studies' results are in docs/pendulum.md and docs/walking.md.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

pytest.importorskip("optuna")

import hpct
from hpct.sweep.errors import SweepError
from hpct.sweep.executors import LocalExecutor
from hpct.sweep.store import Store
from hpct.tune import spec, study

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "configs" / "pendulum.yaml"
LEAN = "levels.lean.controllers.lean.kp"
BOB_VX = "levels.bob_velocity.controllers.bob_vx.kp"
SHORT = ["timing.duration=3", "disturbances=[]"]
OVER = ["plant.params.rod_length=0.8", "plant.params.rod_length=1.2"]
runner = CliRunner()


def _app() -> Any:
    from hpct.cli import app

    return app


def small(trials: int, **kw: Any) -> spec.Tune:
    args: dict[str, Any] = {"params": [f"{LEAN}=4:9", f"{BOB_VX}=0.35:0.6:log"],
                            "minimize": "controllers.bob_x.rms_error", "over": OVER,
                            "sets": SHORT, "trials": trials, "sampler_seed": 3,
                            "claims": False}
    args.update(kw)
    return spec.build(CONFIG, **args)


def trials_of(store: Path, name: str = "pendulum") -> list[Any]:
    optuna = study.import_optuna()
    s = optuna.load_study(study_name=name, storage=f"sqlite:///{store}")
    return s.get_trials(deepcopy=False)


class Inline:
    """The executor interface in this process (no worker to spawn): for the tests of the
    study's own logic."""

    def run(self, tasks: Any, on_start: Any, on_done: Any) -> bool:
        from hpct.sweep.executors import run_task

        while tasks:
            task = tasks.popleft()
            on_start(task)
            on_done(task, run_task(task))
        return True


def comparable(metrics: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in metrics.items() if k != "wall_time"}


# --------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(("args", "where", "says"), [
    (["--param", "levels.lean.controllers.lean.kpp=1:2"], "--param:1:1", "did you mean 'kp'"),
    (["--param", "levels.leen.controllers.lean.kp=1:2"], "--param:1:1", "no item named"),
    (["--param", f"{LEAN}=5:2"], "--param:1:1", "LOW < HIGH"),
    (["--param", f"{LEAN}=0:2:log"], "--param:1:1", "log range needs LOW > 0"),
    (["--param", f"{LEAN}=1:x"], "--param:1:1", "not a number"),
    (["--param", f"{LEAN}=1:2", "--minimize", "controllers.bob_x.setling_time"],
     "--minimize:1:1", "did you mean 'settling_time'"),
    (["--param", f"{LEAN}=1:2", "--minimize", "plant.max_angle"], "--minimize:1:1",
     "the plant reports no metric"),
    (["--param", f"{LEAN}=1:2", "--aggregate", "median"], "--aggregate:1:1",
     "worst, mean or quantile(Q)"),
    (["--param", f"{LEAN}=1:2", "--over", "plant.params.rod_lenght=2"], "--over:1:1",
     "rod_length"),
])
def test_bad_input_is_one_located_line_before_any_trial(tmp_path: Path, args: list[str],
                                                       where: str, says: str) -> None:
    if "--minimize" not in args:
        args = [*args, "--minimize", "controllers.bob_x.rms_error"]
    store = tmp_path / "s.sqlite"
    res = runner.invoke(_app(), ["tune", str(CONFIG), *args, "--store", str(store)])
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{where}: ") and says in lines[0], lines
    assert not store.exists()  # nothing ran, nothing was created


def test_tune_file_errors_are_located_in_the_file(tmp_path: Path) -> None:
    good = (f"config: {CONFIG}\nparams:\n  {LEAN}: '2:9'\nminimize: controllers.bob_x.rms_error\n"
            "trials: 3\n")
    cases = [
        (good + "trails: 3\n", ":6:1: trails: ", "did you mean 'trials'"),
        (good.replace("trials: 3", "trials: 0"), ":5:1: trials: ", "1 .. 100000"),
        (good.replace("'2:9'", "'9:2'"), ":3:3: ", "LOW < HIGH"),
        (good.replace("'2:9'", "{low: -1, high: 2, log: true}"), ":3:3: ", "LOW > 0"),
        (good.replace("'2:9'", "2:9"), ":3:3: ", "base-60"),
        (good.replace("'2:9'", "[2, 9, lg]"), ":3:3: ", "[LOW, HIGH, log]"),
        (good.replace("rms_error", "rms_eror"), ":4:1: ", "did you mean 'rms_error'"),
        (good + "sampler: cma\n", ":6:1: sampler: ", "'tpe', 'cmaes' or 'random'"),
        (good + "over: [plant.params.rod_lenght=2]\n", ":6:8: ", "did you mean 'rod_length'"),
    ]
    for i, (text, where, says) in enumerate(cases):
        f = tmp_path / f"t{i}.yaml"
        f.write_text(text)
        with pytest.raises(SweepError) as exc:
            spec.build(tune_file=f)
        assert str(exc.value).startswith(f"{f}{where}") and says in str(exc.value), \
            (text, str(exc.value))


def test_shipped_studies_check_and_name_their_configs() -> None:
    pend = spec.build(tune_file=ROOT / "tunes" / "pendulum.yaml")
    assert len(pend.variants) == 27 and pend.runs_per_trial == 27 and len(pend.params) == 4
    assert pend.objective.metrics == ("expectations.4.value", "expectations.6.value")
    walk = spec.build(tune_file="hexapod_walk")  # a packaged name
    assert walk.objective.direction == "maximize" and walk.seeds == (0, 1, 2)
    assert walk.baseline is not None and walk.baseline["levels.gait.gait.period"] == 0.4


def test_a_study_starts_from_the_configs_own_values_by_default() -> None:
    """Issue 29 item 19: trial 0 is the config's own values (enqueued) unless asked not to,
    so a short study is never worse than the config; a parameter the config does not write
    (or writes outside the range) leaves trial 0 sampled, said, not refused."""
    own = small(1)
    assert own.baseline == {LEAN: 6.0, BOB_VX: 0.45}
    assert small(1, baseline=False).baseline is None
    unwritten = small(1, params=[f"{LEAN}=4:9", "levels.lean.controllers.lean.ki=0:1"])
    assert unwritten.baseline is None
    assert "levels.lean.controllers.lean.ki is not written in the config" in \
        str(unwritten.no_baseline)
    outside = small(1, params=[f"{LEAN}=7:9"])
    assert outside.baseline is None and "outside" in str(outside.no_baseline)
    with pytest.raises(SweepError, match="not written in the config"):  # asked for: refused
        small(1, params=["levels.lean.controllers.lean.ki=0:1"], baseline=True)


def test_a_short_study_is_never_worse_than_its_config(tmp_path: Path) -> None:
    store = tmp_path / "b.sqlite"
    res = runner.invoke(_app(), ["tune", str(CONFIG), "-p", f"{LEAN}=4:9", "--minimize",
                                 "controllers.bob_x.rms_error", "--no-claims", "--trials",
                                 "2", "--store", str(store), *[a for s in SHORT
                                                               for a in ("--set", s)]])
    assert res.exit_code == 0, res.output
    assert "trial 0: the config's own values" in res.output
    trials = [t for t in trials_of(store) if t.user_attrs.get("hpct_done")]
    assert trials[0].params == {LEAN: 6.0}
    own = hpct.load(CONFIG, overrides=SHORT).run().metrics["controllers"]["bob_x"]["rms_error"]
    assert trials[0].user_attrs["value"] == pytest.approx(own)
    assert min(t.user_attrs["value"] for t in trials) <= own


def test_the_history_of_a_study_without_a_feasible_trial_draws_no_value() -> None:
    """It drew every trial at a meaningless y = 1.00."""
    from types import SimpleNamespace

    from hpct.viz.study import history_figure

    definition = {"name": "s", "objective": {"direction": "minimize", "aggregate": "worst",
                                             "metric": "plant.x"}}
    trials = [SimpleNamespace(number=i, user_attrs={"feasible": False, "value": None})
              for i in range(4)]
    ax = history_figure(definition, trials).axes[0]
    assert list(ax.get_yticks()) == []
    assert ax.get_ylabel().startswith("no feasible trial")
    crosses = ax.get_lines()[0]
    assert list(crosses.get_xdata()) == [0, 1, 2, 3]
    feasible = [*trials, SimpleNamespace(number=4, user_attrs={
        "feasible": True, "complete": True, "value": 0.25})]
    ax = history_figure(definition, feasible).axes[0]
    assert len(ax.get_yticks()) > 0 and ax.get_ylabel() == "worst of plant.x"


# --------------------------------------------------------------------------- studies


@pytest.fixture(scope="module")
def studied(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """Two 4-trial studies with the same sampler seed on one worker, each in its store."""
    tmp = tmp_path_factory.mktemp("tune")
    out: dict[str, Any] = {"tmp": tmp}
    for name in ("a", "b"):
        store = tmp / f"{name}.sqlite"
        executor = LocalExecutor(1) if name == "a" else Inline()  # one worker either way
        out[name] = study.run_study(small(4), store, executor, 1)  # type: ignore[arg-type]
        out[f"{name}_store"] = store
    return out


def test_one_worker_and_a_sampler_seed_reproduce_a_study(studied: dict[str, Any]) -> None:
    a, b = studied["a"].finished, studied["b"].finished
    assert len(a) == 4 and [t.number for t in a] == [0, 1, 2, 3]
    assert [(t.params, t.value, t.runs_done) for t in a] == \
        [(t.params, t.value, t.runs_done) for t in b]
    assert len({t.params[LEAN] for t in a}) == 4  # the sampler did move
    assert studied["b"].cached == 0  # b's runs are its own


def test_written_config_reproduces_the_trials_runs(studied: dict[str, Any]) -> None:
    tmp, store = studied["tmp"], studied["a_store"]
    target = tmp / "best.yaml"
    res = runner.invoke(_app(), ["results", str(store), "--plot", "all"])
    assert res.exit_code == 0, res.output
    assert "best: trial" in res.stdout and "--set levels.lean.controllers.lean.kp=" in res.stdout
    assert (tmp / "a-history.png").stat().st_size > 5000
    assert (tmp / "a-importance.png").stat().st_size > 5000
    from hpct.cli.tune import _show

    assert _show(store, None, 5, target) == 0
    text = target.read_text()
    assert text.startswith("# yaml-language-server") and "# Tuned by `hpct tune`" in text
    assert "# the step to +1 m at t = 1 settles" in text  # the config's comments are kept
    best = study.best_trial("minimize", study.finished_trials(
        study.open_study(small(4), store)))
    assert best is not None
    trial = next(t for t in trials_of(store) if t.number == best.number)
    with Store(store, create=False) as st:
        rows = {r.run_id: r for r in st.runs(trial.user_attrs["run_ids"])}
    assert len(rows) == 2
    for row in rows.values():
        variant = [f"{k}={v}" for k, v in row.point.items() if k not in (LEAN, BOB_VX)]
        again = hpct.load(target, overrides=[*SHORT, *variant], seed=row.seed).run()
        assert comparable(dict(again.metrics)) == comparable(row.metrics)


def test_an_interrupted_trial_is_asked_again_and_the_count_continues(
        studied: dict[str, Any]) -> None:
    store = studied["tmp"] / "resume.sqlite"
    study.run_study(small(2), store, Inline(), 1)  # type: ignore[arg-type]
    s = study.open_study(small(2), store)
    left = s.ask(study.distributions(small(2), study.import_optuna()))  # a killed trial
    rep = study.run_study(small(4), store, Inline(), 1)  # type: ignore[arg-type]
    assert rep.previous == 2 and rep.recovered == 1
    assert [t.number for t in rep.finished] == [3, 4]
    assert rep.finished[0].params == left.params
    states = {t.number: t.state.name for t in trials_of(store)}
    assert states[left.number] == "FAIL" and len(study.finished_trials(s)) == 4


def test_sigkill_mid_study_then_resume_continues_the_trial_count(tmp_path: Path) -> None:
    store = tmp_path / "killed.sqlite"
    cmd = [sys.executable, "-m", "hpct", "tune", str(CONFIG), "--param", f"{LEAN}=4:9",
           "--minimize", "controllers.bob_x.rms_error", "--over", OVER[0], "--over", OVER[1],
           "--set", "timing.duration=3", "--set", "disturbances=[]", "--no-claims", "--trials",
           "40", "--store",
           str(store), "-q"]
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True)
    try:
        deadline = time.time() + 60
        while time.time() < deadline and proc.poll() is None:
            with contextlib.suppress(sqlite3.Error), sqlite3.connect(store) as db:
                if db.execute("SELECT count(*) FROM trials WHERE state = 'COMPLETE'"
                              ).fetchone()[0] >= 2:
                    break
            time.sleep(0.05)
        assert proc.poll() is None, proc.stderr.read().decode() if proc.stderr else ""
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    before = [t for t in trials_of(store) if t.user_attrs.get("hpct_done")]
    assert 2 <= len(before) < 40
    res = runner.invoke(_app(), [
        "tune", str(CONFIG), "--param", f"{LEAN}=4:9", "--minimize",
        "controllers.bob_x.rms_error", "--over", OVER[0], "--over", OVER[1], "--set",
        "timing.duration=3", "--set", "disturbances=[]", "--no-claims", "--trials",
        str(len(before) + 1), "--store",
        str(store), "-q"])
    assert res.exit_code == 0, res.output
    assert f"{len(before)} were already done" in res.stderr
    after = [t for t in trials_of(store) if t.user_attrs.get("hpct_done")]
    assert len(after) == len(before) + 1
    assert after[-1].number > before[-1].number
    assert [t.params for t in after[:-1]] == [t.params for t in before]


@pytest.mark.slow
def test_a_trial_on_ray_gives_the_local_metrics(studied: dict[str, Any]) -> None:
    pytest.importorskip("ray")
    from hpct.sweep.executors import RayExecutor

    tmp = studied["tmp"]
    local = study.run_study(small(1, baseline=True), tmp / "l.sqlite", LocalExecutor(1), 1)
    ray = study.run_study(small(1, baseline=True), tmp / "r.sqlite", RayExecutor(2), 2)
    assert local.finished[0].params == ray.finished[0].params
    assert local.finished[0].value == ray.finished[0].value
    with Store(tmp / "l.sqlite", create=False) as a, Store(tmp / "r.sqlite", create=False) as b:
        ra, rb = {r.run_id: r for r in a.runs()}, {r.run_id: r for r in b.runs()}
    assert set(ra) == set(rb) and len(ra) == 2
    for rid, row in ra.items():
        assert comparable(row.metrics) == comparable(rb[rid].metrics)
