"""Ground for the legged robot (``plant.params.terrain``): one small class per kind, in a
registry a user can add to.

A terrain kind is a parameter model (a :class:`TerrainParams` subclass whose ``kind``
field is a one-value ``Literal``) with a ``build(client, rng)`` method returning the
built :class:`Ground`: its static bodies and the ground height below a point (what the
plant uses for ``body.height``). The kinds that come with hpct:

* ``flat``: a plane at z = 0.
* ``rough``: a seeded heightfield, heights uniform in [-amplitude, amplitude]; its
  height is found by a ray cast (so it agrees with Bullet's own triangulation).
* ``stairs``: along +x from ``start``. ``up``: flat ground then ``count`` risers with a
  landing at the top (``landing``, three treads by default); ``down``: a landing at the
  height of all the risers (from behind the robot's start) then ``count`` risers down to
  the ground, ``count - 1`` treads between them. Heights are analytic.
* ``slope``: along +x, a plane inclined at ``angle_deg`` (a box turned about y) after a
  flat ``run_in`` from the start. Up (a positive angle): from the ground to a landing
  ``landing`` long at the top; down (negative): from a landing at the slope's full height
  (from behind the robot's start) to the ground. A negative ``run_in`` puts the robot's
  start on the slope (to stand on it). Heights are analytic.

Adding a kind: subclass :class:`TerrainParams` and call :func:`register` with the class,
or name it in an installed package's ``hpct.terrains`` entry point group
(``plateau = "my_pkg.plateau:Plateau"``). A config then writes ``terrain: {kind: plateau,
...}``.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator
from pydantic_core import InitErrorDetails, PydanticCustomError

from hpct.plugins import EntryPoints

ENTRY_POINT_GROUP = "hpct.terrains"
_plugins = EntryPoints(ENTRY_POINT_GROUP, lambda ep: register(ep.load()))
MAX_HEIGHTFIELD_CELLS = 1_000_000  # rough terrain: (size / cell + 1)^2
STAIRS_DOWN_BACK = 3.0  # m behind x = 0 the top landing of a descending flight starts
MAX_SLOPE_DEG = 30.0  # |angle_deg| below this (a legged robot's feet slip beyond it)
SLOPE_THICKNESS = 0.2  # m, of the box whose top face is the slope


class Ground:
    """A built terrain: its static bodies (friction set, no restitution) and the ground
    height below a point; flat at z = 0 unless a subclass says otherwise."""

    def __init__(self, client: Any, bodies: list[int], friction: float) -> None:
        self.client = client
        self.body = bodies[0]
        self.bodies = bodies
        for b in bodies:
            client.changeDynamics(b, -1, lateralFriction=friction, restitution=0.0)

    def height_at(self, x: float, y: float, z_from: float) -> float:
        """Ground height below (x, y), searching down from ``z_from``."""
        return 0.0

    def max_height_near(self, points: np.ndarray) -> float:
        """Highest ground under a set of (x, y) points (used to spawn above the terrain)."""
        return max(self.height_at(float(x), float(y), 2.0) for x, y in points[:, :2])


class RayGround(Ground):
    """Ground whose height is found by a ray cast down onto its bodies."""

    def __init__(self, client: Any, bodies: list[int], friction: float) -> None:
        import pybullet

        super().__init__(client, bodies, friction)
        self._cid = client._client
        self._ray = pybullet.rayTest

    def height_at(self, x: float, y: float, z_from: float) -> float:
        top = z_from
        for _ in range(4):  # skip anything lying on the ground (a dropped leg)
            hit = self._ray((x, y, top), (x, y, top - 5.0), physicsClientId=self._cid)[0]
            if hit[0] < 0:
                return 0.0
            if hit[0] in self.bodies:
                return float(hit[3][2])
            top = float(hit[3][2]) - 1e-4
        return top


def plane(client: Any) -> int:
    """A static ground plane at z = 0."""
    import pybullet

    shape = client.createCollisionShape(pybullet.GEOM_PLANE)
    return int(client.createMultiBody(0, shape, -1, (0, 0, 0)))


def box(client: Any, half: tuple[float, float, float], pos: tuple[float, float, float],
        rgba: tuple[float, float, float, float] = (0.6, 0.6, 0.65, 1)) -> int:
    """A static box of these half extents centred at ``pos``."""
    import pybullet

    shape = client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
    visual = client.createVisualShape(pybullet.GEOM_BOX, halfExtents=half, rgbaColor=rgba)
    return int(client.createMultiBody(0, shape, visual, pos))


# ------------------------------------------------------------------ the kinds


class TerrainParams(BaseModel):
    """Base of every terrain kind: its ``kind`` and the ground's friction."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    # a world restored after a run on this ground runs bit for bit as a fresh one
    reusable: ClassVar[bool] = False

    kind: str = Field("", description="ground kind")
    friction: float = Field(1.0, ge=0, description="lateral friction of the ground")

    def build(self, client: Any, rng: np.random.Generator) -> Ground:
        raise NotImplementedError(f"terrain {self.kind!r} has no build method")

    def margin(self) -> float:
        """How far above its nominal level the ground may rise, m (the plant asks Bullet
        whether the body touches it within this, plus a centimetre)."""
        return 0.0

    def edges(self) -> list[float] | None:
        """x of each stair edge, for the ``stairs_cleared`` metric (None: no stairs)."""
        return None

    def slope_span(self) -> tuple[float, float] | None:
        """x where a slope starts and ends, for the ``slope_cleared`` metric (None: no
        slope)."""
        return None


