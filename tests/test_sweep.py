"""hpct sweep: axes, store, resume after SIGKILL, dead workers, Ray = local, results CLI.

Every sweep here runs the real two-level point-mass config (shortened to a few seconds of
simulated time) in real worker processes.
"""

from __future__ import annotations

import csv
import math
import os
import re
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from hpct.sweep import summary
from hpct.sweep.axes import Axis, expand, format_value, parse_axis
from hpct.sweep.errors import SweepError
from hpct.sweep.executors import DIE_ENV, SIGNAL_ENV, LocalExecutor
from hpct.sweep.plan import build, run_id
from hpct.sweep.runner import run_sweep
from hpct.sweep.store import Store

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "configs" / "two_level.yaml"
RHO = "levels.velocity.defaults.kp"
SHORT = ["timing.duration=4"]


def small(values: str, *, sets: list[str] | None = None, seeds: int | None = None) -> Any:
    return build(CONFIG, grid=[f"{RHO}={values}"], sets=SHORT + (sets or []), seeds=seeds)


def table(store: Path, metrics: list[str]) -> list[dict[str, Any]]:
    with Store(store, create=False) as st:
        _, plan = st.plan()
        rows = st.runs([r[0] for r in plan["runs"]])
    return summary.table_records(summary.summarise(plan, rows, metrics))


def rows_by_id(store: Path) -> dict[str, Any]:
    with Store(store, create=False) as st:
        return {r.run_id: r for r in st.runs()}


def comparable(metrics: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in metrics.items() if k != "wall_time"}


# --------------------------------------------------------------------------- axes, plan


def test_axis_forms() -> None:
    assert parse_axis("a.b=1,2,3").values == (1, 2, 3)
    assert parse_axis("a=range(0, 10, 3)").values == (0, 3, 6, 9)
    assert parse_axis("a=range(0.5, 1.75, 0.25)").values == (0.5, 0.75, 1.0, 1.25, 1.5)
    assert parse_axis("a=linspace(0, 1, 11)").values[3] == 0.3
    assert parse_axis("a=[1,2],[3,4]").values == ([1, 2], [3, 4])
    assert parse_axis("a=x,y").values == ("x", "y")
    rnd = parse_axis("a=uniform(2, 3)", random=True)
    assert rnd.kind == "random"
    for bad, random in [("a", False), ("a=", False), ("a=linspace(0,1)", False),
                        ("a=range(0,1,0)", False), ("a=uniform(3,2)", True),
                        ("a=uniform(0,1)", False), ("a=1,2", True), ("a=foo(1)", False)]:
        with pytest.raises(SweepError):
            parse_axis(bad, random=random)


def test_format_value_round_trips_through_yaml() -> None:
    import yaml

    for v in [1, 2.5, 1e-05, -0.0, 1e20, True, "abc", "1.0", [1, 2.5], {"a": 1}]:
        assert yaml.safe_load(format_value(v)) == v


def test_expansion_is_deterministic_and_random_draws_stable() -> None:
    axes = [parse_axis("a=1,2"), parse_axis("b=x,y,z"), parse_axis("c=uniform(0,1)", random=True)]
    pts = expand(axes, 4, seed=7)
    assert len(pts) == 2 * 3 * 4
    assert pts == expand(axes, 4, seed=7)
    assert [p["a"] for p in pts[:12]] == [1] * 12  # first axis slowest
    assert pts[0]["c"] != pts[1]["c"]
    # a random axis keeps its draws when another axis is added or the order changes
    alone = expand([axes[2]], 4, seed=7)
    assert [p["c"] for p in alone] == [p["c"] for p in pts[:4]]
    assert [p["c"] for p in expand([axes[2]], 4, seed=8)] != [p["c"] for p in alone]
    with pytest.raises(SweepError):
        expand(axes, None, seed=0)
    with pytest.raises(SweepError):
        expand([Axis("a", "1", "grid", (1,)), Axis("a", "2", "grid", (2,))], None, 0)


def test_run_ids_and_seeds() -> None:
    sw = small("1,2", seeds=3)
    assert [r.seed for r in sw.runs[:3]] == [0, 1, 2]  # config seed 0, then +1, +2
    assert len({r.run_id for r in sw.runs}) == 6
    assert sw.runs == small("1,2", seeds=3).runs
    # 2 and 2.0 are the same run; another seed or fixed override is another run
    assert run_id("h", (), {"k": 2}, 0) == run_id("h", (), {"k": 2.0}, 0)
    assert run_id("h", (), {"k": 2}, 0) != run_id("h", (), {"k": 2}, 1)
    assert run_id("h", (), {"k": 2}, 0) != run_id("h", ("x=1",), {"k": 2}, 0)
    assert sw.runs[0].overrides == (*SHORT, f"{RHO}=1")


