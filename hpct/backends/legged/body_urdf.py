"""A legged robot from a URDF file (``plant.params.body: {urdf: ...}``).

``urdf`` is a path (relative to the config file's folder, or absolute) or the name of a
model that comes with pybullet (:data:`hpct.backends.legged.urdf_model.SHIPPED`: ``a1``,
``laikago``, ``aliengo``, ``mini_cheetah``, each with a preset: base orientation,
standing and rest pose, torque limit where the URDF gives none). The legs and feet are
found in the XML (:mod:`hpct.backends.legged.urdf_model`), so ``hpct validate`` knows the
interface without loading Bullet.

Joints ``leg<i>.<role>`` (roles by position from the body, ``abduct``, ``hip``, ``knee``
for three-joint legs; ``roles`` and ``joint_roles`` rename them) with ``.angle`` and
``.rate``; actuators ``leg<i>.<role>.torque`` (N m, clipped to the URDF's effort limit or
``torque_limit``; Bullet enforces the URDF's position limits). The motors' velocity
control is switched off: the joints are driven by torque alone.

Perceptions are those of the built-in robot (:mod:`hpct.backends.legged.plant`):
``body.height`` sensed above the ground below the base; ``body.pitch/roll/yaw/surge/sway``
from forward kinematics of the joint angles (the chains read from the URDF) relative to
the feet, ``leg<i>.foot.x|y|z`` with analytic jacobians. The nominal footprint (body.yaw's
reference) is the feet at the ``stand`` pose. The robot starts at rest (``rest`` pose)
with its feet on the ground.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from pydantic import Field, ValidationInfo, field_validator, model_validator

from hpct.backends.base import PlantError
from hpct.backends.legged.body import Body, BodyParams, spawn_height
from hpct.backends.legged.pose import ChainKinematics, Kinematics
from hpct.backends.legged.urdf_model import Robot, UrdfError, load, resolve, rpy_matrix
from hpct.backends.legged.world import stdout_to_stderr


@dataclass(frozen=True)
class Preset:
    """Defaults for a shipped model (angles per role: abduct, hip, knee)."""

    stand: tuple[float, ...]
    rest: tuple[float, ...]
    base_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    torque_limit: float | None = None


PRESETS = {
    "a1": Preset(stand=(0.0, 0.9, -1.8), rest=(0.0, 1.25, -2.6)),
    "aliengo": Preset(stand=(0.0, 0.8, -1.6), rest=(0.0, 1.2, -2.6)),
    "mini_cheetah": Preset(stand=(0.0, -0.8, 1.6), rest=(0.0, -1.2, 2.5), torque_limit=18.0),
    "laikago": Preset(stand=(0.0, 0.6, -1.2), rest=(0.0, 1.0, -2.0),
                      base_rpy=(math.pi / 2, 0.0, math.pi / 2)),
}

def default_roles(n: int) -> tuple[str, ...]:
    return {3: ("abduct", "hip", "knee"), 2: ("hip", "knee")}.get(
        n, tuple(f"j{k}" for k in range(n)))


class UrdfBody(BodyParams):
    """A robot from a URDF file: its links, joints, limits and mass read from the XML."""

    kind: ClassVar[str] = "urdf"

    feet: tuple[str, ...] | None = Field(
        None, description="foot links in leg order (default: the last link of each leg "
        "chain, legs front to back, left before right)",
    )
    urdf: str = Field("a1", validate_default=True, description="URDF file (relative to "
                      "the config's folder) or a model shipped with pybullet: a1, laikago, "
                      "aliengo, mini_cheetah")
    base_rpy: tuple[float, float, float] | None = Field(
        None, description="roll, pitch, yaw turning the URDF's base frame into the body "
        "frame (x forward, y left, z up), rad (default: the preset's, else 0 0 0)",
    )
    roles: tuple[str, ...] | None = Field(
        None, description="names of each leg's joints from the body out (default abduct, "
        "hip, knee for three joints; hip, knee for two)",
    )
    joint_roles: dict[str, str] = Field(
        default_factory=dict, description="URDF joint name -> role, overriding `roles` for "
        "that joint",
    )
    stand: tuple[float, ...] | None = Field(
        None, description="standing pose: each leg's joint angles by role, rad (default: "
        "the preset's, else zeros); its feet are the nominal footprint",
    )
    rest: tuple[float, ...] | None = Field(
        None, description="the pose the robot starts in, feet on the ground, rad (default: "
        "the preset's, else the standing pose)",
    )
    torque_limit: float | None = Field(
        None, gt=0, description="torque limit of every joint, N m (default: the URDF's "
        "effort, else the preset's)",
    )

    @field_validator("urdf")
    @classmethod
    def _urdf(cls, v: str, info: ValidationInfo) -> str:
        base = info.context.get("base_dir") if isinstance(info.context, dict) else None
        path = resolve(v, base)
        try:
            load(path, info.data.get("feet"))
        except UrdfError as exc:
            raise ValueError(str(exc)) from None
        return path

    @field_validator("joint_roles")
    @classmethod
    def _joint_roles(cls, v: dict[str, str], info: ValidationInfo) -> dict[str, str]:
        path = info.data.get("urdf")
        if path is None or not v:
            return v
        robot = load(path, info.data.get("feet"))
        movable = {j for leg in robot.legs for j in leg.joint_names}
        for name in v:
            if name not in movable:
                from hpct.backends.registry import did_you_mean

                raise ValueError(f"{robot.path} has no leg joint {name!r}"
                                 f"{did_you_mean(name, sorted(movable))}")
        return v

    @model_validator(mode="after")
    def _fit(self) -> UrdfBody:
        robot = self.robot()
        n = robot.legs[0].chain.n
        if self.roles is not None and len(self.roles) != n:
            raise ValueError(f"roles names {len(self.roles)} joints; the legs have {n}")
        for what in ("stand", "rest"):
            pose = getattr(self, what)
            if pose is not None and len(pose) != n:
                raise ValueError(f"{what} gives {len(pose)} angles; the legs have {n} joints")
        names = self.joints()
        if len(set(names)) != len(names):
            raise ValueError("two joints of one leg have the same role")
        if len(robot.legs) % 2 or not 4 <= len(robot.legs) <= 12:
            raise ValueError(f"{robot.path}: {len(robot.legs)} legs; pybullet:legged takes "
                             "an even number from 4 to 12")
        if self.torque_limit is None and self.preset().torque_limit is None:
            missing = [j.name for leg in robot.legs for j in leg.chain.movable
                       if not j.effort]
            if missing:
                raise ValueError(f"{robot.path}: joint {missing[0]!r} has no effort limit; "
                                 "give torque_limit")
        return self

    def preset(self) -> Preset:
        for name, preset in PRESETS.items():
            if self.urdf == resolve(name):
                return preset
        return Preset(stand=(), rest=())

    def robot(self) -> Robot:
        """The robot read from the file (once: :func:`load` keeps it)."""
        return load(self.urdf, self.feet, self.rotation())

    def rotation(self) -> tuple[float, float, float]:
        return self.base_rpy if self.base_rpy is not None else self.preset().base_rpy

    def pose(self, what: str) -> list[float]:
        """``stand`` or ``rest`` angles of one leg, by role."""
        n = self.robot().legs[0].chain.n
        given = getattr(self, what)
        if given is not None:
            return list(given)
        preset = getattr(self.preset(), what)
        if preset:
            return list(preset)
        return self.pose("stand") if what == "rest" else [0.0] * n

    def n_legs(self) -> int:
        return len(self.robot().legs)

    def joints(self) -> tuple[str, ...]:
        """``leg<i>.<role>`` of every movable joint, leg by leg."""
        out = []
        for i, leg in enumerate(self.robot().legs):
            roles = self.roles or default_roles(leg.chain.n)
            for k, joint in enumerate(leg.chain.movable):
                out.append(f"leg{i}.{self.joint_roles.get(joint.name, roles[k])}")
        return tuple(out)

    def torque_limits(self) -> np.ndarray:
        fallback = self.torque_limit or self.preset().torque_limit
        return np.array([self.torque_limit or j.effort or fallback or 0.0
                         for leg in self.robot().legs for j in leg.chain.movable])

    def total_mass(self) -> float:
        return self.robot().mass

    def joint_limits(self) -> np.ndarray:
        return np.array([[-math.inf if j.lower is None else j.lower,
                          math.inf if j.upper is None else j.upper]
                         for leg in self.robot().legs for j in leg.chain.movable])

    def stance(self) -> tuple[Kinematics, list[float], int]:
        """The kinematics with the stand pose's footprint, the standing joint angles and
        the joints per leg."""
        robot = self.robot()
        chains = [leg.chain for leg in robot.legs]
        stand = self.pose("stand")
        nominal = np.array([c.foot(stand)[:2] for c in chains])
        radius = max(leg.radius for leg in robot.legs)
        return ChainKinematics(chains, radius, nominal), stand * len(chains), chains[0].n

    def build(self) -> Body:
        return UrdfRobot(self)


class UrdfRobot(Body):
    """A URDF robot built for one plant. Never restorable: a URDF robot's links other
    than the feet (boxes, meshes) may rest near the ground at the start, where a contact
    manifold with several points left from the run before would change the solver's
    order (see :mod:`hpct.backends.legged.world`)."""

    def __init__(self, params: UrdfBody) -> None:
        super().__init__(params)
        self.model = robot = params.robot()
        self.rest = params.pose("rest") * len(robot.legs)
        size = robot.base_size
        self.half = None if size is None else (0.5 * size[0], 0.5 * size[1], 0.5 * size[2])
        self._foot_links: dict[int, int] = {}

    def foot_leg(self, link: int) -> int | None:
        return self._foot_links.get(link)

    def load(self, c: Any, pybullet: Any, ground: Any, start_yaw: float,
             kin: Kinematics) -> int:
        p = self.params
        assert isinstance(p, UrdfBody)
        rest = self.rest
        feet = np.array([kin.foot(rest, leg) for leg in range(len(self.model.legs))])
        z0 = spawn_height(ground, feet, start_yaw, kin.radius)
        turn = rpy_matrix((0.0, 0.0, start_yaw)) @ rpy_matrix(p.rotation())
        try:
            with stdout_to_stderr():
                r = int(c.loadURDF(self.model.path, (0.0, 0.0, z0), _quaternion(turn),
                                   flags=pybullet.URDF_USE_INERTIA_FROM_FILE))
        except pybullet.error as exc:  # what the XML checks cannot foresee
            raise PlantError(f"URDF file {self.model.path}: Bullet cannot load it ({exc}; "
                             "its warnings are above)", loc=("plant", "params", "body", "urdf")
                             ) from None
        index, links = {}, {}
        for j in range(c.getNumJoints(r)):
            info = c.getJointInfo(r, j)
            index[info[1].decode()] = j
            links[info[12].decode()] = j
        self.jids = [index[j.name] for leg in self.model.legs for j in leg.chain.movable]
        self._foot_links = {links[leg.foot]: i for i, leg in enumerate(self.model.legs)
                            if leg.foot in links}
        for j, angle in zip(self.jids, rest, strict=True):
            c.resetJointState(r, j, float(angle), 0.0)
            c.setJointMotorControl2(r, j, pybullet.VELOCITY_CONTROL, force=0.0)
            # the motor's reflected rotor inertia on the link it turns (every axis, as
            # for the built-in robot), and passive damping
            inertia = c.getDynamicsInfo(r, j)[2]
            c.changeDynamics(r, j, jointDamping=p.joint_damping,
                             localInertiaDiagonal=[x + p.armature for x in inertia])
        for link in self._foot_links:
            c.changeDynamics(r, link, lateralFriction=p.foot_friction)
        rot = rpy_matrix(p.rotation())
        self.matrix = None
        if not np.allclose(rot, np.eye(3)):  # the body frame, not the URDF base's
            raw, back = pybullet.getMatrixFromQuaternion, rot.T
            self.matrix = lambda q: tuple((np.reshape(raw(q), (3, 3)) @ back).ravel())
        return r


def _quaternion(m: np.ndarray) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation matrix."""
    w = math.sqrt(max(0.0, 1.0 + m[0, 0] + m[1, 1] + m[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1.0 + m[0, 0] - m[1, 1] - m[2, 2])) / 2,
                      m[2, 1] - m[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - m[0, 0] + m[1, 1] - m[2, 2])) / 2,
                      m[0, 2] - m[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - m[0, 0] - m[1, 1] + m[2, 2])) / 2,
                      m[1, 0] - m[0, 1])
    return x, y, z, w