class Flat(TerrainParams):
    """A plane at z = 0."""

    reusable: ClassVar[bool] = True
    kind: Literal["flat"] = Field("flat", description="ground kind")

    def build(self, client: Any, rng: np.random.Generator) -> Ground:
        return Ground(client, [plane(client)], self.friction)


class Rough(TerrainParams):
    """A seeded heightfield centred on the origin."""

    kind: Literal["rough"] = Field("rough", description="ground kind")
    amplitude: float = Field(0.04, ge=0, description="heights uniform in [-a, a], m")
    cell: float = Field(0.15, gt=0, description="heightfield grid spacing, m")
    size: float = Field(8.0, gt=0, description="side of the square field, m")

    @model_validator(mode="after")
    def _cells(self) -> Rough:
        cells = (round(self.size / self.cell) + 1) ** 2
        if cells > MAX_HEIGHTFIELD_CELLS:
            raise ValueError(f"size / cell gives a heightfield of {cells:.3g} cells (limit "
                             f"{MAX_HEIGHTFIELD_CELLS:,}): raise cell or lower size")
        return self

    def margin(self) -> float:
        return 2.0 * self.amplitude

    def build(self, client: Any, rng: np.random.Generator) -> Ground:
        import pybullet

        n = round(self.size / self.cell) + 1
        n += (n + 1) % 2  # odd: a grid vertex sits at the origin
        heights = rng.uniform(-self.amplitude, self.amplitude, (n, n))
        shape = client.createCollisionShape(
            pybullet.GEOM_HEIGHTFIELD,
            meshScale=[self.cell, self.cell, 1.0],
            heightfieldData=heights.ravel().tolist(),
            numHeightfieldRows=n,
            numHeightfieldColumns=n,
        )
        # Bullet centres a heightfield on the middle of its height range
        mid = 0.5 * (float(heights.max()) + float(heights.min()))
        body = int(client.createMultiBody(0, shape, -1, (0, 0, mid)))
        client.changeVisualShape(body, -1, rgbaColor=(0.45, 0.6, 0.4, 1))
        ground = RayGround(client, [body], self.friction)
        ground.heights = heights  # type: ignore[attr-defined]  # for tests and plots
        return ground


class StairsGround(Ground):
    """A flight of stairs: height analytic."""

    def __init__(self, client: Any, bodies: list[int], stairs: Stairs) -> None:
        super().__init__(client, bodies, stairs.friction)
        self.stairs = stairs

    def height_at(self, x: float, y: float, z_from: float) -> float:
        return self.stairs.height(x, y)


