"""SQLite store of a sweep: one row per run, committed the moment the run finishes.

Tables: ``sweeps`` (one row per sweep definition: its plan as JSON) and ``runs`` (one row
per run, keyed by the run id — a hash of the config content, fixed overrides, point and
seed — so a run is found again by any sweep that contains it). The database uses WAL
journaling, so a reader (``hpct results``, a test) can watch a sweep while it runs and a
SIGKILL of the sweep loses at most the runs still in flight.
"""

from __future__ import annotations

import json
import math
import sqlite3
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hpct.sweep.errors import SweepError, option, whole_file

SCHEMA_VERSION = "1"

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS sweeps (
    sweep_id TEXT PRIMARY KEY,
    created REAL NOT NULL,
    updated REAL NOT NULL,
    plan TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS runs (
    run_id TEXT PRIMARY KEY,
    sweep_id TEXT NOT NULL,
    point_index INTEGER NOT NULL,
    seed_index INTEGER NOT NULL,
    point TEXT NOT NULL,
    seed INTEGER NOT NULL,
    status TEXT NOT NULL,
    run_status TEXT,
    metrics TEXT,
    wall_time REAL,
    error TEXT,
    detail TEXT,
    worker TEXT,
    started REAL,
    finished REAL,
    attempts INTEGER NOT NULL DEFAULT 0
);
"""


@dataclass(frozen=True)
class RunRow:
    """One run as stored. ``status`` is ``ok`` or ``failed``; ``run_status`` is the run's
    own status (``ok``, ``diverged``) or how it failed (``error``, ``died``, ``timeout``)."""

    run_id: str
    sweep_id: str
    point_index: int
    seed_index: int
    point: dict[str, Any]
    seed: int
    status: str
    run_status: str | None
    metrics: dict[str, Any] | None
    wall_time: float | None
    error: str | None
    detail: str | None
    worker: str | None
    started: float | None
    finished: float | None
    attempts: int


def _json_default(obj: Any) -> Any:
    if hasattr(obj, "tolist"):
        return obj.tolist()
    if hasattr(obj, "item"):
        return obj.item()
    return str(obj)


def dumps(obj: Any) -> str:
    """Compact JSON; numpy values become plain numbers, NaN stays NaN."""
    return json.dumps(obj, default=_json_default, separators=(",", ":"))


def read_only_uri(path: Path) -> str:
    """An SQLite URI that opens ``path`` without writing anything beside or in it: with no
    -wal file (no writer) the file is read as it is (immutable: no -shm, no -wal made);
    else shared with the writer, read-only."""
    idle = not Path(f"{path}-wal").exists()
    return f"{path.resolve().as_uri()}?mode=ro" + ("&immutable=1" if idle else "")


OPTUNA_TABLES = frozenset({"studies", "trials", "trial_params", "trial_values",
                           "study_directions", "study_user_attributes",
                           "trial_user_attributes", "version_info"})
STORE_TABLES = frozenset({"meta", "sweeps", "runs"})


def store_kind(path: Path) -> str | None:
    """``"tune"`` (a study: Optuna's tables beside the run store's), ``"sweep"``, or None
    (not a store, or not readable), found by reading only."""
    if not path.is_file() or path.stat().st_size == 0:
        return None
    try:
        db = sqlite3.connect(read_only_uri(path), uri=True)
        try:
            return _kind(db)
        finally:
            db.close()
    except sqlite3.Error:
        return None


def _kind(db: sqlite3.Connection) -> str | None:
    names = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
    if not names >= STORE_TABLES:
        return None
    if names >= OPTUNA_TABLES:
        return "tune"
    if names & OPTUNA_TABLES:
        return None  # some of Optuna's tables but not all: not a store hpct made
    kinds = {r[0] for r in db.execute("SELECT json_extract(plan, '$.kind') FROM sweeps "
                                      "WHERE json_valid(plan)")}
    if not kinds:
        return None  # nothing stored yet
    return "tune" if "tune" in kinds else "sweep"


KIND_NAMES = {"sweep": "a sweep's runs (hpct sweep)", "tune": "a study (hpct tune)"}


def _guarded(method: Any) -> Any:
    """A read of the store: SQLite's damage (corrupt pages, a locked or vanished file) and
    damaged JSON become one located SweepError."""
    import functools

    @functools.wraps(method)
    def read(self: Store, *args: Any, **kwargs: Any) -> Any:
        try:
            return method(self, *args, **kwargs)
        except sqlite3.Error as exc:
            raise SweepError(f"damaged or unreadable store: {exc}", self.where) from None
        except (ValueError, TypeError) as exc:
            if isinstance(exc, SweepError):
                raise
            raise SweepError(f"damaged store: {exc}", self.where) from None
    return read


_OK = ("status = 'ok' AND (metrics IS NULL OR CASE WHEN json_valid(metrics) THEN "
       "json_type(metrics) = 'object' ELSE 0 END)")  # a run whose metrics are damaged: again


class Store:
    """A sweep database; use as a context manager or call :meth:`close`."""

    def __init__(self, path: str | Path, *, create: bool = True, kind: str = "sweep",
                 exclusive: bool = False) -> None:
        """``create``: open for a sweep (made if missing; an existing file must already be a
        sweep store). Otherwise read-only: nothing is created, converted or written.
        ``kind``: what the writer stores (``sweep`` or ``tune``); a store holding the other
        kind is refused: one store holds one kind. ``exclusive``: refuse a store another
        process holds exclusively (one ``hpct tune`` per store)."""
        self.path = Path(path)
        self.kind = kind
        self._lock: int | None = None
        self.where = whole_file(self.path)  # where its errors are placed
        fresh = self._check_file(create)
        try:
            if create:
                self.db = sqlite3.connect(self.path, timeout=30.0, isolation_level=None)
            else:
                self.db = sqlite3.connect(read_only_uri(self.path), uri=True, timeout=30.0,
                                          isolation_level=None)
        except sqlite3.Error as exc:
            raise SweepError(f"cannot open: {exc}", self.where) from None
        try:
            if not fresh:
                version = self._version()
            if create:
                self.db.execute("PRAGMA journal_mode=WAL")
                self.db.execute("PRAGMA synchronous=FULL")
                if fresh:
                    self.db.executescript(_SCHEMA)
                    self.db.execute(
                        "INSERT OR IGNORE INTO meta VALUES ('schema', ?)", (SCHEMA_VERSION,)
                    )
                    version = self._version()
        except SweepError:
            self.db.close()
            raise
        except sqlite3.OperationalError as exc:
            self.db.close()
            raise SweepError(f"cannot use: {exc}", self.where) from None
        except sqlite3.DatabaseError as exc:
            self.db.close()
            raise SweepError(f"not a sweep store ({exc})", self.where) from None
        if version != SCHEMA_VERSION:
            self.db.close()
            raise SweepError(f"unsupported store schema {version}", self.where)
        if create:
            self._claim(kind, exclusive)

    def _check_file(self, create: bool) -> bool:
        """Refuse what cannot be a store; True when the store is still to be made."""
        if self.path.exists() and not self.path.is_file():
            raise SweepError("not a file", self.where)
        if not create and not self.path.is_file():
            raise SweepError("no sweep store here", self.where)
        if not create and self.path.stat().st_size == 0:
            raise SweepError("empty, not a sweep store", self.where)
        if create:
            try:
                self.path.parent.mkdir(parents=True, exist_ok=True)
            except OSError as exc:
                raise SweepError(f"cannot create {self.path.parent}: {exc.strerror}",
                                 self.where) from None
        return not self.path.is_file() or self.path.stat().st_size == 0

    def _claim(self, kind: str, exclusive: bool) -> None:
        """Refuse a store of the other kind, or (``exclusive``) one another writer holds."""
        try:
            found = _kind(self.db)
        except sqlite3.Error as exc:
            self.db.close()
            raise SweepError(f"damaged, not readable as a store ({exc})", self.where) from None
        if found is not None and found != kind:
            self.db.close()
            raise SweepError(f"this store holds {KIND_NAMES[found]}; one store holds one "
                             f"kind: give the {'study' if kind == 'tune' else kind} its own "
                             "--store", self.where)
        if exclusive:
            import fcntl
            import os

            fd = os.open(self.path, os.O_RDONLY | os.O_CLOEXEC)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                self.db.close()
                raise SweepError("another hpct tune is writing this store; wait for it to "
                                 "end (or give another --store)", self.where) from None
            self._lock = fd

    def _version(self) -> str | None:
        """The store's schema version; SweepError for an SQLite file that is not a store."""
        tables = {r[0] for r in self.db.execute(
            "SELECT name FROM sqlite_master WHERE type='table'").fetchall()}
        if not {"meta", "sweeps", "runs"} <= tables:
            raise SweepError("an SQLite database but not a sweep store "
                             f"(tables: {', '.join(sorted(tables))[:300] or 'none'})",
                             self.where)
        if tables & OPTUNA_TABLES and not tables >= OPTUNA_TABLES:
            raise SweepError("a damaged study store: Optuna's tables "
                             f"{', '.join(sorted(OPTUNA_TABLES - tables))} are missing",
                             self.where)
        row = self.db.execute("SELECT value FROM meta WHERE key='schema'").fetchone()
        return None if row is None else str(row[0])

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self.db.close()
        if self._lock is not None:
            import os

            os.close(self._lock)  # releases the lock
            self._lock = None

    # ------------------------------------------------------------------ sweeps

    def save_plan(self, sweep_id: str, plan: dict[str, Any]) -> None:
        now = time.time()
        try:
            self.db.execute(
                "INSERT INTO sweeps VALUES (?, ?, ?, ?) ON CONFLICT(sweep_id) DO UPDATE SET "
                "updated=excluded.updated, plan=excluded.plan",
                (sweep_id, now, now, dumps(plan)),
            )
        except sqlite3.Error as exc:
            raise SweepError(f"cannot write to the store: {exc}", self.where) from None

    @_guarded
    def plan(self, sweep_id: str | None = None) -> tuple[str, dict[str, Any]]:
        """The given sweep's plan, or the most recently started one."""
        if sweep_id is None:
            row = self.db.execute(
                "SELECT sweep_id, plan FROM sweeps ORDER BY updated DESC LIMIT 1"
            ).fetchone()
        else:  # a prefix of the id, matched literally (no LIKE wildcards)
            rows = self.db.execute(
                "SELECT sweep_id, plan FROM sweeps WHERE substr(sweep_id, 1, length(?)) = ?",
                (sweep_id, sweep_id),
            ).fetchall()
            if len(rows) > 1:
                raise SweepError(f"sweep id {sweep_id!r} is ambiguous in {self.path}: "
                                 f"{', '.join(r[0] for r in rows)}", option("--sweep"))
            row = rows[0] if rows else None
        if row is None:
            if sweep_id is None:
                raise SweepError("no sweep recorded", self.where)
            known = [r[0] for r in self.db.execute("SELECT sweep_id FROM sweeps").fetchall()]
            raise SweepError(f"no sweep {sweep_id!r} recorded in {self.path} (sweeps: "
                             f"{', '.join(known) or 'none'})", option("--sweep"))
        try:
            found = json.loads(row[1])
        except ValueError:
            raise SweepError(f"the plan of sweep {row[0]} is damaged", self.where) from None
        if isinstance(found, dict) and found.get("kind") == "tune" and self.kind != "tune":
            raise SweepError(f"{row[0]} is a study's (hpct tune), not a sweep", self.where)
        lists = ("runs", "axes") if self.kind == "tune" else ("runs", "axes", "points", "seeds")
        if not isinstance(found, dict) or not all(isinstance(found.get(k), list)
                                                  for k in lists):
            raise SweepError(f"the plan of sweep {row[0]} is damaged", self.where)
        return row[0], found

    def check_code_version(self, version: str) -> None:
        """Refuse to add runs of this code version to a store whose runs another version
        computed (a resumed sweep would mix their numbers under the same run ids)."""
        try:
            rows = self.db.execute(
                "SELECT DISTINCT json_extract(plan, '$.hpct_version') FROM sweeps").fetchall()
        except sqlite3.Error:
            return  # a plan that is not JSON is reported where it is read
        others = sorted({str(r[0]) for r in rows if r[0] is not None and r[0] != version})
        if others:
            raise SweepError(
                f"its runs were computed by hpct {', '.join(others)} and this is hpct "
                f"{version}, which may give other numbers: give a new --store (or remove "
                "this one) to run the sweep again; `hpct results` still reads it", self.where)

    @_guarded
    def sweeps(self) -> list[tuple[str, float, float, dict[str, Any]]]:
        rows = self.db.execute(
            "SELECT sweep_id, created, updated, plan FROM sweeps ORDER BY updated"
        ).fetchall()
        return [(r[0], r[1], r[2], json.loads(r[3])) for r in rows]

    # ------------------------------------------------------------------ runs

    @_guarded
    def finished_ok(self, run_ids: list[str]) -> set[str]:
        """Those of ``run_ids`` that already finished with status ok."""
        stored = self.db.execute("SELECT count(*) FROM runs").fetchone()[0]
        if stored <= len(run_ids):  # scan the store's ok ids once (a big sweep resumed)
            ok = {r[0] for r in self.db.execute(f"SELECT run_id FROM runs WHERE {_OK}")}
            return ok.intersection(run_ids)
        found: set[str] = set()
        for chunk in _chunks(run_ids, 500):
            marks = ",".join("?" * len(chunk))
            found.update(r[0] for r in self.db.execute(
                f"SELECT run_id FROM runs WHERE {_OK} AND run_id IN ({marks})", chunk))
        return found

    def record(
        self,
        *,
        run_id: str,
        sweep_id: str,
        point_index: int,
        seed_index: int,
        point: dict[str, Any],
        seed: int,
        status: str,
        run_status: str | None,
        metrics: dict[str, Any] | None,
        wall_time: float | None,
        error: str | None,
        detail: str | None,
        worker: str | None,
        started: float | None,
    ) -> None:
        """Insert or replace one finished run and commit it at once."""
        try:
            self._record(run_id, sweep_id, point_index, seed_index, point, seed, status,
                         run_status, metrics, wall_time, error, detail, worker, started)
        except sqlite3.Error as exc:  # a full disk, a read-only file: say so, plainly
            raise SweepError(f"cannot write to the store: {exc}", self.where) from None

    def _record(self, run_id: str, sweep_id: str, point_index: int, seed_index: int,
                point: dict[str, Any], seed: int, status: str, run_status: str | None,
                metrics: dict[str, Any] | None, wall_time: float | None, error: str | None,
                detail: str | None, worker: str | None, started: float | None) -> None:
        self.db.execute(
            "INSERT INTO runs (run_id, sweep_id, point_index, seed_index, point, seed, status,"
            " run_status, metrics, wall_time, error, detail, worker, started, finished,"
            " attempts) VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,1)"
            " ON CONFLICT(run_id) DO UPDATE SET sweep_id=excluded.sweep_id,"
            " point_index=excluded.point_index, seed_index=excluded.seed_index,"
            " point=excluded.point, seed=excluded.seed, status=excluded.status,"
            " run_status=excluded.run_status, metrics=excluded.metrics,"
            " wall_time=excluded.wall_time, error=excluded.error, detail=excluded.detail,"
            " worker=excluded.worker, started=excluded.started, finished=excluded.finished,"
            " attempts=runs.attempts + 1",
            (
                run_id, sweep_id, point_index, seed_index, dumps(point), seed, status,
                run_status, None if metrics is None else dumps(metrics),
                None if wall_time is None or not math.isfinite(wall_time) else wall_time,
                error, detail, worker, started, time.time(),
            ),
        )

    @_guarded
    def runs(self, run_ids: list[str] | None = None) -> list[RunRow]:
        """Stored runs (all, or those of ``run_ids`` that exist), in storage order."""
        cols = (
            "run_id, sweep_id, point_index, seed_index, point, seed, status, run_status,"
            " metrics, wall_time, error, detail, worker, started, finished, attempts"
        )
        if run_ids is None:
            rows = self.db.execute(f"SELECT {cols} FROM runs ORDER BY rowid").fetchall()
        else:
            rows = []
            for chunk in _chunks(run_ids, 500):
                marks = ",".join("?" * len(chunk))
                rows += self.db.execute(
                    f"SELECT {cols} FROM runs WHERE run_id IN ({marks})", chunk
                ).fetchall()
        return [_row(r, self.where) for r in rows]


def _row(r: tuple[Any, ...], where: str) -> RunRow:
    """A stored run; one whose metrics are damaged (not a JSON object) is a failed run,
    which a resumed sweep runs again."""
    try:
        point = json.loads(r[4])
        if not isinstance(point, dict) or not isinstance(r[5], int):
            raise ValueError("not a point")
    except (ValueError, TypeError):
        raise SweepError(f"run {r[0]}: its stored point is damaged", where) from None
    status, run_status, error = r[6], r[7], r[10]
    try:
        metrics = None if r[8] is None else json.loads(r[8])
        if metrics is not None and not isinstance(metrics, dict):
            raise ValueError("not an object")
    except (ValueError, TypeError):
        metrics, status, run_status, error = None, "failed", "damaged", \
            "its stored metrics are damaged"
    return RunRow(
        run_id=str(r[0]), sweep_id=str(r[1]), point_index=r[2], seed_index=r[3],
        point=point, seed=r[5], status=str(status), run_status=run_status,
        metrics=metrics, wall_time=r[9], error=error,
        detail=r[11], worker=r[12], started=r[13], finished=r[14], attempts=r[15],
    )




def _chunks(items: list[str], size: int) -> Iterator[list[str]]:
    for i in range(0, len(items), size):
        yield items[i : i + size]
