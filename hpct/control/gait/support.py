"""Support geometry: how many legs must stay down, the support polygon's margin, the
groups that keep a stable support once a leg is lost, and the body shift over the
support polygon before a lift."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from hpct.control.gait.settings import GaitSettings


def default_min_support(phase_offsets: Sequence[float]) -> int:
    """Other legs that must bear load for one to lift: three (a support triangle), or all
    but the largest group stepping together when that is fewer (a trot's diagonal)."""
    groups: dict[float, int] = {}
    for o in phase_offsets:
        key = round(o % 1.0, 9)
        groups[key] = groups.get(key, 0) + 1
    return min(3, len(phase_offsets) - max(groups.values()))


def support_margin(points: np.ndarray, target: np.ndarray) -> float:
    """Signed distance (m) from ``target`` to the edge of the convex hull of ``points``
    (x, y rows): positive inside, negative outside; -inf for fewer than three points."""
    if len(points) < 3:
        return -math.inf
    pts = sorted(map(tuple, np.asarray(points, dtype=float)))

    def cross(o: tuple, a: tuple, b: tuple) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    hull: list[tuple] = []  # Andrew's monotone chain, counter-clockwise
    for seq in (pts, pts[::-1]):
        part: list[tuple] = []
        for p in seq:
            while len(part) >= 2 and cross(part[-2], part[-1], p) <= 0:
                part.pop()
            part.append(p)
        hull += part[:-1]
    if len(hull) < 3:
        return -math.inf
    margin = math.inf
    for a, b in zip(hull, hull[1:] + hull[:1], strict=True):
        edge = math.hypot(b[0] - a[0], b[1] - a[1])
        margin = min(margin, cross(a, b, (float(target[0]), float(target[1]))) / edge)
    return margin


def _partitions(items: list[int], k: int) -> list[list[list[int]]]:
    """Every partition of ``items`` into exactly ``k`` non-empty groups."""
    out: list[list[list[int]]] = []

    def grow(i: int, groups: list[list[int]]) -> None:
        if len(groups) + len(items) - i < k:
            return
        if i == len(items):
            out.append([list(g) for g in groups])
            return
        for g in groups:
            g.append(items[i])
            grow(i + 1, groups)
            g.pop()
        if len(groups) < k:
            groups.append([items[i]])
            grow(i + 1, groups)
            groups.pop()

    grow(0, [])
    return out


def regroup(home: np.ndarray, legs: Sequence[int], min_support: int = 3,
            max_groups: int = 6) -> list[list[int]] | None:
    """The stepping groups for the legs that remain: the fewest groups such that while
    any one steps, at least ``min_support`` others stay down and hold the centroid of all
    ``legs``' home positions (x, y of ``home``) inside their support polygon; of those,
    the grouping with the largest least margin. Groups are ordered back to front (by the
    mean x of their feet). None when no grouping of at most ``max_groups`` is stable."""
    legs = [int(i) for i in legs]
    xy = np.asarray(home, dtype=float)[:, :2]
    centre = xy[legs].mean(axis=0)
    for k in range(2, min(max_groups, len(legs)) + 1):
        best: tuple[float, list[list[int]]] | None = None
        for groups in _partitions(legs, k):
            if any(len(legs) - len(g) < max(3, min_support) for g in groups):
                continue
            margin = min(support_margin(xy[[i for i in legs if i not in g]], centre)
                         for g in groups)
            if margin > 0.0 and (best is None or margin > best[0] + 1e-12):
                best = (margin, groups)
        if best is not None:
            return sorted(best[1], key=lambda g: float(xy[g, 0].mean()))
    return None


def _smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def shift_weights(local: np.ndarray, swing_part: float, lead: float) -> np.ndarray:
    """Each leg's share of the body shift at its phase ``local`` in [0, 1): 1 through its
    swing [0, swing_part), rising smoothly over ``lead`` before it and falling over
    ``lead`` after it, 0 otherwise."""
    if lead <= 0.0:
        return (local < swing_part).astype(float)
    rise = _smoothstep((local - (1.0 - lead)) / lead)
    fall = 1.0 - _smoothstep((local - swing_part) / lead)
    return np.where(local < swing_part, 1.0, np.maximum(rise, fall))


def support_offsets(feet: np.ndarray) -> np.ndarray:
    """(legs, 2): per leg, the centroid of the other legs' feet minus that of all feet."""
    xy = np.asarray(feet, dtype=float)[:, :2]
    n = xy.shape[0]
    total = xy.sum(axis=0)
    return (total[None, :] - xy) / (n - 1) - total[None, :] / n


def body_shift(local: np.ndarray, offsets_xy: np.ndarray, settings: GaitSettings
               ) -> np.ndarray:
    """(surge, sway) the body is sent to at these leg phases: ``shift`` times the
    window-weighted mean of the legs' support offsets."""
    w = shift_weights(local, 1.0 - settings.cycle.duty, settings.body.shift_lead)
    total = float(w.sum())
    return settings.body.shift * (w @ offsets_xy) / max(1.0, total)


