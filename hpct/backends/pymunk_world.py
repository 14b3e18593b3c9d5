"""The one module that reaches pymunk's API; plant modules build their worlds through it.

pymunk is imported on first use, so importing a plant's spec never loads the engine.
Conventions: explicit mass and moment on every dynamic body, constant dt, y up, SI units.
"""

from __future__ import annotations

from functools import cache
from types import ModuleType
from typing import Any


@cache
def pymunk() -> ModuleType:
    """The pymunk module (>=7,<8), imported once on first call."""
    import pymunk as _pymunk

    major = int(_pymunk.version.split(".")[0])
    if major != 7:
        raise ImportError(f"hpct needs pymunk 7.x, found {_pymunk.version}")
    return _pymunk


def new_space(gravity: float = -9.81, iterations: int = 30) -> Any:
    """A space with gravity along -y and a fixed solver iteration count."""
    pm = pymunk()
    space = pm.Space()
    space.gravity = (0.0, gravity)
    space.iterations = iterations
    return space


def dynamic_body(
    space: Any,
    mass: float,
    moment: float,
    position: tuple[float, float] = (0.0, 0.0),
    center_of_gravity: tuple[float, float] = (0.0, 0.0),
    angle: float = 0.0,
) -> Any:
    """A dynamic body with explicit mass, moment (``math.inf``: never rotates) and centre
    of gravity (in body coordinates), added to ``space``. ``position`` is where the body's
    origin lands after rotating it by ``angle`` (radians, counter-clockwise)."""
    pm = pymunk()
    body = pm.Body(mass, moment)
    body.center_of_gravity = center_of_gravity
    body.angle = angle  # pymunk rotates about the centre of gravity: set before position
    body.position = position
    space.add(body)
    return body


def add_constraint(space: Any, constraint: Any) -> Any:
    """Add a joint to ``space`` without letting the bodies it joins collide; return it."""
    constraint.collide_bodies = False
    space.add(constraint)
    return constraint


# --------------------------------------------------------------- helpers (arm plant)


def rod_moment(mass: float, length: float) -> float:
    """Moment of inertia of a thin rod about its centre, kg m^2."""
    return mass * length * length / 12.0


def draw_segments(
    segments: list[tuple[tuple[float, float], tuple[float, float]]],
    bounds: tuple[float, float, float, float],
    *,
    guides: list[tuple[tuple[float, float], tuple[float, float]]] | None = None,
    size: tuple[int, int] = (320, 320),
    marks: list[tuple[float, float]] | None = None,
) -> Any:
    """An RGB uint8 frame (H, W, 3) of thick dark segments over thin red guide lines, with
    ``marks`` (targets) as red crosses.

    bounds = (x_min, y_min, x_max, y_max) in world metres, centred in the frame; y points
    up in the world and down in the image. Numpy only (no drawing library).
    """
    import numpy as np

    h, w = size
    frame = np.full((h, w, 3), 255, dtype=np.uint8)
    x0, y0, x1, y1 = bounds
    scale = min(w / (x1 - x0), h / (y1 - y0))
    x0 -= (w / scale - (x1 - x0)) / 2  # centre the bounds in a frame of another aspect
    y0 -= (h / scale - (y1 - y0)) / 2

    def pixels(a: tuple[float, float], b: tuple[float, float], radius: int) -> Any:
        count = int(max(abs(b[0] - a[0]), abs(b[1] - a[1])) * scale) + 2
        t = np.linspace(0.0, 1.0, count)
        px = ((a[0] + t * (b[0] - a[0]) - x0) * scale).astype(int)
        py = (h - 1 - (a[1] + t * (b[1] - a[1]) - y0) * scale).astype(int)
        out = []
        for dx in range(-radius, radius + 1):
            for dy in range(-radius, radius + 1):
                out.append((py + dy, px + dx))
        ys = np.concatenate([o[0] for o in out])
        xs = np.concatenate([o[1] for o in out])
        keep = (xs >= 0) & (xs < w) & (ys >= 0) & (ys < h)
        return ys[keep], xs[keep]

    for a, b in guides or []:
        frame[pixels(a, b, 0)] = (220, 40, 40)
    for a, b in segments:
        frame[pixels(a, b, 2)] = (40, 40, 60)
    arm = 8.0 / scale  # crosses 16 px wide whatever the scale
    for x, y in marks or []:
        for a, b in (((x - arm, y - arm), (x + arm, y + arm)),
                     ((x - arm, y + arm), (x + arm, y - arm))):
            frame[pixels(a, b, 1)] = (220, 30, 30)
    return frame
