"""Property fuzz of hostile inputs, round two (issue 29, acceptance 2): random damage to run
folders (``hpct report``, ``hpct plot``), to sweep and study stores (``hpct results``, a
resumed sweep), to traces and to config text and ``--set`` paths of hostile size.

Every example: no traceback (only a clean exit), one located line when refused, no example
slower than 10 s, no file outside the folder read (an audit hook records every file the
process opens; the files a mutation points at live outside the folder), and nothing
written by a read-only command (``results``: the store's bytes and its folder unchanged;
``report``/``plot``: only their own outputs appear).

CI runs a few examples of each (the same ones every time: ``derandomize``).
``HPCT_FUZZ_EXAMPLES=2000`` selects the full run recorded in docs/reliability.md;
``HPCT_FUZZ_RANDOM=1`` draws new examples.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import re
import shutil
import sqlite3
import sys
import time
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from hpct.cli import app
from tests.conftest import CONFIGS

EXAMPLES = int(os.environ.get("HPCT_FUZZ_EXAMPLES", "25"))
SETTINGS = settings(deadline=None, derandomize=not os.environ.get("HPCT_FUZZ_RANDOM"),
                    database=None, max_examples=EXAMPLES,
                    suppress_health_check=list(HealthCheck))
LOCATED = re.compile(r"^\S.*:\d+:\d+: \S")
LIMIT_S = 10.0
runner = CliRunner()

_OPENED: list[str] | None = None  # while recording: every path the process opens


def _audit(event: str, args: tuple[Any, ...]) -> None:
    if _OPENED is not None and event == "open" and isinstance(args[0], str | bytes | Path):
        flags = args[2] if len(args) > 2 and isinstance(args[2], int) else 0
        if not flags & os.O_NOFOLLOW:  # an open that cannot follow a link reads no target
            _OPENED.append(os.fsdecode(args[0]))


sys.addaudithook(_audit)


def _run(args: list[str]) -> tuple[int, str, list[str], float]:
    """The command in this process: exit code, stderr, the files it opened, seconds."""
    global _OPENED
    _OPENED = []
    start = time.monotonic()
    try:
        result = runner.invoke(app, args)
    finally:
        opened, _OPENED = _OPENED, None
    took = time.monotonic() - start
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        repr(result.exception))
    return result.exit_code, result.stderr, opened, took


def _check_refusal(code: int, err: str) -> None:
    assert "Traceback" not in err, err
    if code == 2:
        lines = [ln for ln in err.splitlines() if ln.strip()]
        assert lines and all(LOCATED.match(ln) for ln in lines), err
        assert len(lines) == 1, err


def _read_outside(opened: list[str], outside: Path) -> list[str]:
    zone = str(outside.resolve())
    return [p for p in opened if os.path.realpath(p).startswith(zone)
            or os.path.realpath(p) == "/etc/passwd"]


def _files(folder: Path) -> dict[str, str]:
    return {p.name: hashlib.md5(p.read_bytes()).hexdigest() if p.is_file() else "?"
            for p in sorted(folder.iterdir())}


# ------------------------------------------------------------------------- run folders


@pytest.fixture(scope="module")
def folders(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    base = tmp_path_factory.mktemp("fuzz-folders")
    made = {}
    for kind, flag in (("report", "--report"), ("out", "--out")):
        extra = ["--no-report-video"] if kind == "report" else []
        code, err, _, _ = _run(["run", str(CONFIGS / "two_level.yaml"), "--set",
                                "timing.duration=0.3", flag, str(base / kind), "--json",
                                *extra])
        assert code in (0, 1), err
        made[kind] = base / kind
    outside = base / "outside"
    outside.mkdir()
    (outside / "secret.mp4").write_bytes(b"SECRET" * 100)
    (outside / "secret.json").write_text(json.dumps({"name": "two_level", "status": "ok"}))
    shutil.copy(made["report"] / "trace.npz", outside / "secret.npz")
    made["outside"] = outside
    return made


JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers(-(2**70), 2**70) | st.floats()
    | st.text(max_size=20), lambda inner: st.lists(inner, max_size=4)
    | st.dictionaries(st.text(max_size=8), inner, max_size=4), max_leaves=12)
FILES = ["metrics.json", "run.json", "trace.npz", "trace.csv", "video.mp4", "video.gif",
         "diagram.svg", "report.html"]


def _mutate_bytes(data: bytes, draw: Any) -> bytes:
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, len(data)))
        kind = draw(st.sampled_from(["insert", "delete", "replace", "truncate"]))
        blob = draw(st.binary(max_size=16))
        if kind == "insert":
            data = data[:at] + blob + data[at:]
        elif kind == "delete":
            data = data[:at] + data[at + draw(st.integers(1, 64)):]
        elif kind == "replace":
            data = data[:at] + blob + data[at + len(blob):]
        else:
            data = data[:at]
    return data


def _mutate_json(path: Path, draw: Any) -> None:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        data = {}
    if not isinstance(data, dict):
        data = {}
    key = draw(st.sampled_from([*data, "video", "config", "config_text", "overrides",
                                "seed", "expectations", "controllers", "plant", "status",
                                "name"]))
    data[key] = draw(JSON_VALUES | st.sampled_from(
        ["/etc/passwd", "../outside/secret.mp4", (CONFIGS / "pendulum.yaml").read_text(),
         (CONFIGS / "a1.yaml").read_text().replace("urdf: a1", "urdf: /etc/passwd")]))
    path.write_text(json.dumps(data, default=str))


def _damage_folder(folder: Path, outside: Path, draw: Any) -> None:
    for _ in range(draw(st.integers(1, 3))):
        name = draw(st.sampled_from(FILES))
        path = folder / name
        how = draw(st.sampled_from(["bytes", "json", "link", "remove", "fifo", "folder",
                                    "npz"]))
        if how == "link":
            path.unlink(missing_ok=True) if not path.is_dir() else shutil.rmtree(path)
            target = draw(st.sampled_from(["secret.mp4", "secret.json", "secret.npz"]))
            path.symlink_to(outside / target)
        elif how == "remove":
            if path.is_dir() and not path.is_symlink():
                shutil.rmtree(path)
            else:
                path.unlink(missing_ok=True)
        elif how == "fifo" and not os.path.lexists(path):
            os.mkfifo(path)
        elif how == "folder" and not os.path.lexists(path):
            path.mkdir()
        elif how == "npz" and name == "trace.npz" and path.is_file():
            _mutate_npz(path, draw)
        elif how == "json" and name.endswith(".json") and path.is_file():
            _mutate_json(path, draw)
        elif path.is_file() and not path.is_symlink():
            path.write_bytes(_mutate_bytes(path.read_bytes(), draw))


def _mutate_npz(path: Path, draw: Any) -> None:
    """A trace.npz rebuilt with other arrays: other shapes, dtypes, names, compression."""
    rows = draw(st.integers(0, 50))
    cols = draw(st.integers(0, 6))
    names = draw(st.lists(st.sampled_from(["t", "x.perception", "x.reference", "vx.perception",
                                           "vx.reference", "x.output", "nope", ""]),
                          min_size=0, max_size=cols + 1))
    dtype = draw(st.sampled_from(["<f8", "<f4", "<i8", "|b1", "<U3", "O"]))
    data = np.zeros((rows, cols), dtype=object if dtype == "O" else dtype)
    buf = io.BytesIO()
    compression = draw(st.sampled_from([zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED]))
    with zipfile.ZipFile(buf, "w", compression) as z:
        for member, array in (("names.npy", np.array(names)), ("data.npy", data)):
            raw = io.BytesIO()
            np.save(raw, array, allow_pickle=True)
            z.writestr(member, raw.getvalue())
    path.write_bytes(buf.getvalue())


@SETTINGS
@given(st.data())
def test_fuzzed_run_folders(folders: dict[str, Path], tmp_path_factory: pytest.TempPathFactory,
                            data: st.DataObject) -> None:
    kind = data.draw(st.sampled_from(["report", "out"]), label="folder")
    command = data.draw(st.sampled_from(["report", "plot"]), label="command")
    folder = tmp_path_factory.mktemp("f") / kind
    shutil.copytree(folders[kind], folder, symlinks=True)
    _damage_folder(folder, folders["outside"], data.draw)
    before_outside = _files(folders["outside"])
    before = set(os.listdir(folder))
    args = [command, str(folder)]
    if kind == "out" and command == "report":
        args += ["--config", str(CONFIGS / "two_level.yaml"), "--set", "timing.duration=0.3"]
    code, err, opened, took = _run(args)
    _check_refusal(code, err)
    assert code in (0, 2), (code, err)
    assert took < LIMIT_S, took
    assert not _read_outside(opened, folders["outside"]), opened
    assert _files(folders["outside"]) == before_outside
    made = set(os.listdir(folder)) - before
    assert made <= {"report.html", "diagram.svg", "run.json", "plot.png"}, made
    assert not [n for n in os.listdir(folder) if n.startswith(".") and n.endswith(".tmp")]


# ------------------------------------------------------------------------------ traces


@SETTINGS
@given(st.data())
def test_fuzzed_traces(folders: dict[str, Path], tmp_path_factory: pytest.TempPathFactory,
                       data: st.DataObject) -> None:
    """The trace reader alone, on random damage to both trace formats: columns of one
    length with a t, or a FolderError; never more memory than the file's size."""
    from hpct.viz import folder as fo

    d = tmp_path_factory.mktemp("t")
    source = data.draw(st.sampled_from(["npz", "csv"]), label="format")
    src = folders["report"] / "trace.npz" if source == "npz" else folders["out"] / "trace.csv"
    target = d / f"trace.{source}"
    if source == "npz" and data.draw(st.booleans(), label="rebuilt"):
        shutil.copy(src, target)
        _mutate_npz(target, data.draw)
    else:
        target.write_bytes(_mutate_bytes(src.read_bytes(), data.draw))
    start = time.monotonic()
    try:
        cols = fo.read_trace(d)
    except fo.FolderError as exc:
        assert LOCATED.match(str(exc)) and "\n" not in str(exc), exc
    else:
        assert "t" in cols and len({c.shape for c in cols.values()}) == 1
        assert sum(c.nbytes for c in cols.values()) <= 8 * target.stat().st_size + 1024
    assert time.monotonic() - start < LIMIT_S