def test_bad_points_are_rejected_before_running() -> None:
    with pytest.raises(SweepError, match="kpp"):
        build(CONFIG, grid=["levels.velocity.defaults.kpp=1,2"])
    with pytest.raises(SweepError, match="no item named"):
        build(CONFIG, grid=["levels.nolevel.defaults.kp=1"])
    with pytest.raises(SweepError, match="--seeds"):
        build(CONFIG, grid=["seed=1,2"])


def test_sweep_files_name_config_axes_seeds_metrics(tmp_path: Path) -> None:
    for name in ("rho", "alpha", "rho_band", "linkage_noise"):
        sw = build(sweep_file=ROOT / "sweeps" / f"{name}.yaml")
        assert sw.name == name and sw.runs and sw.metrics
    rho = build(sweep_file=ROOT / "sweeps" / "rho.yaml")
    assert rho.config == CONFIG.resolve()
    assert [a.path for a in rho.axes] == [RHO]
    assert 4.0 in rho.axes[0].values and 2.5 in rho.axes[0].values
    alpha = build(sweep_file=ROOT / "sweeps" / "alpha.yaml")
    assert {1.0, 0.0, -0.9, -1.0, -1.5} <= set(alpha.axes[0].values)
    noise = build(sweep_file=ROOT / "sweeps" / "linkage_noise.yaml")
    assert noise.seeds == tuple(range(20)) and len(noise.runs) == 20 * len(noise.points)
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"config: {CONFIG}\naxes: {{a: 1}}\nsedes: 3\n")
    with pytest.raises(SweepError, match="sedes"):
        build(sweep_file=bad)


# --------------------------------------------------------------------------- local runs


@pytest.mark.slow
def test_local_sweep_resumes_and_records_divergence(tmp_path: Path) -> None:
    store = tmp_path / "s.sqlite"
    sw = small("-20,2,4")
    rep = run_sweep(sw, store, LocalExecutor(2))
    assert (rep.ran, rep.ok, rep.failed) == (3, 2, 1)
    rows = rows_by_id(store)
    bad = rows[sw.runs[0].run_id]
    assert bad.status == "failed" and bad.run_status == "diverged"
    assert bad.error is not None and bad.error.startswith("diverged")
    good = rows[sw.runs[2].run_id]
    assert good.status == "ok" and good.metrics is not None
    assert good.metrics["controllers"]["x"]["settling_time"] == pytest.approx(2.917, abs=0.01)
    assert good.wall_time and good.wall_time > 0
    # again: the two ok runs are skipped, the diverged one is run again
    rep2 = run_sweep(sw, store, LocalExecutor(2))
    assert (rep2.skipped, rep2.ran, rep2.failed) == (2, 1, 1)
    assert rows_by_id(store)[sw.runs[2].run_id].finished == good.finished
    assert rows_by_id(store)[sw.runs[0].run_id].attempts == 2


@pytest.mark.slow
def test_fail_fast_stops_and_timeout_fails_one_run(tmp_path: Path) -> None:
    sw = small("-20,2,4")
    rep = run_sweep(sw, tmp_path / "ff.sqlite", LocalExecutor(1), fail_fast=True)
    assert rep.stopped and rep.ran == 1 and rep.failed == 1
    assert len(rows_by_id(tmp_path / "ff.sqlite")) == 1
    long = build(CONFIG, grid=[f"{RHO}=4"], sets=["timing.duration=400"])
    rep = run_sweep(long, tmp_path / "to.sqlite", LocalExecutor(1, timeout=1.0))
    row = next(iter(rows_by_id(tmp_path / "to.sqlite").values()))
    assert rep.failed == 1 and row.run_status == "timeout" and "timed out" in (row.error or "")


@pytest.mark.slow
def test_analysis_metrics_put_the_fastest_pole_at_rho_4(tmp_path: Path) -> None:
    sw = build(CONFIG, grid=[f"{RHO}=2,4,8"], sets=SHORT, analysis=True)
    assert sw.runs[0].run_id != small("2,4,8").runs[0].run_id  # other metrics: other run
    run_sweep(sw, tmp_path / "a.sqlite", LocalExecutor(2))
    rows = table(tmp_path / "a.sqlite", ["analysis.dominant_time_constant"])
    tau = {r["point"][RHO]: r["analysis.dominant_time_constant"][1] for r in rows}
    assert tau[4] == pytest.approx(0.5, rel=1e-6)  # double root at -2 k
    assert tau[2] == pytest.approx(1.0, rel=1e-6) and tau[8] > 0.5


