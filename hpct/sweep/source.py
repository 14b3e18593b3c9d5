"""The config a sweep (or a study, :mod:`hpct.tune`) runs: found by path or packaged name,
read once (its hash names the runs), and checked with its overrides the way a run will
load it, each problem placed at the override, axis or file entry that caused it.

These are the public pieces :mod:`hpct.tune.spec` builds a study from.
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from hpct.sweep.axes import Axis, Point, format_value
from hpct.sweep.errors import SweepError, from_problem, option, placed, whole_file

FULL_CHECK = 64  # sweeps up to this many points have every point validated


@dataclass(frozen=True)
class ConfigSource:
    """A config file as read once: every run of the sweep or study runs ``text``."""

    path: Path
    config_hash: str
    text: str


def packaged_file(target: str | Path, *kinds: Literal["configs", "sweeps", "tunes"]) -> Path:
    """``target`` if it is a file, else the packaged file it names (see hpct.packaged)."""
    from hpct.config.errors import ConfigError
    from hpct.packaged import resolve

    try:
        return resolve(target, kinds)
    except ConfigError as exc:
        raise from_problem(exc.problems[0]) from None


def find_config(given: str | Path | None, written: Any, source: Path | None,
                place: Any, missing: SweepError) -> Path:
    """The config to run: ``given`` (the command line's), else the one a sweep or tune file
    at ``source`` names (``written``, relative to the file or a packaged name; errors placed
    at ``place()``); ``missing`` is raised as it is when there is neither."""
    if given is not None:
        cfg = packaged_file(given, "configs")
        if not cfg.is_file():
            raise SweepError("no such config file", whole_file(cfg))
        return cfg.resolve()
    if written is None or source is None:
        raise missing
    with placed(place):
        cfg = source.parent / str(written)
        if not cfg.exists() and "/" not in str(written):  # a packaged config
            cfg = packaged_file(f"hpct:{written}", "configs")
        if not cfg.is_file():
            raise SweepError(f"config: no config file {cfg}")
    return cfg.resolve()


def read_config(cfg: Path) -> ConfigSource:
    """Read ``cfg`` once: its bytes' hash and its text (newlines as ``read_text`` gives)."""
    try:
        raw = cfg.read_bytes()
    except OSError as exc:
        raise SweepError(f"cannot read: {exc.strerror}", whole_file(cfg)) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise SweepError("not UTF-8 text", whole_file(cfg)) from None
    text = text.replace("\r\n", "\n").replace("\r", "\n")  # as read_text() reads it
    return ConfigSource(cfg, hashlib.sha256(raw).hexdigest(), text)


def load_checked(cfg: Path, overrides: list[str], places: list[str], label: str,
                 text: str) -> tuple[Any, Any]:
    """Validate config + overrides the way a run will (without running); SweepError if bad,
    placed at the override that caused it (``places[i]`` is where ``overrides[i]`` came
    from) or at the config's own token."""
    from hpct.config.errors import ConfigError
    from hpct.config.loader import load_config

    try:
        experiment, resolved = load_config(cfg, overrides, text=text)
    except ConfigError as exc:
        first = exc.problems[0]
        more = f" (+{len(exc.problems) - 1} more)" if len(exc.problems) > 1 else ""
        if first.file == "--set" and 1 <= first.line <= len(places):
            message = re.sub(r" \(from --set [^)]*\)$", "", first.message)
            message = f"{first.path}: {message}" if first.path else message
            raise SweepError(f"{label}{message}{more}", places[first.line - 1]) from None
        located = from_problem(first)
        raise SweepError(f"{label}{located.message}{more}", located.where) from None
    return experiment, resolved


def check_metric_names(metrics: list[str], resolved: Any, analysis: bool,
                       places: list[str] | None = None) -> None:
    """Every metric must be one a run of the config reports (before the first run)."""
    from hpct.config.semantic import metric_problem

    for i, m in enumerate(metrics):
        where = places[i] if places else option("--metric", i + 1)
        if m == "wall_time":
            continue
        if m.split(".")[0] == "analysis":
            if not analysis:
                raise SweepError(f"metric {m!r}: analysis.* metrics need --analysis", where)
            continue
        if m.split(".")[0] == "expectations":
            with placed(where):
                _check_expectation_metric(m, len(resolved.model.expect))
            continue
        problem = metric_problem(m, resolved.controller_level, resolved.interface)
        if problem is not None:
            raise SweepError(f"metric {m!r}: {problem}", where)


def _check_expectation_metric(metric: str, claims: int) -> None:
    """``expectations.I.value`` (or ``.passed``): claim I (0-based) of the config's
    ``expect:`` list, in the order written."""
    parts = metric.split(".")
    if len(parts) != 3 or not parts[1].isdigit() or parts[2] not in ("value", "passed"):
        raise SweepError(f"metric {metric!r}: use expectations.I.value or "
                         "expectations.I.passed (I: the claim's index in expect:, from 0)")
    if int(parts[1]) >= claims:
        raise SweepError(f"metric {metric!r}: the config states {claims} claims "
                         f"(indices 0 to {claims - 1})")


def check_points(cfg: Path, fixed: tuple[str, ...], points: list[Point], text: str,
                 axes: list[Axis], fixed_places: list[str],
                 axis_places: dict[str, str]) -> None:
    """Every point must give a valid config; the first bad one is reported.

    A larger sweep is not validated point by point (a million points would take hours):
    each axis's extreme values (first, last, smallest, largest) are, with the other axes at
    the first point's values. A point that still fails fails as its run does, stored."""
    chosen = points if len(points) <= FULL_CHECK else _corners(points, axes)
    for point in chosen:
        label = ", ".join(f"{k}={format_value(v)}" for k, v in point.items())
        overrides = [*fixed, *(f"{p}={format_value(v)}" for p, v in point.items())]
        places = [*fixed_places, *(axis_places[p] for p in point)]
        load_checked(cfg, overrides, places, f"point {label}: ", text)


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _corners(points: list[Point], axes: list[Axis]) -> list[Point]:
    """The first point, and the points that move one axis from it to an extreme value
    (a grid axis's values are its column's, so its column is not gathered)."""
    grid = {a.path: a.values for a in axes if a.kind == "grid"}
    first = points[0]
    out = [first]
    for path in first:
        column = grid.get(path) or [p[path] for p in points]
        picks = [column[0], column[-1]]
        numbers = [v for v in column if _number(v)]
        if numbers:
            picks += [min(numbers), max(numbers)]
        for value in picks:
            point = {**first, path: value}
            if point not in out:
                out.append(point)
    return out