# ------------------------------------------------------------------------------ stores

SWEEP_ARGS = [str(CONFIGS / "two_level.yaml"), "--grid", "levels.velocity.defaults.kp=2,4",
              "--set", "timing.duration=0.3", "--workers", "1", "-q"]


class Instant:
    """An executor that 'runs' each task at once with a fixed result: the resume path of
    the store without a simulation."""

    def run(self, tasks: Any, on_start: Any, on_done: Any) -> bool:
        for task in list(tasks):
            on_start(task)
            on_done(task, {"status": "ok", "run_status": "ok", "metrics": {"status": "ok"},
                           "wall_time": 0.0})
        return True


@pytest.fixture(scope="module")
def stores(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    pytest.importorskip("optuna")
    from hpct.tune import study
    from tests.test_hardening_stores import Inline, small

    base = tmp_path_factory.mktemp("fuzz-stores")
    sweep, tune = base / "sweep.sqlite", base / "tune.sqlite"
    code, err, _, _ = _run(["sweep", *SWEEP_ARGS, "--store", str(sweep)])
    assert code == 0, err
    study.run_study(small(2), tune, Inline(), 1)  # type: ignore[arg-type]
    for path in (sweep, tune):
        db = sqlite3.connect(path)
        db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
        db.close()
    return {"sweep": sweep, "tune": tune}


SQL_TEXT = st.one_of(st.text(max_size=30), st.sampled_from(
    ["{", "[]", "{}", "null", '{"runs": 5}', '{"kind": "tune"}', "nan", "[[1]]",
     '{"axes": [], "runs": [], "points": [], "seeds": []}']))


def _damage_store(path: Path, draw: Any) -> None:
    how = draw(st.sampled_from(["sql", "sql", "bytes", "drop", "delete"]))
    if how == "bytes":
        data = path.read_bytes()
        path.write_bytes(_mutate_bytes(data, draw))
        return
    db = sqlite3.connect(path)
    try:
        tables = [r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE "
                                           "type='table'")]
        table = draw(st.sampled_from(tables))
        columns = [r[1] for r in db.execute(f"PRAGMA table_info('{table}')")]
        if how == "drop":
            db.execute(f"DROP TABLE '{table}'")
        elif how == "delete":
            db.execute(f"DELETE FROM '{table}'")
        elif columns:
            column = draw(st.sampled_from(columns))
            value = draw(SQL_TEXT | st.integers(-5, 10**12) | st.none()
                         | st.binary(max_size=8))
            db.execute(f"UPDATE '{table}' SET '{column}' = ?", (value,))
        db.commit()
    except sqlite3.Error:
        pass  # the damage itself failed (a constraint): the store stays as it was
    finally:
        db.close()


