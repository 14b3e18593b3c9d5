"""Things in the legged robot's world (``plant.params.objects``): food blobs and
landmarks, what the robot senses of them, and how well it reached them (numpy only; the
plant draws them in Bullet).

A blob is eaten when the body centre comes within ``eat_radius`` of it (horizontally);
the senses then point at the nearest blob still uneaten. A landmark is reached within
``reach_radius``. The senses are what a direction sensor on the body could give:

* ``<thing>.bearing``: direction of the target in the body's heading frame, rad,
  counter-clockwise positive, in (-pi, pi];
* ``<thing>.distance``: horizontal distance from the body centre, m;
* ``<thing>.ahead``: the distance times the cosine of the bearing when the target is in
  front, else 0 (m): how far there is still to walk straight on;
* ``food.visible``: 1 while an uneaten blob is within ``sense_range``, else 0 (and then
  bearing, distance and ahead read 0).

Targets are sensed in turn: blobs from the start, and the path efficiency of reaching one
is the straight-line distance from where the body was when it became the target (the
start, or the previous blob eaten) to its edge (the distance minus the eat or reach
radius) over the path walked, averaged over the targets reached. The path is the
length of the body's ground track sampled every ``TRACK_SAMPLE`` seconds (and at each
target reached), so that the body's sway within each step is not counted as walking.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

SENSES = ("bearing", "distance", "ahead")
FOOD_SIGNALS = (*(f"food.{s}" for s in SENSES), "food.visible")
FOOD_METRICS = ("food_eaten", "time_to_first_food", "path_efficiency")
LANDMARK_METRICS = ("landmark_reached", "time_to_landmark", "path_efficiency")
TRACK_SAMPLE = 0.5  # s between the points of the ground track the path is measured on


class Food(BaseModel):
    """Food blobs scattered from the run's seed over a square centred on the start."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    count: int = Field(8, ge=1, le=1000, description="number of blobs")
    area: float = Field(4.0, gt=0, le=1000.0, description="side of the square they are "
                        "scattered over, centred on the robot's start, m")
    radius: float = Field(0.04, gt=0, le=1.0, description="drawn sphere radius, m")
    eat_radius: float = Field(0.15, gt=0, le=10.0, description="a blob is eaten when the "
                              "body centre comes this close, m")
    clear_start: float = Field(0.5, ge=0, le=100.0, description="no blob nearer the start "
                               "than this, m")
    sense_range: float = Field(100.0, gt=0, description="blobs further away are not sensed, m")

    @model_validator(mode="after")
    def _fits(self) -> Food:
        if self.clear_start >= 0.5 * math.sqrt(2.0) * self.area:
            raise ValueError("clear_start leaves no room in the area")
        return self


class ObjectsParams(BaseModel):
    """``plant.params.objects``: what the robot can find in its world."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    food: Food | None = Field(
        None, description="food blobs scattered from the seed (senses food.bearing, "
        "food.distance, food.ahead, food.visible)",
    )
    landmarks: tuple[tuple[float, float], ...] = Field(
        (), max_length=100, description="landmark positions (x, y) in the world, m "
        "(senses landmark<k>.bearing, .distance, .ahead)",
    )
    landmark_radius: float = Field(
        0.3, gt=0, le=100.0, description="a landmark counts as reached within this "
        "horizontal distance of the body centre, m",
    )

    def signals(self) -> tuple[str, ...]:
        """The senses of food and landmarks."""
        return (FOOD_SIGNALS if self.food is not None else ()) \
            + landmark_signals(len(self.landmarks))

    def metrics(self) -> tuple[str, ...]:
        names = (FOOD_METRICS if self.food is not None else ()) \
            + (LANDMARK_METRICS if self.landmarks else ())
        return tuple(dict.fromkeys(names))

    def targets(self, seed: int) -> Targets:
        """The run's food (scattered from ``seed``) and landmarks."""
        return Targets(self.food, np.zeros((0, 2)) if self.food is None
                       else scatter(self.food, seed),
                       np.array(self.landmarks, dtype=float).reshape(-1, 2),
                       self.landmark_radius)

    def draw(self, c: Any, targets: Targets, height_at: Any) -> list[int]:
        """Food as green spheres and landmarks as red poles: drawn, never touched; the
        blobs' body ids."""
        blobs: list[int] = []
        food = self.food
        for x, y in targets.blobs:
            assert food is not None
            shape = c.createVisualShape(c.GEOM_SPHERE, radius=food.radius,
                                        rgbaColor=(0.2, 0.8, 0.2, 1.0))
            z = height_at(float(x), float(y), 2.0) + food.radius
            blobs.append(c.createMultiBody(0.0, -1, shape, (float(x), float(y), z)))
        for x, y in targets.landmarks:
            shape = c.createVisualShape(c.GEOM_CYLINDER, radius=0.03, length=0.6,
                                        rgbaColor=(0.85, 0.2, 0.2, 1.0))
            z = height_at(float(x), float(y), 2.0) + 0.3
            c.createMultiBody(0.0, -1, shape, (float(x), float(y), z))
        return blobs


def landmark_signals(count: int) -> tuple[str, ...]:
    return tuple(f"landmark{k}.{s}" for k in range(count) for s in SENSES)


