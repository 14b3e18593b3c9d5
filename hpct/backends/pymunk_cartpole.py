"""Cart-pole on pymunk: the paper's inverted pendulum with its full nonlinear dynamics.

A cart (mass ``cart_mass``, never rotating) slides on a horizontal track: a groove joint
of length ``track_length`` to the static body, so the track ends are hard stops. A rigid
pole swivels freely on a pivot joint at the cart's centre; the pole is one body made of a
uniform rod (``rod_mass``, ``rod_length``) and a disc bob (``bob_mass``, ``bob_radius``)
centred at the rod's far end, with the combined centre of gravity and moment computed
explicitly. Being one body, rod and bob cannot separate; the only soft constraint is the
pivot, whose separation is reported as ``plant.max_joint_error``.

Sign conventions: x to the right, y up; ``pole.angle`` is the pole's angle from upright,
positive when the bob is to the right of the cart (bob.x - cart.x = L sin angle).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, ClassVar

import numpy as np
from pydantic import Field, ValidationInfo, field_validator

from hpct.backends.base import (
    Disturbance,
    Interface,
    NameIndex,
    Plant,
    PlantDiverged,
    PlantError,
    PlantParams,
    PlantSpec,
    check_finite,
)
from hpct.backends.imperfect import RandomiseParams, draw

SIGNALS = (
    "cart.x", "cart.vx", "bob.x", "bob.vx", "bob.y", "bob.vy",
    "pole.angle", "pole.rate", "cart.applied_force",
)
_TARGETS = {"bob": 2, "cart": 2}
# what randomise.physical scales: the masses, lengths and frictions
PHYSICAL = ("cart_mass", "bob_mass", "bob_radius", "rod_length", "rod_mass", "friction",
            "pivot_friction")
_KIND = {"cart.x": "position", "bob.x": "position", "bob.y": "position",
         "cart.vx": "velocity", "bob.vx": "velocity", "bob.vy": "velocity",
         "pole.angle": "angle", "pole.rate": "rate", "cart.applied_force": "force"}


class CartPoleRandomise(RandomiseParams):
    """``plant.params.randomise`` of the cart-pole (:mod:`hpct.backends.imperfect`):
    ``physical: F`` draws every physical parameter (:data:`PHYSICAL`) times uniform(1 - F,
    1 + F), each from its own stream (``{NAME: F}``: those named); a parameter that is 0
    stays 0."""

    KINDS: ClassVar[tuple[str, ...]] = ("position", "velocity", "angle", "rate", "force")

    physical: float | dict[str, float] | None = Field(
        None, description="every physical parameter (or those named) times uniform(1 - F, "
        "1 + F), 0 <= F < 1")

    @field_validator("physical")
    @classmethod
    def _fractions(cls, v: float | dict[str, float] | None) -> Any:
        for name, f in ({"physical": v} if isinstance(v, float | int) else v or {}).items():
            if name != "physical" and name not in PHYSICAL:
                raise ValueError(f"no physical parameter {name!r}; "
                                 f"parameters: {', '.join(PHYSICAL)}")
            if not 0 <= f < 1:
                raise ValueError(f"a fraction is 0 <= F < 1 (1 or more reaches zero mass or "
                                 f"length), not {f:g}")
        return v

    @classmethod
    def kind_of(cls, signal: str) -> str | None:
        return _KIND.get(signal)

    def draw(self, p: CartPoleParams, seed: int) -> dict[str, float]:
        """The run's physical parameters (those drawn)."""
        v = self.physical
        fractions = dict.fromkeys(PHYSICAL, float(v)) if isinstance(v, float | int) \
            else dict(v or {})
        return {name: getattr(p, name) * draw(seed, name, (1 - f, 1 + f))
                for name, f in fractions.items()}


