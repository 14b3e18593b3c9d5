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
    baseline: true                         # trial 0: the config's own values (the default
                                           # when the config writes each within its range)

A METRIC is a dotted run metric (``plant.mean_vx``) or ``max(A, B, ...)`` / ``min(...)``
of several, per run. The parameters, objective and variants are parsed by
:mod:`hpct.tune.params`; the config is found, read and checked by :mod:`hpct.sweep.source`.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from hpct.sweep.axes import check_seeds, derive_seeds, format_value
from hpct.sweep.errors import SweepError, option, placed, whole_file
from hpct.sweep.files import fixed_from_file
from hpct.sweep.source import (
    check_metric_names,
    find_config,
    load_checked,
    packaged_file,
    read_config,
)
from hpct.tune.files import MAX_TRIALS, TuneFile, TuneFileModel, is_tune_file, read_tune_file
from hpct.tune.params import (
    Objective,
    Param,
    Point,
    list_range,
    make_param,
    parse_objective,
    parse_param,
    parse_range,
    parse_variant,
)

__all__ = [
    "MAX_TRIALS",
    "Objective",
    "Param",
    "Point",
    "Tune",
    "TuneFile",
    "TuneFileModel",
    "build",
    "is_tune_file",
    "make_param",
    "parse_objective",
    "parse_param",
    "parse_range",
    "parse_variant",
    "read_tune_file",
]

SAMPLERS = ("tpe", "cmaes", "random")
MAX_RUNS_PER_TRIAL = 10_000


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
    no_baseline: str | None = None  # why trial 0 is not the config's own values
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


def _points_of_sweep(path: Path, cfg: Path) -> tuple[list[Point], list[str]]:
    """The points of a sweep file's axes (and its fixed ``set``), for ``over:``."""
    from hpct.sweep.plan import build

    sw = build(cfg, sweep_file=path, validate=False)
    return [dict(p) for p in sw.points], list(sw.fixed)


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


def _sampler_seed(m: Any, given: int | None) -> int | None:
    """``--sampler-seed`` (checked: a 32-bit seed) over the tune file's."""
    if given is not None and not 0 <= given < 2**32:
        raise SweepError(f"must be 0 .. 2^32-1, got {given}", option("--sampler-seed"))
    return given if given is not None else m.sampler_seed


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
    file, source = _open(tune_file)
    m = file.model
    whole = whole_file(tune_file) if tune_file is not None else "CONFIG:1:1"
    cfg = find_config(target, m.config, source, lambda: file.place("config"),
                      SweepError("no config: give CONFIG or a tune file with `config:`", whole))
    read = read_config(cfg)
    found = _params(file, params, whole if tune_file is not None else "--param:1:1")
    objective, objective_where = _objective(file, minimize, maximize, aggregate,
                                            whole if tune_file is not None else "--minimize:1:1")
    fixed_placed, variants, over_texts = _over(file, source, cfg, over, whole, found)
    fixed_placed += [(t, option("--set", i)) for i, t in enumerate(sets or [], 1)]
    fixed = tuple(t for t, _ in fixed_placed)
    fixed_places = [w for _, w in fixed_placed]
    experiment, resolved = load_checked(cfg, list(fixed), fixed_places, "", read.text)
    seed_list = _seeds(file, seeds, int(experiment.seed or 0), len(variants))
    with placed(objective_where):
        check_metric_names(list(objective.metrics), resolved, False,
                           [objective_where] * len(objective.metrics))
    _check_ends(cfg, read.text, fixed, fixed_places, variants, found)
    param_list = [p for p, _ in found.values()]
    base_values, no_baseline = _first_trial(_either(baseline, m.baseline, None), cfg, fixed,
                                            read.text, param_list)
    return Tune(
        name=m.name or (source.stem if source else cfg.stem), config=cfg,
        config_hash=read.config_hash, config_text=read.text, fixed=fixed,
        params=tuple(param_list), objective=objective, variants=tuple(p for p, _ in variants),
        seeds=tuple(seed_list), trials=_trials(m, trials), sampler=_sampler(m, sampler),
        sampler_seed=_sampler_seed(m, sampler_seed),
        claims=_either(claims, m.claims, True), early_stop=_either(early_stop, m.early_stop, True),
        baseline=base_values, no_baseline=no_baseline,
        timeout=timeout if timeout is not None else m.timeout, source=source,
        over_text=tuple(over_texts),
    )


