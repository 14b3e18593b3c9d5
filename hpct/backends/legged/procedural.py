"""The built-in robot's geometry, forward kinematics and URDF text (procedural: from its
dimensions, ``plant.params.body``).

Conventions (body frame): x forward, y left, z up, origin at the body's centre. Legs come
in pairs along the body, pair 0 at the front; leg ``2k`` is the left leg of pair ``k`` and
``2k + 1`` the right one. Each leg has its own frame at the hip, rotated so that its +y
points outward (a right leg's frame is the left one's turned 180° about z). In that frame

* ``yaw`` turns the whole leg about +z (counter-clockwise seen from above),
* ``pitch`` turns the thigh about +x: positive lifts the foot,
* ``knee`` turns the shin about +x relative to the thigh: 0 is a straight leg sticking
  out sideways, -pi/2 (with a level thigh) a vertical shin; increasing it swings the foot
  outward.

This module is pure numpy plus string building; the engine is touched only in the
functions that take a client.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass
from typing import Any

import numpy as np

from hpct.backends.legged.world import stdout_to_stderr

JOINTS = ("yaw", "pitch", "knee")


@dataclass(frozen=True)
class LegGeometry:
    """Everything the kinematics and the URDF need, derived from the plant parameters."""

    legs: int
    body_size: tuple[float, float, float]  # length, width, thickness
    body_mass: float
    hip_mass: float
    thigh_length: float
    thigh_mass: float
    shin_length: float
    shin_mass: float
    foot_radius: float
    leg_span: float  # fraction of the body length the hips are spread over
    limits: tuple[tuple[float, float], tuple[float, float], tuple[float, float]]
    torque_limits: tuple[float, float, float]
    joint_damping: float
    armature: float = 0.0  # added to each leg link's inertia (isotropically)

    @property
    def pairs(self) -> int:
        return self.legs // 2

    def hips(self) -> np.ndarray:
        """(legs, 3) hip positions in the body frame."""
        length, width, _ = self.body_size
        if self.pairs == 1:
            xs = np.zeros(1)
        else:
            half = 0.5 * length * self.leg_span
            xs = np.linspace(half, -half, self.pairs)
        out = np.zeros((self.legs, 3))
        out[0::2, 0] = xs
        out[1::2, 0] = xs
        out[0::2, 1] = 0.5 * width
        out[1::2, 1] = -0.5 * width
        return out

    def side(self) -> np.ndarray:
        """+1 for left legs, -1 for right legs."""
        s = np.ones(self.legs)
        s[1::2] = -1.0
        return s

    def total_mass(self) -> float:
        return self.body_mass + self.legs * (self.hip_mass + self.thigh_mass + self.shin_mass)


def feet(geom: LegGeometry, angles: np.ndarray) -> np.ndarray:
    """Foot-sphere centres in the body frame from joint angles ``(legs, 3)`` (yaw, pitch,
    knee): the robot's forward kinematics."""
    yaw, pitch, knee = angles[:, 0], angles[:, 1], angles[:, 2]
    a2 = pitch + knee
    reach = geom.thigh_length * np.cos(pitch) + geom.shin_length * np.cos(a2)
    z = geom.thigh_length * np.sin(pitch) + geom.shin_length * np.sin(a2)
    # leg frame: outward direction after yaw is (-sin yaw, cos yaw); a right leg's frame is
    # turned by pi, which flips both horizontal components
    s = geom.side()
    out = np.empty((geom.legs, 3))
    out[:, 0] = -s * reach * np.sin(yaw)
    out[:, 1] = s * reach * np.cos(yaw)
    out[:, 2] = z
    return out + geom.hips()


def stance_for_height(geom: LegGeometry, height: float) -> tuple[float, float]:
    """(pitch, knee) putting the shin vertical with the hip ``height`` above the ground."""
    drop = geom.shin_length + geom.foot_radius - height
    ratio = max(-0.99, min(0.99, drop / geom.thigh_length))
    pitch = math.asin(ratio)
    return pitch, -0.5 * math.pi - pitch


# --------------------------------------------------------------------------- URDF