@pytest.mark.slow
@pytest.mark.parametrize("sig", ["KILL", "SEGV"])
def test_a_dying_worker_fails_only_its_run(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                           sig: str) -> None:
    monkeypatch.setenv(DIE_ENV, f"{RHO}=2")
    monkeypatch.setenv(SIGNAL_ENV, sig)
    sw = small("1,2,4,8")
    store = tmp_path / "die.sqlite"
    rep = run_sweep(sw, store, LocalExecutor(2))
    rows = rows_by_id(store)
    assert len(rows) == 4 and rep.ok == 3 and rep.failed == 1
    dead = rows[sw.runs[1].run_id]
    assert dead.status == "failed" and dead.run_status == "died"
    assert dead.error == f"worker killed by SIG{sig}"
    for r in (sw.runs[0], sw.runs[2], sw.runs[3]):
        assert rows[r.run_id].status == "ok"
        assert rows[r.run_id].metrics["status"] == "ok"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie is dead too
        return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except OSError:
        return False


@pytest.mark.slow
def test_sigkill_mid_sweep_then_resume_keeps_finished_runs(tmp_path: Path) -> None:
    store = tmp_path / "killed.sqlite"
    grid = f"{RHO}=linspace(1, 12, 14)"
    sets = ["timing.duration=6"]
    cmd = [sys.executable, "-m", "hpct.sweep", "sweep", str(CONFIG), "--grid", grid,
           "--set", sets[0], "--workers", "2", "--store", str(store), "-q"]
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True)
    try:
        deadline = time.time() + 60
        done = 0
        while time.time() < deadline and proc.poll() is None:
            if store.exists():
                with sqlite3.connect(store) as db:
                    try:
                        done = db.execute("SELECT count(*) FROM runs").fetchone()[0]
                    except sqlite3.OperationalError:
                        done = 0
                if done >= 4:
                    break
            time.sleep(0.02)
        assert proc.poll() is None, proc.stderr.read().decode() if proc.stderr else ""
        proc.send_signal(signal.SIGKILL)  # the sweep process only: its workers must follow
        proc.wait(timeout=10)
    finally:
        with __import__("contextlib").suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    before = rows_by_id(store)
    assert 4 <= len(before) < 14, f"kill landed at {len(before)} of 14 runs"
    assert all(r.status == "ok" and r.attempts == 1 for r in before.values())
    workers = {int(r.worker.rsplit(":", 1)[1]) for r in before.values() if r.worker}
    time.sleep(0.5)
    assert not any(_alive(pid) for pid in workers), "workers outlived the killed sweep"

    sw = build(CONFIG, grid=[grid], sets=sets)
    rep = run_sweep(sw, store, LocalExecutor(2))
    assert rep.skipped == len(before) and rep.ran == 14 - len(before) and rep.failed == 0
    after = rows_by_id(store)
    assert len(after) == 14
    for rid, row in before.items():  # kept, not recomputed
        assert after[rid].finished == row.finished and after[rid].attempts == 1
        assert after[rid].metrics == row.metrics

    fresh = tmp_path / "fresh.sqlite"
    run_sweep(sw, fresh, LocalExecutor(2))
    metrics = ["controllers.x.settling_time", "controllers.x.rms_error", "plant.max_abs_x"]
    assert table(store, metrics) == table(fresh, metrics)


# --------------------------------------------------------------------------- ray