@SETTINGS
@given(st.data())
def test_fuzzed_stores(stores: dict[str, Path], tmp_path_factory: pytest.TempPathFactory,
                       data: st.DataObject) -> None:
    from hpct.sweep import plan as plan_mod
    from hpct.sweep.errors import SweepError
    from hpct.sweep.runner import run_sweep

    kind = data.draw(st.sampled_from(["sweep", "tune"]), label="store")
    d = tmp_path_factory.mktemp("s")
    path = d / f"{kind}.sqlite"
    shutil.copy(stores[kind], path)
    _damage_store(path, data.draw)
    before = _files(d)
    code, err, opened, took = _run(["results", str(path)])
    _check_refusal(code, err)
    assert took < LIMIT_S, took
    assert _files(d) == before, "results wrote to what it read"
    assert not [p for p in opened if os.path.realpath(p).startswith(str(d.resolve()))
                and os.path.realpath(p) != str(path.resolve())], opened
    if kind == "sweep" and data.draw(st.booleans(), label="resume"):
        sw = plan_mod.build(CONFIGS / "two_level.yaml", sweep_file=None,
                            grid=["levels.velocity.defaults.kp=2,4"], random=None,
                            samples=None, seeds=None, sets=["timing.duration=0.3"],
                            metrics=None, analysis=False)
        start = time.monotonic()
        try:
            run_sweep(sw, path, Instant())  # type: ignore[arg-type]
        except SweepError as exc:
            assert LOCATED.match(str(exc)) or str(exc), exc
        assert time.monotonic() - start < LIMIT_S


