"""The legged robot's task metrics, from the recorded run (numpy only, no engine):
attitude and height errors, walking and terrain.

Each helper takes the arrays of one window (one entry per control tick) and returns a
plain float, an int, or None when the window is too short to say; :func:`task_metrics`
is the plant spec's.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from hpct.backends.base import TaskTrace, max_abs, maximum, rms
from hpct.backends.legged.params import LeggedParams

G = 9.81

WALKING_METRICS = ("mean_vx", "mean_vy", "mean_yaw_rate_deg", "distance", "lateral_drift",
                   "heading_change_deg", "steps", "cost_of_transport", "touchdown_error",
                   "turn_radius", "centroid_drift")
# a ground track whose points sweep less than this about the centre of their fitted circle
# is straight: turn_radius is None
STRAIGHT_SWEEP_DEG = 30.0
# the line the lateral drift is measured off: the mean heading over the window's first
# seconds, so a stride's yaw wobble at the window's first tick does not set its direction
# (the hexapod at 0.8 m/s swings +-3 deg within a 0.4 s stride; 2 s averages 3-5 strides)
LINE_HEADING_SPAN = 2.0
TERRAIN_METRICS = ("climbed", "stairs_cleared", "slope_cleared")


def walking_metrics(time: np.ndarray, x: np.ndarray, y: np.ndarray, heading: np.ndarray,
                    dt: float) -> dict[str, float | None]:
    """Mean velocity in the body's heading frame (m/s), mean yaw rate (deg/s), distance
    from start to end in the ground plane (m), lateral drift off the start heading line
    (the mean heading of the first :data:`LINE_HEADING_SPAN` s; m) and heading change
    (deg), all from the true body motion."""
    if time.size < 2:
        return {k: None for k in ("mean_vx", "mean_vy", "mean_yaw_rate_deg", "distance",
                                  "lateral_drift", "heading_change_deg")}
    span = float(time[-1] - time[0])
    psi = np.unwrap(heading)
    dx, dy = np.diff(x), np.diff(y)
    mid = 0.5 * (psi[1:] + psi[:-1])
    c, s = np.cos(mid), np.sin(mid)
    forward = float(np.sum(c * dx + s * dy))  # path integrated in the heading frame
    left = float(np.sum(-s * dx + c * dy))
    ex, ey = float(x[-1] - x[0]), float(y[-1] - y[0])
    h0 = float(np.mean(psi[time < time[0] + LINE_HEADING_SPAN]))
    return {
        "mean_vx": forward / span,
        "mean_vy": left / span,
        "mean_yaw_rate_deg": math.degrees(float(psi[-1] - psi[0])) / span,
        "distance": math.hypot(ex, ey),
        "lateral_drift": abs(-math.sin(h0) * ex + math.cos(h0) * ey),
        "heading_change_deg": math.degrees(float(psi[-1] - psi[0])),
    }


def touchdowns(contacts: Sequence[np.ndarray]) -> list[np.ndarray]:
    """Per leg, the ticks at which its contact signal rises from 0 to 1."""
    return [np.flatnonzero((c[1:] > 0.5) & (c[:-1] <= 0.5)) + 1 for c in contacts]


def touchdown_error(events: Sequence[np.ndarray],
                    targets: Sequence[tuple[np.ndarray, np.ndarray] | None],
                    feet: Sequence[tuple[np.ndarray, np.ndarray]]) -> float | None:
    """RMS horizontal distance (m) between where each foot was sent (its foot
    controllers' references x, y on the tick before touchdown) and where it came down
    (its perceived position then). Legs without foot controllers are left out."""
    errors: list[float] = []
    for ticks, target, foot in zip(events, targets, feet, strict=True):
        if target is None:
            continue
        before = ticks - 1
        before = before[before >= 0]
        errors += list(np.hypot(target[0][before] - foot[0][before],
                                target[1][before] - foot[1][before]))
    return float(np.sqrt(np.mean(np.square(errors)))) if errors else None


def cost_of_transport(torques: np.ndarray, rates: np.ndarray, dt: float, mass: float,
                      distance: float | None) -> float | None:
    """Mechanical cost of transport: the sum over joints and ticks of |torque x rate| dt,
    divided by m g distance. None when the robot did not move."""
    if distance is None or distance < 1e-6 or torques.size == 0:
        return None
    work = float(np.sum(np.abs(torques * rates)) * dt)
    return work / (mass * G * distance)


def turn_radius(x: np.ndarray, y: np.ndarray,
                straight_sweep_deg: float = STRAIGHT_SWEEP_DEG) -> float | None:
    """Radius (m) of the least-squares circle through the ground track (x, y): the
    algebraic (Kasa) fit, x^2 + y^2 = 2 a x + 2 b y + c, radius sqrt(c + a^2 + b^2).

    None for a straight track: one whose points turn by less than ``straight_sweep_deg``
    (net, unwrapped) about the fitted centre from the first to the last, i.e. an arc too
    short for its curvature to mean anything (a straight walk with a little drift fits a
    huge circle it sweeps a degree of), or when the fit is degenerate (fewer than three
    points, all in one place or on a line)."""
    if x.size < 3:
        return None
    x0, y0 = float(np.mean(x)), float(np.mean(y))
    u, v = x - x0, y - y0  # centred: the fit is well conditioned far from the origin
    a = np.stack([2.0 * u, 2.0 * v, np.ones_like(u)], axis=1)
    sol, _, rank, _ = np.linalg.lstsq(a, u * u + v * v, rcond=None)
    if rank < 3:
        return None
    cu, cv, c = (float(k) for k in sol)
    radius_sq = c + cu * cu + cv * cv
    if not radius_sq > 0.0:
        return None
    swept = np.unwrap(np.arctan2(v - cv, u - cu))
    if abs(math.degrees(float(swept[-1] - swept[0]))) < straight_sweep_deg:
        return None
    return math.sqrt(radius_sq)


def centroid_drift(x: np.ndarray, y: np.ndarray) -> float | None:
    """How far the body's ground position wanders (m): the largest distance of the ground
    track (x, y) from its mean over the window. For turning in place: 0 for a body that
    spins about one point, the radius for one that circles it."""
    if x.size < 1:
        return None
    return float(np.max(np.hypot(x - np.mean(x), y - np.mean(y))))


def climbed(z: np.ndarray) -> float | None:
    """Height the body gained over the window (m): its world height at the end minus at
    the start. The body is held at a set height above its feet, so on stairs this is the
    rise of the treads gained, negative going down; the terrain's height at the start is
    subtracted by measuring from the start."""
    return float(z[-1] - z[0]) if z.size >= 2 else None


def stairs_cleared(x: np.ndarray, edges: Sequence[float]) -> int | None:
    """Stair edges (risers, at world x ``edges``) the body centre has crossed forward over
    the window: those between its x at the start and its x at the end. Crossing riser k
    puts the centre over the next tread (going down, the last one onto the ground)."""
    if x.size < 2:
        return None
    x0, x1 = float(x[0]), float(x[-1])
    return sum(1 for e in edges if x0 < e <= x1)


def slope_cleared(x: np.ndarray, span: tuple[float, float]) -> float | None:
    """Fraction of a slope's horizontal length (from world x ``span[0]`` to ``span[1]``)
    the body centre has crossed forward over the window: 1 from its foot to its top or
    beyond, negative for ground lost backwards."""
    if x.size < 2:
        return None
    start, end = span
    x0, x1 = (min(max(float(v), start), end) for v in (x[0], x[-1]))
    return (x1 - x0) / (end - start)


# ------------------------------------------------------------------ over a run

TASK_METRICS = ("max_rel_tilt_deg", "max_world_tilt_deg", "height_rms_error", "max_height_error",
                *WALKING_METRICS,
                *TERRAIN_METRICS)


def task_metrics(trace: TaskTrace) -> dict[str, Any]:
    """Over the window: the largest tilt relative to the plane of the feet (the angle
    between the body's z axis and the plane's normal, from pitch and roll, as the robot
    perceives them), the largest world tilt (the simulator's truth), and the RMS and
    largest error of ``body.height`` against the height controller's reference (None
    without a controller perceiving exactly ``body.height``); the walking and terrain
    metrics."""
    pitch, roll = trace.signals["body.pitch"], trace.signals["body.roll"]
    rel = np.degrees(np.arccos(np.clip(np.cos(pitch) * np.cos(roll), -1.0, 1.0)))
    ref = trace.references.get("body.height")
    err = None if ref is None else trace.signals["body.height"] - ref
    world = trace.signals.get("body.tilt")
    return {"max_rel_tilt_deg": maximum(rel),
            "max_world_tilt_deg": None if world is None else maximum(np.degrees(world)),
            "height_rms_error": rms(err),
            "max_height_error": max_abs(err), **_walking(trace),
            **_terrain(trace)}


def _terrain(trace: TaskTrace) -> dict[str, Any]:
    """``climbed`` (m, from the body's world height), ``stairs_cleared`` (on stairs
    only, else None) and ``slope_cleared`` (on a slope only, else None)."""
    p = trace.params
    assert isinstance(p, LeggedParams)
    sig = trace.signals
    z, x = sig.get("body.z"), sig.get("body.x")
    edges, span = p.terrain.edges(), p.terrain.slope_span()
    return {"climbed": None if z is None else climbed(z),
            "stairs_cleared": stairs_cleared(x, edges)
            if x is not None and edges is not None else None,
            "slope_cleared": slope_cleared(x, span)
            if x is not None and span is not None else None}


def _walking(trace: TaskTrace) -> dict[str, Any]:
    """The walking metrics; steps and touchdown_error need sensed stance
    (``sensing.stance: sensed``), else they are None. The cost of transport counts the
    body's joints, their torque limits and its mass."""
    p = trace.params
    assert isinstance(p, LeggedParams)
    sig = trace.signals
    if "body.x" not in sig:  # a trace recorded without the body's track
        return dict.fromkeys(WALKING_METRICS)
    out: dict[str, Any] = walking_metrics(trace.time, sig["body.x"], sig["body.y"],
                                          sig["body.heading"], trace.control_dt)
    joints, limits, mass = p.body.joints(), p.body.torque_limits(), p.body.total_mass()
    torques = np.stack([trace.commands[f"{j}.torque"] for j in joints
                        if f"{j}.torque" in trace.commands] or [np.zeros(len(trace))])
    rates = np.stack([sig[f"{j}.rate"] for j in joints if f"{j}.torque" in trace.commands]
                     or [np.zeros(len(trace))])
    limit = np.asarray(limits, dtype=float)[:len(torques), None]
    torques = np.clip(torques, -limit, limit)  # what the motors could deliver
    out["cost_of_transport"] = cost_of_transport(torques, rates, trace.control_dt,
                                                 mass, out["distance"])
    out["turn_radius"] = turn_radius(sig["body.x"], sig["body.y"])
    out["centroid_drift"] = centroid_drift(sig["body.x"], sig["body.y"])
    if p.sensing.stance != "sensed" or len(trace) < 2:
        out.update(steps=None, touchdown_error=None)
        return {k: out[k] for k in WALKING_METRICS}
    events = touchdowns([sig[f"leg{i}.contact"] for i in range(p.legs)])
    by_signal = {next(iter(c.perceive)): c for c in trace.controllers.values()
                 if len(c.perceive) == 1}
    targets, feet_xy = [], []
    for i in range(p.legs):
        cx, cy = by_signal.get(f"leg{i}.foot.x"), by_signal.get(f"leg{i}.foot.y")
        targets.append(None if cx is None or cy is None else (cx.reference, cy.reference))
        feet_xy.append((sig[f"leg{i}.foot.x"], sig[f"leg{i}.foot.y"]))
    out["steps"] = int(sum(e.size for e in events))
    out["touchdown_error"] = touchdown_error(events, targets, feet_xy)
    return {k: out[k] for k in WALKING_METRICS}


# --------------------------------------------------------------------------- plant
