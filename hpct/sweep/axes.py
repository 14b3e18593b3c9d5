"""Sweep axes: parse ``PATH=SPEC`` and expand the cross product deterministically.

A grid axis lists its values: ``1,2,3``, ``range(a, b, step)`` (b excluded, floats
allowed), ``linspace(a, b, n)`` (both ends included) or a YAML list. A random axis draws
``samples`` values: ``uniform(a, b)``, ``loguniform(a, b)``, ``normal(mean, std)`` or
``randint(a, b)`` (b included). Random axes are sampled together (one sample fixes every
random axis) and crossed with the grid axes; each axis has its own stream seeded by the
sweep seed and the axis path, so adding an axis does not change the others' values.
"""

from __future__ import annotations

import functools
import itertools
import math
import re
import zlib
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import yaml

from hpct.config.limits import MAX_SEED, MAX_SWEEP_RUNS, MAX_SWEEP_SEEDS
from hpct.config.yaml_doc import non_finite
from hpct.sweep.errors import SweepError

Point = dict[str, Any]

GRID_FUNCS = ("range", "linspace")
RANDOM_FUNCS = ("uniform", "loguniform", "normal", "randint")
_CALL = re.compile(r"^\s*([a-z]+)\s*\((.*)\)\s*$")


@dataclass(frozen=True)
class Axis:
    """One swept path: its source text, kind, and (grid) values or (random) draw."""

    path: str
    spec: str
    kind: str  # "grid" | "random"
    values: tuple[Any, ...] = ()
    dist: str = ""
    args: tuple[float, ...] = ()
    label: str = ""  # a short name for tables and plots (sweep files: {values, label})

    def sample(self, n: int, seed: int) -> list[Any]:
        """n draws of a random axis, reproducible from (seed, path)."""
        import numpy as np

        rng = np.random.default_rng(np.random.SeedSequence([seed, zlib.crc32(self.path.encode())]))
        a, b = self.args
        if self.dist == "uniform":
            out = rng.uniform(a, b, n)
        elif self.dist == "loguniform":
            out = np.exp(rng.uniform(math.log(a), math.log(b), n))
        elif self.dist == "normal":
            out = rng.normal(a, b, n)
        else:
            return [int(v) for v in rng.integers(int(a), int(b), n, endpoint=True)]
        return [tidy(float(v)) for v in out]


def tidy(v: float) -> float:
    """Round away float noise (``0.30000000000000004`` -> ``0.3``) at 12 significant digits."""
    return float(f"{v:.12g}") if math.isfinite(v) else v


def format_value(value: Any) -> str:
    """Render a value so that the core's ``--set`` (YAML) parser reads it back unchanged."""
    if isinstance(value, str | int | float | bool) or value is None:
        return _format_scalar(value)  # values repeat across points
    return _dump(value)


@functools.lru_cache(maxsize=65536, typed=True)  # typed: 1, 1.0 and True apart
def _format_scalar(value: Any) -> str:
    return _dump(value)


def _dump(value: Any) -> str:
    text = yaml.safe_dump(value, default_flow_style=True, width=1_000_000)
    return text.removesuffix("\n...\n").strip()


def _numbers(text: str, func: str, count: int) -> list[float]:
    parts = [p.strip() for p in text.split(",")] if text.strip() else []
    if len(parts) != count:
        raise SweepError(f"{func}() takes {count} numbers, got {len(parts)}: {func}({text})")
    out: list[float] = []
    for p in parts:
        try:
            v = yaml.safe_load(p)
        except yaml.YAMLError:
            v = None
        if isinstance(v, bool) or not isinstance(v, int | float):
            try:
                v = float(p)
            except ValueError:
                raise SweepError(f"{func}(): {p!r} is not a number") from None
        if not math.isfinite(v):
            raise SweepError(f"{func}(): {p!r} is not finite")
        out.append(v)
    return out


def _too_many(n: float, spec: str) -> None:
    """Refuse an axis longer than a whole sweep may be, before its values are made."""
    if n > MAX_SWEEP_RUNS:
        raise SweepError(f"{spec} has {n:.3g} values; a sweep has at most "
                         f"{MAX_SWEEP_RUNS:,} runs")


