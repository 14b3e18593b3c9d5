"""Sweep integrity and limits (issue 14): a sweep runs the config text it started with,
sizes are refused from the axis specs, names are checked before the first run, and
``hpct results`` never writes to what it reads."""

from __future__ import annotations

import sqlite3
import time
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

import hpct
from hpct.cli import app
from hpct.sweep import plan as plan_mod
from hpct.sweep import source as source_mod
from hpct.sweep.errors import SweepError
from hpct.sweep.executors import LocalExecutor
from hpct.sweep.plan import build
from hpct.sweep.runner import pending, run_sweep
from hpct.sweep.store import Store

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "configs" / "two_level.yaml"
RHO = "levels.velocity.defaults.kp"
runner = CliRunner()


def sweep_cli(*args: str) -> Any:
    res = runner.invoke(app, ["sweep", *args])
    assert res.exception is None or isinstance(res.exception, SystemExit), res.exception
    return res


def plain(metrics: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in metrics.items() if k != "wall_time"}


@pytest.mark.parametrize("change", ["edit", "delete"])
def test_changing_the_config_during_a_sweep_changes_no_stored_number(
        change: str, tmp_path: Path) -> None:
    """Workers re-read the path: runs after an edit were stored as the original's."""
    config = tmp_path / "two_level.yaml"
    original = CONFIG.read_text()
    config.write_text(original)
    sw = build(config, grid=[f"{RHO}=2,3,4"], sets=["timing.duration=3"])
    store = tmp_path / "s.sqlite"

    def listener(event: str, spec: Any, outcome: Any) -> None:
        if event == "start" and config.exists():  # the first run has started
            if change == "edit":
                config.write_text(original.replace("kp: 1.0}", "kp: 3.0}"))
            else:
                config.unlink()

    report = run_sweep(sw, store, LocalExecutor(1), listener=listener)
    assert report.ok == 3, report.failures
    config.write_text(original)  # restored: nothing to redo
    again = build(config, grid=[f"{RHO}=2,3,4"], sets=["timing.duration=3"])
    with Store(store, create=False) as st:
        assert pending(again, st) == []
        rows = {r.run_id: r for r in st.runs()}
    for spec in sw.runs:
        fresh = hpct.load(config, overrides=list(spec.overrides), seed=spec.seed).run()
        stored = rows[spec.run_id].metrics
        assert stored is not None
        assert plain(stored)["controllers"] == plain(fresh.metrics)["controllers"]


def _foreign_store(tmp_path: Path) -> Path:
    """An SQLite file that is not a sweep store."""
    foreign = tmp_path / "foreign.sqlite"
    db = sqlite3.connect(foreign)
    db.execute("CREATE TABLE t (x)")
    db.commit()
    db.close()
    return foreign


def test_results_never_creates_or_converts_a_file(tmp_path: Path) -> None:
    foreign = _foreign_store(tmp_path)
    empty = tmp_path / "empty.sqlite"
    empty.touch()
    for path, message in ((foreign, "not a sweep store"), (empty, "empty")):
        before = path.read_bytes()
        res = runner.invoke(app, ["results", str(path)])
        assert res.exit_code == 2 and message in res.output, res.output
        assert res.output.startswith(f"{path}:1:1: ") and res.output.count("\n") == 1
        assert path.read_bytes() == before
        assert not Path(f"{path}-wal").exists() and not Path(f"{path}-shm").exists()
    mode = sqlite3.connect(foreign).execute("PRAGMA journal_mode").fetchone()[0]
    assert mode == "delete"


def test_a_sweep_refuses_a_foreign_store(tmp_path: Path) -> None:
    foreign = _foreign_store(tmp_path)
    before = foreign.read_bytes()
    res = sweep_cli(str(CONFIG), "--grid", f"{RHO}=2", "--store", str(foreign), "-q")
    assert res.exit_code == 2 and "not a sweep store" in res.output, res.output
    assert foreign.read_bytes() == before


def test_misspelled_metric_is_refused_before_the_first_run(tmp_path: Path) -> None:
    store = tmp_path / "m.sqlite"
    res = sweep_cli(str(CONFIG), "--grid", f"{RHO}=2", "--store", str(store), "-q",
                    "--metric", "controllers.x.setling_time")
    assert res.exit_code == 2
    assert "did you mean 'settling_time'" in res.output and res.output.count("\n") == 1
    assert not store.exists()
    res = sweep_cli(str(CONFIG), "--grid", f"{RHO}=2", "--store", str(store), "-q",
                    "--metric", "analysis.dominant_time_constant")
    assert res.exit_code == 2 and "need --analysis" in res.output