def _either(given: Any, written: Any, default: Any) -> Any:
    """The command line's value, else the file's, else ``default``."""
    return given if given is not None else (default if written is None else written)


def _open(tune_file: str | Path | None) -> tuple[TuneFile, Path | None]:
    """The tune file (an empty one without) and its resolved path."""
    if tune_file is None:
        return TuneFile(), None
    shown = packaged_file(tune_file, "tunes")
    return read_tune_file(shown), shown.resolve()


def _params(file: TuneFile, params: list[str] | None, nothing_at: str
            ) -> dict[str, tuple[Param, str]]:
    """The searched parameters, the file's then the command line's, each with its place."""
    found: dict[str, tuple[Param, str]] = {}
    for path, spec in (file.model.params or {}).items():
        where = file.place("params", path)
        with placed(where):
            found[path] = (_file_param(path, spec), where)
    for i, param_text in enumerate(params or [], 1):
        with placed(option("--param", i)):
            p = parse_param(param_text)
        found[p.path] = (p, option("--param", i))
    if not found:
        raise SweepError("nothing to tune: give --param PATH=LOW:HIGH or a tune file with "
                         "params:", nothing_at)
    return found


def _file_param(path: str, spec: Any) -> Param:
    """A tune file's ``PATH: LOW:HIGH``, ``[LOW, HIGH]`` or ``{low: .., high: ..}``."""
    if isinstance(spec, str):
        return parse_range(path, spec)
    if isinstance(spec, int | float):
        raise SweepError(f"{path}: a range, not the number {format_value(spec)} (YAML "
                         "reads an unquoted 2:9 as the base-60 number 129): write "
                         "'2:9' in quotes, [2, 9] or {low: 2, high: 9}")
    if isinstance(spec, list):
        return list_range(path, spec)
    return make_param(path, spec.low, spec.high, spec.log, spec.int)


def _objective(file: TuneFile, minimize: str | None, maximize: str | None,
               aggregate: str | None, nothing_at: str) -> tuple[Objective, str]:
    """The objective (the command line's, else the file's) and its place."""
    m = file.model
    if minimize is not None and maximize is not None:
        raise SweepError("give --minimize or --maximize, not both", option("--maximize"))
    direction: Literal["minimize", "maximize"]
    if minimize is not None or maximize is not None:
        direction = "minimize" if minimize is not None else "maximize"
        text = minimize if minimize is not None else maximize
        where = option(f"--{direction}")
    elif m.minimize is not None or m.maximize is not None:
        direction = "minimize" if m.minimize is not None else "maximize"
        text = m.minimize if m.minimize is not None else m.maximize
        where = file.place(direction)
    else:
        raise SweepError("no objective: give --minimize METRIC or --maximize METRIC",
                         nothing_at)
    assert text is not None
    agg_text = aggregate if aggregate is not None else m.aggregate
    agg_where = option("--aggregate") if aggregate is not None else file.place("aggregate")
    with placed(where):
        parse_objective(direction, text, None)
    with placed(agg_where):
        return parse_objective(direction, text, agg_text), where


def _over(file: TuneFile, source: Path | None, cfg: Path, over: list[str] | None,
          whole: str, found: dict[str, tuple[Param, str]]
          ) -> tuple[list[tuple[str, str]], list[tuple[Point, str]], list[str]]:
    """The fixed overrides (the file's, and those its sweep files bring), the variants
    (``--over``'s, else the file's; one empty variant without) with their places, and the
    text of each ``over`` entry."""
    fixed_placed = fixed_from_file(file) if file.doc is not None else []
    variants: list[tuple[Point, str]] = []
    texts: list[str] = []
    if over:
        for i, text in enumerate(over, 1):
            where = option("--over", i)
            with placed(where):
                if "=" not in text:
                    pts, extra = _points_of_sweep(_sweep_path(Path.cwd(), text), cfg)
                    variants += [(p, where) for p in pts]
                    fixed_placed += [(f, where) for f in extra]
                else:
                    variants.append((parse_variant(text), where))
            texts.append(text)
    elif source is not None:
        variants, extra_placed, texts = _file_over(file, source, cfg)
        fixed_placed += extra_placed
    if not variants:
        variants = [({}, whole)]
    for point, where in variants:
        clash = sorted(set(point) & set(found))
        if clash:
            raise SweepError(f"{clash[0]} is both a tuned parameter and set by a variant",
                             where)
    return fixed_placed, variants, texts