@pytest.mark.slow
def test_ray_executor_matches_local(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("ray")
    from hpct.sweep.executors import RayExecutor

    sw = small("1,2,4,8", seeds=2)
    run_sweep(sw, tmp_path / "local.sqlite", LocalExecutor(2))
    monkeypatch.setenv(DIE_ENV, f"{RHO}=8")  # ray must survive a dead worker, too
    rep = run_sweep(sw, tmp_path / "ray.sqlite", RayExecutor(2))
    local, ray_rows = rows_by_id(tmp_path / "local.sqlite"), rows_by_id(tmp_path / "ray.sqlite")
    assert rep.ok == 6 and rep.failed == 2
    for r in sw.runs:
        if r.point[RHO] == 8:
            assert ray_rows[r.run_id].status == "failed"
            assert ray_rows[r.run_id].run_status == "died"
            continue
        assert ray_rows[r.run_id].status == "ok"
        assert comparable(ray_rows[r.run_id].metrics) == comparable(local[r.run_id].metrics)


# --------------------------------------------------------------------------- CLI


def _app() -> Any:
    from hpct.cli import app

    return app


@pytest.mark.slow
def test_cli_sweep_results_export_plot(tmp_path: Path) -> None:
    runner = CliRunner()
    app = _app()
    store = tmp_path / "cli.sqlite"
    args = ["sweep", str(CONFIG), "--grid", f"{RHO}=2,4", "--grid",
            "levels.position.controllers.x.kp=1,2", "--set", SHORT[0], "--seeds", "2",
            "--workers", "2", "--store", str(store), "-q", "-m", "controllers.x.rms_error"]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    assert "rms_error" in res.output and "2/2" in res.output
    res = runner.invoke(app, args)  # everything done: nothing runs
    assert res.exit_code == 0 and "ran 0" in res.output

    csv_path, png = tmp_path / "runs.csv", tmp_path / "heat.png"
    res = runner.invoke(app, ["results", str(store), "--export", str(csv_path),
                              "--plot", "controllers.x.settling_time", "--out", str(png)])
    assert res.exit_code == 0, res.output
    rows = list(csv.DictReader(csv_path.open()))
    assert len(rows) == 8 and {RHO, "seed", "status", "controllers.x.rms_error"} <= set(rows[0])
    assert png.stat().st_size > 5000 and "heatmap" in res.output
    line = tmp_path / "line.png"
    res = runner.invoke(app, ["results", str(store), "--plot", "controllers.x.rms_error",
                              "--x", RHO, "--out", str(line)])
    assert res.exit_code == 0 and line.stat().st_size > 5000 and "line" in res.output
    pq = tmp_path / "runs.parquet"
    res = runner.invoke(app, ["results", str(store), "--export", str(pq)])
    assert res.exit_code == 0
    import pandas as pd

    frame = pd.read_parquet(pq)
    assert len(frame) == 8
    assert frame["controllers.x.rms_error"].notna().all()
    assert not math.isnan(float(frame["controllers.x.rms_error"].iloc[0]))


@pytest.mark.slow  # a real process or a full run: CI runs it, the quick set does not
def test_cli_exit_codes(tmp_path: Path) -> None:
    runner = CliRunner()
    app = _app()
    store = tmp_path / "e.sqlite"
    res = runner.invoke(app, ["sweep", str(CONFIG), "--grid", f"{RHO}=-20,4", "--set", SHORT[0],
                              "--workers", "1", "--store", str(store), "-q"])
    assert res.exit_code == 1 and "diverged" in res.output
    missing = tmp_path / "missing.yaml"
    for bad, where in (
            (["sweep", str(CONFIG), "--grid", f"{RHO}=linspace(1,2)"], "--grid:1:1: "),
            (["sweep", str(CONFIG), "--grid", f"{RHO}=1", "--grid",
              "levels.velocity.defaults.kpp=1"], "--grid:2:1: .*kpp"),
            (["sweep", str(CONFIG)], "--grid:1:1: nothing to sweep"),
            (["sweep", str(missing), "--grid", f"{RHO}=1"], re.escape(f"{missing}:1:1: ")),
            (["sweep", str(CONFIG), "--grid", f"{RHO}=1", "--executor", "slurm"],
             "--executor:1:1: "),
            (["sweep", str(CONFIG), "--grid", f"{RHO}=1", "--metric", "controllers.x.rms_error",
              "--metric", "controllers.x.nope"], "--metric:2:1: "),
            (["sweep", str(CONFIG), "--grid", f"{RHO}=1", "--set", "timing.duration=-1"],
             "--set:1:1: timing.duration"),
            (["sweep", str(CONFIG), "--grid", f"{RHO}=1", "--seeds", "0"], "--seeds:1:1: "),
            (["results", str(tmp_path / "none.sqlite")],
             re.escape(f"{tmp_path / 'none.sqlite'}:1:1: no sweep store")),
            (["results", str(store), "--metric", "controllers.x.no_such"], "--metric:1:1: "),
            (["results", str(store), "--export", str(tmp_path / "x.xlsx")], "--export:1:1: "),
            (["results", str(store), "--plot", "controllers.x.rms_error", "--x", "nope"],
             "--x:1:1: "),
            (["results", str(store), "--sweep", "nope"], "--sweep:1:1: ")):
        res = runner.invoke(app, bad)
        assert res.exit_code == 2, (bad, res.output)
        assert res.output.count("\n") == 1 and re.match(where, res.output), (bad, res.output)
        assert "Traceback" not in res.output


# --------------------------------------------------------------------------- the paper's sweeps

ALPHA = "levels.legs.linkage.matrix.height.x_rate"


@pytest.mark.slow
def test_alpha_sweep_file_shows_the_four_regimes(tmp_path: Path) -> None:
    """sweeps/alpha.yaml, as shipped: 1 and 0 return, -0.9 is slower than 0, -1 leaves the
    height push uncorrected, -1.5 diverges (recorded failed)."""
    store = tmp_path / "alpha.sqlite"
    sw = build(sweep_file=ROOT / "sweeps" / "alpha.yaml")
    run_sweep(sw, store, LocalExecutor(2))
    keys = ["controllers.height.settling_time", "controllers.height.final_error"]
    rows = {r["point"][ALPHA]: r for r in table(store, keys)}
    settle = {a: rows[a][keys[0]][1] for a in rows}
    final = {a: rows[a][keys[1]][1] for a in rows}
    assert final[1.0] < 1e-3 and final[0.0] < 1e-3
    assert settle[1.0] < settle[0.0] and settle[-0.9] > 5 * settle[0.0]
    assert final[-1.0] == pytest.approx(0.1, abs=1e-6)
    diverged = [r for r in rows_by_id(store).values() if r.run_status == "diverged"]
    assert [r.point[ALPHA] for r in diverged] == [-1.5]


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured with sweeps/rho.yaml: the 2 % settling time is smallest at rho = 2.5 "
    "(2.33 s), not near 4 (2.92 s); the dominant time constant is smallest at 4 "
    "(test_analysis_metrics_put_the_fastest_pole_at_rho_4)",
)
def test_rho_sweep_file_settles_fastest_near_4(tmp_path: Path) -> None:
    store = tmp_path / "rho.sqlite"
    run_sweep(build(sweep_file=ROOT / "sweeps" / "rho.yaml"), store, LocalExecutor(2))
    key = "controllers.x.settling_time"
    rows = [(r["point"][RHO], r[key][1]) for r in table(store, [key]) if r[key][1] is not None]
    best = min(rows, key=lambda pv: pv[1])[0]
    assert 3.5 <= best <= 5.0


