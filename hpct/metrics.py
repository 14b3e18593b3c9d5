"""Metrics of a run and the ``expect:`` claims checked against them.

Controller metrics come from the rollout's perceptions and references; the plant's task
metrics from its spec's ``task_metrics`` over a :class:`~hpct.backends.base.TaskTrace` of
the recorded run. Both can be taken over a half-open window [t0, t1).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from hpct.backends.base import (
    ControllerTrace,
    PlantParams,
    PlantSpec,
    TaskTrace,
    Window,
    window_mask,
)
from hpct.rollout import Rollout

if TYPE_CHECKING:
    from hpct.config.models import Expectation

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


def _step_response(t: np.ndarray, y: np.ndarray, first: int, stop: int,
                   target: float) -> tuple[float | None, float | None]:
    """(10-90 % rise time, overshoot) of the response to a reference change that starts
    after tick ``first - 1`` and ends at ``target``, over ticks up to ``stop``: the fraction
    of the way from the perception before the change to the target, and how far past the
    target it went (a fraction of the step, 0 if never past). None where undefined (no
    step, or never reaching 90 %)."""
    start = max(first - 1, 0)
    step = target - y[start]
    if stop - start < 2 or abs(step) <= 1e-12 * max(1.0, abs(target)):
        return None, None
    f = (y[start:stop] - y[start]) / step
    overshoot = float(max(0.0, float(np.max(f)) - 1.0))
    above10 = np.flatnonzero(f >= 0.1)
    above90 = np.flatnonzero(f >= 0.9)
    if above10.size == 0 or above90.size == 0:
        return None, overshoot
    return float(t[start + above90[0]] - t[start + above10[0]]), overshoot


def _controller_entry(rms_error: float | None, max_abs_error: float | None,
                      final_error: float | None, times: list[float | None],
                      final_perception: float | None,
                      rises: list[tuple[float | None, float | None]] | None = None
                      ) -> dict[str, Any]:
    """One controller's metrics, by key: the only place a controller metric is named
    (:data:`CONTROLLER_KEYS`, which ``expect:`` accepts, is read from it). ``rises``:
    (rise time, overshoot) of each change of its own reference."""
    rises = rises or []
    return {
        "rms_error": rms_error,
        "max_abs_error": max_abs_error,
        "final_error": final_error,
        "settling_time": times[-1] if times else None,
        "settling_times": times,
        "settling_time_max": (None if not times or any(x is None for x in times)
                              else float(max(x for x in times if x is not None))),
        "final_perception": final_perception,
        "rise_time": rises[-1][0] if rises else None,
        "rise_times": [r for r, _ in rises],
        "overshoot": rises[-1][1] if rises else None,
        "overshoots": [o for _, o in rises],
    }


# the keys of every controller's metrics (``controllers.NAME.KEY``), in order
CONTROLLER_KEYS: tuple[str, ...] = tuple(_controller_entry(None, None, None, [], None))


def controller_metrics(t: np.ndarray, y: np.ndarray, r: np.ndarray, own: np.ndarray,
                       band: float | None) -> dict[str, Any]:
    """Error statistics and settling times; changes are those of the controller's own
    reference signal ``own`` (the top level's references, or a lower level's own)."""
    if t.size == 0:
        return _controller_entry(None, None, None, [], None)
    err = r - y
    segments = _change_segments(own)
    times: list[float | None] = []
    rises = []
    for i, (first, last, size) in enumerate(segments):
        stop = segments[i + 1][0] if i + 1 < len(segments) else t.size
        width = band if band is not None else DEFAULT_BAND * size
        times.append(_settle(t, err, last, stop, width))
        rises.append(_step_response(t, y, first, stop, float(own[last])))
    if not segments and band is not None:
        times.append(_settle(t, err, 0, t.size, band))
    return _controller_entry(float(np.sqrt(np.mean(err**2))), float(np.max(np.abs(err))),
                             float(abs(err[-1])), times, float(y[-1]), rises)


def all_controller_metrics(rollout: Rollout, own: np.ndarray, bands: list[float | None],
                           window: Window | None = None) -> dict[str, Any]:
    """:func:`controller_metrics` of every controller, the error statistics of all of
    them in a few array calls (each controller's errors are a contiguous row, reduced as
    its own array would be: the same floats)."""
    t = rollout.time
    mask = window_mask(t, window)
    tm = t[mask]
    names = rollout.controllers
    if tm.size == 0:
        return {name: controller_metrics(tm, tm, tm, tm, None) for name in names}
    y, ref, mine = rollout.perception[mask], rollout.reference[mask], own[mask]
    err = np.ascontiguousarray((ref - y).T)  # (controllers, ticks)
    rms_error = np.sqrt(np.mean(err**2, axis=1)).tolist()
    max_abs_error = np.max(np.abs(err), axis=1).tolist()
    final_error = np.abs(err[:, -1]).tolist()
    final_perception = y[-1].tolist()
    # the controllers whose own reference moves (the others have no change segments)
    scale = np.fmax(1.0, np.max(np.abs(mine), axis=0))
    moves = (np.abs(np.diff(mine, axis=0)) > 1e-12 * scale).any(axis=0).tolist() \
        if tm.size >= 2 else [False] * len(names)
    out = {}
    for i, name in enumerate(names):
        band = bands[i]
        segments = _change_segments(np.ascontiguousarray(mine[:, i])) if moves[i] else []
        times: list[float | None] = []
        rises = []
        for k, (first, last, size) in enumerate(segments):
            stop = segments[k + 1][0] if k + 1 < len(segments) else tm.size
            width = band if band is not None else DEFAULT_BAND * size
            times.append(_settle(tm, err[i], last, stop, width))
            rises.append(_step_response(tm, y[:, i], first, stop, float(mine[last, i])))
        if not segments and band is not None:
            times.append(_settle(tm, err[i], 0, tm.size, band))
        out[name] = _controller_entry(rms_error[i], max_abs_error[i], final_error[i], times,
                                      final_perception[i], rises)
    return out


def task_trace(rollout: Rollout, perceive: Mapping[str, Mapping[str, float]],
               params: PlantParams, control_dt: float) -> TaskTrace:
    """The whole recorded run as a task trace. perceive: controller -> its perception's
    weights; a signal's reference is that of the topmost controller perceiving exactly it."""
    controllers = {name: ControllerTrace(dict(perceive[name]), rollout.perception[:, i],
                                         rollout.reference[:, i])
                   for i, name in enumerate(rollout.controllers)}
    references: dict[str, np.ndarray] = {}
    for c in controllers.values():  # top level first
        if len(c.perceive) == 1:
            ((signal, weight),) = c.perceive.items()
            if weight == 1.0:
                references.setdefault(signal, c.reference)
    return TaskTrace(
        rollout.time,
        {name: rollout.recorded[:, j] for j, name in enumerate(rollout.records)},
        references, controllers,
        {name: rollout.command[:, j] for j, name in enumerate(rollout.actuators)},
        params, control_dt)


def task_metrics(spec: PlantSpec, trace: TaskTrace, window: Window | None) -> dict[str, Any]:
    """The plant's task metrics over the window ({} for a plant without any)."""
    if spec.task_metrics is None:
        return {}
    return spec.task_metrics(trace.window(window))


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
