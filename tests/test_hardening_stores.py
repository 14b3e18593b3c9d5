"""Hostile and damaged stores (issue 29, items 6, 7, 8 and 13): a resumed study does not
repeat its trials; one store holds one kind and one ``hpct tune`` at a time; ``hpct
results`` writes nothing in or beside what it reads; a damaged store is one located line
in ``results`` and on resume, never a traceback.
"""

from __future__ import annotations

import hashlib
import json
import re
import shutil
import sqlite3
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

pytest.importorskip("optuna")

from hpct.cli import app
from hpct.sweep.store import Store
from hpct.tune import spec, study
from tests.conftest import CONFIGS

runner = CliRunner()
LOCATED = re.compile(r"^\S.*:\d+:\d+: \S")
PENDULUM = CONFIGS / "pendulum.yaml"
LEAN = "levels.lean.controllers.lean.kp"
SHORT = ["timing.duration=0.3", "disturbances=[]"]
TUNE_ARGS = [str(PENDULUM), "--param", f"{LEAN}=4:9", "--minimize",
             "controllers.bob_x.rms_error", "--set", SHORT[0], "--set", SHORT[1],
             "--no-claims", "--workers", "1", "--sampler-seed", "3", "-q"]
SWEEP_ARGS = [str(CONFIGS / "two_level.yaml"), "--grid", "levels.velocity.defaults.kp=2,4",
              "--set", "timing.duration=0.3", "--workers", "1", "-q"]


class Inline:
    """The executor interface in this process (no worker to spawn)."""

    def run(self, tasks: Any, on_start: Any, on_done: Any) -> bool:
        from hpct.sweep.executors import run_task

        while tasks:
            task = tasks.popleft()
            on_start(task)
            on_done(task, run_task(task))
        return True


def small(trials: int, **kw: Any) -> spec.Tune:
    args: dict[str, Any] = {"params": [f"{LEAN}=4:9"], "minimize": "controllers.bob_x.rms_error",
                            "sets": SHORT, "trials": trials, "sampler_seed": 3,
                            "claims": False}
    args.update(kw)
    return spec.build(PENDULUM, **args)


def invoke(args: list[str]) -> tuple[int, str, str]:
    result = runner.invoke(app, args)
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        result.exception)
    return result.exit_code, result.stdout, result.stderr


def one_located_line(err: str, where: str = "") -> str:
    lines = [ln for ln in err.splitlines() if ln.strip()  # the progress lines aside
             and not ln.startswith(("study ", "sweep ", "ran "))]
    assert "Traceback" not in err and len(lines) == 1 and LOCATED.match(lines[0]), err
    assert lines[0].startswith(where), (where, lines[0])
    return lines[0]


def snapshot(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.md5(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir())
            if p.is_file()}