class Stairs(TerrainParams):
    """Stairs along +x, up to a landing or down from one (see the module docstring)."""

    kind: Literal["stairs"] = Field("stairs", description="ground kind")
    start: float = Field(0.8, description="x of the first riser, m")
    riser: float = Field(0.04, gt=0, description="step height, m")
    tread: float = Field(0.3, gt=0, description="step depth, m")
    count: int = Field(5, ge=1, le=1000, description="number of steps")
    width: float = Field(2.0, gt=0, description="width along y, m")
    landing: float | None = Field(
        None, gt=0, description="up: length of the landing at the top, m (default three "
        "treads)",
    )
    direction: Literal["up", "down"] = Field(
        "up", description="`up` from the ground to a landing, or `down` from a landing "
        "(the robot starts on it) to the ground",
    )

    def margin(self) -> float:
        return 3.0 * self.riser

    def edges(self) -> list[float] | None:
        return [self.start + k * self.tread for k in range(self.count)]

    def top_landing(self) -> float:
        return 3.0 * self.tread if self.landing is None else self.landing

    def height(self, x: float, y: float) -> float:
        """Height of the stairs' surface at (x, y) (0 off the flight)."""
        if abs(y) > 0.5 * self.width:
            return 0.0
        k = math.floor((x - self.start) / self.tread)  # the tread after riser k
        if self.direction == "down":
            if x < -STAIRS_DOWN_BACK:
                return 0.0
            return max(0, self.count - 1 - k) * self.riser if k >= 0 else \
                self.count * self.riser
        if k < 0 or x >= self.start + (self.count - 1) * self.tread + self.top_landing():
            return 0.0
        return min(k + 1, self.count) * self.riser

    def build(self, client: Any, rng: np.random.Generator) -> Ground:
        bodies = [plane(client)]
        for k in range(self.count):
            if self.direction == "down":  # box k (top at count - k risers) from behind
                top = (self.count - k) * self.riser  # the start to riser k
                end, back = self.start + k * self.tread, -STAIRS_DOWN_BACK
                half = (0.5 * (end - back), 0.5 * self.width, 0.5 * top)
                bodies.append(box(client, half, (back + half[0], 0.0, half[2])))
                continue
            top = (k + 1) * self.riser
            depth = self.tread * (self.count - k - 1) + self.top_landing()  # to the end
            half = (0.5 * depth, 0.5 * self.width, 0.5 * top)
            x0 = self.start + k * self.tread
            bodies.append(box(client, half, (x0 + half[0], 0.0, half[2])))
        return StairsGround(client, bodies, self)


class SlopeGround(Ground):
    """A slope: height analytic."""

    def __init__(self, client: Any, bodies: list[int], slope: Slope) -> None:
        super().__init__(client, bodies, slope.friction)
        self.slope = slope

    def height_at(self, x: float, y: float, z_from: float) -> float:
        return self.slope.height(x, y)


class Slope(TerrainParams):
    """A slope along +x, up to a landing or down from one (see the module docstring)."""

    kind: Literal["slope"] = Field("slope", description="ground kind")
    angle_deg: float = Field(
        10.0, gt=-MAX_SLOPE_DEG, lt=MAX_SLOPE_DEG, description="inclination along +x, "
        "degrees: positive climbs from the ground to a landing, negative descends from a "
        "landing (the robot starts on it) to the ground",
    )
    run_in: float = Field(
        0.8, gt=-STAIRS_DOWN_BACK, description="x where the slope starts, m: the flat "
        "ground (up) or landing (down) before it; negative puts the robot's start on the "
        "slope",
    )
    length: float = Field(3.0, gt=0, le=100.0,
                          description="horizontal length of the slope, m")
    landing: float = Field(2.0, ge=0, le=100.0, description="up: length of the flat "
                           "landing at the top, m (0: the slope ends in a drop)")
    width: float = Field(2.0, gt=0, le=100.0, description="width along y, m")

    @model_validator(mode="after")
    def _inclined(self) -> Slope:
        if self.angle_deg == 0.0:
            raise ValueError("angle_deg 0 is flat ground: use kind: flat")
        return self

    def rise(self) -> float:
        """Height of the top of the slope above the ground, m."""
        return self.length * math.tan(math.radians(abs(self.angle_deg)))

    def margin(self) -> float:
        # the ground under a corner of the body (within a metre of its centre) may stand
        # this far above the ground under its centre
        return math.tan(math.radians(abs(self.angle_deg)))

    def slope_span(self) -> tuple[float, float] | None:
        return self.run_in, self.run_in + self.length

    def height(self, x: float, y: float) -> float:
        """Height of the surface at (x, y) (0 off the slope and its landing)."""
        if abs(y) > 0.5 * self.width:
            return 0.0
        top, start, end = self.rise(), self.run_in, self.run_in + self.length
        if self.angle_deg < 0:  # down: a landing from behind the start, then the slope
            if x < -STAIRS_DOWN_BACK or x >= end:
                return 0.0
            return top if x < start else top * (end - x) / self.length
        if x < start or x >= end + self.landing:
            return 0.0
        return top if x >= end else top * (x - start) / self.length

    def build(self, client: Any, rng: np.random.Generator) -> Ground:
        import pybullet

        a = math.radians(self.angle_deg)
        top, half_w = self.rise(), 0.5 * self.width
        # the box's top face runs from (run_in, height there) to the slope's end
        mid_z = 0.5 * top
        cx = self.run_in + 0.5 * self.length + 0.5 * SLOPE_THICKNESS * math.sin(a)
        cz = mid_z - 0.5 * SLOPE_THICKNESS * math.cos(a)
        half = (0.5 * self.length / math.cos(a), half_w, 0.5 * SLOPE_THICKNESS)
        shape = client.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half)
        visual = client.createVisualShape(pybullet.GEOM_BOX, halfExtents=half,
                                          rgbaColor=(0.6, 0.6, 0.65, 1))
        orn = client.getQuaternionFromEuler((0.0, -a, 0.0))
        bodies = [plane(client), int(client.createMultiBody(0, shape, visual, (cx, 0.0, cz),
                                                            orn))]
        if a < 0:  # the landing the robot starts on, from behind it to the slope
            depth = self.run_in + STAIRS_DOWN_BACK
            bodies.append(box(client, (0.5 * depth, half_w, 0.5 * top),
                              (self.run_in - 0.5 * depth, 0.0, 0.5 * top)))
        elif self.landing > 0:
            end = self.run_in + self.length
            bodies.append(box(client, (0.5 * self.landing, half_w, 0.5 * top),
                              (end + 0.5 * self.landing, 0.0, 0.5 * top)))
        return SlopeGround(client, bodies, self)


