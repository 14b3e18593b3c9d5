"""What a study searches and how it scores a trial: the parameters (a ``--set`` path and
its range), the objective (a metric per run, aggregated over a trial's runs) and the
variants every trial runs on, each parsed from its command-line or tune-file text."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any, Literal

from hpct.sweep.axes import format_value
from hpct.sweep.errors import SweepError

Point = dict[str, Any]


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
        from hpct.sweep.metric_path import lookup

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


def list_range(path: str, spec: list[Any]) -> Param:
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
