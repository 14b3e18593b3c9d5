"""A study definition (from a tune file and/or the command line), checked before any trial.

A tune file is YAML, validated by a pydantic model (errors located ``FILE:LINE:COL``)::

    name: pendulum                         # study and store name (default: the file's stem)
    config: ../configs/pendulum.yaml       # relative to the tune file, or a packaged name
    set: [timing.duration=24]              # fixed overrides for every run (or a mapping)
    params:                                # PATH: LOW:HIGH[:log|:int], same paths as --set
      levels.lean.controllers.lean.kp: 2:20:log
      levels.cart_velocity.controllers.cart_vx.kp: {low: 20, high: 120, log: true}
    minimize: max(expectations.4.value, expectations.6.value)   # or maximize: METRIC
    aggregate: worst                       # worst | mean | quantile(Q), over variants x seeds
    over: ../sweeps/pendulum_plants.yaml   # variants: a sweep's grid, or a list of overrides
    seeds: 1                               # count (from the config seed) or a list
    trials: 200                            # finished trials the study aims at (resumable)
    sampler: tpe                           # tpe (default) | cmaes | random
    sampler_seed: 0
    claims: true                           # a run failing a claim of `expect:` is infeasible
    early_stop: true                       # stop a trial once it is infeasible or cannot win
    baseline: false                        # trial 0: the config's own values of the params

A METRIC is a dotted run metric (``plant.mean_vx``) or ``max(A, B, ...)`` / ``min(...)``
of several, per run.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from hpct.sweep.axes import check_seeds, derive_seeds, format_value
from hpct.sweep.errors import SweepError, from_problem, option, placed, whole_file
from hpct.sweep.plan import (
    SweepFile,
    _fixed_from_file,
    _load_checked,
    _read_config,
    check_metric_names,
    packaged_file,
)
from hpct.sweep.plan import _decode as decode_config

Point = dict[str, Any]
SAMPLERS = ("tpe", "cmaes", "random")
MAX_TRIALS = 100_000
MAX_RUNS_PER_TRIAL = 10_000


class _ParamModel(BaseModel):
    model_config = ConfigDict(extra="forbid")
    low: float
    high: float
    log: bool = False
    int: bool = False


class TuneFileModel(BaseModel):
    """The keys of a tune file (see the module docstring)."""

    model_config = ConfigDict(extra="forbid")
    name: str | None = None
    description: str | None = None
    config: str | None = None
    set: list[str] | dict[str, Any] | None = None
    params: dict[str, str | list[float | str] | _ParamModel | float] | None = None
    minimize: str | None = None
    maximize: str | None = None
    aggregate: str | None = None
    over: str | list[str | list[str] | dict[str, Any]] | None = None
    seeds: int | list[int] | None = None
    trials: int | None = None
    sampler: Literal["tpe", "cmaes", "random"] | None = None
    sampler_seed: Annotated[int, Field(ge=0, le=2**32 - 1)] | None = None
    claims: bool | None = None
    early_stop: bool | None = None
    baseline: bool | None = None
    timeout: float | None = None

    @field_validator("trials")
    @classmethod
    def _trials(cls, v: int | None) -> int | None:
        if v is not None and not 1 <= v <= MAX_TRIALS:
            raise ValueError(f"must be 1 .. {MAX_TRIALS}")
        return v

    @field_validator("timeout")
    @classmethod
    def _timeout(cls, v: float | None) -> float | None:
        if v is not None and not 0 < v < math.inf:
            raise ValueError("must be a positive number of seconds")
        return v


@dataclass(frozen=True)
class Param:
    """One searched parameter: a ``--set`` path and its range."""

    path: str
    low: float
    high: float
    log: bool = False
    integer: bool = False

    def spec(self) -> str:
        return f"{format_value(self.low)}:{format_value(self.high)}" + \
            (":log" if self.log else "") + (":int" if self.integer else "")


@dataclass(frozen=True)
class Objective:
    """The per-run metric (one name, or the max/min of several) and its aggregate."""

    direction: Literal["minimize", "maximize"]
    text: str
    metrics: tuple[str, ...]
    combine: Literal["max", "min"] | None
    aggregate: Literal["worst", "mean", "quantile"] = "worst"
    q: float = 1.0

    @property
    def aggregate_text(self) -> str:
        return f"quantile({format_value(self.q)})" if self.aggregate == "quantile" \
            else self.aggregate

    def of_run(self, metrics: dict[str, Any]) -> float | None:
        """The run's objective value, or None if a metric is missing or not a number."""
        from hpct.sweep.summary import lookup

        values: list[float] = []
        for m in self.metrics:
            try:
                v = lookup(metrics, m)
            except KeyError:
                return None
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                return None
            values.append(float(v))
        if self.combine == "min":
            return min(values)
        return max(values)

    def of_trial(self, values: list[float]) -> float:
        """The aggregate over a trial's runs (worst: max when minimising, min when
        maximising; quantile Q: the value a fraction Q of the runs do at least as well as)."""
        import numpy as np

        if not values:
            return math.inf if self.direction == "minimize" else -math.inf
        if self.aggregate == "mean":
            return math.fsum(values) / len(values)
        if self.aggregate == "quantile":
            q = self.q if self.direction == "minimize" else 1.0 - self.q
            return float(np.quantile(np.asarray(values), q))
        return max(values) if self.direction == "minimize" else min(values)

    def better(self, a: float, b: float) -> bool:
        """``a`` strictly better than ``b``."""
        return a < b if self.direction == "minimize" else a > b


