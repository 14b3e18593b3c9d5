"""What ``hpct report`` and ``hpct plot`` may read of a run folder (issue 29).

A run folder is something people send each other, so these commands read only the files
hpct itself writes there, by fixed names, inside the folder: ``metrics.json``,
``run.json``, ``trace.npz`` or ``trace.csv``, ``video.mp4`` or ``video.gif``. Each is opened
without following a link and must be a regular file under a size limit; a trace never
asks for more memory than its file's size. Whatever a file holds, a problem is one
located line (:class:`FolderError`), never a traceback.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import stat
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

MIB = 1 << 20
JSON_LIMIT = 64 * MIB  # metrics.json, run.json
NPZ_LIMIT = 2048 * MIB  # trace.npz: the rollout's own limit (hpct/config/limits.py)
CSV_LIMIT = 256 * MIB  # trace.csv (parsed value by value)
VIDEO_LIMIT = 256 * MIB  # embedded in the page as base64
VIDEO_NAMES = ("video.mp4", "video.gif")
TRACE_NAMES = ("trace.npz", "trace.csv")


class LocatedError(ValueError):
    """A problem whose ``str()`` is already one located line (``WHERE:LINE:COL: ...``)."""


class FolderError(LocatedError):
    """A run folder's file that cannot be used: ``str()`` is ``FILE:LINE:COL: message``."""

    def __init__(self, path: Path, message: str, line: int = 1, col: int = 1) -> None:
        self.path = path
        one = message.replace("\r", "\\r").replace("\n", "\\n")
        super().__init__(f"{path}:{line}:{col}: {one}")


def _open(path: Path) -> int | None:
    """A descriptor of ``path`` if it is a regular file (no link followed, a FIFO is not
    waited on), None if absent."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    except FileNotFoundError:
        return None
    except OSError as exc:
        if os.path.islink(path):
            raise FolderError(path, "is a link; a run folder's files are read only as "
                              "regular files inside the folder") from None
        raise FolderError(path, f"cannot read: {exc.strerror or exc}") from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise FolderError(path, "is not a regular file")
    return fd


def read_bytes(path: Path, limit: int) -> bytes | None:
    """The bytes of a folder file (None if absent), refused above ``limit`` bytes."""
    fd = _open(path)
    if fd is None:
        return None
    with os.fdopen(fd, "rb") as fh:
        size = os.fstat(fh.fileno()).st_size
        if size > limit:
            raise FolderError(path, f"is {size:,} bytes, more than the {limit:,} a run "
                              "folder's file may have")
        try:
            data = fh.read(limit + 1)
        except OSError as exc:
            raise FolderError(path, f"cannot read: {exc.strerror or exc}") from None
    if len(data) > limit:
        raise FolderError(path, f"is more than the {limit:,} bytes a run folder's file may "
                          "have")
    return data


def read_json(path: Path) -> dict[str, Any] | None:
    """A JSON object file of the folder (None if absent)."""
    data = read_bytes(path, JSON_LIMIT)
    if data is None:
        return None
    try:
        value = json.loads(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise FolderError(path, f"is not UTF-8 text (byte {exc.start})") from None
    except json.JSONDecodeError as exc:
        raise FolderError(path, f"is not JSON: {exc.msg}", exc.lineno, exc.colno) from None
    except RecursionError:
        raise FolderError(path, "is nested too deeply") from None
    except ValueError as exc:  # an integer of more digits than Python converts
        raise FolderError(path, f"is not usable JSON: {exc}") from None
    if not isinstance(value, dict):
        raise FolderError(path, f"holds a {type(value).__name__}, not a JSON object")
    return value


def _want(path: Path, data: dict[str, Any], key: str, kinds: type | tuple[type, ...],
          required: bool = False) -> Any:
    value = data.get(key)
    if value is None and not required:
        return None
    if not isinstance(value, kinds) or (isinstance(value, bool) and bool not in (
            kinds if isinstance(kinds, tuple) else (kinds,))):
        names = kinds.__name__ if isinstance(kinds, type) else " or ".join(
            k.__name__ for k in kinds)
        raise FolderError(path, f"{key}: expected {names}, got "
                          f"{'nothing' if value is None else type(value).__name__}")
    return value


NUMBER = (int, float)


def read_metrics(directory: Path) -> dict[str, Any] | None:
    """``metrics.json`` with the fields a page or a plot uses checked for their type."""
    path = directory / "metrics.json"
    m = read_json(path)
    if m is None:
        return None
    _want(path, m, "name", str)
    _want(path, m, "status", str)
    _want(path, m, "reason", str)
    for key in ("sim_time", "wall_time"):
        _want(path, m, key, NUMBER)
    for key in ("steps", "seed"):
        _want(path, m, key, int)
    for key in ("plant", "controllers"):
        _want(path, m, key, dict)
    for name, c in (m.get("controllers") or {}).items():
        if not isinstance(c, dict):
            raise FolderError(path, f"controllers.{name}: expected an object")
    for i, e in enumerate(_want(path, m, "expectations", list) or []):
        if not isinstance(e, dict):
            raise FolderError(path, f"expectations.{i}: expected an object")
        _want(path, e, "claim", str, required=True)
        _want(path, e, "passed", bool, required=True)
    return m


def read_run_info(directory: Path) -> dict[str, Any] | None:
    """``run.json`` (config name and text, overrides, seed, command), None if absent."""
    path = directory / "run.json"
    info = read_json(path)
    if info is None:
        return None
    _want(path, info, "config", str, required=True)
    _want(path, info, "config_text", str, required=True)
    overrides = _want(path, info, "overrides", list) or []
    if not all(isinstance(o, str) for o in overrides):
        raise FolderError(path, "overrides: expected a list of strings")
    seed = _want(path, info, "seed", int, required=True)
    if not 0 <= seed < 2**63:
        raise FolderError(path, f"seed: {seed} is not in 0 .. 2^63-1")
    _want(path, info, "command", str)
    return {"config": info["config"], "config_text": info["config_text"],
            "overrides": overrides, "seed": seed, "command": info.get("command") or ""}


def trace_path(directory: Path) -> Path | None:
    """The folder's trace (trace.npz from --report, else trace.csv from --out), if any."""
    return next((directory / n for n in TRACE_NAMES if os.path.lexists(directory / n)),
                None)