class CartPoleParams(PlantParams):
    cart_mass: float = Field(1.0, gt=0, description="cart mass, kg")
    bob_mass: float = Field(0.1, gt=0, description="bob mass, kg")
    bob_radius: float = Field(0.05, ge=0, description="bob disc radius, m (its own moment)")
    rod_length: float = Field(1.0, gt=0, description="pivot to bob centre, m")
    rod_mass: float = Field(0.0, ge=0, description="uniform rod mass, kg (0: massless rod)")
    track_length: float = Field(20.0, gt=0, description="track length, m, centred on x=0")
    max_force: float = Field(20.0, gt=0, description="|cart.force| is clipped to this, N")
    friction: float = Field(0.0, ge=0, description="viscous cart-track friction, N s/m")
    pivot_friction: float = Field(0.0, ge=0, description="viscous pivot friction, N m s/rad")
    gravity: float = Field(9.81, gt=0, description="gravitational acceleration, m/s^2")
    initial_angle_deg: float = Field(0.0, description="initial pole angle from upright, deg")
    initial_rate_dps: float = Field(0.0, description="initial pole rate, deg/s")
    cart_x0: float = Field(0.0, description="initial cart position, m")
    iterations: int = Field(30, ge=1, le=10_000, description="pymunk solver iterations")
    max_speed: float = Field(1e3, gt=0, description="|velocity| beyond this counts as diverged")
    randomise: CartPoleRandomise | None = Field(
        None, description="physical parameters drawn per run from the seed, sensor noise "
        "and delays (docs/robustness.md)")

    @field_validator("cart_x0")
    @classmethod
    def _on_the_track(cls, x0: float, info: ValidationInfo) -> float:
        half = info.data.get("track_length", 20.0) / 2
        if abs(x0) >= half:
            raise ValueError(f"the cart starts off the track: |cart_x0| must be under half "
                             f"the track_length ({half:g} m)")
        return x0


def _interface(p: CartPoleParams) -> Interface:
    return Interface(
        signals=SIGNALS,
        actuators=("cart.force",),
        disturbances={"impulse": _TARGETS, "velocity": _TARGETS, "force": _TARGETS},
        metrics=(
            "fell", "max_angle_deg", "min_angle_deg", "max_force", "cart_travel",
            "final_angle_deg",
            "hit_track_end", "max_joint_error", *(("randomised",) if p.randomise else ()),
        ),
    )


def pole_properties(p: CartPoleParams) -> tuple[float, float, float]:
    """(mass, centre-of-gravity distance from the pivot, moment about that centre)."""
    m = p.rod_mass + p.bob_mass
    length = p.rod_length
    com = (p.rod_mass * length / 2 + p.bob_mass * length) / m
    rod = p.rod_mass * length**2 / 12 + p.rod_mass * (length / 2 - com) ** 2
    bob = p.bob_mass * p.bob_radius**2 / 2 + p.bob_mass * (length - com) ** 2
    return m, com, rod + bob


