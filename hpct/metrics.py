"""Metrics of a run and the ``expect:`` claims checked against them."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from hpct.config.models import Expectation
from hpct.rollout import Rollout

DEFAULT_BAND = 0.02  # fraction of each reference change


def _change_segments(ref: np.ndarray, tol: float = 1e-12) -> list[tuple[int, int, float]]:
    """Maximal runs of ticks where the reference moves: (first tick, last tick, size)."""
    if ref.size < 2:
        return []
    moving = np.abs(np.diff(ref)) > tol * max(1.0, float(np.max(np.abs(ref))))
    if not moving.any():
        return []
    edges = np.diff(np.concatenate(([0], moving.astype(np.int8), [0])))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    return [(int(a) + 1, int(b), float(abs(ref[b] - ref[a])))
            for a, b in zip(starts, stops, strict=True)]


def _settle(t: np.ndarray, err: np.ndarray, start: int, stop: int, band: float) -> float | None:
    """Time from t[start] until |err| enters and stays within band up to tick stop."""
    outside = np.nonzero(np.abs(err[start:stop]) > band)[0]
    if outside.size == 0:
        return 0.0
    last = start + int(outside[-1])
    if last + 1 >= stop:
        return None
    return float(t[last + 1] - t[start])


def controller_metrics(t: np.ndarray, y: np.ndarray, r: np.ndarray, own: np.ndarray,
                       band: float | None) -> dict[str, Any]:
    """Error statistics and settling times; changes are those of the controller's own
    reference signal ``own`` (the top level's references, or a lower level's own)."""
    if t.size == 0:
        return {"rms_error": None, "max_abs_error": None, "final_error": None,
                "settling_time": None, "settling_times": [], "settling_time_max": None,
                "final_perception": None}
    err = r - y
    segments = _change_segments(own)
    times: list[float | None] = []
    for i, (_, last, size) in enumerate(segments):
        stop = segments[i + 1][0] if i + 1 < len(segments) else t.size
        width = band if band is not None else DEFAULT_BAND * size
        times.append(_settle(t, err, last, stop, width))
    if not segments and band is not None:
        times.append(_settle(t, err, 0, t.size, band))
    return {
        "rms_error": float(np.sqrt(np.mean(err**2))),
        "max_abs_error": float(np.max(np.abs(err))),
        "final_error": float(abs(err[-1])),
        "settling_time": times[-1] if times else None,
        "settling_times": times,
        "settling_time_max": (None if not times or any(x is None for x in times)
                              else float(max(x for x in times if x is not None))),
        "final_perception": float(y[-1]),
    }


def all_controller_metrics(rollout: Rollout, own: np.ndarray, bands: list[float | None],
                           window: tuple[float, float | None] | None = None) -> dict[str, Any]:
    t = rollout.time
    mask = np.ones(t.size, dtype=bool)
    if window is not None:
        mask = t >= window[0] - 1e-12
        if window[1] is not None:  # half-open: a change at t1 belongs to the next window
            mask &= t < window[1] - 1e-12
    out = {}
    for i, name in enumerate(rollout.controllers):
        out[name] = controller_metrics(t[mask], rollout.perception[mask, i],
                                       rollout.reference[mask, i], own[mask, i], bands[i])
    return out


def lookup(metrics: dict[str, Any], path: str) -> Any:
    cur: Any = metrics
    for part in path.split(".") if not path.startswith("plant.") else ["plant", path[6:]]:
        if not isinstance(cur, dict) or part not in cur:
            raise KeyError(path)
        cur = cur[part]
    return cur


def check(expectation: Expectation, value: Any) -> bool:
    """Whether ``value`` satisfies every comparison the expectation states."""
    ops = {"lt": lambda a, b: a < b, "le": lambda a, b: a <= b, "gt": lambda a, b: a > b,
           "ge": lambda a, b: a >= b, "eq": lambda a, b: a == b, "ne": lambda a, b: a != b}
    for name, op in ops.items():
        if name not in expectation.model_fields_set:
            continue
        bound = getattr(expectation, name)
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return name == "eq" and bound is None
        if name in ("lt", "le", "gt", "ge") and isinstance(value, bool | str):
            return False
        if not op(value, bound):
            return False
    return True


def describe(expectation: Expectation) -> str:
    parts = [f"{k} {getattr(expectation, k)}" for k in ("lt", "le", "gt", "ge", "eq", "ne")
             if k in expectation.model_fields_set]
    text = f"{expectation.metric} " + " and ".join(parts)
    if expectation.window is not None:
        end = "end" if expectation.window[1] is None else expectation.window[1]
        text += f" over [{expectation.window[0]}, {end})"
    return text
