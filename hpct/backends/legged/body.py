"""The robot the legged plant carries (``plant.params.body``): the built-in procedural
robot, or a robot from a URDF file (:mod:`hpct.backends.legged.body_urdf`), behind one
interface.

A body's parameters (:class:`BodyParams`) say what it is and give, without an engine, its
joints (``leg<i>.<role>``, leg by leg), their torque limits, its mass and its kinematic
model (:meth:`BodyParams.stance`: the pose fit over its feet, the standing joint angles,
the joints per leg). Built for a run (:meth:`BodyParams.build`), a :class:`Body` loads the
robot into a world, tells which Bullet link is which foot, and drops a removed leg.

Which body a mapping is (:mod:`hpct.backends.legged.params` decides): ``urdf`` given (or
the plant ``pybullet:urdf``): a URDF robot; otherwise the built-in one, whose dimensions
are the mapping's keys.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from hpct.backends.base import PlantError
from hpct.backends.legged.pose import Kinematics
from hpct.backends.legged.procedural import (
    JOINTS,
    LegGeometry,
    drop_leg_copy,
    feet,
    load_robot,
    stance_for_height,
)


class BodyParams(BaseModel):
    """What every body has: the feet's friction and each joint's damping and motor."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    kind: ClassVar[str] = ""  # builtin | urdf
    removable_legs: ClassVar[bool] = False  # supports the remove_leg disturbance

    foot_friction: float = Field(1.0, ge=0, description="lateral friction of the feet")
    joint_damping: float = Field(0.02, ge=0, description="passive joint damping, N m s/rad")
    armature: float = Field(
        0.02, ge=0, description="reflected rotor inertia of each joint's motor, kg m^2 "
        "(added to the inertia of the link it turns, on every axis)",
    )

    def n_legs(self) -> int:
        """The number of legs."""
        raise NotImplementedError

    def joints(self) -> tuple[str, ...]:
        """``leg<i>.<role>`` of every driven joint, leg by leg."""
        raise NotImplementedError

    def torque_limits(self) -> np.ndarray:
        """Each joint's torque limit, N m, in joint order."""
        raise NotImplementedError

    def total_mass(self) -> float:
        """The whole robot's mass, kg."""
        raise NotImplementedError

    def joint_limits(self) -> np.ndarray:
        """Each joint's (lower, upper) position limit, rad, in joint order ((n, 2); an
        infinite bound where the joint has none)."""
        raise NotImplementedError

    def stance(self) -> tuple[Kinematics, list[float], int]:
        """The robot's own kinematic model (fitted over the nominal footprint), the
        standing joint angles and the joints per leg."""
        raise NotImplementedError

    def build(self) -> Body:
        """The body for one plant."""
        raise NotImplementedError


class Body:
    """A body built for one plant: loads the robot into a world (``load``), tells which
    Bullet link is which leg's foot (``foot_leg``)."""

    restorable: ClassVar[bool] = False  # a world restored after a run is bit for bit fresh

    def __init__(self, params: BodyParams) -> None:
        self.params = params
        self.joints = params.joints()
        self.jpl = len(self.joints) // params.n_legs()  # joints per leg
        self.torque_limits = params.torque_limits()
        self.jids = list(range(len(self.joints)))  # Bullet joint index of each joint
        # half extents of the base box (None: unknown), for the fall check
        self.half: tuple[float, float, float] | None = None
        # the body frame's rotation matrix from the base's quaternion, when the base
        # frame is not the body frame (None: Bullet's own is)
        self.matrix: Callable[[Any], tuple[Any, ...]] | None = None

    def load(self, c: Any, pybullet: Any, ground: Any, start_yaw: float,
             kin: Kinematics) -> int:
        """Load the robot standing on ``ground`` at its start pose, motors off; its id."""
        raise NotImplementedError

    def foot_leg(self, link: int) -> int | None:
        """The leg whose foot is Bullet link ``link`` (None: not a foot)."""
        raise NotImplementedError

    def drop_leg(self, c: Any, robot: int, leg: int) -> int:
        """A loose copy of a removed leg falling to the ground; its id."""
        raise PlantError("this body's legs cannot be removed")