class CartPole(Plant[CartPoleParams]):
    """The pymunk cart-pole; see the module docstring for geometry and signs."""

    def __init__(self, params: CartPoleParams, physics_dt: float, *,
                 spec: PlantSpec[CartPoleParams] | None = None, gui: bool = False) -> None:
        super().__init__(params, physics_dt, spec=spec, gui=gui)
        self._rows = NameIndex(SIGNALS, "pymunk:cartpole", "signal")
        self._state = np.zeros(len(SIGNALS))
        self._fresh = False
        self.space: Any = None
        self._nominal = params  # the config's; self.params is the run's (randomise)
        self._drawn: dict[str, float] | None = None

    # ------------------------------------------------------------------ world
    def reset(self, seed: int) -> None:
        from hpct.backends import pymunk_world as pw

        pm = pw.pymunk()
        p = self._nominal
        self._drawn = None
        if p.randomise is not None and p.randomise.physical:
            self._drawn = p.randomise.draw(p, seed)
            p = self.params = p.model_copy(update=self._drawn)  # this run's plant
        self.time = 0.0
        self.space = space = pw.new_space(gravity=-p.gravity, iterations=p.iterations)
        half = p.track_length / 2
        self.cart = pw.dynamic_body(space, p.cart_mass, math.inf, (p.cart_x0, 0.0))
        pole_mass, com, moment = pole_properties(p)
        self._com = com
        self.pole = pw.dynamic_body(
            space, pole_mass, moment, (p.cart_x0, 0.0), (0.0, com),
            angle=-math.radians(p.initial_angle_deg),
        )
        self.pole.angular_velocity = -math.radians(p.initial_rate_dps)
        self._groove = pw.add_constraint(
            space, pm.GrooveJoint(space.static_body, self.cart, (-half, 0.0), (half, 0.0), (0, 0))
        )
        self._pivot = pw.add_constraint(space, pm.PivotJoint(self.cart, self.pole, (0, 0), (0, 0)))
        self._force = 0.0
        self._held: dict[str, tuple[float, float]] = {}
        self._fresh = False
        self._fell = False
        self._max_angle = abs(p.initial_angle_deg)
        self._min_angle = abs(p.initial_angle_deg)
        self._max_force = 0.0
        self._travel = 0.0
        self._hit_end = False
        self._joint_error = 0.0

    def _bob_world(self) -> Any:
        return self.pole.local_to_world((0.0, self.params.rod_length))

    def step(self) -> None:
        p: CartPoleParams = self.params
        cart, pole = self.cart, self.pole
        fx = self._force
        if p.friction:
            fx -= p.friction * cart.velocity.x
        if fx:
            cart.apply_force_at_local_point((fx, 0.0))
        if p.pivot_friction:
            pole.torque -= p.pivot_friction * (pole.angular_velocity - cart.angular_velocity)
        for target, f in self._held.items():
            if target == "cart":
                cart.apply_force_at_local_point(f)
            else:
                pole.apply_force_at_world_point(f, self._bob_world())
        self.space.step(self.physics_dt)
        self.time += self.physics_dt
        self._fresh = False

    # ------------------------------------------------------------------ io
    def _refresh(self) -> np.ndarray:
        if not self._fresh:
            cart, pole = self.cart, self.pole
            cx, cvx = cart.position.x, cart.velocity.x
            ox, oy = pole.position
            vx, vy = pole.velocity  # of the centre of gravity
            a, w = pole.angle, pole.angular_velocity
            s, c = math.sin(a), math.cos(a)
            length = self.params.rod_length
            arm = length - self._com  # centre of gravity to bob centre
            st = self._state
            st[0], st[1] = cx, cvx
            st[2], st[3] = ox - length * s, vx - w * arm * c
            st[4], st[5] = oy + length * c, vy - w * arm * s
            st[6] = -math.atan2(s, c)
            st[7] = -w
            st[8] = self._force
            self._fresh = True
        return self._state

    def read(self, names: Sequence[str]) -> np.ndarray:
        return self._refresh()[self._rows(names)]

    def write(self, names: Sequence[str], values: np.ndarray) -> None:
        for name, v in zip(names, values, strict=True):
            if name != "cart.force":
                raise PlantError(f"{self.spec.key} has no actuator {name!r}")
            limit = self.params.max_force
            self._force = min(max(float(v), -limit), limit)
        self._state[8] = self._force

    def disturb(self, event: Disturbance) -> None:
        if event.target not in _TARGETS:
            raise PlantError(f"{self.spec.key}: unknown disturbance target {event.target!r}")
        value = np.zeros(2)
        given = np.atleast_1d(np.asarray(event.value, dtype=float))
        value[: min(2, given.size)] = given[:2]
        vec = (float(value[0]), float(value[1]))
        body = self.cart if event.target == "cart" else self.pole
        if event.kind == "force":
            if vec == (0.0, 0.0):
                self._held.pop(event.target, None)
            else:
                self._held[event.target] = vec
        elif event.kind == "impulse":
            if event.target == "cart":
                body.apply_impulse_at_local_point(vec)
            else:
                body.apply_impulse_at_world_point(vec, self._bob_world())
        elif event.kind == "velocity":
            self._add_velocity(event.target, vec)
        else:
            raise PlantError(f"{self.spec.key} does not support disturbance {event.kind!r}")
        self._fresh = False

    def _add_velocity(self, target: str, dv: tuple[float, float]) -> None:
        if target == "cart":
            # the cart is constrained to x: only that component applies
            self.cart.velocity = (self.cart.velocity.x + dv[0], self.cart.velocity.y)
            return
        # the bob can only move tangentially about the pivot: change the pole's rate (and
        # its centre's velocity with it, so the pivot keeps its velocity) such that the
        # bob's velocity changes by the tangential part of dv
        a = self.pole.angle
        c, s = math.cos(a), math.sin(a)
        along = -dv[0] * c - dv[1] * s  # along d(bob)/d(angle) / L = (-cos a, -sin a)
        dw = along / self.params.rod_length
        vx, vy = self.pole.velocity
        self.pole.velocity = (vx - dw * self._com * c, vy - dw * self._com * s)
        self.pole.angular_velocity += dw

    # ------------------------------------------------------------------ bookkeeping
    def after_tick(self) -> None:
        st = self._refresh()
        cx, cvx, _, bvx, _, bvy, angle_rad, rate, _ = st.tolist()
        if not math.isfinite(cx + cvx + bvx + bvy + angle_rad + rate):
            check_finite(st, "cart-pole state")
        p: CartPoleParams = self.params
        if max(abs(cvx), abs(bvx), abs(bvy)) > p.max_speed:
            raise PlantDiverged(f"speed beyond {p.max_speed:g} m/s")
        angle = abs(math.degrees(angle_rad))
        if angle > 90.0:
            self._fell = True
        if angle > self._max_angle:
            self._max_angle = angle
        if angle < self._min_angle:
            self._min_angle = angle
        force = abs(self._force)
        if force > self._max_force:
            self._max_force = force
        travel = abs(cx - p.cart_x0)
        if travel > self._travel:
            self._travel = travel
        if abs(cx) >= p.track_length / 2 - 1e-6:
            self._hit_end = True
        (ox, oy), (px, py) = self.pole.position, self.cart.position
        error = math.hypot(ox - px, oy - py)
        if error > self._joint_error:
            self._joint_error = error

    def metrics(self) -> dict[str, Any]:
        return {
            "fell": self._fell,
            "max_angle_deg": self._max_angle,
            "min_angle_deg": self._min_angle,
            "max_force": self._max_force,
            "cart_travel": self._travel,
            "final_angle_deg": math.degrees(float(self._refresh()[6])),
            "hit_track_end": self._hit_end,
            "max_joint_error": self._joint_error,
            **({"randomised": self._drawn or {}} if self._nominal.randomise else {}),
        }

    def render(self, size: tuple[int, int] | None = None,
               markers: Mapping[str, float] | None = None) -> np.ndarray:
        """Track, cart, rod and bob; the bob's (or the cart's) target as a red flag."""
        hw = (240, 480) if size is None else (size[1], size[0])
        return _render(self._refresh(), self.params, hw, markers or {})

    def close(self) -> None:
        self.space = None


