"""The legged robot's physics drawn per run, and its imperfect sensors and motors
(``plant.params.randomise``; the drawing and the sensing and actuation channel are
:mod:`hpct.backends.imperfect`'s).

Physical factors, each drawn once per run from its own stream:

* ``friction [lo, hi]``: the feet's friction coefficient on the ground (the feet's
  lateral friction is the draw and the ground's 1, so Bullet's product is the draw);
* ``payload [lo, hi]``: kg added to the base (its inertia scaled with its mass);
* ``com_offset H``: the base's centre of mass moved by uniform(-H, H) m on each axis,
  modelled as the moment of the base's weight about the moved point (a pair of forces
  applied every physics step; the inertia is not moved);
* ``link_mass_scale [lo, hi]``: every link's mass and inertia (the base's too) times its
  own draw;
* ``motor_strength [lo, hi]``: each joint's applied torque times its own draw (after the
  torque limit: a weak motor also reaches less);
* ``joint_offset H``: each joint encoder's zero off by uniform(-H, H) rad (a sensing
  error, drawn once: :class:`EncoderError`).

Joint angles are what the plant computes the body pose and the feet from, so their
errors (the offsets, and ``noise.joint_position`` drawn every tick) reach the hierarchy
through those too: it sees the joint angles plus the error, and the kinematic signals
(``body.pitch``, ``roll``, ``yaw``, ``surge``, ``sway``, the feet, and ``body.height`` when
sensed from the feet) computed at those angles (:class:`EncoderError`). Not odometry
(``body.ground_*``, which also takes the rates) nor a ``jacobian`` linkage's matrix: those
use the true angles.

Pushes are disturbances: ``disturbances: [{kind: velocity, target: body, random: {every:
15, magnitude: 1.0, axes: [0, 1], start: 15}}]``. The drawn values are in the run's
metrics under ``plant.randomised``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from pydantic import Field, field_validator

from hpct.backends.imperfect import Channel, RandomiseParams, Range, draw, parse_range, stream

KINDS = ("joint_position", "joint_velocity", "body_rate", "orientation", "height",
         "position", "velocity", "contact")
_BY_SUFFIX = {".angle": "joint_position", ".rate": "joint_velocity",
              ".load": "contact", ".load_excess": "contact",
              ".foot.x": "position", ".foot.y": "position", ".foot.z": "position"}
_BODY = {"body.height": "height", "body.z": "height",
         **dict.fromkeys(("body.pitch", "body.roll", "body.yaw", "body.tilt",
                          "body.heading"), "orientation"),
         **dict.fromkeys(("body.surge", "body.sway", "body.x", "body.y"), "position"),
         **dict.fromkeys(("body.vx", "body.vy", "body.vz", "body.ground_vx",
                          "body.ground_vy"), "velocity"),
         "body.ground_yaw_rate": "body_rate", "body.gyro_yaw_rate": "body_rate",
         "body.gyro_heading": "orientation"}


class LeggedRandomise(RandomiseParams):
    """``plant.params.randomise`` of the legged plant."""

    KINDS: ClassVar[tuple[str, ...]] = KINDS

    friction: Range | None = Field(None, description="feet-ground friction coefficient "
                                   "[lo, hi]")
    payload: Range | None = Field(None, description="kg added to the base [lo, hi]")
    com_offset: float | None = Field(None, ge=0, description="the base's centre of mass "
                                     "moved by up to this on each axis, m")
    link_mass_scale: Range | None = Field(None, description="each link's mass times "
                                          "[lo, hi]")
    motor_strength: Range | None = Field(None, description="each joint's torque times "
                                         "[lo, hi]")
    joint_offset: float | None = Field(None, ge=0, description="each joint angle's sensed "
                                       "zero off by up to this, rad")

    @field_validator("friction", mode="before")
    @classmethod
    def _friction(cls, v: Any) -> Any:
        return None if v is None else parse_range(v, low=0.0, what="friction is never "
                                                  "negative")

    @field_validator("payload", mode="before")
    @classmethod
    def _payload(cls, v: Any) -> Any:
        return None if v is None else parse_range(v)

    @field_validator("link_mass_scale", "motor_strength", mode="before")
    @classmethod
    def _scale(cls, v: Any) -> Any:
        return None if v is None else parse_range(v, low=0.0, low_open=True,
                                                  what="a scale is above 0")

    @classmethod
    def kind_of(cls, signal: str) -> str | None:
        if signal in _BODY:
            return _BODY[signal]
        for suffix, kind in _BY_SUFFIX.items():
            if signal.endswith(suffix):
                return kind
        return None

    @property
    def physical(self) -> bool:
        """Whether any physical factor is drawn (then the world is built afresh)."""
        return any(v is not None for v in (self.friction, self.payload, self.com_offset,
                                           self.link_mass_scale, self.motor_strength))

    def _imperfect_extra(self) -> bool:
        return bool(self.joint_offset)

    def noise_std(self, signals: Sequence[str]) -> np.ndarray:
        """The per-kind noise but on the joint angles (:class:`EncoderError` adds it)."""
        std = super().noise_std(signals)
        std[[self.kind_of(s) == "joint_position" for s in signals]] = 0.0
        return std

    def channel(self, signals: Sequence[str], n_actuators: int, seed: int,
                plant: Any = None) -> Channel:
        ch = super().channel(signals, n_actuators, seed, plant)
        q_std = self.noise_scale * self.noise.get("joint_position", 0.0)
        if plant is not None and (q_std > 0 or self.joint_offset):
            joints = list(plant.body.joints)
            offset = np.zeros(len(joints)) if not self.joint_offset else draw(
                seed, "joint_offset", (-self.joint_offset, self.joint_offset), len(joints))
            ch.computed = EncoderError(plant, list(signals), joints, offset, q_std,
                                       stream(seed, "joint_position"))
        return ch

    def draw(self, seed: int, links: int, joints: int) -> Draw:
        """This run's physical factors (``links``: the robot's links, the base not
        counted)."""
        com = None if self.com_offset is None else draw(
            seed, "com_offset", (-self.com_offset, self.com_offset), 3)
        return Draw(
            friction=None if self.friction is None else draw(seed, "friction", self.friction),
            payload=None if self.payload is None else draw(seed, "payload", self.payload),
            com_offset=com,
            link_mass_scale=None if self.link_mass_scale is None else draw(
                seed, "link_mass_scale", self.link_mass_scale, links + 1),
            motor_strength=None if self.motor_strength is None else draw(
                seed, "motor_strength", self.motor_strength, joints))


@dataclass(frozen=True)
class Draw:
    """One run's physical factors (None: not drawn)."""

    friction: float | None
    payload: float | None
    com_offset: np.ndarray | None
    link_mass_scale: np.ndarray | None  # the base's first, then link by link
    motor_strength: np.ndarray | None

    def apply(self, c: Any, robot: int, feet: list[int], ground: list[int]) -> float:
        """Friction and masses into the built world; the base's mass after them, kg."""
        if self.friction is not None:
            for link in feet:
                c.changeDynamics(robot, link, lateralFriction=self.friction)
            for b in ground:
                c.changeDynamics(b, -1, lateralFriction=1.0)
        if self.link_mass_scale is not None:
            for link, s in enumerate(self.link_mass_scale.tolist(), start=-1):
                _scale_mass(c, robot, link, s)
        base = float(c.getDynamicsInfo(robot, -1)[0])
        if self.payload is not None:
            if base + self.payload <= 0:
                from hpct.backends.base import PlantError

                raise PlantError(f"{self.payload:g} kg leaves the base no mass (it has "
                                 f"{base:.3g} kg)", loc=(
                                     "plant", "params", "randomise", "payload"))
            _scale_mass(c, robot, -1, (base + self.payload) / base)
            base += self.payload
        return base

    def metrics(self) -> dict[str, Any]:
        """The drawn values (lists per link or joint)."""
        out: dict[str, Any] = {}
        for name, v in vars(self).items():
            if v is not None:
                out[name] = v.tolist() if isinstance(v, np.ndarray) else v
        return out