def test_zero_workers_is_refused(tmp_path: Path) -> None:
    store = tmp_path / "w.sqlite"
    res = sweep_cli(str(CONFIG), "--grid", f"{RHO}=2", "--store", str(store), "--workers", "0")
    assert res.exit_code == 2 and res.output == "--workers:1:1: must be >= 1, got 0\n"
    assert not store.exists()


def test_a_huge_range_is_refused_before_it_is_expanded() -> None:
    t0 = time.perf_counter()
    with pytest.raises(SweepError, match=r"1e\+12 values; a sweep has at most 1,000,000"):
        build(CONFIG, grid=[f"{RHO}=range(0,1e12,1)"])
    with pytest.raises(SweepError, match=r"at most 1,000,000"):
        build(CONFIG, grid=[f"{RHO}=linspace(1,2,1e9)"])
    with pytest.raises(SweepError, match=r"1,000,000 points x 2 seeds"):
        build(CONFIG, grid=[f"{RHO}=range(0,1000,1)", "levels.position.controllers.x.kp="
                            "range(0,1000,1)"], seeds=2)
    with pytest.raises(SweepError, match=r"the limit is 1,000,000 runs"):
        build(CONFIG, random=[f"{RHO}=uniform(1,2)"], samples=10**12)
    assert time.perf_counter() - t0 < 5.0


def test_a_large_grid_is_not_validated_point_by_point(monkeypatch: pytest.MonkeyPatch) -> None:
    calls = []
    real = source_mod.load_checked

    def counting(*args: Any, **kwargs: Any) -> Any:
        calls.append(args)
        return real(*args, **kwargs)

    monkeypatch.setattr(source_mod, "load_checked", counting)
    sw = build(CONFIG, grid=[f"{RHO}=linspace(1,10,10)",
                             "levels.position.controllers.x.kp=linspace(0.5,2,10)"])
    assert len(sw.runs) == 100
    assert len(calls) <= 1 + 1 + 4 * 2  # the base config, the first point, each axis's ends
    # a bad value at an axis's end is still found before running
    with pytest.raises(SweepError, match=r"point .*=-1.*greater than or equal to 0"):
        build(CONFIG, grid=["levels.position.controllers.x.d_filter=linspace(1,-1,100)"])


def test_seeds_beyond_int64_are_refused_when_planned(tmp_path: Path) -> None:
    """Every sweep crashed at its first finished run (SQLite INTEGER overflow)."""
    with pytest.raises(SweepError, match=r"beyond 2\^63-1"):
        build(CONFIG, grid=[f"{RHO}=2"], sets=["seed=9223372036854775807"], seeds=2)
    file = tmp_path / "s.yaml"
    file.write_text(f"config: {CONFIG}\naxes: {{{RHO}: [2]}}\nseeds: [1, 9223372036854775808]\n")
    with pytest.raises(SweepError, match=r"outside 0 \.\. 2\^63-1"):
        build(sweep_file=file)


def test_non_finite_axis_values_are_refused() -> None:
    for spec in ("1,.nan", "[1, .inf]"):
        with pytest.raises(SweepError, match=r"not finite"):
            build(CONFIG, grid=[f"{RHO}={spec}"])


@pytest.mark.parametrize(("text", "message"), [
    ("config: two_level\naxis: {a: [1, 2]}\n", r"s\.yaml:2:1: axis: unknown key \(did you "
     r"mean 'axes'\?\)"),
    ("config: two_level\naxes: {a: [1, 2}\n", r"s\.yaml:2:16: YAML: expected ',' or '\]'"),
    ("config: two_level\naxes: !!python/object/apply:os.system [x]\n", r"tag not allowed"),
])
def test_a_broken_sweep_file_says_what_is_wrong(text: str, message: str,
                                                tmp_path: Path) -> None:
    """Both said only 'nothing to sweep'."""
    import re

    file = tmp_path / "s.yaml"
    file.write_text(text)
    res = sweep_cli(str(file), "--dry-run")
    assert res.exit_code == 2 and res.output.count("\n") == 1, res.output
    assert re.search(message, res.output), res.output
    assert "nothing to sweep" not in res.output