# ---------------------------------------------------------------- hostile config sizes


@SETTINGS
@given(st.data())
def test_fuzzed_config_sizes(data: st.DataObject) -> None:
    """Huge lists and mappings, deep `--set` paths, long keys: a ConfigError placed at the
    file or --set (one short line each), in well under 10 s."""
    from hpct.config.errors import ConfigError
    from hpct.config.loader import load_config

    base = (CONFIGS / "two_level.yaml").read_text()
    n = data.draw(st.sampled_from([10, 1000, 100_000, 250_000]), label="size")
    shape = data.draw(st.sampled_from(["block", "flow", "mapping", "set_path", "set_key",
                                       "set_value"]), label="shape")
    overrides: list[str] = []
    text = base
    if shape == "block":
        text = base + "extra:\n" + "  - 1\n" * n
    elif shape == "flow":
        text = base + "extra: [" + "1," * n + "1]\n"
    elif shape == "mapping":
        text = base + "extra: {" + ", ".join(f"k{i}: {i}" for i in range(n // 4)) + "}\n"
    elif shape == "set_path":
        overrides = [".".join(data.draw(st.sampled_from(["a", "0", "levels", "x.y"]))
                              for _ in range(min(n, 60_000))) + "=1"]
    elif shape == "set_key":
        overrides = ["plant.params." + "k" * min(n, 300_000) + "=1"]
    else:
        overrides = ["timing.duration=[" + "1," * min(n, 250_000) + "1]"]
    start = time.monotonic()
    try:
        load_config("fuzz.yaml", overrides, text=text)
    except ConfigError as exc:
        for p in exc.problems:
            assert p.file in ("fuzz.yaml", "--set") and p.line >= 1, p
            assert "\n" not in str(p) and len(str(p)) < 2000, str(p)[:300]
    assert time.monotonic() - start < LIMIT_S
