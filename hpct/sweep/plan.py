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
point and the seed: change any of them and it is a different run. The file itself is read
by :mod:`hpct.sweep.files`, the config by :mod:`hpct.sweep.source`.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import operator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hpct.sweep import source as src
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
from hpct.sweep.errors import SweepError, option, placed, whole_file
from hpct.sweep.files import (
    SweepFile,
    file_axis,
    fixed_from_file,
    read_sweep_file,
    seeds_from_file,
)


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
    file, source = _open(sweep_file)
    whole = whole_file(sweep_file) if sweep_file is not None else ""
    cfg = src.find_config(config, file.data.get("config"), source,
                          lambda: file.place("config"),
                          SweepError("no config: give CONFIG or a sweep file with `config:`",
                                     whole or "CONFIG:1:1"))
    read = src.read_config(cfg)  # read once: every run of the sweep runs this text
    # every fixed override and axis with its place, for located errors
    fixed_placed = fixed_from_file(file) + [
        (text, option("--set", i)) for i, text in enumerate(sets or [], 1)]
    fixed = tuple(text for text, _ in fixed_placed)
    fixed_places = [where for _, where in fixed_placed]
    axes, axis_places = _axes(file, grid, random, whole or "--grid:1:1", seeds)
    samples, samples_place = _samples(file, samples)
    base_seed, resolved = _base_config(cfg, list(fixed), fixed_places, read.text)
    seed_list = _seeds(file, seeds, base_seed, axes, axis_places, samples)
    metric_list, metric_places = _metrics(file, metrics)
    analysis = _analysis(file, analysis)
    src.check_metric_names(metric_list, resolved, analysis, metric_places)
    with placed(samples_place):
        points = expand(list(axes.values()), samples, base_seed)
    if validate:
        src.check_points(cfg, fixed, points, read.text, list(axes.values()), fixed_places,
                         axis_places)
    runs = _runs(read.config_hash, fixed, analysis, list(axes.values()), points, seed_list)
    sweep_key = json.dumps(
        {"config": read.config_hash, "runs": [r.run_id for r in runs]}, separators=(",", ":")
    )
    return Sweep(
        name=str(file.data.get("name") or (source.stem if source else cfg.stem)), config=cfg,
        config_hash=read.config_hash, fixed=fixed, axes=tuple(axes.values()),
        samples=samples, seeds=tuple(seed_list), metrics=tuple(metric_list),
        points=tuple(points), runs=tuple(runs),
        sweep_id=hashlib.sha256(sweep_key.encode()).hexdigest()[:16], source=source,
        analysis=analysis, config_text=read.text,
    )


def _open(sweep_file: str | Path | None) -> tuple[SweepFile, Path | None]:
    """The sweep file (an empty one without) and its resolved path."""
    if sweep_file is None:
        return SweepFile(), None
    shown = src.packaged_file(sweep_file, "sweeps")
    return read_sweep_file(shown), shown.resolve()


def _axes(file: SweepFile, grid: list[str] | None, random: list[str] | None,
          nothing_at: str, seeds: int | None = None) -> tuple[dict[str, Axis], dict[str, str]]:
    """The file's axes, then the command line's (replacing the file's on the same path),
    and the place of each. None at all is a sweep of episodes when seeds are given (the
    config as it is, over them)."""
    axes: dict[str, Axis] = {}
    axis_places: dict[str, str] = {}
    file_axes = file.data.get("axes") or {}
    if not isinstance(file_axes, dict):
        raise file.error("`axes` is a mapping PATH: values", "axes")
    for path, spec in file_axes.items():
        axes[str(path)] = file_axis(str(path), spec, file)
        axis_places[str(path)] = file.place("axes", path)
    for flag, texts_ in (("--grid", grid), ("--random", random)):
        for i, text in enumerate(texts_ or [], 1):
            with placed(option(flag, i)):
                a = parse_axis(text, random=flag == "--random")
            axes[a.path] = a
            axis_places[a.path] = option(flag, i)
    if not axes and seeds is None and "seeds" not in file.data:
        raise SweepError("nothing to sweep: give --grid/--random axes, --seeds N (episodes "
                         "of the config as it is) or a sweep file", nothing_at)
    if "seed" in axes:
        raise SweepError("sweep seeds with --seeds (or `seeds:` in a sweep file), not an axis",
                         axis_places["seed"])
    return axes, axis_places


def _samples(file: SweepFile, samples: int | None) -> tuple[int | None, str]:
    """The number of random draws (the command line's, else the file's) and its place."""
    data = file.data
    if samples is None and "samples" in data:
        samples = data["samples"]
        if not isinstance(samples, int) or isinstance(samples, bool) or samples < 1:
            raise file.error("`samples` must be a whole number >= 1", "samples")
    if samples is not None and samples < 1:
        raise SweepError(f"must be >= 1, got {samples}", option("--samples"))
    return samples, option("--samples") if "samples" not in data else file.place("samples")


def _seeds(file: SweepFile, seeds: int | None, base_seed: int, axes: dict[str, Axis],
           axis_places: dict[str, str], samples: int | None) -> list[int]:
    """The seeds every point runs with (a count derived from the config's seed, or the
    file's list), once the sweep's size is known to be within bounds."""
    seeds_place = option("--seeds") if seeds is not None or "seeds" not in file.data \
        else file.place("seeds")
    seed_spec = seeds if seeds is not None else seeds_from_file(file)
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
    return seed_list


def _metrics(file: SweepFile, metrics: list[str] | None) -> tuple[list[str], list[str]]:
    """The metrics to summarise (the command line's, else the file's), with their places."""
    written = file.data.get("metrics") or []
    places = [option("--metric", i) for i in range(1, len(metrics or []) + 1)] \
        if metrics else [file.place("metrics", i) for i in range(len(written))]
    chosen = list(metrics) if metrics else list(written)
    for m, where in zip(chosen, places, strict=True):
        if not isinstance(m, str) or not m:
            raise SweepError("metrics are dotted names, e.g. controllers.x.settling_time", where)
    return chosen, places


def _analysis(file: SweepFile, analysis: bool | None) -> bool:
    if analysis is not None:
        return analysis
    value = file.data.get("analysis", False)
    if not isinstance(value, bool):
        raise file.error("`analysis` is true or false", "analysis")
    return value


def _runs(config_hash: str, fixed: tuple[str, ...], analysis: bool, axes: list[Axis],
          points: list[Point], seed_list: list[int]) -> list[RunSpec]:
    """Every (point, seed) with its run id, point by point."""
    runs: list[RunSpec] = []
    ids = RunIds(config_hash, fixed, analysis)
    texts = ids.grid_texts(axes) if axes and all(a.kind == "grid" for a in axes) else None
    for pi, point in enumerate(points):
        text = texts[pi] if texts is not None else ids.point_text(point)
        for si, seed in enumerate(seed_list):
            runs.append(RunSpec(ids.of_seed(text, seed), pi, si, point, seed, fixed))
    return runs


def _base_config(cfg: Path, fixed: list[str], places: list[str], text: str) -> tuple[int, Any]:
    """The config's seed (after the fixed overrides) and its resolved form."""
    experiment, resolved = src.load_checked(cfg, fixed, places, "", text)
    return int(experiment.seed or 0), resolved