def _inertial(mass: float, ixx: float, iyy: float, izz: float, xyz: str = "0 0 0") -> str:
    return (
        f'<inertial><origin xyz="{xyz}" rpy="0 0 0"/><mass value="{mass:.6g}"/>'
        f'<inertia ixx="{ixx:.6g}" iyy="{iyy:.6g}" izz="{izz:.6g}" ixy="0" ixz="0" iyz="0"/>'
        "</inertial>"
    )


def _rod(mass: float, length: float, radius: float,
         armature: float = 0.0) -> tuple[float, float, float]:
    """Principal inertias of a rod along y about its centre, plus ``armature`` on each."""
    across = mass * (3 * radius**2 + length**2) / 12.0 + armature
    along = 0.5 * mass * radius**2 + armature
    return across, along, across


def _leg_urdf(geom: LegGeometry, i: int, hip: np.ndarray) -> list[str]:
    """The links and joints of leg ``i`` (hip at ``hip``), as URDF text."""
    rad = 0.02
    l1, l2 = geom.thigh_length, geom.shin_length
    (ylo, yhi), (plo, phi), (klo, khi) = geom.limits
    ty, tp, tk = geom.torque_limits
    damping = geom.joint_damping
    turn = 0.0 if i % 2 == 0 else math.pi
    hx, hy, hz = hip
    h, arm = geom.hip_mass, geom.armature
    hip_i = 4e-4 * h / 0.1
    # a geared motor's reflected rotor inertia, lumped into the link it turns; added on
    # every axis because Bullet rejects tensors that break the triangle inequality
    t1 = _rod(geom.thigh_mass, l1, rad, arm)
    t2 = _rod(geom.shin_mass, l2, rad, arm)
    cyl = 'rpy="1.5707963 0 0"'
    return [
        f'<link name="leg{i}_hip">',
        _inertial(h, hip_i + arm, hip_i + arm, hip_i + arm),
        f'<visual><geometry><sphere radius="{rad * 1.6}"/></geometry>'
        '<material name="leg"/></visual></link>',
        f'<joint name="leg{i}_yaw" type="revolute"><parent link="body"/>'
        f'<child link="leg{i}_hip"/><origin xyz="{hx} {hy} {hz}" rpy="0 0 {turn}"/>'
        f'<axis xyz="0 0 1"/><limit lower="{ylo}" upper="{yhi}" effort="{ty}" '
        f'velocity="30"/><dynamics damping="{damping}"/></joint>',
        f'<link name="leg{i}_thigh">',
        _inertial(geom.thigh_mass, *t1, xyz=f"0 {l1 / 2} 0"),
        f'<visual><origin xyz="0 {l1 / 2} 0" {cyl}/><geometry><cylinder radius="{rad}" '
        f'length="{l1}"/></geometry><material name="leg"/></visual></link>',
        f'<joint name="leg{i}_pitch" type="revolute"><parent link="leg{i}_hip"/>'
        f'<child link="leg{i}_thigh"/><origin xyz="0 0 0" rpy="0 0 0"/>'
        f'<axis xyz="1 0 0"/><limit lower="{plo}" upper="{phi}" effort="{tp}" '
        f'velocity="30"/><dynamics damping="{damping}"/></joint>',
        f'<link name="leg{i}_shin">',
        _inertial(geom.shin_mass, *t2, xyz=f"0 {l2 / 2} 0"),
        f'<visual><origin xyz="0 {l2 / 2} 0" {cyl}/><geometry><cylinder radius="{rad}" '
        f'length="{l2}"/></geometry><material name="leg"/></visual>',
        f'<visual><origin xyz="0 {l2} 0"/><geometry><sphere radius="{geom.foot_radius}"/>'
        '</geometry><material name="foot"/></visual>',
        f'<collision><origin xyz="0 {l2} 0"/><geometry>'
        f'<sphere radius="{geom.foot_radius}"/></geometry></collision></link>',
        f'<joint name="leg{i}_knee" type="revolute"><parent link="leg{i}_thigh"/>'
        f'<child link="leg{i}_shin"/><origin xyz="0 {l1} 0" rpy="0 0 0"/>'
        f'<axis xyz="1 0 0"/><limit lower="{klo}" upper="{khi}" effort="{tk}" '
        f'velocity="30"/><dynamics damping="{damping}"/></joint>',
    ]