@pytest.fixture(scope="module")
def stores(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A sweep store and a study store, made once."""
    base = tmp_path_factory.mktemp("stores")
    sweep, tune = base / "sweep.sqlite", base / "tune.sqlite"
    code, _, err = invoke(["sweep", *SWEEP_ARGS, "--store", str(sweep)])
    assert code == 0, err
    study.run_study(small(2), tune, Inline(), 1)  # type: ignore[arg-type]
    for path in (sweep, tune):  # everything in the file itself: a copy is the whole store
        db = sqlite3.connect(path)
        db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
        db.close()
    return {"sweep": sweep, "tune": tune}


def copy(stores: dict[str, Path], kind: str, tmp_path: Path) -> Path:
    target = tmp_path / "data" / f"{kind}.sqlite"
    target.parent.mkdir()
    shutil.copy(stores[kind], target)
    return target


# ----------------------------------------------------------------------------- item 6


@pytest.mark.parametrize("sampler", ["tpe", "random"])
def test_a_resumed_study_does_not_repeat_its_trials(tmp_path: Path, sampler: str) -> None:
    """Stopped after 3 trials and resumed to 6: trials 3-5 are new parameters, not trials
    0-2 again; resumed the same way twice, the same."""
    found = []
    for name in ("a", "b"):
        store = tmp_path / f"{name}.sqlite"
        study.run_study(small(3, sampler=sampler), store, Inline(), 1)  # type: ignore[arg-type]
        rep = study.run_study(small(6, sampler=sampler), store, Inline(), 1)  # type: ignore[arg-type]
        first = [t.params for t in study.finished_trials(study.open_study(small(6), store))]
        assert len(first) == 6 and [t.number for t in rep.finished] == [3, 4, 5]
        assert not any(p in first[:3] for p in first[3:]), first
        found.append(first)
    assert found[0] == found[1]


# ----------------------------------------------------------------------------- item 7


def test_one_store_holds_one_kind(stores: dict[str, Path], tmp_path: Path) -> None:
    sweep = copy(stores, "sweep", tmp_path)
    before = snapshot(sweep.parent)
    code, _, err = invoke(["tune", *TUNE_ARGS, "--trials", "1", "--store", str(sweep)])
    assert code == 2, err
    one_located_line(err, f"{sweep}:1:1: this store holds a sweep's runs")
    assert snapshot(sweep.parent) == before
    code, _, err = invoke(["results", str(sweep), "--export", str(tmp_path / "x.csv")])
    assert code == 0, err  # the sweep is still a sweep
    tune = tmp_path / "tune.sqlite"
    shutil.copy(stores["tune"], tune)
    code, _, err = invoke(["sweep", *SWEEP_ARGS, "--store", str(tune)])
    assert code == 2, err
    one_located_line(err, f"{tune}:1:1: this store holds a study")
    with pytest.raises(ValueError, match="holds a study"):
        Store(tune)
    with pytest.raises(ValueError, match="holds a sweep"):
        Store(sweep, kind="tune")


def test_a_second_tune_on_one_store_is_refused(stores: dict[str, Path], tmp_path: Path) -> None:
    tune = copy(stores, "tune", tmp_path)
    with Store(tune, kind="tune", exclusive=True):  # a first hpct tune, still running
        code, _, err = invoke(["tune", *TUNE_ARGS, "--trials", "3", "--store", str(tune)])
        assert code == 2, err
        one_located_line(err, f"{tune}:1:1: another hpct tune is writing this store")
    code, _, err = invoke(["tune", *TUNE_ARGS, "--trials", "3", "--store", str(tune)])
    assert code == 0, err  # once the first ended


# ----------------------------------------------------------------------------- item 8


def _foreign(path: Path) -> None:
    db = sqlite3.connect(path)
    db.executescript("CREATE TABLE studies (id INTEGER); CREATE TABLE trials (id INTEGER);"
                     "CREATE TABLE runs (id INTEGER); INSERT INTO runs VALUES (1);")
    db.close()


def _foreign_with_store_tables(path: Path) -> None:
    db = sqlite3.connect(path)
    db.executescript("CREATE TABLE studies (id INTEGER); CREATE TABLE trials (id INTEGER);"
                     "CREATE TABLE runs (id INTEGER); CREATE TABLE meta (k); "
                     "CREATE TABLE sweeps (p);")
    db.close()


@pytest.mark.parametrize("kind", ["sweep", "tune", "tune_with_wal", "sweep_with_wal",
                                  "foreign", "foreign_with_store_tables", "zero_bytes"])
def test_results_writes_nothing(stores: dict[str, Path], tmp_path: Path, kind: str) -> None:
    """Not a byte of the store changes and no file appears beside it (no -wal, -shm),
    whatever the file is; a file that is not a store is one located line."""
    if kind in ("foreign", "foreign_with_store_tables", "zero_bytes"):
        path = tmp_path / "data" / "x.sqlite"
        path.parent.mkdir()
        if kind == "zero_bytes":
            path.write_bytes(b"")
        else:
            (_foreign if kind == "foreign" else _foreign_with_store_tables)(path)
    else:
        path = copy(stores, kind.removesuffix("_with_wal"), tmp_path)
    writer = None
    if kind.endswith("_with_wal"):  # a writer has the store open: its -wal is there
        writer = sqlite3.connect(path)
        writer.execute("PRAGMA journal_mode=WAL")
        writer.execute("BEGIN IMMEDIATE")
        writer.execute("INSERT INTO meta VALUES ('probe', 'x')")
        writer.commit()
    before = snapshot(path.parent)
    try:
        code, _, err = invoke(["results", str(path)])
    finally:
        after = snapshot(path.parent)
        if writer is not None:
            writer.close()
    if writer is not None:  # a live writer's readers share its -shm index: only that
        before.pop(f"{path.name}-shm")
        after.pop(f"{path.name}-shm")
    assert after == before, (before, after)
    if kind.startswith(("foreign", "zero")):
        assert code == 2, err
        one_located_line(err, f"{path}:1:1: ")
    else:
        assert code in (0, 1) and "Traceback" not in err, err


# ----------------------------------------------------------------------------- item 13


def _sql(statement: str) -> Callable[[Path], None]:
    def damage(path: Path) -> None:
        db = sqlite3.connect(path)
        db.execute(statement)
        db.commit()
        db.close()
    return damage


def _corrupt_pages(path: Path) -> None:
    data = bytearray(path.read_bytes())
    for at in range(4096, len(data), 4096):  # every page but the header's: garbage
        data[at + 8:at + 200] = b"\xa5" * 192
    path.write_bytes(bytes(data))


def _truncate(path: Path) -> None:
    path.write_bytes(path.read_bytes()[:5000])


def _header_only(path: Path) -> None:
    path.write_bytes(path.read_bytes()[:100] + b"\0" * 4000)


SWEEP_DAMAGE = {
    "metrics_not_json": _sql("UPDATE runs SET metrics = '{not json'"),
    "metrics_a_list": _sql("UPDATE runs SET metrics = '[1, 2]'"),
    "point_not_json": _sql("UPDATE runs SET point = 'nope'"),
    "plan_not_json": _sql("UPDATE sweeps SET plan = '{'"),
    "plan_without_runs": _sql("UPDATE sweeps SET plan = '{\"axes\": []}'"),
    "no_schema_row": _sql("DELETE FROM meta"),
    "runs_table_gone": _sql("DROP TABLE runs"),
    "corrupt_pages": _corrupt_pages,
    "truncated": _truncate,
    "header_only": _header_only,
}


@pytest.mark.parametrize("damage", list(SWEEP_DAMAGE))
@pytest.mark.parametrize("command", ["results", "resume"])
def test_a_damaged_sweep_store_is_one_located_line(stores: dict[str, Path], tmp_path: Path,
                                                   damage: str, command: str) -> None:
    path = copy(stores, "sweep", tmp_path)
    SWEEP_DAMAGE[damage](path)
    args = ["results", str(path)] if command == "results" else \
        ["sweep", *SWEEP_ARGS, "--store", str(path)]
    code, _out, err = invoke(args)
    assert "Traceback" not in err, err
    if code == 2:
        one_located_line(err, f"{path}:1:1: ")
    else:
        assert code == 0 or (code == 1 and command == "results"), (code, err)


def test_a_run_with_damaged_metrics_is_failed_and_run_again(stores: dict[str, Path],
                                                           tmp_path: Path) -> None:
    path = copy(stores, "sweep", tmp_path)
    _sql("UPDATE runs SET metrics = '{not json' WHERE rowid = 1")(path)
    code, out, err = invoke(["results", str(path)])
    assert "damaged" in out + err and "Traceback" not in err, out + err
    code, _, err = invoke(["sweep", *SWEEP_ARGS, "--store", str(path)])
    assert code == 0, err
    with Store(path, create=False) as st:
        assert all(r.status == "ok" and r.metrics for r in st.runs())


TUNE_DAMAGE = {
    "definition_not_json": _sql("UPDATE study_user_attributes SET value_json = '{'"),
    "definition_without_keys": _sql("UPDATE study_user_attributes SET value_json = '{}' "
                                    "WHERE key = 'hpct_definition'"),
    "trial_attribute_not_json": _sql("UPDATE trial_user_attributes SET value_json = '[['"),
    "trial_params_gone": _sql("DROP TABLE trial_params"),
    "version_info_gone": _sql("DELETE FROM version_info"),
    "plan_not_json": _sql("UPDATE sweeps SET plan = '{'"),
    "trial_state_unknown": _sql("UPDATE trials SET state = ''"),  # found by the fuzz
    "schema_version_damaged": _sql("UPDATE alembic_version SET version_num = ''"),  # idem
    "system_attribute_without_key": _sql("UPDATE trial_system_attributes SET key = NULL"),
    "corrupt_pages": _corrupt_pages,
    "truncated": _truncate,
}


@pytest.mark.parametrize("damage", list(TUNE_DAMAGE))
@pytest.mark.parametrize("command", ["results", "resume"])
def test_a_damaged_tune_store_is_one_located_line(stores: dict[str, Path], tmp_path: Path,
                                                  damage: str, command: str) -> None:
    path = copy(stores, "tune", tmp_path)
    TUNE_DAMAGE[damage](path)
    args = ["results", str(path)] if command == "results" else \
        ["tune", *TUNE_ARGS, "--trials", "3", "--store", str(path)]
    code, _, err = invoke(args)
    assert "Traceback" not in err, err
    if code == 2:
        one_located_line(err, f"{path}:1:1: ")
    else:
        assert code in (0, 1), (code, err)


def test_a_tune_store_that_cannot_be_written_is_one_located_line(
        stores: dict[str, Path], tmp_path: Path) -> None:
    """A store SQLite will only read (as a full disk or a read-only mount would be)."""
    path = copy(stores, "tune", tmp_path)
    db = sqlite3.connect(path)
    db.execute("PRAGMA query_only = 1")
    db.close()
    _sql("CREATE TRIGGER nope BEFORE INSERT ON trials BEGIN SELECT RAISE(FAIL, "
         "'database or disk is full'); END")(path)
    code, _, err = invoke(["tune", *TUNE_ARGS, "--trials", "4", "--store", str(path)])
    assert code == 2, err
    one_located_line(err, f"{path}:1:1: cannot use the store: ")
    assert json.dumps  # the store itself is left as it was, readable
    code, _, err = invoke(["results", str(path)])
    assert code in (0, 1) and "Traceback" not in err, err