def scatter(food: Food, seed: int) -> np.ndarray:
    """Blob positions (count, 2), uniform over the area outside ``clear_start``; their own
    random stream of the seed, so adding food changes nothing else the seed draws."""
    rng = np.random.default_rng([seed, 0xF00D])
    out: list[tuple[float, float]] = []
    half = 0.5 * food.area
    while len(out) < food.count:
        x, y = rng.uniform(-half, half, size=2)
        if math.hypot(x, y) >= food.clear_start:
            out.append((float(x), float(y)))
    return np.array(out)


def senses(x: float, y: float, heading: float, tx: float, ty: float) -> tuple[float, ...]:
    """(bearing, distance, ahead) of a target at (tx, ty) from a body at (x, y)."""
    dx, dy = tx - x, ty - y
    dist = math.hypot(dx, dy)
    bearing = math.atan2(dy, dx) - heading
    bearing = math.atan2(math.sin(bearing), math.cos(bearing))
    return bearing, dist, dist * max(0.0, math.cos(bearing))


class Targets:
    """The food and landmarks of one run, tracked as the body moves."""

    def __init__(self, food: Food | None, blobs: np.ndarray, landmarks: np.ndarray,
                 reach_radius: float) -> None:
        self.food, self.blobs, self.landmarks = food, blobs, landmarks
        self.reach_radius = reach_radius
        self.eaten_at: list[float | None] = [None] * len(blobs)
        self.reached_at: list[float | None] = [None] * len(landmarks)
        self.efficiency: list[float] = []
        self._walked = 0.0  # length of the sampled ground track so far
        self._start: tuple[float, float] | None = None  # where landmarks became targets
        self._from: tuple[float, float] | None = None  # where the food target was set
        self._from_walked = 0.0  # the track length then
        self._last: tuple[float, float] | None = None
        self._last_t = 0.0
        self._nearest: int | None = None

    def update(self, t: float, x: float, y: float) -> list[int]:
        """Advance to the body at (x, y) at time t; the blobs eaten now."""
        if self._last is None:
            self._start = self._from = self._last = (x, y)
            self._last_t = t
        eaten: list[int] = []
        if self.food is not None:
            for i, (bx, by) in enumerate(self.blobs):
                if self.eaten_at[i] is None and math.hypot(bx - x, by - y) <= self.food.eat_radius:
                    self.eaten_at[i] = t
                    eaten.append(i)
            if eaten:
                self._walk(t, x, y)
                self._credit(self._from, self._walked - self._from_walked,
                             [self.blobs[i] for i in eaten], self.food.eat_radius)
                self._from, self._from_walked = (x, y), self._walked
        for k, (lx, ly) in enumerate(self.landmarks):
            if self.reached_at[k] is None and math.hypot(lx - x, ly - y) <= self.reach_radius:
                self.reached_at[k] = t
                self._walk(t, x, y)
                self._credit(self._start, self._walked, [self.landmarks[k]],
                             self.reach_radius)
        if t - self._last_t >= TRACK_SAMPLE - 1e-9:
            self._walk(t, x, y)
        self._nearest = self._nearest_blob(x, y)
        return eaten

    def _walk(self, t: float, x: float, y: float) -> None:
        """Extend the sampled ground track to (x, y)."""
        assert self._last is not None
        self._walked += math.hypot(x - self._last[0], y - self._last[1])
        self._last, self._last_t = (x, y), t

    def _credit(self, start: tuple[float, float] | None, path: float,
                targets: Sequence[np.ndarray], radius: float) -> None:
        if start is None:
            return
        for tx, ty in targets:
            straight = max(0.0, math.hypot(tx - start[0], ty - start[1]) - radius)
            self.efficiency.append(1.0 if path <= 1e-9 else min(1.0, straight / path))

    def _nearest_blob(self, x: float, y: float) -> int | None:
        if self.food is None:
            return None
        best, best_d = None, self.food.sense_range
        for i, (bx, by) in enumerate(self.blobs):
            if self.eaten_at[i] is None:
                d = math.hypot(bx - x, by - y)
                if d <= best_d:
                    best, best_d = i, d
        return best

    def signals(self, x: float, y: float, heading: float) -> list[float]:
        """Food senses (when food is set), then each landmark's, in interface order."""
        out: list[float] = []
        if self.food is not None:
            i = self._nearest if self._last is not None else self._nearest_blob(x, y)
            if i is None:
                out += [0.0, 0.0, 0.0, 0.0]
            else:
                out += [*senses(x, y, heading, *self.blobs[i]), 1.0]
        for lx, ly in self.landmarks:
            out += senses(x, y, heading, float(lx), float(ly))
        return out

    def metrics(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if self.food is not None:
            times = [t for t in self.eaten_at if t is not None]
            out["food_eaten"] = len(times)
            out["time_to_first_food"] = min(times) if times else None
        if len(self.landmarks):
            out["landmark_reached"] = all(t is not None for t in self.reached_at)
            times = [t for t in self.reached_at if t is not None]
            out["time_to_landmark"] = max(times) if out["landmark_reached"] else None
        if self.food is not None or len(self.landmarks):
            out["path_efficiency"] = (float(np.mean(self.efficiency)) if self.efficiency
                                      else None)
        return out
