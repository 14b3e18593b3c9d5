"""Walking metrics of the legged robot, from the recorded run (numpy only, no engine).

Each function takes the arrays of one window (one entry per control tick) and returns a
plain float, an int, or None when the window is too short to say.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

G = 9.81

WALKING_METRICS = ("mean_vx", "mean_vy", "mean_yaw_rate_deg", "distance", "lateral_drift",
                   "heading_change_deg", "steps", "cost_of_transport", "touchdown_error")


def walking_metrics(time: np.ndarray, x: np.ndarray, y: np.ndarray, heading: np.ndarray,
                    dt: float) -> dict[str, float | None]:
    """Mean velocity in the body's heading frame (m/s), mean yaw rate (deg/s), distance
    from start to end in the ground plane (m), lateral drift off the start heading line
    (m) and heading change (deg), all from the true body motion."""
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
    h0 = float(psi[0])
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