class _Canvas:
    """A white raster of ``size`` centred on the cart at ``cx``: metres to pixels, and
    shapes painted in."""

    def __init__(self, size: tuple[int, int], p: CartPoleParams, cx: float) -> None:
        self.h, self.w = size
        self.img = np.full((self.h, self.w, 3), 255, dtype=np.uint8)
        self.scale = min(self.h / (2.6 * p.rod_length), self.w / (5.2 * p.rod_length))
        self.ground = int(self.h * 0.75)
        self.cx = cx

    def px(self, x: float, y: float) -> tuple[float, float]:
        return self.w / 2 + (x - self.cx) * self.scale, self.ground - y * self.scale

    def paint(self, x0: float, x1: float, y0: float, y1: float, color: tuple[int, int, int],
              inside: Callable[[np.ndarray, np.ndarray], np.ndarray]) -> None:
        """Colour the pixels of the box [x0, x1] x [y0, y1] where ``inside(xx, yy)``
        holds (pixel grids of that box only: a frame costs its shapes, not its size)."""
        c0, c1 = max(0, math.floor(x0)), min(self.w, math.ceil(x1) + 1)
        r0, r1 = max(0, math.floor(y0)), min(self.h, math.ceil(y1) + 1)
        if c0 >= c1 or r0 >= r1:
            return
        yy, xx = np.mgrid[r0:r1, c0:c1]
        self.img[r0:r1, c0:c1][inside(xx, yy)] = color