def _scale_mass(c: Any, robot: int, link: int, s: float) -> None:
    mass, _, inertia, *_ = c.getDynamicsInfo(robot, link)
    c.changeDynamics(robot, link, mass=mass * s, localInertiaDiagonal=[x * s for x in inertia])


def check_payload(randomise: LeggedRandomise, mass: float, what: str) -> str | None:
    """The message when the lightest payload leaves ``what`` (the base, or a URDF robot
    whose base's mass is known only once loaded: the whole robot) of ``mass`` kg no mass
    (None: it does not)."""
    if randomise.payload is None:
        return None
    lo = randomise.payload[0]
    scale = 1.0 if randomise.link_mass_scale is None else randomise.link_mass_scale[0]
    if mass * scale + lo <= 0:
        return (f"payload: {lo:g} kg leaves the {what} ({mass * scale:g} kg at the "
                "lightest) no mass")
    return None


class Randomised:
    """The legged plant's drawn physics, set into its world and applied every step (a
    part of :class:`hpct.backends.legged.plant.LeggedPlant`, which sets the attributes
    used)."""

    robot: int
    body: Any
    terrain: Any
    n_joints: int
    _cid: int
    _randomise: LeggedRandomise | None
    _drawn: Draw | None
    _strength: np.ndarray | None
    _com: tuple[float, tuple[float, ...]] | None
    _reports: bool
    _base: Callable[..., Any]
    _matrix: Callable[..., Any]
    _force: Callable[..., Any]
    _world_frame: int

    def _init_randomised(self, rnd: LeggedRandomise | None) -> None:
        self._randomise = rnd if rnd is not None and rnd.physical else None
        self._drawn = self._strength = self._com = None
        self._reports = rnd is not None  # plant.randomised: the draws ({}: none)

    def metrics(self) -> dict[str, Any]:
        """The plant's metrics, and the drawn values under ``randomised``."""
        out: dict[str, Any] = super().metrics()  # type: ignore[misc]
        if self._reports:
            out["randomised"] = {} if self._drawn is None else self._drawn.metrics()
        return out

    def _draw_physics(self, c: Any, seed: int) -> None:
        """This run's friction, masses, motors, encoders and centre of mass
        (``randomise``, :mod:`hpct.backends.legged.randomise`), into the built world."""
        if self._randomise is None:
            return
        r = self.robot
        links = c.getNumJoints(r)
        d = self._drawn = self._randomise.draw(seed, links, self.n_joints)
        feet = [link for link in range(links) if self.body.foot_leg(link) is not None]
        base = d.apply(c, r, feet, self.terrain.bodies)
        self._strength = d.motor_strength
        if d.com_offset is not None:
            self._com = (base * 9.81, tuple(d.com_offset.tolist()))

    def _com_moment(self) -> None:
        """The base's weight acting at its drawn centre of mass: its weight there and
        the opposite force at Bullet's centre (the moment alone; the weight itself Bullet
        applies)."""
        cid, (weight, d) = self._cid, self._com  # type: ignore[misc]
        pos, orn = self._base(self.robot, physicsClientId=cid)
        m = self._matrix(orn)
        at = tuple(pos[i] + m[3 * i] * d[0] + m[3 * i + 1] * d[1] + m[3 * i + 2] * d[2]
                   for i in range(3))
        self._force(self.robot, -1, (0.0, 0.0, -weight), at, self._world_frame,
                    physicsClientId=cid)
        self._force(self.robot, -1, (0.0, 0.0, weight), pos, self._world_frame,
                    physicsClientId=cid)