@dataclass(frozen=True)
class Tune:
    name: str
    config: Path
    config_hash: str
    config_text: str
    fixed: tuple[str, ...]
    params: tuple[Param, ...]
    objective: Objective
    variants: tuple[Point, ...]
    seeds: tuple[int, ...]
    trials: int
    sampler: str = "tpe"
    sampler_seed: int | None = None
    claims: bool = True
    early_stop: bool = True
    baseline: dict[str, float] | None = None
    timeout: float | None = None
    source: Path | None = None
    over_text: tuple[str, ...] = field(default=())

    def identity(self) -> dict[str, Any]:
        """What makes two invocations the same study (a resumed store must match it)."""
        return {
            "config_hash": self.config_hash, "set": list(self.fixed),
            "params": [[p.path, p.low, p.high, p.log, p.integer] for p in self.params],
            "objective": [self.objective.direction, self.objective.text,
                          self.objective.aggregate_text],
            "variants": [dict(v) for v in self.variants], "seeds": list(self.seeds),
            "claims": self.claims,
        }

    def study_id(self) -> str:
        text = json.dumps(self.identity(), sort_keys=True, separators=(",", ":"), default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    @property
    def runs_per_trial(self) -> int:
        return len(self.variants) * len(self.seeds)


# --------------------------------------------------------------------------- parsing pieces

_RANGE = re.compile(r"^\s*([^:]+):([^:]+)((?::(?:log|int))*)\s*$")
_COMBINE = re.compile(r"^\s*(max|min)\((.*)\)\s*$")
_QUANTILE = re.compile(r"^\s*quantile\(\s*([^)]*)\)\s*$")


def _number(text: str) -> float:
    import yaml

    try:
        v = yaml.safe_load(text)
    except yaml.YAMLError:
        v = None
    if isinstance(v, bool) or not isinstance(v, int | float):
        try:
            v = float(text)
        except ValueError:
            raise SweepError(f"{text.strip()!r} is not a number") from None
    if not math.isfinite(v):
        raise SweepError(f"{text.strip()!r} is not finite")
    return float(v)


def make_param(path: str, low: float, high: float, log: bool, integer: bool) -> Param:
    """A checked range: LOW < HIGH, log needs LOW > 0, int needs whole bounds."""
    if not path or any(not seg for seg in path.split(".")):
        raise SweepError(f"bad path {path!r} (empty segment)")
    if not low < high:
        raise SweepError(f"{path}: the range needs LOW < HIGH, got {format_value(low)}:"
                         f"{format_value(high)}")
    if log and low <= 0:
        raise SweepError(f"{path}: a log range needs LOW > 0, got {format_value(low)}")
    if integer and (low != int(low) or high != int(high)):
        raise SweepError(f"{path}: an int range needs whole bounds")
    return Param(path, low, high, log, integer)


def parse_param(text: str) -> Param:
    """``PATH=LOW:HIGH[:log][:int]`` from the command line."""
    path, sep, spec = text.partition("=")
    if not sep or not path.strip():
        raise SweepError(f"--param expects PATH=LOW:HIGH[:log], got {text!r}")
    return parse_range(path.strip(), spec)


def parse_range(path: str, spec: str) -> Param:
    m = _RANGE.match(spec)
    if not m:
        raise SweepError(f"{path}: expected LOW:HIGH[:log] (e.g. 0.1:10:log), got {spec!r}")
    flags = [f for f in m.group(3).split(":") if f]
    return make_param(path, _number(m.group(1)), _number(m.group(2)), "log" in flags,
                      "int" in flags)


def _list_range(path: str, spec: list[Any]) -> Param:
    """``[LOW, HIGH]``, ``[LOW, HIGH, log]`` (or ``int``)."""
    ends = spec[:2]
    flags = spec[2:]
    if len(ends) != 2 or not all(isinstance(v, int | float) and not isinstance(v, bool)
                                 for v in ends) or any(f not in ("log", "int") for f in flags):
        raise SweepError(f"{path}: a range is [LOW, HIGH] or [LOW, HIGH, log], got {spec!r}")
    return make_param(path, float(ends[0]), float(ends[1]), "log" in flags, "int" in flags)


def parse_objective(direction: Literal["minimize", "maximize"], text: str,
                    aggregate: str | None) -> Objective:
    m = _COMBINE.match(text)
    if m:
        metrics = tuple(s.strip() for s in m.group(2).split(","))
        if not all(metrics):
            raise SweepError(f"{m.group(1)}(A, B, ...) needs metric names, got {text!r}")
        combine: Literal["max", "min"] | None = "max" if m.group(1) == "max" else "min"
    else:
        if not text.strip() or "(" in text or " " in text.strip():
            raise SweepError(f"expected a dotted metric or max(A, B, ...), got {text!r}")
        metrics, combine = (text.strip(),), None
    agg, q = "worst", 1.0
    if aggregate is not None:
        qm = _QUANTILE.match(aggregate)
        if qm:
            q = _number(qm.group(1))
            if not 0 <= q <= 1:
                raise SweepError(f"quantile(Q) needs 0 <= Q <= 1, got {format_value(q)}")
            agg = "quantile"
        elif aggregate.strip() in ("worst", "mean"):
            agg = aggregate.strip()
        else:
            raise SweepError(f"aggregate is worst, mean or quantile(Q), got {aggregate!r}")
    return Objective(direction, text.strip(), metrics, combine,
                     "quantile" if agg == "quantile" else "mean" if agg == "mean" else "worst",
                     q)


def parse_variant(text: str) -> Point:
    """``PATH=VALUE[;PATH=VALUE...]``: one variant."""
    from hpct.config.overrides import OverrideError, parse_override

    point: Point = {}
    for i, part in enumerate(p for p in text.split(";") if p.strip()):
        try:
            segments, value = parse_override(part.strip(), i + 1)
        except OverrideError as exc:
            raise SweepError(f"{exc.path}: {exc.message}") from None
        point[".".join(segments)] = value
    if not point:
        raise SweepError(f"a variant is PATH=VALUE[;PATH=VALUE...], got {text!r}")
    return point


def _points_of_sweep(path: Path, cfg: Path) -> tuple[list[Point], list[str]]:
    """The points of a sweep file's axes (and its fixed ``set``), for ``over:``."""
    from hpct.sweep.plan import build

    sw = build(cfg, sweep_file=path, validate=False)
    return [dict(p) for p in sw.points], list(sw.fixed)


# --------------------------------------------------------------------------- tune files


class TuneFile(SweepFile):
    """A tune file's data and the place of each of its entries (a sweep file's located
    errors, plus its validated model)."""

    def __init__(self, doc: Any = None) -> None:
        super().__init__(doc)
        self.model = TuneFileModel()


def read_tune_file(path: str | Path) -> TuneFile:
    p = Path(path)
    if not p.is_file():
        raise SweepError("no such tune file", whole_file(p))
    from hpct.config.errors import ConfigError
    from hpct.config.loader import parse_yaml, problems_from_validation, read_text

    try:
        file = TuneFile(parse_yaml(read_text(p), str(p)))
    except ConfigError as exc:
        raise from_problem(exc.problems[0]) from None
    if not isinstance(file.data, dict):
        raise SweepError("a tune file is a mapping with config, params, minimize, ...",
                         whole_file(p))
    keys = list(TuneFileModel.model_fields)
    for key in file.data:
        if key not in keys:
            from hpct.backends.registry import did_you_mean

            raise file.error(f"unknown key{did_you_mean(str(key), keys)}; known: "
                             f"{', '.join(keys)}", key)
    try:
        file.model = TuneFileModel.model_validate(file.data)
    except ValidationError as exc:
        problems = problems_from_validation(exc, file.doc)
        raise from_problem(problems[0]) from None
    if file.model.minimize is not None and file.model.maximize is not None:
        raise file.error("give minimize or maximize, not both", "maximize")
    return file


def is_tune_file(path: str | Path) -> bool:
    """A YAML mapping with ``params`` (and neither ``levels`` nor ``plant``)."""
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError, UnicodeDecodeError, RecursionError):
        return False
    return isinstance(data, dict) and "levels" not in data and "plant" not in data and (
        "params" in data or "minimize" in data or "maximize" in data)


