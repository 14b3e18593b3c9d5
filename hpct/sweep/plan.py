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
import json
import math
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
from hpct.sweep.errors import SweepError

FILE_KEYS = ("name", "description", "config", "set", "axes", "samples", "seeds", "metrics",
             "analysis")


@dataclass(frozen=True)
class RunSpec:
    run_id: str
    point_index: int
    seed_index: int
    point: Point
    seed: int
    overrides: tuple[str, ...]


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
        text = f"{self.head}{{{','.join(parts)}}},\"seed\":{int(seed)}{self.tail}"
        return hashlib.sha256(text.encode()).hexdigest()[:20]


def read_sweep_file(path: str | Path) -> dict[str, Any]:
    p = Path(path)
    if not p.is_file():
        raise SweepError(f"no sweep file {p}")
    from hpct.config.errors import ConfigError
    from hpct.config.loader import parse_yaml, read_text

    try:  # the config reader's safe, located YAML (tags, aliases, duplicates, bombs)
        data = parse_yaml(read_text(p), str(p)).data
    except ConfigError as exc:
        raise SweepError(str(exc.problems[0])) from None
    if not isinstance(data, dict):
        raise SweepError(f"{p}: a sweep file is a mapping with config, axes, seeds, ...")
    unknown = sorted(set(data) - set(FILE_KEYS))
    if unknown:
        import difflib

        hints = [f"{k!r} (did you mean {close[0]!r}?)" if close else repr(k)
                 for k in unknown
                 if (close := difflib.get_close_matches(k, FILE_KEYS, n=1)) or True]
        raise SweepError(f"{p}: unknown key(s) {', '.join(hints)}; known: "
                         f"{', '.join(FILE_KEYS)}")
    return data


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


def _file_axis(path: str, spec: Any, where: Path | None) -> Axis:
    """``PATH: values`` or ``PATH: {values: ..., label: NAME}``."""
    if isinstance(spec, dict):
        unknown = sorted(set(spec) - {"values", "label"})
        if unknown or "values" not in spec:
            raise SweepError(f"{where}: axis {path}: expected {{values: ..., label: NAME}}")
        axis = _parse_values(path, spec["values"])
        return replace(axis, label=str(spec.get("label") or ""))
    return _parse_values(path, spec)


def _fixed_from_file(value: Any, where: Path) -> list[str]:
    if value is None:
        return []
    if isinstance(value, dict):
        return [f"{k}={format_value(v)}" for k, v in value.items()]
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return list(value)
    raise SweepError(f"{where}: `set` is a list of PATH=VALUE or a mapping PATH: VALUE")


def _seeds_from_file(value: Any, where: Path) -> int | list[int] | None:
    if value is None:
        return None
    if isinstance(value, bool):
        raise SweepError(f"{where}: `seeds` is a count or a list of integers")
    if isinstance(value, int):
        return value
    if isinstance(value, list) and value and all(
        isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in value
    ):
        if len(set(value)) != len(value):
            raise SweepError(f"{where}: `seeds` has duplicates")
        return value
    raise SweepError(f"{where}: `seeds` is a count or a list of non-negative integers")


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
    data: dict[str, Any] = {}
    source: Path | None = None
    if sweep_file is not None:
        source = packaged_file(sweep_file, "sweeps").resolve()
        data = read_sweep_file(source)
    if config is None:
        if "config" not in data:
            raise SweepError("no config: give CONFIG or a sweep file with `config:`")
        assert source is not None
        cfg = source.parent / str(data["config"])
        if not cfg.exists() and "/" not in str(data["config"]):  # a packaged config's name
            cfg = packaged_file(f"hpct:{data['config']}", "configs")
        cfg = cfg.resolve()
    else:
        cfg = packaged_file(config, "configs").resolve()
    if not cfg.is_file():
        raise SweepError(f"no config file {cfg}")
    raw = _read_config(cfg)  # read once: every run of the sweep runs this text
    config_hash = hashlib.sha256(raw).hexdigest()
    config_text = _decode(raw, cfg)

    fixed = tuple(_fixed_from_file(data.get("set"), source or cfg) + list(sets or []))
    axes: dict[str, Axis] = {}
    file_axes = data.get("axes") or {}
    if not isinstance(file_axes, dict):
        raise SweepError(f"{source}: `axes` is a mapping PATH: values")
    for path, spec in file_axes.items():
        axes[str(path)] = _file_axis(str(path), spec, source)
    for text in grid or []:
        a = parse_axis(text)
        axes[a.path] = a
    for text in random or []:
        a = parse_axis(text, random=True)
        axes[a.path] = a
    if not axes:
        raise SweepError("nothing to sweep: give --grid/--random axes or a sweep file")
    if "seed" in axes:
        raise SweepError("sweep seeds with --seeds (or `seeds:` in a sweep file), not an axis")

    if samples is None and "samples" in data:
        samples = data["samples"]
        if not isinstance(samples, int) or isinstance(samples, bool) or samples < 1:
            raise SweepError(f"{source}: `samples` must be a whole number >= 1")
    if samples is not None and samples < 1:
        raise SweepError(f"--samples must be >= 1, got {samples}")

    base_seed, resolved = _base_config(cfg, list(fixed), config_text)
    seed_spec = seeds if seeds is not None else _seeds_from_file(data.get("seeds"), source or cfg)
    n_seeds = len(seed_spec) if isinstance(seed_spec, list) else \
        1 if seed_spec is None else int(seed_spec)
    check_size(list(axes.values()), samples, max(n_seeds, 1))
    seed_list = list(seed_spec) if isinstance(seed_spec, list) \
        else derive_seeds(base_seed, n_seeds)
    check_seeds(seed_list)

    metric_list = list(metrics) if metrics else list(data.get("metrics") or [])
    if not all(isinstance(m, str) and m for m in metric_list):
        raise SweepError("metrics are dotted names, e.g. controllers.x.settling_time")

    if analysis is None:
        analysis = data.get("analysis", False)
        if not isinstance(analysis, bool):
            raise SweepError(f"{source}: `analysis` is true or false")
    check_metric_names(metric_list, resolved, analysis)
    points = expand(list(axes.values()), samples, base_seed)
    if validate:
        check_points(cfg, fixed, points, config_text)
    runs: list[RunSpec] = []
    ids = RunIds(config_hash, fixed, analysis)
    texts: dict[tuple[str, type, Any], str] = {}  # (path, type, value) -> "path=value"

    def setting(path: str, value: Any) -> str:
        if isinstance(value, list | dict):
            return f"{path}={format_value(value)}"
        text = texts.get((path, type(value), value))
        if text is None:
            text = texts[(path, type(value), value)] = f"{path}={format_value(value)}"
        return text

    for pi, point in enumerate(points):
        overrides = (*fixed, *(setting(p, v) for p, v in point.items()))
        for si, seed in enumerate(seed_list):
            runs.append(RunSpec(ids(point, seed), pi, si, point, seed, overrides))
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


