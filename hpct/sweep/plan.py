"""A sweep definition (from a sweep file and/or the command line) expanded into runs.

A sweep file is YAML::

    name: rho                              # store name (default: the file's stem)
    config: ../configs/two_level.yaml      # relative to the sweep file, or a packaged name
    set: [timing.duration=15]              # fixed overrides for every run (or a mapping)
    axes:                                  # PATH: values, same paths as --set
      levels.velocity.defaults.kp: linspace(0.5, 10, 20)
      levels.position.controllers.x.kp: {values: [1, 2], label: k}   # label: table/plot name
      plant.params.mass: uniform(0.5, 2)   # random axis, needs samples
    samples: 8
    seeds: 3                               # count (derived from the config seed) or a list
    metrics: [controllers.x.settling_time]
    analysis: true                         # also linearise each run: analysis.* metrics

A run is identified by a hash of the config file's content, the fixed overrides, the
point and the seed: change any of them and it is a different run.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import operator
import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

import yaml

from hpct.sweep.axes import (
    Axis,
    Point,
    check_seeds,
    check_size,
    derive_seeds,
    expand,
    format_value,
    parse_axis,
)
from hpct.sweep.axes import parse_values as _parse_values
from hpct.sweep.errors import SweepError, from_problem, option, placed, whole_file

FILE_KEYS = ("name", "description", "config", "set", "axes", "samples", "seeds", "metrics",
             "analysis")


@dataclass(frozen=True)
class RunSpec:
    run_id: str
    point_index: int
    seed_index: int
    point: Point
    seed: int
    fixed: tuple[str, ...] = ()

    @property
    def overrides(self) -> tuple[str, ...]:
        """The run's ``--set`` overrides: the sweep's fixed ones, then the point's."""
        return (*self.fixed, *(f"{p}={format_value(v)}" for p, v in self.point.items()))


@dataclass(frozen=True)
class Sweep:
    name: str
    config: Path
    config_hash: str
    fixed: tuple[str, ...]
    axes: tuple[Axis, ...]
    samples: int | None
    seeds: tuple[int, ...]
    metrics: tuple[str, ...]
    points: tuple[Point, ...]
    runs: tuple[RunSpec, ...]
    sweep_id: str
    source: Path | None = None
    analysis: bool = False
    config_text: str = ""  # the config as read when the sweep was built: what every run runs

    def plan(self) -> dict[str, Any]:
        """JSON-able description stored with the sweep (what ``hpct results`` reads)."""
        return {
            "name": self.name,
            "config": str(self.config),
            "config_hash": self.config_hash,
            "config_text": self.config_text,
            "hpct_version": _version(),
            "source": None if self.source is None else str(self.source),
            "set": list(self.fixed),
            "axes": [{"path": a.path, "kind": a.kind, "spec": a.spec, "label": a.label}
                     for a in self.axes],
            "samples": self.samples,
            "seeds": list(self.seeds),
            "metrics": list(self.metrics),
            "analysis": self.analysis,
            "points": [dict(p) for p in self.points],
            "runs": [[r.run_id, r.point_index, r.seed_index, r.seed] for r in self.runs],
        }


def _version() -> str:
    from hpct import __version__

    return __version__