def _range(a: float, b: float, step: float, spec: str) -> tuple[Any, ...]:
    if step == 0:
        raise SweepError(f"range step must not be zero: {spec}")
    if all(isinstance(x, int) for x in (a, b, step)):
        ints = range(int(a), int(b), int(step))
        _too_many(len(ints), spec)
        vals: tuple[Any, ...] = tuple(ints)
    else:
        n = math.ceil((b - a) / step - 1e-9)
        _too_many(n, spec)
        vals = tuple(tidy(a + i * step) for i in range(max(n, 0)))
    if not vals:
        raise SweepError(f"range is empty: {spec}")
    return vals


def _linspace(a: float, b: float, n: float, spec: str) -> tuple[Any, ...]:
    if not float(n).is_integer() or n < 1:
        raise SweepError(f"linspace needs a whole number of points >= 1: {spec}")
    _too_many(n, spec)
    k = int(n)
    if k == 1:
        return (tidy(float(a)),)
    return tuple(tidy(a + (b - a) * i / (k - 1)) for i in range(k))


def _scalar(text: str) -> Any:
    try:
        return yaml.safe_load(text) if text.strip() else ""
    except yaml.YAMLError:
        return text.strip()


def parse_values(path: str, spec: Any, *, kind: str = "any") -> Axis:
    """An :class:`Axis` from a spec string (or, for a sweep file, a list of values).

    ``kind`` is "grid" or "random" to insist on one (command-line flags), else "any".
    """
    random = kind == "random"
    if isinstance(spec, list | tuple):
        if random:
            raise SweepError(f"random axis {path}: expected e.g. uniform(a, b), got a list")
        return _listed(path, format_value(list(spec)), tuple(spec), counted=True)
    if not isinstance(spec, str):
        spec = format_value(spec)
    text = spec.strip()
    m = _CALL.match(text)
    if m:
        return _called(path, text, m.group(1), m.group(2), kind)
    if random:
        raise SweepError(f"random axis {path}: expected e.g. uniform(a, b), got {text!r}")
    if text.startswith("["):
        loaded = _scalar(text)
        if isinstance(loaded, list):
            return parse_values(path, loaded, kind=kind)
    return _listed(path, text, tuple(_scalar(part) for part in _split_top(text)))


def _listed(path: str, text: str, values: tuple[Any, ...], counted: bool = False) -> Axis:
    """A grid axis of the values written out (``1,2,3``, or a list: ``counted`` against the
    sweep's size before its values are checked)."""
    if not values or values == ("",):
        raise SweepError(f"axis {path} has no values")
    if counted:
        _too_many(len(values), f"axis {path}")
    bad = non_finite(list(values))
    if bad:
        raise SweepError(f"axis {path}: value {bad[0][1]} is not finite")
    return Axis(path, text, "grid", values)


def _called(path: str, text: str, func: str, inner: str, kind: str) -> Axis:
    """``func(inner)``: a distribution (random axis) or range/linspace (grid axis)."""
    if func in RANDOM_FUNCS:
        if kind == "grid":
            raise SweepError(f"{path}={text} is a distribution: use --random, not --grid")
        return _distribution(path, text, func, inner)
    if kind == "random":
        raise SweepError(
            f"random axis {path}: unknown distribution {func!r} "
            f"(use {', '.join(RANDOM_FUNCS)})"
        )
    if func == "range":
        a, b, step = _numbers(inner, func, 3)
        return Axis(path, text, "grid", _range(a, b, step, text))
    if func == "linspace":
        a, b, n = _numbers(inner, func, 3)
        return Axis(path, text, "grid", _linspace(a, b, n, text))
    raise SweepError(
        f"axis {path}: unknown function {func!r} "
        f"(grid: {', '.join(GRID_FUNCS)}; random: {', '.join(RANDOM_FUNCS)})"
    )


def _distribution(path: str, text: str, func: str, inner: str) -> Axis:
    lo, hi = _numbers(inner, func, 2)
    if func in ("uniform", "loguniform", "randint") and not lo < hi:
        raise SweepError(f"{func}(a, b) needs a < b: {path}={text}")
    if func == "loguniform" and lo <= 0:
        raise SweepError(f"loguniform needs positive bounds: {path}={text}")
    if func == "normal" and hi <= 0:
        raise SweepError(f"normal(mean, std) needs std > 0: {path}={text}")
    return Axis(path, text, "random", dist=func, args=(lo, hi))


