"""Where a lifted foot lands and the path it swings on (body frame, metres).

A foot lands at its home plus half a stride of its home point's ground velocity
(``turn: linear``), or at its home turned about the footprint centre by half the
stride's rotation and moved by the translation (``turn: rotate``), within ``reach`` of
its home either way. ``period`` below is the configured cycle.
"""

from __future__ import annotations

import math

import numpy as np

from hpct.control.gait.settings import StepSettings

# the "clear" swing: the foot rises over the first CLEAR_RISE of the swing, descends over
# the last CLEAR_RISE, and moves over the ground between CLEAR_MOVE and 1 - CLEAR_MOVE
CLEAR_RISE, CLEAR_MOVE = 0.3, 0.2
# the "arrive" swing: the foot's travel over the ground ends at ARRIVE_MOVE of the swing;
# it rises over the first ARRIVE_RISE and then descends to ARRIVE_DEPTH below the landing
# point at the swing's end (past the expected ground: the touchdown is sensed on the way)
ARRIVE_RISE, ARRIVE_MOVE, ARRIVE_DEPTH = 0.35, 0.75, 0.02


def landing(home: np.ndarray, stride: np.ndarray, period: float, reach: float
            ) -> np.ndarray:
    """Where a leg whose home is ``home`` lands for ``turn: linear``: its home plus half a
    stride of its home point's ground velocity, at most ``reach`` from home."""
    hx, hy, hz = home
    half = 0.5 * period
    vx = stride[0] - stride[2] * hy  # ground velocity of this foot's home point
    vy = stride[1] + stride[2] * hx
    dx, dy = vx * half, vy * half
    step = math.hypot(dx, dy)
    if step > reach:  # a foot is sent no further than it can reach
        dx, dy = dx * reach / step, dy * reach / step
    return np.array([hx + dx, hy + dy, hz])


def turned(home: np.ndarray, stride: np.ndarray, period: float, reach: float
           ) -> np.ndarray:
    """Landing points of every leg for ``turn: rotate``: each home turned by half the
    rotation of a stride, phi / 2 with phi = yaw_rate * period / 2, about the footprint
    centre m (the centroid of the homes), then moved by the translation
    (vx, vy) * period / 2; all scaled down together so that no foot lands more than
    ``reach`` from its home. The other half of the rotation is the heading lead."""
    return rotated(home, stride * reach_scale(home, stride, period, reach), period)


def heading_lead(home: np.ndarray, stride: np.ndarray, period: float, reach: float
                 ) -> float:
    """The body's heading lead over its footprint for ``turn: rotate`` (rad): phi / 2 of
    the stride as scaled for reach. A footprint that lands turned by phi / 2 and a body
    held phi / 2 ahead of it sweep the stance feet from +phi / 2 to -phi / 2 about their
    homes, using the shoulders' yaw range both ways instead of from phi to 0."""
    return 0.25 * float(stride[2]) * reach_scale(home, stride, period, reach) * period


def reach_scale(home: np.ndarray, stride: np.ndarray, period: float, reach: float
                ) -> float:
    """The factor (<= 1) on the stride that brings the farthest landing point to
    ``reach`` from its home (a few fixed-point steps: the distance is nearly linear in
    the stride)."""
    scale = 1.0
    for _ in range(8):
        land = rotated(home, stride * scale, period)
        worst = float(np.max(np.hypot(*(land - home)[:, :2].T)))
        if worst <= reach * (1.0 + 1e-9):
            break
        scale *= reach / worst
    return scale


def rotated(home: np.ndarray, stride: np.ndarray, period: float) -> np.ndarray:
    """The homes turned by ``yaw_rate * period / 4`` about their centroid and moved by
    half a stride's translation."""
    half = 0.5 * period
    vx, vy, w = (float(v) for v in stride)
    c, s = math.cos(0.5 * w * half), math.sin(0.5 * w * half)
    m = home[:, :2].mean(axis=0)
    rel = home[:, :2] - m
    land = home.copy()
    land[:, 0] = m[0] + c * rel[:, 0] - s * rel[:, 1] + vx * half
    land[:, 1] = m[1] + s * rel[:, 0] + c * rel[:, 1] + vy * half
    return land