class EncoderError:
    """The joint encoders' errors as the hierarchy sees them (see the module docstring):
    the drawn zero offsets plus Gaussian noise drawn every tick, added to the joint angles
    it reads, and the kinematic signals it reads recomputed at the erring angles
    (:meth:`~hpct.backends.legged.plant.LeggedPlant.kinematics_at`)."""

    def __init__(self, plant: Any, signals: list[str], joints: list[str],
                 offset: np.ndarray, std: float, rng: np.random.Generator) -> None:
        self._plant, self._offset, self._std, self._rng = plant, offset, std, rng
        at = {f"{j}.angle": i for i, j in enumerate(joints)}
        self._angle_rows = np.array([k for k, s in enumerate(signals) if s in at], dtype=int)
        self._angle_joint = np.array([at[s] for s in signals if s in at], dtype=int)
        kinematic = set(_KINEMATIC) | ({"body.height"} if plant.params.sensing.height
                                       == "feet" else set())
        self._kin_names = tuple(s for s in signals if s in kinematic or _is_foot(s))
        self._kin_rows = np.array([signals.index(s) for s in self._kin_names], dtype=int)

    def apply(self, signals: np.ndarray) -> np.ndarray:
        dq = self._offset if self._std == 0 else \
            self._offset + self._std * self._rng.standard_normal(self._offset.size)
        x = signals.copy()
        x[self._angle_rows] += dq[self._angle_joint]
        if self._kin_names:
            x[self._kin_rows] = self._plant.kinematics_at(self._kin_names, dq)
        return x

    def drawn(self) -> dict[str, Any]:
        return {"joint_offset": self._offset.tolist()} if self._offset.any() else {}


_KINEMATIC = ("body.pitch", "body.roll", "body.yaw", "body.surge", "body.sway")


def _is_foot(signal: str) -> bool:
    return signal.startswith("leg") and signal.rsplit(".", 2)[-2:-1] == ["foot"]
