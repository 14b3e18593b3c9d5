"""A legged robot from a URDF file on pybullet (plant ``pybullet:urdf``).

``urdf`` is a path (relative to the config file's folder, or absolute) or the name of a
model that comes with pybullet (:data:`hpct.backends.urdf_model.SHIPPED`: ``a1``,
``laikago``, ``aliengo``, ``mini_cheetah``, each with a preset: base orientation,
standing and rest pose, torque limit where the URDF gives none). The legs and feet are
found in the XML (:mod:`hpct.backends.urdf_model`), so ``hpct validate`` knows the
interface without loading Bullet.

Joints ``leg<i>.<role>`` (roles by position from the body, ``abduct``, ``hip``, ``knee``
for three-joint legs; ``roles`` and ``joint_roles`` rename them) with ``.angle`` and
``.rate``; actuators ``leg<i>.<role>.torque`` (N m, clipped to the URDF's effort limit or
``torque_limit``; Bullet enforces the URDF's position limits). The motors' velocity
control is switched off: the joints are driven by torque alone.

Perceptions are those of the built-in robot (:mod:`hpct.backends.pybullet_legged`, whose
plant this one extends): ``body.height`` sensed above the ground below the base;
``body.pitch/roll/yaw/surge/sway`` from forward kinematics of the joint angles (the chains
read from the URDF) relative to the feet, ``leg<i>.foot.x|y|z`` with analytic jacobians.
The nominal footprint (body.yaw's reference) is the feet at the ``stand`` pose. The robot
starts at rest (``rest`` pose) with its feet on the ground.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from pydantic import Field, ValidationInfo, field_validator, model_validator

from hpct.backends.base import Interface, PlantSpec, TaskTrace
from hpct.backends.pybullet_legged import (
    Kinematics,
    LeggedParams,
    LeggedPlant,
)
from hpct.backends.pybullet_legged import describe as legged_describe
from hpct.backends.pybullet_legged import task_metrics as legged_task_metrics
from hpct.backends.urdf_model import Chain, Robot, UrdfError, load, resolve, rpy_matrix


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

# the built-in robot's geometry: pybullet:urdf takes its own from the URDF
GEOMETRY = ("legs", "body_length", "body_width", "body_thickness", "body_mass", "hip_mass",
            "thigh_length", "thigh_mass", "shin_length", "shin_mass", "foot_radius",
            "leg_span", "yaw_limits", "pitch_limits", "knee_limits", "yaw_torque",
            "pitch_torque", "knee_torque", "start_height", "footprint_height",
            "drop_removed_legs", "kinematic_errors")


def _plain(v: Any) -> Any:
    return tuple(_plain(x) for x in v) if isinstance(v, list | tuple) else v


def default_roles(n: int) -> tuple[str, ...]:
    return {3: ("abduct", "hip", "knee"), 2: ("hip", "knee")}.get(
        n, tuple(f"j{k}" for k in range(n)))


class UrdfParams(LeggedParams):
    """The built-in robot's ground, sensing and navigation parameters, with the robot
    from a URDF (its geometry parameters do not apply and are refused)."""

    hidden_params: ClassVar[tuple[str, ...]] = GEOMETRY  # not listed by `hpct list`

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

    @model_validator(mode="before")
    @classmethod
    def _no_geometry(cls, data: Any) -> Any:
        if isinstance(data, dict):
            fields = LeggedParams.model_fields
            given = [k for k in GEOMETRY if k in data and k != "legs"
                     and _plain(data[k]) != _plain(fields[k].default)]
            if given:
                raise ValueError(f"pybullet:urdf takes {', '.join(given)} from the URDF; "
                                 "remove them")
        return data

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
    def _fit(self) -> UrdfParams:
        robot = self.robot()
        n = robot.legs[0].chain.n
        if self.roles is not None and len(self.roles) != n:
            raise ValueError(f"roles names {len(self.roles)} joints; the legs have {n}")
        for what in ("stand", "rest"):
            pose = getattr(self, what)
            if pose is not None and len(pose) != n:
                raise ValueError(f"{what} gives {len(pose)} angles; the legs have {n} joints")
        names = joint_list(self, robot)
        if len(set(names)) != len(names):
            raise ValueError("two joints of one leg have the same role")
        if len(robot.legs) % 2 or not 4 <= len(robot.legs) <= 12:
            raise ValueError(f"{robot.path}: {len(robot.legs)} legs; pybullet:urdf takes "
                             "an even number from 4 to 12")
        if "legs" in self.model_fields_set and self.legs != len(robot.legs):
            raise ValueError(f"legs: the URDF has {len(robot.legs)}")
        object.__setattr__(self, "legs", len(robot.legs))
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


def joint_list(p: UrdfParams, robot: Robot) -> tuple[str, ...]:
    """``leg<i>.<role>`` of every movable joint, leg by leg."""
    out = []
    for i, leg in enumerate(robot.legs):
        roles = p.roles or default_roles(leg.chain.n)
        for k, joint in enumerate(leg.chain.movable):
            out.append(f"leg{i}.{p.joint_roles.get(joint.name, roles[k])}")
    return tuple(out)


def torque_limits(p: UrdfParams, robot: Robot) -> np.ndarray:
    fallback = p.torque_limit or p.preset().torque_limit
    return np.array([p.torque_limit or j.effort or fallback or 0.0
                     for leg in robot.legs for j in leg.chain.movable])


class ChainKinematics(Kinematics):
    """:class:`Kinematics` (support sets, footholds, the body pose relative to the feet)
    over URDF leg chains instead of the built-in three-joint legs."""

    def __init__(self, chains: Sequence[Chain], radius: float, nominal: np.ndarray) -> None:
        legs = len(chains)
        self.chains = list(chains)
        self.jpl = chains[0].n
        self.geom = dataclasses.make_dataclass("Legs", [("legs", int)])(legs)
        self.hx, self.hy, self.side = [0.0] * legs, [0.0] * legs, [1.0] * legs
        self.l1s = self.l2s = [0.0] * legs  # the built-in legs' link lengths: unused
        self.radius = radius
        self.nominal = nominal
        self._cache: dict[tuple[int, ...], tuple[list[Any], float, float, float]] = {}
        self.footholds: list[tuple[float, float, float] | None] | None = None
        self.settle: float | None = None  # as in Kinematics (foothold_blend)
        self.share = [0.0] * legs
        self._down_at: list[float | None] = [None] * legs
        self._counted: list[tuple[float, float, float] | None] = [None] * legs
        self.set_present(np.ones(legs, dtype=bool))

    def foot(self, q: Sequence[float], leg: int) -> tuple[float, float, float]:
        k = self.jpl
        return self.chains[leg].foot(q[k * leg:k * leg + k])

    def foot_jacobian(self, q: Sequence[float], leg: int) -> np.ndarray:
        k = self.jpl
        return self.chains[leg].jacobian(q[k * leg:k * leg + k])

    def pose(self, q: Sequence[float]) -> tuple[float, float, float, float, float, float]:
        """As :meth:`Kinematics.pose`, with feet from the chains (plain floats)."""
        feet = {leg: self.foot(q, leg) for leg in self.legs}
        sx = sy = hxx = hxy = hyx = hyy = 0.0
        for row in self._rows:
            x, y, _ = feet[row[0] // 3]
            px, py = row[4], row[5]
            sx, sy = sx + x, sy + y
            hxx, hxy, hyx, hyy = hxx + x * px, hxy + x * py, hyx + y * px, hyy + y * py
        sums = [0.0] * 8  # x, y, z, xx, xy, xz, yy, yz
        settle = self.settle is not None
        for row in self._plane_rows:
            leg = row[0] // 3
            held = None if self.footholds is None or (leg in self.support and not settle) \
                else self.footholds[leg]
            share = self.share[leg] if settle else 0.0
            x, y, z = held if held is not None and share <= 0.0 else feet[leg]
            if held is not None and 0.0 < share < 1.0:  # settling: part where it was
                x, y, z = (h + share * (v - h) for h, v in zip(held, (x, y, z), strict=True))
            for k, v in enumerate((x, y, z, x * x, x * y, x * z, y * y, y * z)):
                sums[k] += v
        inv = self.inv_n
        return self._fit(sx * inv, sy * inv, hxx, hxy, hyx, hyy, tuple(sums),
                         len(self._plane_rows))


def kinematics(p: UrdfParams) -> tuple[ChainKinematics, list[float], int]:
    """The kinematics with the stand pose's footprint, the standing joint angles and the
    joints per leg (``Interface.stance``)."""
    robot = p.robot()
    chains = [leg.chain for leg in robot.legs]
    stand = p.pose("stand")
    nominal = np.array([c.foot(stand)[:2] for c in chains])
    radius = max(leg.radius for leg in robot.legs)
    return ChainKinematics(chains, radius, nominal), stand * len(chains), chains[0].n


def describe(p: UrdfParams) -> Interface:
    robot = p.robot()
    out = legged_describe(p, joint_list(p, robot))
    disturbances = {k: v for k, v in out.disturbances.items() if k != "remove_leg"}
    return dataclasses.replace(out, disturbances=disturbances,
                               stance=lambda: kinematics(p))


def task_metrics(trace: TaskTrace) -> dict[str, Any]:
    """As the built-in robot's, with this robot's joints, torque limits and mass."""
    p = trace.params
    assert isinstance(p, UrdfParams)
    robot = p.robot()
    return legged_task_metrics(trace, joint_list(p, robot), torque_limits(p, robot),
                               robot.mass)


class UrdfPlant(LeggedPlant):
    """The built-in robot's plant with the robot loaded from the URDF."""

    def __init__(self, params: UrdfParams, physics_dt: float, *, gui: bool = False) -> None:
        self.model = robot = params.robot()
        self._names = joint_list(params, robot)
        self._jpl = robot.legs[0].chain.n
        super().__init__(params, physics_dt, gui=gui)
        self._rest = params.pose("rest") * len(robot.legs)
        size = robot.base_size
        self._half = (0.0, 0.0, 0.0) if size is None else \
            (0.5 * size[0], 0.5 * size[1], 0.5 * size[2])
        self._contact_margin = math.inf if size is None else self._contact_margin

    def _restorable(self) -> bool:
        """Never: a URDF robot's links other than the feet (boxes, meshes) may rest near
        the ground at the start, where a contact manifold with several points left from
        the run before would change the solver's order (see the built-in robot's)."""
        return False

    def _kinematics(self) -> Kinematics:
        assert isinstance(self.params, UrdfParams)
        return kinematics(self.params)[0]

    def _torque_limits(self) -> np.ndarray:
        assert isinstance(self.params, UrdfParams)
        return torque_limits(self.params, self.params.robot())

    def _joint_names(self) -> tuple[str, ...]:
        return self._names

    def _foot_leg(self, link: int) -> int | None:
        return self._foot_links.get(link)

    def _load_robot(self, c: Any, pybullet: Any) -> None:
        p: UrdfParams = self.params  # type: ignore[assignment]
        rest = self._rest
        feet = np.array([self.kin.foot(rest, leg) for leg in range(p.legs)])
        cy, sy = math.cos(p.start_yaw), math.sin(p.start_yaw)
        world_xy = np.stack([cy * feet[:, 0] - sy * feet[:, 1],
                             sy * feet[:, 0] + cy * feet[:, 1]], 1)
        ground = self.terrain.max_height_near(world_xy)
        z0 = ground - float(feet[:, 2].min()) + self.kin.radius + 0.002
        turn = rpy_matrix((0.0, 0.0, p.start_yaw)) @ rpy_matrix(p.rotation())
        orn = _quaternion(turn)
        from hpct.backends.pybullet_world import stdout_to_stderr

        with stdout_to_stderr():
            self.robot = r = int(c.loadURDF(self.model.path, (0.0, 0.0, z0), orn,
                                            flags=pybullet.URDF_USE_INERTIA_FROM_FILE))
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
        self._body_matrix: Callable[[Any], tuple[Any, ...]] | None = None
        if not np.allclose(rot, np.eye(3)):
            raw, back = pybullet.getMatrixFromQuaternion, rot.T
            self._body_matrix = lambda q: tuple((np.reshape(raw(q), (3, 3)) @ back).ravel())

    def reset(self, seed: int) -> None:
        super().reset(seed)
        if self._body_matrix is not None:  # the body frame, not the URDF base's
            self._matrix = self._body_matrix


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


SPEC = PlantSpec(
    backend="pybullet",
    model="urdf",
    summary="a legged robot from a URDF file (A1, Laikago, Aliengo, Mini Cheetah shipped) "
    "over flat, rough or stair ground",
    params=UrdfParams,
    describe=describe,
    factory="hpct.backends.pybullet_urdf:UrdfPlant",
    default_physics_dt=1.0 / 240.0,
    task_metrics=task_metrics,
)