# ------------------------------------------------------------------ the registry

_KINDS: dict[str, type[TerrainParams]] = {"flat": Flat, "rough": Rough, "stairs": Stairs,
                                          "slope": Slope}
_BUILTIN = frozenset(_KINDS)


class InvalidTerrain(ValueError):
    """A terrain class that cannot be registered."""


def kind_of(cls: type[TerrainParams]) -> str:
    """The kind a terrain class is registered under: its ``kind`` field's default."""
    if not (isinstance(cls, type) and issubclass(cls, TerrainParams)):
        raise InvalidTerrain(f"{cls!r} is not a TerrainParams subclass")
    kind = cls.model_fields["kind"].default
    if not isinstance(kind, str) or not kind.isidentifier():
        raise InvalidTerrain(f"{cls.__qualname__}: kind needs a name as its default "
                             f"(kind: Literal['name'] = 'name'), got {kind!r}")
    try:
        cls()
    except Exception as exc:  # whatever fails, the terrain's author has to fix it
        raise InvalidTerrain(f"terrain {kind!r}: every parameter needs a valid default "
                             f"({exc})") from None
    return kind


def register(cls: type[TerrainParams], *, replace: bool = False) -> type[TerrainParams]:
    """Add a terrain kind so configs can name it; returns the class. A built-in kind
    cannot be replaced; another registered one only with ``replace``."""
    kind = kind_of(cls)
    if kind in _BUILTIN:
        raise InvalidTerrain(f"terrain {kind!r} is a built-in kind")
    old = _KINDS.get(kind)
    if old is not None and old is not cls and not replace:
        raise InvalidTerrain(f"terrain {kind!r} is already registered ({old.__qualname__})")
    _KINDS[kind] = cls
    return cls


def unregister(kind: str) -> None:
    """Remove a kind added with :func:`register` (no error if it is not there)."""
    if kind not in _BUILTIN:
        _KINDS.pop(kind, None)


def kinds() -> list[str]:
    """Every terrain kind: built-in, registered and from entry points."""
    _plugins.discover()
    return sorted(_KINDS)


def terrain_class(kind: str) -> type[TerrainParams]:
    """The class of a kind; KeyError with a message naming the closest known kind."""
    _plugins.discover()
    found = _KINDS.get(kind)
    if found is None:
        from hpct.backends.registry import did_you_mean

        broken = "".join(f"; entry point {n!r} failed: {why}" for n, why in _plugins.broken.items())
        raise KeyError(f"unknown terrain kind {kind!r}{did_you_mean(kind, kinds())}; "
                       f"known: {', '.join(kinds())}{broken}")
    return found


def parse(value: Any, context: Any = None) -> TerrainParams:
    """``plant.params.terrain`` validated by the class its ``kind`` names (flat when it
    names none); errors are placed inside the terrain's mapping."""
    if isinstance(value, TerrainParams):
        return value
    if not isinstance(value, dict):
        raise ValueError("terrain needs a mapping with a `kind` (flat, rough, stairs, slope, "
                         "...)")
    kind = value.get("kind", "flat")
    try:
        cls = terrain_class(str(kind))
    except KeyError as exc:
        raise ValidationError.from_exception_data("terrain", [InitErrorDetails(
            type=PydanticCustomError("terrain_kind", str(exc.args[0]).replace("{", "{{")
                                     .replace("}", "}}")),
            loc=("kind",), input=kind)]) from None
    return cls.model_validate(value, context=context)