def _canon(value: Any) -> Any:
    """Value as hashed: numbers as floats (2 and 2.0 are the same run)."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, int | float):
        return float(value)
    if isinstance(value, list | tuple):
        return [_canon(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _canon(v) for k, v in sorted(value.items())}
    return str(value)


def run_id(config_hash: str, fixed: tuple[str, ...], point: Point, seed: int,
           analysis: bool = False) -> str:
    """Stable id of one run: config content + fixed overrides + point + seed (+ whether
    the run also reports the linear analysis)."""
    # json.dumps({"analysis"?, "config", "point", "seed", "set"}, sort_keys=True, compact),
    # assembled from its parts (a million-run sweep is planned in seconds)
    key = "".join((
        '{"analysis":true,' if analysis else "{",
        '"config":', json.dumps(config_hash),
        ',"point":', json.dumps(_canon(dict(point)), sort_keys=True, separators=(",", ":")),
        ',"seed":', str(int(seed)),
        ',"set":', json.dumps(list(fixed), separators=(",", ":")), "}",
    ))
    return hashlib.sha256(key.encode()).hexdigest()[:20]


class RunIds:
    """:func:`run_id` for many points of one sweep: the same ids, the constant parts of the
    hashed text made once (a million-run sweep is planned in seconds)."""

    def __init__(self, config_hash: str, fixed: tuple[str, ...], analysis: bool = False) -> None:
        self.head = ('{"analysis":true,' if analysis else "{") + '"config":' + \
            json.dumps(config_hash) + ',"point":'
        self.tail = ',"set":' + json.dumps(list(fixed), separators=(",", ":")) + "}"
        self.parts: dict[tuple[str, type, Any], str] = {}  # (path, type, value) -> JSON

    def _part(self, k: str, v: Any) -> str:
        key = json.dumps(str(k)) + ":"
        if isinstance(v, float | int) and not isinstance(v, bool) and math.isfinite(v):
            return key + float.__repr__(float(v))
        return key + json.dumps(_canon(v), sort_keys=True, separators=(",", ":"))

    def __call__(self, point: Point, seed: int) -> str:
        return self.of_seed(self.point_text(point), seed)

    def point_text(self, point: Point) -> str:
        """The hashed text of a point (made once per point, whatever the number of seeds)."""
        parts = []
        for k in sorted(point):
            v = point[k]
            if isinstance(v, list | dict):
                parts.append(self._part(k, v))
                continue
            part = self.parts.get((k, type(v), v))
            if part is None:
                part = self.parts[(k, type(v), v)] = self._part(k, v)
            parts.append(part)
        return f"{self.head}{{{','.join(parts)}}},\"seed\":"

    def grid_texts(self, axes: list[Axis]) -> list[str]:
        """:meth:`point_text` of every point of a grid-only sweep, in :func:`expand`'s
        order (first axis slowest), from each axis's value texts made once."""
        columns = [[self._part(a.path, v) for v in a.values] for a in axes]
        order = sorted(range(len(axes)), key=lambda i: axes[i].path)
        head, tail = self.head + "{", "},\"seed\":"
        if len(axes) == 1:
            return [f"{head}{part}{tail}" for part in columns[0]]
        pick = operator.itemgetter(*order)
        return [f"{head}{','.join(pick(combo))}{tail}" for combo in itertools.product(*columns)]

    def of_seed(self, point_text: str, seed: int) -> str:
        text = f"{point_text}{int(seed)}{self.tail}"
        return hashlib.sha256(text.encode()).hexdigest()[:20]


class SweepFile:
    """A sweep file's data and the place of each of its entries (for located errors)."""

    def __init__(self, doc: Any = None) -> None:
        self.doc = doc
        self.data: dict[str, Any] = doc.data if doc is not None else {}

    def error(self, message: str, *loc: str | int) -> SweepError:
        """``message`` placed at the entry ``loc`` (``FILE:LINE:COL: path: message``)."""
        return from_problem(self.doc.problem(loc, message))

    def place(self, *loc: str | int) -> str:
        """``FILE:LINE:COL`` of the entry ``loc``; empty without a file."""
        if self.doc is None:
            return ""
        p = self.doc.problem(loc, "")
        return f"{p.file}:{p.line}:{p.col}"