def _render(state: np.ndarray, p: CartPoleParams, size: tuple[int, int] = (240, 480),
            markers: Mapping[str, float] | None = None) -> np.ndarray:
    """A plain raster of track, cart, rod and bob, centred on the cart; ``markers``'
    ``bob.x`` / ``cart.x`` (the targets) as red / orange flags on the track."""
    canvas = _Canvas(size, p, float(state[0]))
    _draw_track(canvas)
    marks = markers or {}
    for signal, color in (("cart.x", (230, 140, 20)), ("bob.x", (220, 30, 30))):
        if signal in marks:
            _draw_flag(canvas, float(marks[signal]), 1.15 * p.rod_length, color)
    _draw_cart_and_pole(canvas, state, p)
    return canvas.img


def _draw_track(canvas: _Canvas) -> None:
    """The track, with a tick every metre (which shows the cart's motion)."""
    img, w, ground, scale, cx = canvas.img, canvas.w, canvas.ground, canvas.scale, canvas.cx
    img[ground, :] = (120, 120, 120)
    for mark in range(math.floor(cx - w / (2 * scale)), math.ceil(cx + w / (2 * scale)) + 1):
        col = round(canvas.px(float(mark), 0.0)[0])
        if 0 <= col < w:
            img[ground : ground + 6, col] = (120, 120, 120)


def _draw_flag(canvas: _Canvas, x: float, height: float, color: tuple[int, int, int]) -> None:
    """A target at track position ``x``: a dashed pole from the track up to ``height``
    and a pennant at its top."""
    ground = canvas.ground
    mx, top = canvas.px(x, height)
    fw, fh = 0.18 * canvas.scale, 0.05 * canvas.scale

    def pole(xx: np.ndarray, yy: np.ndarray) -> np.ndarray:  # dashed, from the track up
        return (np.abs(xx - mx) < 1.2) & (yy > top) & (yy < ground) & ((yy // 6) % 2 == 0)

    def pennant(xx: np.ndarray, yy: np.ndarray) -> np.ndarray:
        return (xx >= mx) & (xx - mx < fw) & (np.abs(yy - top - fh)
                                              < fh * (1 - (xx - mx) / fw))

    canvas.paint(mx - 2, mx + 2, top, ground, color, pole)
    canvas.paint(mx, mx + fw, top, top + 2 * fh, color, pennant)


def _draw_cart_and_pole(canvas: _Canvas, state: np.ndarray, p: CartPoleParams) -> None:
    """The cart on the track, the rod from it to the bob, and the bob."""
    ux, uy = canvas.px(canvas.cx, 0.0)
    cw, ch = 0.25 * canvas.scale, 0.08 * canvas.scale
    canvas.paint(ux - cw, ux + cw, uy - ch, uy + ch, (60, 90, 160),
                 lambda xx, yy: (np.abs(xx - ux) < cw) & (np.abs(yy - uy) < ch))
    bx, by = canvas.px(float(state[2]), float(state[4]))
    norm = max((bx - ux) ** 2 + (by - uy) ** 2, 1e-9)

    def rod(xx: np.ndarray, yy: np.ndarray) -> np.ndarray:
        t = np.clip(((xx - ux) * (bx - ux) + (yy - uy) * (by - uy)) / norm, 0, 1)
        return np.hypot(xx - (ux + t * (bx - ux)), yy - (uy + t * (by - uy))) < 2.0

    canvas.paint(min(ux, bx) - 3, max(ux, bx) + 3, min(uy, by) - 3, max(uy, by) + 3,
                 (40, 40, 40), rod)
    radius = max(3.0, p.bob_radius * canvas.scale)
    canvas.paint(bx - radius - 1, bx + radius + 1, by - radius - 1, by + radius + 1,
                 (200, 50, 50), lambda xx, yy: np.hypot(xx - bx, yy - by) < radius)


CARTPOLE = PlantSpec(
    backend="pymunk",
    model="cartpole",
    summary="cart on a frictionless track with a rigid pole and bob (inverted pendulum)",
    params=CartPoleParams,
    describe=_interface,
    factory="hpct.backends.pymunk_cartpole:CartPole",
    default_physics_dt=0.001,
)
# a plant built directly (not through the registry) is built for this spec
CartPole.default_spec = CARTPOLE