def swing_point(a: np.ndarray, b: np.ndarray, s: float, step: StepSettings,
                home: np.ndarray | None, ground: float | None = None, extra: float = 0.0
                ) -> np.ndarray:
    """The foot's target at progress ``s`` of a swing from ``a`` to ``b``: a sine arc
    ``step_height`` high over the chord (``swing: arc``), swung round the footprint centre
    for ``turn: rotate`` (angle and radius about it eased together), the ``clear`` path,
    or the ``arrive`` path, which clears ``step_height`` (plus ``extra``, for uneven ground)
    over the highest of lift-off, landing and ``ground`` (the highest support foot, body
    frame; none: not counted)."""
    if step.swing == "clear":
        return _clear(a, b, s, step.step_height)
    if step.swing == "arrive":
        top = max(a[2], b[2]) if ground is None else max(a[2], b[2], ground)
        return _arrive(a, b, s, top + step.step_height + extra)
    ease = s * s * (3.0 - 2.0 * s)
    z = a[2] + (b[2] - a[2]) * s + step.step_height * math.sin(math.pi * s)
    if step.turn == "rotate" and home is not None:
        m = home[:, :2].mean(axis=0)
        ra, rb = math.hypot(a[0] - m[0], a[1] - m[1]), math.hypot(b[0] - m[0], b[1] - m[1])
        ta, tb = math.atan2(a[1] - m[1], a[0] - m[0]), math.atan2(b[1] - m[1], b[0] - m[0])
        turn = (tb - ta + math.pi) % (2 * math.pi) - math.pi
        r, t = ra + (rb - ra) * ease, ta + turn * ease
        return np.array([m[0] + r * math.cos(t), m[1] + r * math.sin(t), z])
    return np.array([a[0] + (b[0] - a[0]) * ease, a[1] + (b[1] - a[1]) * ease, z])


def _clear(a: np.ndarray, b: np.ndarray, s: float, height: float) -> np.ndarray:
    """A swing that clears an obstacle of up to ``height`` anywhere between lift-off and
    landing: the foot rises to ``height`` above the higher of the two before it moves
    forward, and comes down only once it is over the landing point."""
    apex = max(a[2], b[2]) + height
    if s < CLEAR_RISE:
        z = a[2] + (apex - a[2]) * _ease(s / CLEAR_RISE)
    elif s > 1.0 - CLEAR_RISE:
        z = apex + (b[2] - apex) * _ease((s - 1.0 + CLEAR_RISE) / CLEAR_RISE)
    else:
        z = apex
    m = _ease(min(1.0, max(0.0, (s - CLEAR_MOVE) / (1.0 - 2.0 * CLEAR_MOVE))))
    return np.array([a[0] + (b[0] - a[0]) * m, a[1] + (b[1] - a[1]) * m, z])


def _arrive(a: np.ndarray, b: np.ndarray, s: float, apex: float) -> np.ndarray:
    """A swing whose travel over the ground is over before its end: up to the height
    ``apex``, forward until ARRIVE_MOVE of the swing, then down past the landing point
    (ARRIVE_DEPTH below it at the end), so the foot meets the ground on time or a little
    early instead of hovering while the cycle waits."""
    if s < ARRIVE_RISE:
        z = a[2] + (apex - a[2]) * _ease(s / ARRIVE_RISE)
    else:
        z = apex + (b[2] - ARRIVE_DEPTH - apex) * _ease((s - ARRIVE_RISE) / (1.0 - ARRIVE_RISE))
    m = _ease(min(1.0, s / ARRIVE_MOVE))
    return np.array([a[0] + (b[0] - a[0]) * m, a[1] + (b[1] - a[1]) * m, z])


def _ease(u: float) -> float:
    return u * u * (3.0 - 2.0 * u)