def spawn_height(ground: Any, f: np.ndarray, start_yaw: float, radius: float) -> float:
    """The base height putting the lowest of the feet ``f`` (body frame, at the start pose)
    on the ground below them, plus a hair of clearance."""
    cy, sy = math.cos(start_yaw), math.sin(start_yaw)
    world_xy = np.stack([cy * f[:, 0] - sy * f[:, 1], sy * f[:, 0] + cy * f[:, 1]], 1)
    return float(ground.max_height_near(world_xy) - float(f[:, 2].min()) + radius + 0.002)


# ------------------------------------------------------------------ the built-in robot


class BuiltinBody(BodyParams):
    """The built-in robot: a box body on N three-joint legs (yaw, pitch, knee)."""

    kind: ClassVar[str] = "builtin"
    removable_legs: ClassVar[bool] = True

    legs: int = Field(4, ge=4, le=12, description="number of legs (even, 4 to 12)")
    length: float = Field(0.5, gt=0, description="body length along x, m")
    width: float = Field(0.3, gt=0, description="body width along y, m")
    thickness: float = Field(0.08, gt=0, description="body thickness, m")
    mass: float = Field(8.0, gt=0, description="body mass, kg")
    hip_mass: float = Field(0.1, gt=0, description="mass of each shoulder (yaw) link, kg")
    thigh_length: float = Field(0.16, gt=0, description="hip to knee, m")
    thigh_mass: float = Field(0.5, gt=0, description="kg")
    shin_length: float = Field(0.26, gt=0, description="knee to foot centre, m")
    shin_mass: float = Field(0.3, gt=0, description="kg")
    foot_radius: float = Field(0.02, gt=0, description="radius of the spherical foot, m")
    leg_span: float = Field(
        1.0, gt=0, le=1.0, description="fraction of the body length the hips spread over"
    )
    yaw_limits: tuple[float, float] = Field((-0.8, 0.8), description="shoulder yaw range, rad")
    pitch_limits: tuple[float, float] = Field(
        (-1.3, 1.3), description="shoulder pitch range, rad (positive lifts the foot)"
    )
    knee_limits: tuple[float, float] = Field(
        (-2.8, -0.3), description="knee range, rad (-pi/2 is a vertical shin)"
    )
    yaw_torque: float = Field(20.0, gt=0, description="shoulder yaw torque limit, N m")
    pitch_torque: float = Field(40.0, gt=0, description="shoulder pitch torque limit, N m")
    knee_torque: float = Field(30.0, gt=0, description="knee torque limit, N m")
    start_height: float = Field(
        0.18, gt=0, description="initial crouch: body height with vertical shins, m"
    )
    footprint_height: float = Field(
        0.30, gt=0, description="body height of the vertical-shin stance whose footprint "
        "is the nominal one body.yaw is fitted against, m",
    )
    kinematic_errors: tuple[tuple[float, float], ...] = Field(
        (), max_length=12, description="errors of the robot's own kinematic model: per leg, "
        "(thigh, shin) as fractions, the model assuming (1 + e) x the real length; every "
        "perception, jacobian and odometry computed from the joint angles uses the model "
        "(body.height from the range sensor does not). Empty: the model is exact",
    )

    @field_validator("legs")
    @classmethod
    def _even(cls, v: int) -> int:
        if v % 2:
            raise ValueError(f"legs must be even (pairs), got {v}")
        return v

    @model_validator(mode="after")
    def _ranges(self) -> BuiltinBody:
        if self.kinematic_errors and len(self.kinematic_errors) != self.legs:
            raise ValueError(f"kinematic_errors needs one (thigh, shin) pair per leg "
                             f"({self.legs}), got {len(self.kinematic_errors)}")
        if any(e <= -1.0 for pair in self.kinematic_errors for e in pair):
            raise ValueError("kinematic_errors must be above -1 (a length stays positive)")
        for name in ("yaw_limits", "pitch_limits", "knee_limits"):
            lo, hi = getattr(self, name)
            if lo >= hi:
                raise ValueError(f"{name} needs low < high, got {[lo, hi]}")
        return self

    @functools.cached_property
    def geometry(self) -> LegGeometry:
        return LegGeometry(
            legs=self.legs,
            body_size=(self.length, self.width, self.thickness),
            body_mass=self.mass,
            hip_mass=self.hip_mass,
            thigh_length=self.thigh_length,
            thigh_mass=self.thigh_mass,
            shin_length=self.shin_length,
            shin_mass=self.shin_mass,
            foot_radius=self.foot_radius,
            leg_span=self.leg_span,
            limits=(self.yaw_limits, self.pitch_limits, self.knee_limits),
            torque_limits=(self.yaw_torque, self.pitch_torque, self.knee_torque),
            joint_damping=self.joint_damping,
            armature=self.armature,
        )

    def n_legs(self) -> int:
        return self.legs

    def joints(self) -> tuple[str, ...]:
        return joint_names(self.legs)

    def torque_limits(self) -> np.ndarray:
        return np.tile(np.array(self.geometry.torque_limits), self.legs)

    def total_mass(self) -> float:
        return self.geometry.total_mass()

    def joint_limits(self) -> np.ndarray:
        return np.tile(np.array(self.geometry.limits, dtype=float), (self.legs, 1))

    def stance(self) -> tuple[Kinematics, list[float], int]:
        """The vertical-shin stance at ``footprint_height`` is the nominal footprint."""
        g = self.geometry
        pitch0, knee0 = stance_for_height(g, self.footprint_height)
        angles = np.tile([0.0, pitch0, knee0], (self.legs, 1))
        kin = Kinematics(g, feet(g, angles)[:, :2].copy(), self.kinematic_errors)
        return kin, angles.ravel().tolist(), 3

    def build(self) -> Body:
        return BuiltinRobot(self)


