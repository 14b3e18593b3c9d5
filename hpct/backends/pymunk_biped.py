"""Planar biped on pymunk: a rigid body on two legs of 2 or 3 revolute joints each.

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
from collections.abc import Mapping, Sequence
from typing import Any, Literal

import numpy as np
from pydantic import Field, model_validator

from hpct.backends.base import (
    Disturbance,
    Interface,
    NameIndex,
    Plant,
    PlantDiverged,
    PlantError,
    PlantParams,
    PlantSpec,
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


# ------------------------------------------------------------------ the plant

FOOT_TYPES = {"l": 11, "r": 12}
LIMB_TYPE = 13
GROUND_TYPE = 14


class Biped2D(Plant[BipedParams]):
    """The planar biped; see the module docstring for conventions."""

    def __init__(self, params: BipedParams, physics_dt: float, *, gui: bool = False) -> None:
        super().__init__(params, physics_dt, gui=gui)
        self.p = params
        self.stems = joint_names(params)
        self.signs = joint_signs(params)
        self.n_joints = len(self.stems)
        self.weight = params.total_mass() * 9.81
        self._read_index = NameIndex(self.interface.signals, "pymunk:biped2d", "signal")
        self._write_index = NameIndex([f"{s}.torque" for s in self.stems], "pymunk:biped2d",
                                      "actuator")
        self.space: Any = None

    # building ----------------------------------------------------------------
    def reset(self, seed: int) -> None:
        from hpct.backends.pymunk_world import new_space, pymunk

        pm = pymunk()
        p = self.p
        self.time = 0.0
        self._steps = 0
        space = new_space(iterations=p.solver_iterations)
        self.space = space
        group = pm.ShapeFilter(group=1)

        ground = pm.Segment(space.static_body, (-100.0, GROUND_Y), (100.0, GROUND_Y), 0.0)
        ground.friction = 1.0
        ground.elasticity = 0.0
        ground.collision_type = GROUND_TYPE
        space.add(ground)

        q0 = initial_angles(p)
        th = p.initial_pitch
        c, s = math.cos(th), math.sin(th)
        # place the body so that the lower foot touches the ground, feet centred on x = 0
        feet = foot_centres(p, q0)
        body_y = GROUND_Y + p.foot_radius - min(s * fx + c * fy for fx, fy in feet)
        body_x = -sum(c * fx - s * fy for fx, fy in feet) / 2.0

        w, h = p.body_width, p.body_height
        torso = pm.Body(p.body_mass, pm.moment_for_box(p.body_mass, (w, h)))
        torso.position = (body_x, body_y)
        torso.angle = th
        box = pm.Poly.create_box(torso, (w, h))
        box.filter = group
        box.friction = 0.8
        box.collision_type = LIMB_TYPE
        space.add(torso, box)
        self.torso = torso

        lengths, masses = p.lengths(), p.masses()
        n = p.joints_per_leg
        self.parents: list[Any] = []
        self.children: list[Any] = []
        self.segments: dict[str, list[Any]] = {}
        for k, leg in enumerate(LEGS):
            parent = torso
            anchor = (SIDE[leg] * p.hip_spacing / 2.0, -h / 2.0)  # in parent's frame
            phi = th
            segs = []
            for i in range(n):
                j = k * n + i
                phi += self.signs[j] * q0[j]
                length, mass = lengths[i], masses[i]
                seg = pm.Body(mass, pm.moment_for_segment(mass, (0, length / 2),
                                                          (0, -length / 2), 0.0))
                joint_world = parent.local_to_world(anchor)
                direction = (math.sin(phi), -math.cos(phi))
                seg.position = (joint_world[0] + direction[0] * length / 2,
                                joint_world[1] + direction[1] * length / 2)
                seg.angle = phi
                # the limb's own shape stops short of the foot, which alone meets the ground
                inner = length / 2 - (p.foot_radius if i == n - 1 else 0.0)
                shape = pm.Segment(seg, (0, length / 2), (0, -inner), 0.02)
                shape.filter = group
                shape.friction = 0.8
                shape.collision_type = LIMB_TYPE
                space.add(seg, shape)
                pivot = pm.PivotJoint(parent, seg, anchor, (0, length / 2))
                pivot.collide_bodies = False
                lo, hi = (p.hip_limits, p.knee_limits, p.ankle_limits)[i]
                sg = self.signs[j]
                lim_lo, lim_hi = (lo, hi) if sg > 0 else (-hi, -lo)
                if p.lock_joints:
                    rel = seg.angle - parent.angle
                    lim_lo = lim_hi = rel
                limit = pm.RotaryLimitJoint(parent, seg, lim_lo, lim_hi)
                limit.collide_bodies = False
                space.add(pivot, limit)
                if p.joint_damping > 0:
                    drag = pm.DampedRotarySpring(parent, seg, 0.0, 0.0, p.joint_damping)
                    drag.collide_bodies = False
                    space.add(drag)
                self.parents.append(parent)
                self.children.append(seg)
                segs.append(seg)
                parent = seg
                anchor = (0, -length / 2)
            foot = pm.Circle(parent, p.foot_radius, (0, -lengths[-1] / 2))
            foot.filter = group
            foot.friction = p.friction
            foot.elasticity = 0.0
            foot.collision_type = FOOT_TYPES[leg]
            space.add(foot)
            self.segments[leg] = segs

        # contact bookkeeping: impulses of the current step, low-passed forces
        self._impulse = {leg: [0.0, 0.0] for leg in LEGS}
        self._contact = {leg: 0.0 for leg in LEGS}
        self._force = {leg: np.zeros(2) for leg in LEGS}
        self._limb_touch = False

        def foot_post(arbiter: Any, _space: Any, leg: str) -> None:
            jx, jy = arbiter.total_impulse
            # total_impulse is the ground's impulse on the handler's first shape (the foot)
            self._impulse[leg][0] += jx
            self._impulse[leg][1] += jy
            self._contact[leg] = 1.0

        def limb_begin(arbiter: Any, _space: Any, _data: Any) -> None:
            self._limb_touch = True

        for leg in LEGS:
            space.on_collision(FOOT_TYPES[leg], GROUND_TYPE, post_solve=foot_post, data=leg)
        space.on_collision(LIMB_TYPE, GROUND_TYPE, begin=limb_begin)

        self.torque = np.zeros(self.n_joints)
        self.applied = np.zeros(self.n_joints)
        self.held_force = (0.0, 0.0)
        self._cached_step = -1
        self._values = np.zeros(len(self.interface.signals))
        # metrics
        self.fell = False
        self.fell_time: float | None = None
        self.fell_reason: str | None = None
        self._splay_peak = 0.0
        self._eq_peak = 0.0
        self._min_height = math.inf
        self._max_angle = 0.0

    # stepping ----------------------------------------------------------------
    def step(self) -> None:
        p = self.p
        tau = np.clip(self.torque, -p.max_torque, p.max_torque)
        self.applied = tau
        for parent, child in zip(self.parents, self.children, strict=True):
            parent.torque = 0.0
            child.torque = 0.0
        for j in range(self.n_joints):
            t = self.signs[j] * tau[j]
            self.children[j].torque += t
            self.parents[j].torque -= t
        if self.held_force != (0.0, 0.0):
            self.torso.apply_force_at_local_point(self.held_force, (0.0, 0.0))
        for leg in LEGS:
            self._impulse[leg][0] = self._impulse[leg][1] = 0.0
            self._contact[leg] = 0.0
        self.space.step(self.physics_dt)
        self.time += self.physics_dt
        self._steps += 1
        dt = self.physics_dt
        a = 1.0 if p.force_filter <= 0 else min(1.0, dt / p.force_filter)
        for leg in LEGS:
            raw = np.array(self._impulse[leg]) / dt
            self._force[leg] += a * (raw - self._force[leg])

    # reading -----------------------------------------------------------------
    def _joint_angles(self) -> np.ndarray:
        return np.array([
            self.signs[j] * (self.children[j].angle - self.parents[j].angle)
            for j in range(self.n_joints)
        ])

    def _joint_rates(self) -> np.ndarray:
        return np.array([
            self.signs[j] * (self.children[j].angular_velocity
                             - self.parents[j].angular_velocity)
            for j in range(self.n_joints)
        ])

    def splay_force(self) -> float:
        return float((self._force["l"][0] - self._force["r"][0]) / 2.0)

    def _all_values(self) -> np.ndarray:
        if self._cached_step == self._steps:
            return self._values
        q, qd = self._joint_angles(), self._joint_rates()
        pose = body_pose(self.p, q)
        pose_rate = pose_jacobian(self.p, q) @ qd
        t = self.torso
        fl, fr = self._force["l"], self._force["r"]
        self._values = np.concatenate([
            pose, pose_rate,
            [t.position.x, t.position.y, t.angle, t.velocity.x, t.velocity.y,
             t.angular_velocity],
            q, qd, self.applied,
            [fl[0], fl[1], self._contact["l"], fr[0], fr[1], self._contact["r"]],
            [self.splay_force(), fl[1] + fr[1]],
        ])
        self._cached_step = self._steps
        return self._values

    def read(self, names: Sequence[str]) -> np.ndarray:
        return self._all_values()[self._read_index(names)]

    def write(self, names: Sequence[str], values: np.ndarray) -> None:
        self.torque[self._write_index(names)] = values

    def jacobian(self, perceptions: Sequence[str], wrt: Sequence[str]) -> np.ndarray:
        q = self._joint_angles()
        angle_names = [f"{s}.angle" for s in self.stems]
        cols = []
        for w in wrt:
            if w not in angle_names:
                raise PlantError(f"biped2d jacobian: {w!r} is not a joint coordinate")
            cols.append(angle_names.index(w))
        pose_j = pose_jacobian(self.p, q)
        out = np.zeros((len(perceptions), len(wrt)))
        for i, name in enumerate(perceptions):
            if name in BODY_KINEMATICS:
                out[i] = pose_j[BODY_KINEMATICS.index(name), cols]
            elif name in angle_names:
                out[i] = [1.0 if angle_names.index(name) == c else 0.0 for c in cols]
            else:
                raise PlantError(f"biped2d jacobian: {name!r} is not a kinematic signal")
        return out

    def kinematics_at(self, perceptions: Sequence[str], offset: np.ndarray) -> np.ndarray:
        """Body pose relative to the feet and joint signals at the measured joint signals
        plus ``offset``."""
        q = self._joint_angles() + np.asarray(offset, dtype=float)
        values = dict(zip(BODY_KINEMATICS, body_pose(self.p, q), strict=True))
        values.update(zip(self.interface.joints, q, strict=True))
        try:
            return np.array([values[name] for name in perceptions])
        except KeyError as err:
            raise PlantError(f"biped2d: {err.args[0]!r} is not a kinematic signal") from None

    # events and bookkeeping ----------------------------------------------------
    def disturb(self, event: Disturbance) -> None:
        if event.target != "body":
            raise PlantError(f"biped2d disturbance target must be 'body', got {event.target!r}")
        v = tuple(float(x) for x in np.asarray(event.value, dtype=float).reshape(-1)[:2])
        if len(v) != 2:
            raise PlantError("biped2d body disturbances take a 2-vector [x, y]")
        if event.kind == "impulse":
            self.torso.apply_impulse_at_local_point(v, (0.0, 0.0))
        elif event.kind == "velocity":
            vel = self.torso.velocity
            self.torso.velocity = (vel.x + v[0], vel.y + v[1])
        elif event.kind == "force":
            self.held_force = v
        else:
            raise PlantError(f"biped2d does not support disturbance {event.kind!r}")

    def after_tick(self) -> None:
        values = self._all_values()
        t = self.torso
        if not np.all(np.isfinite(values)):
            raise PlantDiverged("non-finite biped state")
        if abs(t.velocity.x) + abs(t.velocity.y) > 100.0 or abs(t.angular_velocity) > 200.0:
            raise PlantDiverged("biped body speed beyond 100 m/s")
        height = float(t.position.y - GROUND_Y)
        self._min_height = min(self._min_height, height)
        self._max_angle = max(self._max_angle, abs(float(t.angle)))
        if not self.fell:
            reason = (
                "low" if height < self.p.fell_height
                else "tilt" if abs(t.angle) > self.p.fell_angle
                else "touch" if self._limb_touch
                else None
            )
            if reason is not None:
                self.fell = True
                self.fell_time = self.time
                self.fell_reason = reason
        self._splay_peak = max(self._splay_peak, abs(self.splay_force()) / self.weight)
        self._eq_peak = max(self._eq_peak, self.equalise_error_deg())

    def equalise_error_deg(self) -> float:
        """Largest |angle_k - angle_(k-1)| over the extra joints (k >= 3) of both legs."""
        n = self.p.joints_per_leg
        if n < 3:
            return 0.0
        q = self._joint_angles()
        worst = 0.0
        for k in range(len(LEGS)):
            for i in range(2, n):
                worst = max(worst, abs(q[k * n + i] - q[k * n + i - 1]))
        return math.degrees(worst)

    def metrics(self) -> dict[str, Any]:
        return {
            "fell": self.fell,
            "fell_time": self.fell_time,
            "fell_reason": self.fell_reason,
            "weight": self.weight,
            "splay_force_peak": self._splay_peak,
            "equalise_peak_error_deg": self._eq_peak,
            "min_height": self._min_height,
            "max_abs_angle": self._max_angle,
        }

    def render(self, size: tuple[int, int] | None = None,
               markers: Mapping[str, float] | None = None) -> np.ndarray:
        """Body and legs over the ground, the view following the body (no markers: the
        biped's references are heights and angles, not places)."""
        from hpct.backends.pymunk_world import draw_segments

        w, h = self.p.body_width / 2.0, self.p.body_height / 2.0
        corners = [tuple(self.torso.local_to_world(c))
                   for c in ((-w, -h), (w, -h), (w, h), (-w, h))]
        segments = [(corners[i], corners[(i + 1) % 4]) for i in range(4)]
        for leg in LEGS:
            for seg, length in zip(self.segments[leg], self.p.lengths(), strict=True):
                segments.append((tuple(seg.local_to_world((0.0, length / 2.0))),
                                 tuple(seg.local_to_world((0.0, -length / 2.0)))))
        x = float(self.torso.position.x)
        span = self.p.leg_length + self.p.body_height
        bounds = (x - span, GROUND_Y - 0.1, x + span, GROUND_Y + 2.0 * span - 0.1)
        ground = [((x - span, GROUND_Y), (x + span, GROUND_Y))]
        hw = (320, 320) if size is None else (size[1], size[0])
        if size is not None:  # the ground across the whole frame of a wider picture
            extra = span * max(1.0, size[0] / size[1])
            ground = [((x - 2 * extra, GROUND_Y), (x + 2 * extra, GROUND_Y))]
        return draw_segments(segments, bounds, guides=ground, size=hw)

    def close(self) -> None:
        self.space = None


SPEC = PlantSpec(
    backend="pymunk",
    model="biped2d",
    summary="planar biped: body on two legs of 2 or 3 joints, round feet with friction",
    params=BipedParams,
    describe=describe,
    factory="hpct.backends.pymunk_biped:Biped2D",
    default_physics_dt=0.001,
    task_metrics=task_metrics,
)