def read_trace(directory: Path) -> dict[str, np.ndarray]:
    """The trace's columns by name (each 1-D, of one length, a ``t`` among them)."""
    path = trace_path(directory)
    if path is None:
        raise FileNotFoundError(2, "no trace", str(directory / "trace.csv"))
    columns = _read_npz(path) if path.suffix == ".npz" else _read_csv(path)
    if "t" not in columns:
        raise FolderError(path, "has no time column t")
    if columns["t"].size == 0:
        raise FolderError(path, "has no samples")
    return columns


def _read_npz(path: Path) -> dict[str, np.ndarray]:
    data = read_bytes(path, NPZ_LIMIT)
    assert data is not None  # trace_path found it
    try:
        with zipfile.ZipFile(io.BytesIO(data)) as z:
            members = {i.filename: i for i in z.infolist()}
            if sorted(members) != ["data.npy", "names.npy"]:
                raise FolderError(path, "holds " + (", ".join(sorted(members))[:200] or
                                                    "nothing") + "; a trace holds "
                                  "names.npy and data.npy")
            for info in members.values():  # what hpct writes is stored, not compressed
                if info.compress_type != zipfile.ZIP_STORED or info.file_size > len(data):
                    raise FolderError(path, f"{info.filename} is compressed; hpct writes "
                                      "a trace uncompressed")
            names = _npy(path, z.read("names.npy"), "U")
            values = _npy(path, z.read("data.npy"), "f")
    except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, OSError, ValueError,
            NotImplementedError, RuntimeError) as exc:
        if isinstance(exc, FolderError):
            raise
        raise FolderError(path, f"is not a trace written by hpct: {exc}") from None
    if names.ndim != 1 or values.ndim != 2 or values.shape[1] != names.size:
        raise FolderError(path, f"names {names.shape} do not fit data {values.shape}")
    labels = [str(n) for n in names]
    if len(set(labels)) != len(labels):
        raise FolderError(path, "names a column twice")
    return {name: values[:, i] for i, name in enumerate(labels)}


def _npy(path: Path, raw: bytes, kind: str) -> np.ndarray:
    """An .npy array from its bytes, its header checked against its size before anything
    is allocated (no object arrays)."""
    from numpy.lib import format as npy

    fh = io.BytesIO(raw)
    version = npy.read_magic(fh)
    header = npy.read_array_header_1_0 if version == (1, 0) else npy.read_array_header_2_0
    shape, fortran, dtype = header(fh, max_header_size=10_000)
    if dtype.kind != kind or dtype.hasobject:
        raise FolderError(path, f"has a {dtype} array where hpct writes "
                          f"{'text' if kind == 'U' else 'numbers'}")
    count = math.prod(shape)
    body = raw[fh.tell():]
    if count * dtype.itemsize != len(body):
        raise FolderError(path, f"declares {count:,} values of {dtype.itemsize} bytes but "
                          f"holds {len(body):,} bytes")
    return np.frombuffer(body, dtype=dtype).reshape(shape, order="F" if fortran else "C")