def _file_over(file: TuneFile, source: Path, cfg: Path) -> tuple[list[tuple[Point, str]],
                                                                 list[tuple[str, str]], list[str]]:
    """The file's variants (each with its place), the fixed overrides a sweep file brings,
    and the text of each entry."""
    over = file.model.over
    if over is None:
        return [], [], []
    items = [over] if isinstance(over, str) else list(over)
    variants: list[tuple[Point, str]] = []
    extra: list[tuple[str, str]] = []
    texts: list[str] = []
    for i, item in enumerate(items):
        loc: tuple[str | int, ...] = ("over",) if isinstance(over, str) else ("over", i)
        where = file.place(*loc)
        with placed(where):
            if isinstance(item, str) and "=" not in item:
                pts, fixed = _points_of_sweep(_sweep_path(source.parent, item), cfg)
                variants += [(p, where) for p in pts]
                extra += [(f, where) for f in fixed]
                texts.append(item)
            elif isinstance(item, str):
                variants.append((parse_variant(item), where))
                texts.append(item)
            elif isinstance(item, list):
                variants.append((parse_variant(";".join(item)), where))
                texts.append(";".join(item))
            else:
                variants.append(({str(k): v for k, v in item.items()}, where))
                texts.append(";".join(f"{k}={format_value(v)}" for k, v in item.items()))
    return variants, extra, texts


