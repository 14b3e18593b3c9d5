"""The planar biped without its engine: parameters, interface, task metrics and kinematics.

A rigid body on two legs of 2 or 3 revolute joints each (the plant, on pymunk, is
:mod:`hpct.backends.pymunk_biped`).

Geometry (y up, x to the right). The body is a box; the hips sit on its bottom edge at
``x = -hip_spacing/2`` (leg ``l``) and ``+hip_spacing/2`` (leg ``r``). Each leg is a chain
of segments (thigh, shank, and with 3 joints a foot segment) ending in a round foot that
rests on flat ground with friction. Joints are ``hip``, ``knee`` and optionally ``ankle``.

Joint angle convention, the same for both legs (mirror symmetric): ``hip`` positive swings
the thigh outward from straight down; ``knee`` and ``ankle`` positive flex the chain back
inward (the knee points outward of the hip-foot line). A positive joint torque drives its
angle up. Body perceptions come from the joint angles alone (forward kinematics in the
body frame): ``body.height`` is the distance of the body centre above the line through the
feet's ground contacts, ``body.pitch`` the body's anticlockwise tilt against that line and
``body.sway`` the body centre's offset from the feet's midpoint along it (positive right).
``feet.splay_force`` is the horizontal force the legs exert pushing the feet apart,
``(f_l - f_r)/2`` with ``f`` the ground's horizontal force on each foot (positive when the
ground pushes the left foot right and the right foot left), from the contact impulses.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
from pydantic import Field, model_validator

from hpct.backends.base import (
    Interface,
    PlantError,
    PlantParams,
    TaskTrace,
    max_abs,
    maximum,
    rms,
)

LEGS = ("l", "r")
SIDE = {"l": -1.0, "r": 1.0}
JOINT_NAMES = ("hip", "knee", "ankle")
BODY_KINEMATICS = ("body.height", "body.pitch", "body.sway")
GROUND_Y = 0.0


class BipedParams(PlantParams):
    body_width: float = Field(0.4, gt=0, description="body box width, m")
    body_height: float = Field(0.1, gt=0, description="body box height, m")
    body_mass: float = Field(10.0, gt=0, description="body mass, kg")
    hip_spacing: float = Field(
        0.3, gt=0, description="distance between the hips on the body's bottom edge, m"
    )
    joints_per_leg: Literal[2, 3] = Field(2, description="hip, knee (and ankle)")
    leg_length: float = Field(0.8, gt=0, description="total leg length (sum of segments), m")
    segment_lengths: tuple[float, ...] | None = Field(
        None, description="segment lengths hip->foot, m (default: leg_length split equally)"
    )
    leg_mass: float = Field(2.0, gt=0, description="mass of one leg, split by length, kg")
    segment_masses: tuple[float, ...] | None = Field(
        None, description="segment masses hip->foot, kg (default: leg_mass split by length)"
    )
    foot_radius: float = Field(0.03, gt=0, description="radius of the round foot, m")
    friction: float = Field(1.0, ge=0, description="foot friction (ground friction is 1)")
    stance_width: float = Field(0.5, gt=0, description="distance between the feet, m")
    initial_height: float = Field(0.65, gt=0, description="initial body-centre height, m")
    initial_pitch: float = Field(0.0, description="initial body pitch, rad")
    initial_sway: float = Field(0.0, description="initial body sway relative to the feet, m")
    hip_limits: tuple[float, float] = Field((-1.0, 1.8), description="hip angle range, rad")
    knee_limits: tuple[float, float] = Field((-0.2, 2.8), description="knee angle range, rad")
    ankle_limits: tuple[float, float] = Field(
        (-0.2, 2.8), description="ankle angle range, rad"
    )
    max_torque: float = Field(150.0, gt=0, description="actuator torque saturation, N m")
    joint_damping: float = Field(
        0.0, ge=0, description="viscous joint friction (gearbox drag), N m s/rad; solved "
        "implicitly by the engine, so it damps fast leg modes at any time step"
    )
    lock_joints: bool = Field(
        False, description="weld every joint at its initial angle (passive-stance checks)"
    )
    force_filter: float = Field(
        0.01, ge=0, description="low-pass time constant of the contact force signals, s"
    )
    solver_iterations: int = Field(40, ge=1, le=10_000, description="pymunk solver iterations")
    fell_height: float = Field(
        0.3, gt=0, description="body centre below this height (m) counts as a fall"
    )
    fell_angle: float = Field(
        0.8, gt=0, description="|body world angle| above this (rad) counts as a fall"
    )

    @model_validator(mode="after")
    def _lengths(self) -> BipedParams:
        n = self.joints_per_leg
        for name, values in (("segment_lengths", self.segment_lengths),
                             ("segment_masses", self.segment_masses)):
            if values is not None:
                if len(values) != n:
                    raise ValueError(f"{name} needs {n} entries (joints_per_leg), "
                                     f"got {len(values)}")
                if min(values) <= 0:
                    raise ValueError(f"{name} must be positive")
        for name in ("hip_limits", "knee_limits", "ankle_limits"):
            lo, hi = getattr(self, name)
            if lo >= hi:
                raise ValueError(f"{name} needs low < high, got [{lo}, {hi}]")
        if self.hip_spacing > self.body_width:
            raise ValueError("hip_spacing must not exceed body_width")
        return self

    # derived geometry -----------------------------------------------------------
    def lengths(self) -> tuple[float, ...]:
        if self.segment_lengths is not None:
            return tuple(self.segment_lengths)
        n = self.joints_per_leg
        return (self.leg_length / n,) * n

    def masses(self) -> tuple[float, ...]:
        if self.segment_masses is not None:
            return tuple(self.segment_masses)
        lengths = self.lengths()
        total = sum(lengths)
        return tuple(self.leg_mass * seg / total for seg in lengths)

    def total_mass(self) -> float:
        return self.body_mass + 2.0 * sum(self.masses())


def joint_names(params: BipedParams) -> tuple[str, ...]:
    """Joint stems in order: leg_l.hip, leg_l.knee, ..., leg_r.*."""
    joints = JOINT_NAMES[: params.joints_per_leg]
    return tuple(f"leg_{leg}.{j}" for leg in LEGS for j in joints)


def describe(params: BipedParams) -> Interface:
    stems = joint_names(params)
    angles = tuple(f"{s}.angle" for s in stems)
    rates = tuple(f"{s}.rate" for s in stems)
    torques = tuple(f"{s}.torque" for s in stems)
    feet = tuple(f"leg_{leg}.foot.{q}" for leg in LEGS for q in ("fx", "fy", "contact"))
    signals = (
        *BODY_KINEMATICS,
        "body.height_rate", "body.pitch_rate", "body.sway_rate",
        "body.x", "body.y", "body.angle", "body.vx", "body.vy", "body.omega",
        *angles, *rates, *torques, *feet,
        "feet.splay_force", "feet.normal_force",
    )
    metrics = ("fell", "fell_time", "fell_reason", "weight", "splay_force_peak",
               "equalise_peak_error_deg", "min_height", "max_abs_angle")
    return Interface(
        signals=signals,
        actuators=torques,
        kinematics=BODY_KINEMATICS + angles,
        joints=angles,
        joint_rates=rates,
        disturbances={"impulse": {"body": 2}, "velocity": {"body": 2}, "force": {"body": 2}},
        metrics=metrics,
        task_metrics=TASK_METRICS,
        records=("feet.splay_force",
                 *(f"{stem}.angle" for pair in equalised_pairs(params) for stem in pair)),
    )


# ------------------------------------------------------------------ task metrics (numpy)

TASK_METRICS = ("splay_force_max", "splay_force_rms", "equalise_max_error_deg")


def equalised_pairs(params: BipedParams) -> list[tuple[str, str]]:
    """(joint k-1, joint k) stems for the extra joints (k >= 3) of each leg: the pairs
    whose angles the paper holds equal."""
    stems = joint_names(params)
    n = params.joints_per_leg
    return [(stems[k * n + i - 1], stems[k * n + i]) for k in range(len(LEGS))
            for i in range(2, n)]


def task_metrics(trace: TaskTrace) -> dict[str, Any]:
    """Over the window: |feet.splay_force| as a fraction of the robot's weight (largest
    and RMS), and the largest |angle_k - angle_(k-1)| over the extra joints, in degrees
    (None with two joints per leg)."""
    p = trace.params
    assert isinstance(p, BipedParams)
    splay = np.abs(trace.signals["feet.splay_force"]) / (p.total_mass() * 9.81)
    s = trace.signals
    peaks = [x for a, b in equalised_pairs(p)
             if (x := max_abs(np.degrees(s[f"{b}.angle"] - s[f"{a}.angle"]))) is not None]
    return {"splay_force_max": maximum(splay), "splay_force_rms": rms(splay),
            "equalise_max_error_deg": max(peaks) if peaks else None}


# ------------------------------------------------------------------ kinematics (no engine)


def joint_signs(params: BipedParams) -> np.ndarray:
    """Physical (anticlockwise, child minus parent) angle per unit of each joint signal."""
    n = params.joints_per_leg
    signs = []
    for leg in LEGS:
        s = SIDE[leg]
        signs += [s] + [-s] * (n - 1)
    return np.array(signs)


def foot_centres(params: BipedParams, q: Sequence[float] | np.ndarray) -> list[tuple[float, float]]:
    """Foot centres (x, y) in the body frame for joint signals ``q`` (both legs)."""
    n = params.joints_per_leg
    lengths = params.lengths()
    signs = joint_signs(params)
    out = []
    for k, leg in enumerate(LEGS):
        x = SIDE[leg] * params.hip_spacing / 2.0
        y = -params.body_height / 2.0
        phi = 0.0
        for i in range(n):
            j = k * n + i
            phi += signs[j] * q[j]
            x += lengths[i] * math.sin(phi)
            y -= lengths[i] * math.cos(phi)
        out.append((x, y))
    return out


def body_pose(params: BipedParams, q: Sequence[float] | np.ndarray) -> tuple[float, float, float]:
    """(height, pitch, sway) of the body relative to the feet, from joint signals."""
    (xl, yl), (xr, yr) = foot_centres(params, q)
    dx, dy = xr - xl, yr - yl
    norm = math.hypot(dx, dy)
    ux, uy = dx / norm, dy / norm
    nx, ny = -uy, ux
    mx, my = (xl + xr) / 2.0, (yl + yr) / 2.0
    height = -(mx * nx + my * ny) + params.foot_radius
    sway = -(mx * ux + my * uy)
    pitch = -math.atan2(uy, ux)
    return height, pitch, sway


def pose_jacobian(params: BipedParams, q: Sequence[float] | np.ndarray,
                  eps: float = 1e-6) -> np.ndarray:
    """d(height, pitch, sway)/d(joint signals), shape (3, n_joints), central differences."""
    at = np.asarray(q, dtype=float)
    jac = np.empty((3, at.size))
    for j in range(at.size):
        qp, qm = at.copy(), at.copy()
        qp[j] += eps
        qm[j] -= eps
        jac[:, j] = (np.array(body_pose(params, qp)) - np.array(body_pose(params, qm))) / (
            2 * eps
        )
    return jac


def initial_angles(params: BipedParams) -> np.ndarray:
    """Joint signals placing the feet on flat ground at ``stance_width`` for the initial
    height, pitch and sway; with 3 joints the knee and ankle start equal."""
    n = params.joints_per_leg
    th, sway, h = params.initial_pitch, params.initial_sway, params.initial_height
    c, s = math.cos(th), math.sin(th)
    q = np.zeros(2 * n)
    for k, leg in enumerate(LEGS):
        # foot centre in the world relative to the body centre, then into the body frame
        wx = SIDE[leg] * params.stance_width / 2.0 - sway
        wy = -(h - params.foot_radius)
        target = np.array([c * wx + s * wy, -s * wx + c * wy])
        ab = np.array([0.8, 1.4])

        def foot(ab: np.ndarray, k: int = k) -> np.ndarray:
            qq = np.zeros(2 * n)
            qq[k * n] = ab[0]
            qq[k * n + 1 : k * n + n] = ab[1]
            return np.array(foot_centres(params, qq)[k])

        for _ in range(100):
            err = foot(ab) - target
            if np.max(np.abs(err)) < 1e-12:
                break
            jac = np.empty((2, 2))
            for i in range(2):
                d = np.zeros(2)
                d[i] = 1e-7
                jac[:, i] = (foot(ab + d) - foot(ab - d)) / 2e-7
            ab = ab - np.linalg.lstsq(jac, err, rcond=None)[0]
        if np.max(np.abs(foot(ab) - target)) > 1e-6:
            raise PlantError(
                f"initial posture unreachable: leg {leg} cannot put its foot at stance "
                f"{params.stance_width} m for height {h} m"
            )
        q[k * n] = ab[0]
        q[k * n + 1 : k * n + n] = ab[1]
    return q