def test_dry_run_creates_no_store(tmp_path: Path) -> None:
    store = tmp_path / "d.sqlite"
    res = sweep_cli(str(CONFIG), "--grid", f"{RHO}=2,3", "--store", str(store), "--dry-run")
    assert res.exit_code == 0 and res.output.count("todo") == 2, res.output
    assert not store.exists()


def test_run_ids_are_unchanged() -> None:
    """Stores made before keep their runs: the same ids for the same runs."""
    assert plan_mod.run_id("h", (), {"k": 2}, 0) == "046abe90eb82fc1da340"
    ids = plan_mod.RunIds("h", ("a=1",), True)
    for point in ({"k": 2}, {"k": 2.5, "j": "x"}, {"k": [1, 2]}, {"k": True}, {"k": None}):
        assert ids(point, 3) == plan_mod.run_id("h", ("a=1",), point, 3, True)


def test_unknown_or_wildcard_sweep_ids_are_errors(tmp_path: Path) -> None:
    store = tmp_path / "s.sqlite"
    with Store(store) as st:
        st.save_plan("abc123", {"runs": [], "points": [], "axes": [], "metrics": []})
    zzz = f"--sweep:1:1: no sweep 'zzz' recorded in {store} (sweeps: abc123)"
    for sweep_id, message in (("zzz", zzz),
                              ("%", "--sweep:1:1: no sweep '%' recorded"),
                              ("_", "--sweep:1:1: no sweep '_' recorded")):
        res = runner.invoke(app, ["results", str(store), "--sweep", sweep_id])
        assert res.exit_code == 2 and message in res.output, res.output


def test_a_store_that_cannot_be_written_is_a_clear_error(tmp_path: Path) -> None:
    store = tmp_path / "s.sqlite"
    with Store(store) as st:
        st.db.execute("PRAGMA query_only = ON")  # as a read-only file or a full disk refuses
        with pytest.raises(SweepError, match=r"s\.sqlite:1:1: cannot write to the store"):
            st.save_plan("x", {})
        with pytest.raises(SweepError, match=r"cannot write to the store"):
            st.record(run_id="r", sweep_id="x", point_index=0, seed_index=0, point={}, seed=0,
                      status="ok", run_status="ok", metrics={}, wall_time=1.0, error=None,
                      detail=None, worker=None, started=None)


def test_too_many_seeds_per_point_are_refused() -> None:
    with pytest.raises(SweepError, match=r"at most 100,000 seeds per point"):
        build(CONFIG, grid=[f"{RHO}=2"], seeds=200_000)


@pytest.mark.parametrize("timeout", ["nan", "inf", "0"])
def test_timeout_must_be_finite_and_positive(timeout: str, tmp_path: Path) -> None:
    res = sweep_cli(str(CONFIG), "--grid", f"{RHO}=2", "--timeout", timeout,
                    "--store", str(tmp_path / "t.sqlite"))
    assert res.exit_code == 2 and res.output.startswith("--timeout:1:1: must be a positive number")


def test_the_plan_records_the_code_version(tmp_path: Path) -> None:
    sw = build(CONFIG, grid=[f"{RHO}=2"])
    assert sw.plan()["hpct_version"] == hpct.__version__
    assert sw.plan()["config_text"] == CONFIG.read_text()


def test_a_store_of_another_code_version_is_not_resumed(tmp_path: Path) -> None:
    """Run ids hash the config, overrides, point and seed, not the code: resuming with
    another hpct would have mixed two versions' numbers under the same ids."""
    store = tmp_path / "v.sqlite"
    args = (str(CONFIG), "--grid", f"{RHO}=2,4", "--set", "timing.duration=1", "--workers",
            "1", "--store", str(store), "-q")
    assert sweep_cli(*args).exit_code == 0
    db = sqlite3.connect(store)
    db.execute("UPDATE sweeps SET plan = json_set(plan, '$.hpct_version', '0.0.1')")
    db.commit()
    db.close()
    before = store.read_bytes()
    for extra in ((), ("--dry-run",)):
        res = sweep_cli(*args, *extra)
        assert res.exit_code == 2 and res.output.count("\n") == 1, res.output
        assert res.output.startswith(f"{store}:1:1: its runs were computed by hpct 0.0.1 "
                                     f"and this is hpct {hpct.__version__}"), res.output
    assert store.read_bytes() == before
    assert runner.invoke(app, ["results", str(store)]).exit_code == 0