def test_claims_as_sweep_metrics() -> None:
    """`passed` (every claim held) and `expectations.I.value|passed` name a config's claims;
    an index past the config's claims, or another key, stops the sweep before it runs."""
    pendulum = ROOT / "configs" / "pendulum.yaml"
    ok = ["passed", "expectations.4.value", "expectations.0.passed"]
    assert build(pendulum, grid=["plant.params.bob_mass=0.1"], metrics=ok).metrics == tuple(ok)
    for bad, message in (("expectations.8.value", "states 8 claims"),
                         ("expectations.4.claim", "use expectations.I.value"),
                         ("expectations.x.value", "use expectations.I.value")):
        with pytest.raises(SweepError, match=message):
            build(pendulum, grid=["plant.params.bob_mass=0.1"], metrics=[bad])


def test_a_pool_worker_is_sent_the_config_text_once() -> None:
    """The config text goes to each worker with its first task only (issue 16: it was
    copied into every task); the worker keeps it for the tasks that follow."""
    from hpct.sweep.executors import _Worker

    class Pipe:
        def __init__(self) -> None:
            self.sent: list[dict] = []

        def send(self, task: dict) -> None:
            self.sent.append(task)

    pipe = Pipe()
    worker = _Worker(proc=None, conn=pipe)
    task = {"run_id": "a", "text": "name: x", "text_id": "h1", "overrides": []}
    worker.send(task)
    worker.send({**task, "run_id": "b"})
    worker.send({**task, "run_id": "c", "text": "name: y", "text_id": "h2"})
    assert ["text" in t for t in pipe.sent] == [True, False, True]
    assert task["text"] == "name: x"  # the sweep's own task is left whole


def test_a_pool_worker_gets_its_next_task_before_the_outcome_is_recorded(
        tmp_path: Path) -> None:
    """One worker, three runs: the second starts before the first is recorded (the worker
    never waits on the store); but a failed run, which may stop the sweep, is recorded
    before anything else starts, so fail_fast starts nothing after it."""
    events: list[tuple[str, str]] = []

    def listen(kind: str, spec: Any, outcome: Any) -> None:
        events.append((kind, spec.run_id))

    sw = small("2,4,6")
    rep = run_sweep(sw, tmp_path / "order.sqlite", LocalExecutor(1), listener=listen)
    a, b, c = (r.run_id for r in sw.runs)
    assert rep.ok == 3
    assert events == [("start", a), ("start", b), ("done", a), ("start", c), ("done", b),
                      ("done", c)]
    events.clear()
    sw = small("-20,2")
    rep = run_sweep(sw, tmp_path / "ff.sqlite", LocalExecutor(1), fail_fast=True,
                    listener=listen)
    assert rep.stopped and rep.failed == 1
    assert events == [("start", sw.runs[0].run_id), ("done", sw.runs[0].run_id)]