def _sweep_path(base: Path, text: str) -> Path:
    path = base / text
    if not path.exists() and "/" not in text:
        path = packaged_file(f"hpct:{text}", "sweeps")
    if not path.is_file():
        raise SweepError(f"no sweep file {path}")
    return path


# --------------------------------------------------------------------------- build


def build(
    target: str | Path | None = None,
    *,
    tune_file: str | Path | None = None,
    params: list[str] | None = None,
    minimize: str | None = None,
    maximize: str | None = None,
    aggregate: str | None = None,
    over: list[str] | None = None,
    sets: list[str] | None = None,
    seeds: int | None = None,
    trials: int | None = None,
    sampler: str | None = None,
    sampler_seed: int | None = None,
    claims: bool | None = None,
    early_stop: bool | None = None,
    baseline: bool | None = None,
    timeout: float | None = None,
) -> Tune:
    """Combine a tune file (if any) with the command line into a checked :class:`Tune`.

    Command-line values win: ``--param`` on a path the file searches replaces its range,
    ``--over`` replaces the file's variants, ``--set`` adds to its ``set``. Every check a
    trial would fail is made here, before the first trial: each parameter path at both
    ends of its range, every variant, the metric names against what the config reports.
    """
    file = TuneFile()
    source: Path | None = None
    if tune_file is not None:
        shown = packaged_file(tune_file, "tunes")
        file = read_tune_file(shown)
        source = shown.resolve()
    m = file.model
    whole = whole_file(tune_file) if tune_file is not None else "CONFIG:1:1"
    if target is None:
        if m.config is None:
            raise SweepError("no config: give CONFIG or a tune file with `config:`", whole)
        assert source is not None
        with placed(lambda: file.place("config")):
            cfg = source.parent / m.config
            if not cfg.exists() and "/" not in m.config:
                cfg = packaged_file(f"hpct:{m.config}", "configs")
            if not cfg.is_file():
                raise SweepError(f"config: no config file {cfg}")
    else:
        cfg = packaged_file(target, "configs")
        if not cfg.is_file():
            raise SweepError("no such config file", whole_file(cfg))
    cfg = cfg.resolve()
    raw = _read_config(cfg)
    config_hash = hashlib.sha256(raw).hexdigest()
    config_text = decode_config(raw, cfg)

    # parameters, each with its place
    found: dict[str, tuple[Param, str]] = {}
    for path, spec in (m.params or {}).items():
        where = file.place("params", path)
        with placed(where):
            if isinstance(spec, str):
                p = parse_range(path, spec)
            elif isinstance(spec, int | float):
                raise SweepError(f"{path}: a range, not the number {format_value(spec)} (YAML "
                                 "reads an unquoted 2:9 as the base-60 number 129): write "
                                 "'2:9' in quotes, [2, 9] or {low: 2, high: 9}")
            elif isinstance(spec, list):
                p = _list_range(path, spec)
            else:
                p = make_param(path, spec.low, spec.high, spec.log, spec.int)
        found[path] = (p, where)
    for i, param_text in enumerate(params or [], 1):
        with placed(option("--param", i)):
            p = parse_param(param_text)
        found[p.path] = (p, option("--param", i))
    if not found:
        raise SweepError("nothing to tune: give --param PATH=LOW:HIGH or a tune file with "
                         "params:", whole if tune_file is not None else "--param:1:1")

    # objective
    if minimize is not None and maximize is not None:
        raise SweepError("give --minimize or --maximize, not both", option("--maximize"))
    if minimize is not None or maximize is not None:
        direction: Literal["minimize", "maximize"] = \
            "minimize" if minimize is not None else "maximize"
        text: str | None = minimize if minimize is not None else maximize
        objective_where = option(f"--{direction}")
    elif m.minimize is not None or m.maximize is not None:
        direction = "minimize" if m.minimize is not None else "maximize"
        text = m.minimize if m.minimize is not None else m.maximize
        objective_where = file.place(direction)
    else:
        raise SweepError("no objective: give --minimize METRIC or --maximize METRIC",
                         whole if tune_file is not None else "--minimize:1:1")
    assert text is not None
    agg_text = aggregate if aggregate is not None else m.aggregate
    agg_where = option("--aggregate") if aggregate is not None else file.place("aggregate")
    with placed(objective_where):
        objective = parse_objective(direction, text, None)
    with placed(agg_where):
        objective = parse_objective(direction, text, agg_text)

    # fixed overrides and variants
    fixed_placed = _fixed_from_file(file) if file.doc is not None else []
    variant_placed: list[tuple[Point, str]] = []
    over_texts: list[str] = []
    if over:
        for i, text_ in enumerate(over, 1):
            where = option("--over", i)
            with placed(where):
                if "=" not in text_:
                    pts, extra_fixed = _points_of_sweep(_sweep_path(Path.cwd(), text_), cfg)
                    variant_placed += [(p, where) for p in pts]
                    fixed_placed += [(f, where) for f in extra_fixed]
                else:
                    variant_placed.append((parse_variant(text_), where))
            over_texts.append(text_)
    elif source is not None:
        variant_placed, extra, over_texts = _file_over(file, source, cfg)
        fixed_placed += extra
    fixed_placed += [(t, option("--set", i)) for i, t in enumerate(sets or [], 1)]
    fixed = tuple(t for t, _ in fixed_placed)
    fixed_places = [w for _, w in fixed_placed]
    if not variant_placed:
        variant_placed = [({}, whole)]
    for point, where in variant_placed:
        clash = sorted(set(point) & set(found))
        if clash:
            raise SweepError(f"{clash[0]} is both a tuned parameter and set by a variant",
                             where)

    # the config with the fixed overrides; seeds; metrics
    experiment, resolved = _load_checked(cfg, list(fixed), fixed_places, "", config_text)
    base_seed = int(experiment.seed or 0)
    seeds_where = option("--seeds") if seeds is not None or m.seeds is None \
        else file.place("seeds")
    with placed(seeds_where):
        if seeds is not None:
            seed_list = derive_seeds(base_seed, seeds)
        elif isinstance(m.seeds, list):
            if not m.seeds or len(set(m.seeds)) != len(m.seeds):
                raise SweepError("`seeds` is a count or a list of distinct integers")
            seed_list = list(m.seeds)
        else:
            seed_list = derive_seeds(base_seed, 1 if m.seeds is None else m.seeds)
        check_seeds(seed_list)
    n_runs = len(variant_placed) * len(seed_list)
    if n_runs > MAX_RUNS_PER_TRIAL:
        raise SweepError(f"a trial would have {n_runs:,} runs (variants x seeds); at most "
                         f"{MAX_RUNS_PER_TRIAL:,}", seeds_where)
    with placed(objective_where):
        check_metric_names(list(objective.metrics), resolved, False,
                           [objective_where] * len(objective.metrics))

    # every variant with the parameters at their low ends, then every parameter at both
    # ends of its range on the first variant
    param_list = [p for p, _ in found.values()]
    param_places = [w for _, w in found.values()]
    lows = [f"{p.path}={format_value(_value(p, p.low))}" for p in param_list]
    for point, where in variant_placed:
        overrides = [*fixed, *(f"{k}={format_value(v)}" for k, v in point.items()), *lows]
        places = [*fixed_places, *([where] * len(point)), *param_places]
        label = ", ".join(f"{k}={format_value(v)}" for k, v in point.items())
        _load_checked(cfg, overrides, places, f"variant {label}: " if label else "",
                      config_text)
    first, first_where = variant_placed[0]
    for j, p in enumerate(param_list):
        for end in (p.low, p.high):
            overrides = [*fixed, *(f"{k}={format_value(v)}" for k, v in first.items()), *lows]
            overrides[len(fixed) + len(first) + j] = f"{p.path}={format_value(_value(p, end))}"
            places = [*fixed_places, *([first_where] * len(first)), *param_places]
            _load_checked(cfg, overrides, places, f"{p.path}={format_value(end)}: ",
                          config_text)

    use_baseline = baseline if baseline is not None else bool(m.baseline)
    base_values = _baseline(cfg, fixed, config_text, param_list) if use_baseline else None

    n_trials = trials if trials is not None else (m.trials or 100)
    if not 1 <= n_trials <= MAX_TRIALS:
        raise SweepError(f"must be 1 .. {MAX_TRIALS}, got {n_trials}", option("--trials"))
    chosen_sampler = sampler if sampler is not None else (m.sampler or "tpe")
    if chosen_sampler not in SAMPLERS:
        raise SweepError(f"unknown sampler {chosen_sampler!r} (use {', '.join(SAMPLERS)})",
                         option("--sampler"))
    if sampler_seed is not None and not 0 <= sampler_seed < 2**32:
        raise SweepError(f"must be 0 .. 2^32-1, got {sampler_seed}", option("--sampler-seed"))
    name = m.name or (source.stem if source else cfg.stem)
    return Tune(
        name=name, config=cfg, config_hash=config_hash, config_text=config_text, fixed=fixed,
        params=tuple(param_list), objective=objective,
        variants=tuple(p for p, _ in variant_placed), seeds=tuple(seed_list),
        trials=n_trials, sampler=chosen_sampler,
        sampler_seed=sampler_seed if sampler_seed is not None else m.sampler_seed,
        claims=claims if claims is not None else (True if m.claims is None else m.claims),
        early_stop=early_stop if early_stop is not None else
        (True if m.early_stop is None else m.early_stop),
        baseline=base_values,
        timeout=timeout if timeout is not None else m.timeout, source=source,
        over_text=tuple(over_texts),
    )


def _value(p: Param, v: float) -> float | int:
    return round(v) if p.integer else v


def _baseline(cfg: Path, fixed: tuple[str, ...], text: str,
              params: list[Param]) -> dict[str, float]:
    """The config's own values of the tuned parameters (after the fixed overrides)."""
    from hpct.config.loader import read_document
    from hpct.config.overrides import locate

    data = read_document(cfg, list(fixed), text=text).data
    out: dict[str, float] = {}
    for p in params:
        try:
            _, parent, key = locate(data, p.path.split("."))
            value = parent[key]
        except (KeyError, IndexError, TypeError):
            raise SweepError(f"baseline: {p.path} is not written in the config (give it "
                             "with --set to use --baseline)", option("--baseline")) from None
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise SweepError(f"baseline: {p.path} is {value!r}, not a number",
                             option("--baseline"))
        if not p.low <= value <= p.high:
            raise SweepError(f"baseline: the config's {p.path} = {format_value(value)} is "
                             f"outside {p.spec()}", option("--baseline"))
        out[p.path] = value
    return out