def robot_urdf(geom: LegGeometry) -> str:
    """A URDF string for the robot: a box body and ``legs`` three-joint legs."""
    length, width, thick = geom.body_size
    m = geom.body_mass
    parts = [
        '<?xml version="1.0"?><robot name="hpct_legged">',
        '<material name="body"><color rgba="0.25 0.45 0.8 1"/></material>',
        '<material name="leg"><color rgba="0.85 0.55 0.2 1"/></material>',
        '<material name="foot"><color rgba="0.15 0.15 0.15 1"/></material>',
        '<link name="body">',
        _inertial(m, m * (width**2 + thick**2) / 12, m * (length**2 + thick**2) / 12,
                  m * (length**2 + width**2) / 12),
        f'<visual><geometry><box size="{length} {width} {thick}"/></geometry>'
        '<material name="body"/></visual>',
        f'<collision><geometry><box size="{length} {width} {thick}"/></geometry></collision>',
        "</link>",
    ]
    hips = geom.hips()
    for i in range(geom.legs):
        parts += _leg_urdf(geom, i, hips[i])
    parts.append("</robot>")
    return "\n".join(parts)


def load_robot(client: Any, geom: LegGeometry, position: tuple[float, float, float],
               yaw: float = 0.0) -> int:
    """Write the URDF to a temporary file, load it and return the body id."""
    import pybullet

    text = robot_urdf(geom)
    fd, path = tempfile.mkstemp(prefix="hpct_legged_", suffix=".urdf")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        orn = pybullet.getQuaternionFromEuler((0.0, 0.0, yaw))
        with stdout_to_stderr():  # the importer's warnings (e.g. a degenerate inertia)
            return int(client.loadURDF(path, position, orn,
                                       flags=pybullet.URDF_USE_INERTIA_FROM_FILE))
    finally:
        os.unlink(path)


def drop_leg_copy(client: Any, robot: int, leg: int, geom: LegGeometry) -> int:
    """A loose rigid copy of leg ``leg`` (thigh, shin and foot at their current pose and
    velocity) that falls to the ground; it never collides with the robot. Returns its id."""
    import pybullet

    thigh = client.getLinkState(robot, 3 * leg + 1, computeLinkVelocity=1,
                                computeForwardKinematics=1)
    shin = client.getLinkState(robot, 3 * leg + 2, computeForwardKinematics=1)
    t_pos, t_orn = thigh[4], thigh[5]
    inv_pos, inv_orn = pybullet.invertTransform(t_pos, t_orn)
    s_pos, s_orn = pybullet.multiplyTransforms(inv_pos, inv_orn, shin[4], shin[5])
    l1, l2, rad = geom.thigh_length, geom.shin_length, 0.02
    along_y = pybullet.getQuaternionFromEuler((math.pi / 2, 0.0, 0.0))
    seg1 = ((0.0, l1 / 2, 0.0), along_y)
    seg2 = pybullet.multiplyTransforms(s_pos, s_orn, (0.0, l2 / 2, 0.0), along_y)
    foot = pybullet.multiplyTransforms(s_pos, s_orn, (0.0, l2, 0.0), (0, 0, 0, 1))
    kinds = [pybullet.GEOM_CYLINDER, pybullet.GEOM_CYLINDER, pybullet.GEOM_SPHERE]
    frames = [seg1, seg2, foot]
    shape = dict(shapeTypes=kinds, radii=[rad, rad, geom.foot_radius], lengths=[l1, l2, 0.0])
    positions, orientations = [f[0] for f in frames], [f[1] for f in frames]
    collision = client.createCollisionShapeArray(
        **shape, collisionFramePositions=positions, collisionFrameOrientations=orientations
    )
    visual = client.createVisualShapeArray(
        **shape, visualFramePositions=positions, visualFrameOrientations=orientations,
        rgbaColors=[(0.85, 0.55, 0.2, 1), (0.85, 0.55, 0.2, 1), (0.15, 0.15, 0.15, 1)],
    )
    body = int(client.createMultiBody(geom.thigh_mass + geom.shin_mass, collision, visual,
                                      t_pos, t_orn))
    client.resetBaseVelocity(body, thigh[6], thigh[7])
    for link in range(-1, client.getNumJoints(robot)):
        client.setCollisionFilterPair(robot, body, link, -1, 0)
    return body