def _read_csv(path: Path) -> dict[str, np.ndarray]:
    data = read_bytes(path, CSV_LIMIT)
    assert data is not None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise FolderError(path, f"is not UTF-8 text (byte {exc.start})") from None
    rows = csv.reader(io.StringIO(text, newline=""))
    try:
        header = next(rows, [])
        if not header or len(set(header)) != len(header):
            raise FolderError(path, "has no header of distinct column names")
        values = np.empty((max(1, text.count("\n")), len(header)))
        n = 0
        for n, row in enumerate(rows, start=1):
            if len(row) != len(header):
                raise FolderError(path, f"has {len(row)} values where the header names "
                                  f"{len(header)}", n + 1)
            values[n - 1] = [_number(path, v, n + 1) for v in row]
    except csv.Error as exc:
        raise FolderError(path, f"is not CSV: {exc}") from None
    values = values[:n]
    return {name: values[:, i] for i, name in enumerate(header)}


def _number(path: Path, text: str, line: int) -> float:
    if not text:
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise FolderError(path, f"{text[:40]!r} is not a number", line) from None


def find_video(directory: Path) -> Path | None:
    """The folder's own video file, by its fixed name (never a path a file names)."""
    for name in VIDEO_NAMES:
        path = directory / name
        fd = _open(path)
        if fd is not None:
            os.close(fd)
            return path
    return None


def video_bytes(path: Path) -> bytes:
    data = read_bytes(path, VIDEO_LIMIT)
    if data is None:
        raise FolderError(path, "is missing")
    return data


def _robots(params: Any, depth: int = 0) -> list[Any]:
    """Every ``urdf:`` value in a plant's parameters, at any depth (``body.urdf``)."""
    if depth > 20:
        return []
    if isinstance(params, dict):
        found = [params["urdf"]] if "urdf" in params else []
        return found + [r for v in params.values() for r in _robots(v, depth + 1)]
    if isinstance(params, list):
        return [r for v in params for r in _robots(v, depth + 1)]
    return []


def load_run_config(directory: Path, info: dict[str, Any], given: bool) -> Any:
    """The resolved config of a folder's run: run.json's text (a problem in it is placed at
    run.json) or the ``--config`` the user gave. A run.json config may name only a robot
    model and bases (``extends:``) that come with hpct: loading it reads no file outside
    the folder."""
    from hpct.config.loader import load_config

    if given:
        return load_config(info["config"], info["overrides"], text=info["config_text"])[1]
    from hpct.config.errors import ConfigError
    from hpct.config.extends import packaged_bases_only

    where = directory / "run.json"
    try:
        with packaged_bases_only("a file run.json names is not read: give the run's config "
                                 "with --config"):
            return _recorded_config(where, info)
    except ConfigError as exc:
        raise FolderError(where, f"config_text: {exc.problems[0]}") from None


def _recorded_config(where: Path, info: dict[str, Any]) -> Any:
    """run.json's config, its robot checked first (only a packaged model)."""
    from hpct.backends.legged.urdf_model import SHIPPED
    from hpct.config.loader import load_config, read_document

    data = read_document(info["config"], text=info["config_text"]).data
    plant = data.get("plant") if isinstance(data, dict) else None
    for robot in _robots(plant.get("params") if isinstance(plant, dict) else None):
        if not isinstance(robot, str) or robot not in SHIPPED:
            raise FolderError(where, f"config_text: the robot file {robot!r} is outside the "
                              "folder; give the run's config with --config")
    return load_config(info["config"], info["overrides"], text=info["config_text"])[1]


def check_fits(directory: Path, resolved: Any, metrics: dict[str, Any] | None,
               columns: dict[str, np.ndarray], where: str) -> None:
    """Refuse a config that is not the folder's run's: another model name, controllers
    the metrics or the trace do not have. ``where`` places the problem (``--config:1:1``
    or run.json)."""
    name = resolved.model.name
    ran = (metrics or {}).get("name")
    if ran is not None and ran != name:
        raise LocatedError(f"{where}: the config is {name!r}, the folder's run is {ran!r}")
    names = [c.name for lv in resolved.levels for c in lv.controllers]
    recorded = (metrics or {}).get("controllers")
    if isinstance(recorded, dict) and recorded and set(recorded) != set(names):
        raise LocatedError(f"{where}: the config's controllers ({', '.join(names)[:200]}) are "
                         f"not the run's ({', '.join(map(str, recorded))[:200]})")
    traced = [n for n in names if f"{n}.perception" in columns]
    if names and not traced:
        raise LocatedError(f"{where}: the folder's trace has none of the config's "
                         "controllers")