def _split_top(text: str) -> list[str]:
    """Split on commas outside brackets/braces, so ``[1,2],[3,4]`` gives two values."""
    parts: list[str] = []
    cur: list[str] = []
    depth = 0
    for ch in text:
        if ch in "[{(":
            depth += 1
        elif ch in "]})":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append("".join(cur))
            cur = []
        else:
            cur.append(ch)
    parts.append("".join(cur))
    return parts


def parse_axis(text: str, *, random: bool = False) -> Axis:
    """``PATH=SPEC`` from the command line."""
    path, sep, spec = text.partition("=")
    path = path.strip()
    if not sep or not path or not spec.strip():
        flag = "--random" if random else "--grid"
        raise SweepError(f"{flag} expects PATH=VALUES, got {text!r}")
    if any(not seg for seg in path.split(".")):
        raise SweepError(f"bad path {path!r} (empty segment)")
    return parse_values(path, spec, kind="random" if random else "grid")


def expand(axes: Sequence[Axis], samples: int | None, seed: int) -> list[Point]:
    """Every point, in a fixed order: grid axes crossed (first axis slowest), then the
    random samples (jointly drawn) as the innermost factor."""
    paths = [a.path for a in axes]
    dupes = sorted({p for p in paths if paths.count(p) > 1})
    if dupes:
        raise SweepError(f"axis given twice: {', '.join(dupes)}")
    grid = [a for a in axes if a.kind == "grid"]
    rand = [a for a in axes if a.kind == "random"]
    if rand and not samples:
        raise SweepError("random axes need --samples N (N >= 1)")
    if samples and not rand:
        raise SweepError("--samples given but there is no --random axis")
    check_size(axes, samples, 1)
    draws: list[tuple[Any, ...]] = [()]
    if rand:
        assert samples is not None
        columns = [a.sample(samples, seed) for a in rand]
        draws = list(zip(*columns, strict=True))
    if not rand and [a.path for a in grid] == paths:  # the common case, made fast
        return [dict(zip(paths, combo, strict=True))
                for combo in itertools.product(*(a.values for a in grid))]
    points: list[Point] = []
    for combo in itertools.product(*(a.values for a in grid)):
        for draw in draws:
            point = dict(zip((a.path for a in grid), combo, strict=True))
            point.update(zip((a.path for a in rand), draw, strict=True))
            points.append({p: point[p] for p in paths})
    return points


def size(axes: Sequence[Axis], samples: int | None) -> int:
    """Points of the sweep, from the axis specs (nothing expanded)."""
    grid = math.prod(len(a.values) for a in axes if a.kind == "grid")
    return grid * ((samples or 1) if any(a.kind == "random" for a in axes) else 1)


def check_size(axes: Sequence[Axis], samples: int | None, seeds: int) -> None:
    """Points x seeds within the limit, computed before any point is made."""
    points = size(axes, samples)
    total = points * seeds
    if total > MAX_SWEEP_RUNS:
        what = f"{points:,} points x {seeds:,} seeds = {total:,} runs" if seeds > 1 \
            else f"{points:,} points"
        raise SweepError(f"the sweep has {what}; the limit is {MAX_SWEEP_RUNS:,} runs")


def derive_seeds(base: int, count: int) -> list[int]:
    """``count`` run seeds from the config seed: base, base + 1, ... (so any run can be
    repeated with ``hpct run --seed S``)."""
    if count < 1:
        raise SweepError(f"--seeds must be >= 1, got {count}")
    if count > MAX_SWEEP_SEEDS:
        raise SweepError(f"--seeds {count:,}: at most {MAX_SWEEP_SEEDS:,} seeds per point")
    if base + count - 1 > MAX_SEED:
        raise SweepError(f"seeds {base} .. {base + count - 1} go beyond 2^63-1 ({MAX_SEED}), "
                         "the largest seed")
    return [base + i for i in range(count)]


def check_seeds(seeds: Sequence[int]) -> None:
    """Every seed in 0 .. 2^63-1."""
    for s in seeds:
        if not 0 <= s <= MAX_SEED:
            raise SweepError(f"seed {s} is outside 0 .. 2^63-1 ({MAX_SEED})")