def _seeds(file: TuneFile, seeds: int | None, base_seed: int, n_variants: int) -> list[int]:
    """The seeds every variant runs with (a trial is at most MAX_RUNS_PER_TRIAL runs)."""
    m = file.model
    where = option("--seeds") if seeds is not None or m.seeds is None else file.place("seeds")
    with placed(where):
        if seeds is not None:
            seed_list = derive_seeds(base_seed, seeds)
        elif isinstance(m.seeds, list):
            if not m.seeds or len(set(m.seeds)) != len(m.seeds):
                raise SweepError("`seeds` is a count or a list of distinct integers")
            seed_list = list(m.seeds)
        else:
            seed_list = derive_seeds(base_seed, 1 if m.seeds is None else m.seeds)
        check_seeds(seed_list)
    n_runs = n_variants * len(seed_list)
    if n_runs > MAX_RUNS_PER_TRIAL:
        raise SweepError(f"a trial would have {n_runs:,} runs (variants x seeds); at most "
                         f"{MAX_RUNS_PER_TRIAL:,}", where)
    return seed_list


def _check_ends(cfg: Path, text: str, fixed: tuple[str, ...], fixed_places: list[str],
                variants: list[tuple[Point, str]], found: dict[str, tuple[Param, str]]
                ) -> None:
    """Every variant with the parameters at their low ends, then every parameter at both
    ends of its range on the first variant, loaded as a trial's run will be."""
    param_list = [p for p, _ in found.values()]
    param_places = [w for _, w in found.values()]
    lows = [f"{p.path}={format_value(_value(p, p.low))}" for p in param_list]
    for point, where in variants:
        overrides = [*fixed, *(f"{k}={format_value(v)}" for k, v in point.items()), *lows]
        places = [*fixed_places, *([where] * len(point)), *param_places]
        label = ", ".join(f"{k}={format_value(v)}" for k, v in point.items())
        load_checked(cfg, overrides, places, f"variant {label}: " if label else "", text)
    first, first_where = variants[0]
    for j, p in enumerate(param_list):
        for end in (p.low, p.high):
            overrides = [*fixed, *(f"{k}={format_value(v)}" for k, v in first.items()), *lows]
            overrides[len(fixed) + len(first) + j] = f"{p.path}={format_value(_value(p, end))}"
            places = [*fixed_places, *([first_where] * len(first)), *param_places]
            load_checked(cfg, overrides, places, f"{p.path}={format_value(end)}: ", text)


def _trials(m: TuneFileModel, trials: int | None) -> int:
    n_trials = trials if trials is not None else (m.trials or 100)
    if not 1 <= n_trials <= MAX_TRIALS:
        raise SweepError(f"must be 1 .. {MAX_TRIALS}, got {n_trials}", option("--trials"))
    return n_trials


def _sampler(m: TuneFileModel, sampler: str | None) -> str:
    chosen = sampler if sampler is not None else (m.sampler or "tpe")
    if chosen not in SAMPLERS:
        raise SweepError(f"unknown sampler {chosen!r} (use {', '.join(SAMPLERS)})",
                         option("--sampler"))
    return chosen


def _value(p: Param, v: float) -> float | int:
    return round(v) if p.integer else v


def _first_trial(asked: bool | None, cfg: Path, fixed: tuple[str, ...], text: str,
                 params: list[Param]) -> tuple[dict[str, float] | None, str | None]:
    """Trial 0's values: the config's own (asked for, or by default when the config writes
    every parameter within its range; a study is then never worse than the config it
    tunes), and why not, when they are not used by default."""
    if asked is False:
        return None, "--no-baseline"
    if asked:
        return _baseline(cfg, fixed, text, params), None
    try:
        return _baseline(cfg, fixed, text, params), None
    except SweepError as exc:
        return None, exc.message.removeprefix("baseline: ")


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
