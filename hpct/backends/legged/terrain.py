"""Ground for the legged robot: a flat plane, a seeded rough heightfield, or stairs.

Stairs run along +x from ``stairs_start``: ``up``, flat ground then ``stairs_count``
risers with a landing at the top (``stairs_landing``, three treads by default); or
``down``, a landing at the height of all the risers (from behind the robot's start) then
``stairs_count`` risers down to the ground, ``stairs_count - 1`` treads between them.

Every terrain is static (mass 0) and reports the ground height below a point, which the
plant uses for ``body.height``: analytically for flat ground and stairs, by a ray cast
for the heightfield (so it agrees with Bullet's own triangulation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class TerrainSpec:
    kind: str  # flat | rough | stairs
    friction: float
    rough_amplitude: float
    rough_cell: float
    rough_size: float
    stairs_start: float
    stairs_riser: float
    stairs_tread: float
    stairs_count: int
    stairs_width: float
    stairs_direction: str = "up"  # up | down
    stairs_landing: float | None = None  # up: length of the top landing (None: 3 treads)


STAIRS_DOWN_BACK = 3.0  # m behind x = 0 the top landing of a descending flight starts


def stairs_height(s: TerrainSpec, x: float, y: float) -> float:
    """Height of the stairs' surface at (x, y) (0 off the flight)."""
    if abs(y) > 0.5 * s.stairs_width:
        return 0.0
    k = math.floor((x - s.stairs_start) / s.stairs_tread)  # the tread after riser k
    if s.stairs_direction == "down":
        if x < -STAIRS_DOWN_BACK:
            return 0.0
        return max(0, s.stairs_count - 1 - k) * s.stairs_riser if k >= 0 else \
            s.stairs_count * s.stairs_riser
    if k < 0 or x >= s.stairs_start + (s.stairs_count - 1) * s.stairs_tread + _landing(s):
        return 0.0
    return min(k + 1, s.stairs_count) * s.stairs_riser


def _landing(s: TerrainSpec) -> float:
    return 3.0 * s.stairs_tread if s.stairs_landing is None else s.stairs_landing


class Terrain:
    """A built terrain: its body id and a ground-height query."""

    def __init__(self, client: Any, spec: TerrainSpec, rng: np.random.Generator) -> None:
        import pybullet

        self.client = client
        self.spec = spec
        self._cid = client._client
        self._ray = pybullet.rayTest
        self.heights: np.ndarray | None = None
        if spec.kind == "flat":
            self.body = self._plane()
        elif spec.kind == "rough":
            self.body = self._heightfield(rng)
        elif spec.kind == "stairs":
            self.body = self._plane()
            self._stairs()
        else:
            raise ValueError(f"unknown terrain {spec.kind!r}")
        self.bodies = [self.body, *getattr(self, "_steps", [])]
        for b in self.bodies:
            client.changeDynamics(b, -1, lateralFriction=spec.friction, restitution=0.0)

    def _plane(self) -> int:
        import pybullet

        shape = self.client.createCollisionShape(pybullet.GEOM_PLANE)
        return int(self.client.createMultiBody(0, shape, -1, (0, 0, 0)))

    def _heightfield(self, rng: np.random.Generator) -> int:
        import pybullet

        s = self.spec
        n = round(s.rough_size / s.rough_cell) + 1
        n += (n + 1) % 2  # odd: a grid vertex sits at the origin
        heights = rng.uniform(-s.rough_amplitude, s.rough_amplitude, (n, n))
        self.heights = heights
        shape = self.client.createCollisionShape(
            pybullet.GEOM_HEIGHTFIELD,
            meshScale=[s.rough_cell, s.rough_cell, 1.0],
            heightfieldData=heights.ravel().tolist(),
            numHeightfieldRows=n,
            numHeightfieldColumns=n,
        )
        # Bullet centres a heightfield on the middle of its height range
        mid = 0.5 * (float(heights.max()) + float(heights.min()))
        body = int(self.client.createMultiBody(0, shape, -1, (0, 0, mid)))
        self.client.changeVisualShape(body, -1, rgbaColor=(0.45, 0.6, 0.4, 1))
        return body

    def _stairs(self) -> None:
        import pybullet

        s = self.spec
        self._steps: list[int] = []
        if s.stairs_direction == "down":
            self._stairs_down()
            return
        for k in range(s.stairs_count):
            top = (k + 1) * s.stairs_riser
            depth = s.stairs_tread * (s.stairs_count - k - 1) + _landing(s)  # to the end
            x0 = s.stairs_start + k * s.stairs_tread
            half = (0.5 * depth, 0.5 * s.stairs_width, 0.5 * top)
            shape = self.client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
            visual = self.client.createVisualShape(
                pybullet.GEOM_BOX, halfExtents=half, rgbaColor=(0.6, 0.6, 0.65, 1)
            )
            pos = (x0 + half[0], 0.0, half[2])
            self._steps.append(int(self.client.createMultiBody(0, shape, visual, pos)))

    def _stairs_down(self) -> None:
        """Box k (top at (count - k) risers) runs from behind the start to riser k."""
        import pybullet

        s = self.spec
        back = -STAIRS_DOWN_BACK
        for k in range(s.stairs_count):
            top = (s.stairs_count - k) * s.stairs_riser
            end = s.stairs_start + k * s.stairs_tread
            half = (0.5 * (end - back), 0.5 * s.stairs_width, 0.5 * top)
            shape = self.client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
            visual = self.client.createVisualShape(
                pybullet.GEOM_BOX, halfExtents=half, rgbaColor=(0.6, 0.6, 0.65, 1)
            )
            pos = (back + half[0], 0.0, half[2])
            self._steps.append(int(self.client.createMultiBody(0, shape, visual, pos)))

    def height_at(self, x: float, y: float, z_from: float) -> float:
        """Ground height below (x, y), searching down from ``z_from``."""
        s = self.spec
        if s.kind == "flat":
            return 0.0
        if s.kind == "stairs":
            return stairs_height(s, x, y)
        top = z_from
        for _ in range(4):  # skip anything lying on the ground (a dropped leg)
            hit = self._ray((x, y, top), (x, y, top - 5.0), physicsClientId=self._cid)[0]
            if hit[0] < 0:
                return 0.0
            if hit[0] in self.bodies:
                return float(hit[3][2])
            top = float(hit[3][2]) - 1e-4
        return top

    def max_height_near(self, points: np.ndarray) -> float:
        """Highest ground under a set of (x, y) points (used to spawn above the terrain)."""
        return max(self.height_at(float(x), float(y), 2.0) for x, y in points[:, :2])
