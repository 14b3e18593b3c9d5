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
import re
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

import yaml

from hpct.sweep.axes import Axis, Point, derive_seeds, expand, format_value, parse_axis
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

    def plan(self) -> dict[str, Any]:
        """JSON-able description stored with the sweep (what ``hpct results`` reads)."""
        return {
            "name": self.name,
            "config": str(self.config),
            "config_hash": self.config_hash,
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
    content: dict[str, Any] = {"config": config_hash, "set": list(fixed),
                               "point": _canon(dict(point)), "seed": int(seed)}
    if analysis:
        content["analysis"] = True
    key = json.dumps(content, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(key.encode()).hexdigest()[:20]


def read_sweep_file(path: str | Path) -> dict[str, Any]:
    p = Path(path)
    if not p.is_file():
        raise SweepError(f"no sweep file {p}")
    try:
        data = yaml.safe_load(p.read_text())
    except yaml.YAMLError as exc:
        raise SweepError(f"{p}: not valid YAML: {str(exc).splitlines()[0]}") from None
    if not isinstance(data, dict):
        raise SweepError(f"{p}: a sweep file is a mapping with config, axes, seeds, ...")
    unknown = sorted(set(data) - set(FILE_KEYS))
    if unknown:
        raise SweepError(f"{p}: unknown key(s) {', '.join(unknown)}; known: {', '.join(FILE_KEYS)}")
    return data


def is_sweep_file(path: str | Path) -> bool:
    """A YAML mapping with ``axes`` and no ``levels`` is a sweep file, not a config."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError):
        return False
    return isinstance(data, dict) and "axes" in data and "levels" not in data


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
    config_hash = hashlib.sha256(cfg.read_bytes()).hexdigest()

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

    base_seed = _config_seed(cfg, list(fixed))
    seed_spec = seeds if seeds is not None else _seeds_from_file(data.get("seeds"), source or cfg)
    if isinstance(seed_spec, list):
        seed_list = list(seed_spec)
    else:
        seed_list = derive_seeds(base_seed, 1 if seed_spec is None else int(seed_spec))

    metric_list = list(metrics) if metrics else list(data.get("metrics") or [])
    if not all(isinstance(m, str) and m for m in metric_list):
        raise SweepError("metrics are dotted names, e.g. controllers.x.settling_time")

    if analysis is None:
        analysis = data.get("analysis", False)
        if not isinstance(analysis, bool):
            raise SweepError(f"{source}: `analysis` is true or false")
    points = expand(list(axes.values()), samples, base_seed)
    runs: list[RunSpec] = []
    for pi, point in enumerate(points):
        overrides = (*fixed, *(f"{p}={format_value(v)}" for p, v in point.items()))
        for si, seed in enumerate(seed_list):
            runs.append(RunSpec(run_id(config_hash, fixed, point, seed, analysis), pi, si,
                                point, seed, overrides))
    if validate:
        check_points(cfg, [r.overrides for r in runs if r.seed_index == 0], points)
    name = str(data.get("name") or (source.stem if source else cfg.stem))
    sweep_key = json.dumps(
        {"config": config_hash, "runs": [r.run_id for r in runs]}, separators=(",", ":")
    )
    return Sweep(
        name=name, config=cfg, config_hash=config_hash, fixed=fixed,
        axes=tuple(axes.values()), samples=samples, seeds=tuple(seed_list),
        metrics=tuple(metric_list), points=tuple(points), runs=tuple(runs),
        sweep_id=hashlib.sha256(sweep_key.encode()).hexdigest()[:16], source=source,
        analysis=analysis,
    )


def packaged_file(target: str | Path, *kinds: Literal["configs", "sweeps"]) -> Path:
    """``target`` if it is a file, else the packaged file it names (see hpct.packaged)."""
    from hpct.config.errors import ConfigError
    from hpct.packaged import resolve

    try:
        return resolve(target, kinds)
    except ConfigError as exc:
        raise SweepError(str(exc)) from None


def _config_seed(cfg: Path, fixed: list[str]) -> int:
    experiment = _load_checked(cfg, fixed, "")
    seed = getattr(experiment, "seed", None)
    if seed is None:
        seed = getattr(getattr(experiment, "config", None), "seed", None)
    return int(seed or 0)


def _load_checked(cfg: Path, overrides: list[str], where: str) -> Any:
    """Validate config + overrides the way a run will (without running); SweepError if bad."""
    try:
        from hpct.config.loader import load_config

        experiment, _ = load_config(cfg, overrides)
    except SweepError:
        raise
    except Exception as exc:
        lines = [ln for ln in str(exc).strip().splitlines() if ln.strip()] or [type(exc).__name__]
        lines[0] = re.sub(r"^--set:\d+:\d+: ", "", lines[0])
        lines[0] = re.sub(r" \(from --set [^)]*\)$", "", lines[0])
        more = f" (+{len(lines) - 1} more)" if len(lines) > 1 else ""
        raise SweepError(f"{where}{lines[0]}{more}") from None
    return experiment


def check_points(cfg: Path, overrides: list[tuple[str, ...]], points: list[Point]) -> None:
    """Every point must give a valid config; the first bad one is reported."""
    for ov, point in zip(overrides, points, strict=True):
        label = ", ".join(f"{k}={format_value(v)}" for k, v in point.items())
        _load_checked(cfg, list(ov), f"point {label}: ")