def packaged_file(target: str | Path, *kinds: Literal["configs", "sweeps"]) -> Path:
    """``target`` if it is a file, else the packaged file it names (see hpct.packaged)."""
    from hpct.config.errors import ConfigError
    from hpct.packaged import resolve

    try:
        return resolve(target, kinds)
    except ConfigError as exc:
        raise SweepError(str(exc)) from None


def _read_config(cfg: Path) -> bytes:
    try:
        return cfg.read_bytes()
    except OSError as exc:
        raise SweepError(f"cannot read {cfg}: {exc.strerror}") from None


def _decode(raw: bytes, cfg: Path) -> str:
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise SweepError(f"{cfg}: not UTF-8 text") from None
    return text.replace("\r\n", "\n").replace("\r", "\n")  # as read_text() reads it


def check_metric_names(metrics: list[str], resolved: Any, analysis: bool) -> None:
    """Every metric must be one a run of the config reports (before the first run)."""
    from hpct.config.semantic import metric_problem

    for m in metrics:
        if m == "wall_time":
            continue
        if m.split(".")[0] == "analysis":
            if not analysis:
                raise SweepError(f"metric {m!r}: analysis.* metrics need --analysis")
            continue
        if m.split(".")[0] == "expectations":
            _check_expectation_metric(m, len(resolved.model.expect))
            continue
        problem = metric_problem(m, resolved.controller_level, resolved.interface)
        if problem is not None:
            raise SweepError(f"metric {m!r}: {problem}")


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


def _base_config(cfg: Path, fixed: list[str], text: str) -> tuple[int, Any]:
    """The config's seed (after the fixed overrides) and its resolved form."""
    experiment, resolved = _load_checked(cfg, fixed, "", text)
    return int(experiment.seed or 0), resolved


def _load_checked(cfg: Path, overrides: list[str], where: str,
                  text: str) -> tuple[Any, Any]:
    """Validate config + overrides the way a run will (without running); SweepError if bad."""
    try:
        from hpct.config.loader import load_config

        experiment, resolved = load_config(cfg, overrides, text=text)
    except SweepError:
        raise
    except Exception as exc:
        lines = [ln for ln in str(exc).strip().splitlines() if ln.strip()] or [type(exc).__name__]
        lines[0] = re.sub(r"^--set:\d+:\d+: ", "", lines[0])
        lines[0] = re.sub(r" \(from --set [^)]*\)$", "", lines[0])
        more = f" (+{len(lines) - 1} more)" if len(lines) > 1 else ""
        raise SweepError(f"{where}{lines[0]}{more}") from None
    return experiment, resolved


FULL_CHECK = 64  # sweeps up to this many points have every point validated


def check_points(cfg: Path, fixed: tuple[str, ...], points: list[Point], text: str) -> None:
    """Every point must give a valid config; the first bad one is reported.

    A larger sweep is not validated point by point (a million points would take hours):
    each axis's extreme values (first, last, smallest, largest) are, with the other axes at
    the first point's values. A point that still fails fails as its run does, stored."""
    chosen = points if len(points) <= FULL_CHECK else _corners(points)
    for point in chosen:
        label = ", ".join(f"{k}={format_value(v)}" for k, v in point.items())
        overrides = [*fixed, *(f"{p}={format_value(v)}" for p, v in point.items())]
        _load_checked(cfg, overrides, f"point {label}: ", text)


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _corners(points: list[Point]) -> list[Point]:
    """The first point, and the points that move one axis from it to an extreme value."""
    first = points[0]
    out = [first]
    for path in first:
        column = [p[path] for p in points]
        picks = [column[0], column[-1]]
        numbers = [v for v in column if _number(v)]
        if numbers:
            picks += [min(numbers), max(numbers)]
        for value in picks:
            point = {**first, path: value}
            if point not in out:
                out.append(point)
    return out