def read_sweep_file(path: str | Path) -> SweepFile:
    p = Path(path)
    if not p.is_file():
        raise SweepError("no such sweep file", whole_file(p))
    from hpct.config.errors import ConfigError
    from hpct.config.loader import parse_yaml, read_text

    try:  # the config reader's safe, located YAML (tags, aliases, duplicates, bombs)
        file = SweepFile(parse_yaml(read_text(p), str(p)))
    except ConfigError as exc:
        raise from_problem(exc.problems[0]) from None
    if not isinstance(file.doc.data, dict):
        raise SweepError("a sweep file is a mapping with config, axes, seeds, ...",
                         whole_file(p))
    for key in file.data:
        if key not in FILE_KEYS:
            import difflib

            close = difflib.get_close_matches(str(key), FILE_KEYS, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise file.error(f"unknown key{hint}; known: {', '.join(FILE_KEYS)}", key)
    return file


def is_sweep_file(path: str | Path) -> bool:
    """A YAML mapping with neither ``levels`` nor ``plant`` is a sweep file, not a config
    (so a sweep file with a misspelled key, or broken YAML, is reported as one)."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except OSError:
        return False
    except (yaml.YAMLError, UnicodeDecodeError, RecursionError):
        return True
    return isinstance(data, dict) and "levels" not in data and "plant" not in data


def _file_axis(path: str, spec: Any, file: SweepFile) -> Axis:
    """``PATH: values`` or ``PATH: {values: ..., label: NAME}``."""
    with placed(lambda: file.place("axes", path)):
        if isinstance(spec, dict):
            unknown = sorted(set(spec) - {"values", "label"})
            if unknown or "values" not in spec:
                raise SweepError(f"axis {path}: expected {{values: ..., label: NAME}}")
            axis = _parse_values(path, spec["values"])
            return replace(axis, label=str(spec.get("label") or ""))
        return _parse_values(path, spec)


def _fixed_from_file(file: SweepFile) -> list[tuple[str, str]]:
    """The file's ``set`` entries, each with its place."""
    value = file.data.get("set")
    if value is None:
        return []
    if isinstance(value, dict):
        return [(f"{k}={format_value(v)}", file.place("set", k)) for k, v in value.items()]
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return [(v, file.place("set", i)) for i, v in enumerate(value)]
    raise file.error("`set` is a list of PATH=VALUE or a mapping PATH: VALUE", "set")


def _seeds_from_file(file: SweepFile) -> int | list[int] | None:
    value = file.data.get("seeds")
    if value is None:
        return None
    if isinstance(value, bool):
        raise file.error("`seeds` is a count or a list of integers", "seeds")
    if isinstance(value, int):
        return value
    if isinstance(value, list) and value and all(
        isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in value
    ):
        if len(set(value)) != len(value):
            raise file.error("`seeds` has duplicates", "seeds")
        return value
    raise file.error("`seeds` is a count or a list of non-negative integers", "seeds")


def build(
    config: str | Path | None = None,
    *,
    sweep_file: str | Path | None = None,
    grid: list[str] | None = None,
    random: list[str] | None = None,
    samples: int | None = None,
    seeds: int | None = None,
    sets: list[str] | None = None,
    metrics: list[str] | None = None,
    analysis: bool | None = None,
    validate: bool = True,
) -> Sweep:
    """Combine a sweep file (if any) with command-line axes and options into a Sweep.

    Command-line values win: a positional config replaces the file's, ``--grid`` and
    ``--random`` on a path the file sweeps replace that axis, ``--seeds`` and ``--metric``
    replace the file's, ``--set`` adds to the file's ``set``. ``analysis`` (linearise each
    run's config too, for ``analysis.*`` metrics) defaults to the file's.
    """
    file = SweepFile()
    source: Path | None = None
    if sweep_file is not None:
        shown = packaged_file(sweep_file, "sweeps")
        file = read_sweep_file(shown)
        source = shown.resolve()
    data = file.data
    if config is None:
        if "config" not in data:
            raise SweepError("no config: give CONFIG or a sweep file with `config:`",
                             whole_file(sweep_file) if sweep_file is not None else "CONFIG:1:1")
        assert source is not None
        with placed(lambda: file.place("config")):
            cfg = source.parent / str(data["config"])
            if not cfg.exists() and "/" not in str(data["config"]):  # a packaged config
                cfg = packaged_file(f"hpct:{data['config']}", "configs")
            if not cfg.is_file():
                raise SweepError(f"config: no config file {cfg}")
    else:
        cfg = packaged_file(config, "configs")
        if not cfg.is_file():
            raise SweepError("no such config file", whole_file(cfg))
    cfg = cfg.resolve()
    raw = _read_config(cfg)  # read once: every run of the sweep runs this text
    config_hash = hashlib.sha256(raw).hexdigest()
    config_text = _decode(raw, cfg)

    # every fixed override and axis with its place, for located errors
    fixed_placed = _fixed_from_file(file) + [
        (text, option("--set", i)) for i, text in enumerate(sets or [], 1)]
    fixed = tuple(text for text, _ in fixed_placed)
    places = {"fixed": [where for _, where in fixed_placed]}
    axes: dict[str, Axis] = {}
    axis_places: dict[str, str] = {}
    file_axes = data.get("axes") or {}
    if not isinstance(file_axes, dict):
        raise file.error("`axes` is a mapping PATH: values", "axes")
    for path, spec in file_axes.items():
        axes[str(path)] = _file_axis(str(path), spec, file)
        axis_places[str(path)] = file.place("axes", path)
    for flag, texts_ in (("--grid", grid), ("--random", random)):
        for i, text in enumerate(texts_ or [], 1):
            with placed(option(flag, i)):
                a = parse_axis(text, random=flag == "--random")
            axes[a.path] = a
            axis_places[a.path] = option(flag, i)
    if not axes and seeds is None and "seeds" not in data:  # axes, or episodes over seeds
        raise SweepError("nothing to sweep: give --grid/--random axes, --seeds N (episodes "
                         "of the config as it is) or a sweep file",
                         whole_file(sweep_file) if sweep_file is not None else "--grid:1:1")
    if "seed" in axes:
        raise SweepError("sweep seeds with --seeds (or `seeds:` in a sweep file), not an axis",
                         axis_places["seed"])

    if samples is None and "samples" in data:
        samples = data["samples"]
        if not isinstance(samples, int) or isinstance(samples, bool) or samples < 1:
            raise file.error("`samples` must be a whole number >= 1", "samples")
    if samples is not None and samples < 1:
        raise SweepError(f"must be >= 1, got {samples}", option("--samples"))
    samples_place = option("--samples") if "samples" not in data else file.place("samples")
    seeds_place = option("--seeds") if seeds is not None or "seeds" not in data \
        else file.place("seeds")

    base_seed, resolved = _base_config(cfg, list(fixed), places["fixed"], config_text)
    seed_spec = seeds if seeds is not None else _seeds_from_file(file)
    n_seeds = len(seed_spec) if isinstance(seed_spec, list) else \
        1 if seed_spec is None else int(seed_spec)
    largest = max(axes.values(), key=lambda a: len(a.values) if a.kind == "grid" else 0,
                  default=None)
    with placed(axis_places[largest.path] if largest is not None else seeds_place):
        check_size(list(axes.values()), samples, max(n_seeds, 1))
    with placed(seeds_place):
        seed_list = list(seed_spec) if isinstance(seed_spec, list) \
            else derive_seeds(base_seed, n_seeds)
        check_seeds(seed_list)

    metric_places = [option("--metric", i) for i in range(1, len(metrics or []) + 1)] \
        if metrics else [file.place("metrics", i) for i in range(len(data.get("metrics") or []))]
    metric_list = list(metrics) if metrics else list(data.get("metrics") or [])
    for m, where in zip(metric_list, metric_places, strict=True):
        if not isinstance(m, str) or not m:
            raise SweepError("metrics are dotted names, e.g. controllers.x.settling_time", where)

    if analysis is None:
        analysis = data.get("analysis", False)
        if not isinstance(analysis, bool):
            raise file.error("`analysis` is true or false", "analysis")
    check_metric_names(metric_list, resolved, analysis, metric_places)
    with placed(samples_place):
        points = expand(list(axes.values()), samples, base_seed)
    if validate:
        check_points(cfg, fixed, points, config_text, list(axes.values()),
                     places["fixed"], axis_places)
    runs: list[RunSpec] = []
    ids = RunIds(config_hash, fixed, analysis)
    grid_only = bool(axes) and all(a.kind == "grid" for a in axes.values())
    texts = ids.grid_texts(list(axes.values())) if grid_only else None
    for pi, point in enumerate(points):
        text = texts[pi] if texts is not None else ids.point_text(point)
        for si, seed in enumerate(seed_list):
            runs.append(RunSpec(ids.of_seed(text, seed), pi, si, point, seed, fixed))
    name = str(data.get("name") or (source.stem if source else cfg.stem))
    sweep_key = json.dumps(
        {"config": config_hash, "runs": [r.run_id for r in runs]}, separators=(",", ":")
    )
    return Sweep(
        name=name, config=cfg, config_hash=config_hash, fixed=fixed,
        axes=tuple(axes.values()), samples=samples, seeds=tuple(seed_list),
        metrics=tuple(metric_list), points=tuple(points), runs=tuple(runs),
        sweep_id=hashlib.sha256(sweep_key.encode()).hexdigest()[:16], source=source,
        analysis=analysis, config_text=config_text,
    )


def packaged_file(target: str | Path, *kinds: Literal["configs", "sweeps", "tunes"]) -> Path:
    """``target`` if it is a file, else the packaged file it names (see hpct.packaged)."""
    from hpct.config.errors import ConfigError
    from hpct.packaged import resolve

    try:
        return resolve(target, kinds)
    except ConfigError as exc:
        raise from_problem(exc.problems[0]) from None


def _read_config(cfg: Path) -> bytes:
    try:
        return cfg.read_bytes()
    except OSError as exc:
        raise SweepError(f"cannot read: {exc.strerror}", whole_file(cfg)) from None


def _decode(raw: bytes, cfg: Path) -> str:
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise SweepError("not UTF-8 text", whole_file(cfg)) from None
    return text.replace("\r\n", "\n").replace("\r", "\n")  # as read_text() reads it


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


def _base_config(cfg: Path, fixed: list[str], places: list[str], text: str) -> tuple[int, Any]:
    """The config's seed (after the fixed overrides) and its resolved form."""
    experiment, resolved = _load_checked(cfg, fixed, places, "", text)
    return int(experiment.seed or 0), resolved


def _load_checked(cfg: Path, overrides: list[str], places: list[str], label: str,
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


FULL_CHECK = 64  # sweeps up to this many points have every point validated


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
        _load_checked(cfg, overrides, places, f"point {label}: ", text)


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