def joint_names(legs: int) -> tuple[str, ...]:
    return tuple(f"leg{i}.{j}" for i in range(legs) for j in JOINTS)


class BuiltinRobot(Body):
    """The built-in robot, its URDF written from its dimensions."""

    restorable: ClassVar[bool] = True

    def __init__(self, params: BuiltinBody) -> None:
        super().__init__(params)
        self.geom = params.geometry
        self.half = (0.5 * params.length, 0.5 * params.width, 0.5 * params.thickness)

    def load(self, c: Any, pybullet: Any, ground: Any, start_yaw: float,
             kin: Kinematics) -> int:
        p = self.params
        assert isinstance(p, BuiltinBody)
        pitch0, knee0 = stance_for_height(self.geom, p.start_height)
        start = np.tile([0.0, pitch0, knee0], (p.legs, 1))
        z0 = spawn_height(ground, feet(self.geom, start), start_yaw, p.foot_radius)
        r = load_robot(c, self.geom, (0.0, 0.0, z0), start_yaw)
        if c.getNumJoints(r) != len(self.joints):
            raise PlantError("robot URDF has an unexpected number of joints")
        for j in range(len(self.joints)):
            c.resetJointState(r, j, float(start.ravel()[j]), 0.0)
            c.setJointMotorControl2(r, j, pybullet.VELOCITY_CONTROL, force=0.0)
        for leg in range(p.legs):
            c.changeDynamics(r, 3 * leg + 2, lateralFriction=p.foot_friction)
        return r

    def foot_leg(self, link: int) -> int | None:
        return link // 3 if link % 3 == 2 else None

    def drop_leg(self, c: Any, robot: int, leg: int) -> int:
        return drop_leg_copy(c, robot, leg, self.geom)
