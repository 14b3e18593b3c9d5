"""Planar n-joint arm (the paper's backhoe and its longer cousins) on pymunk.

Geometry. Joint 1 pivots link 1 (the boom) on a fixed base at ``base``; joint i pivots
link i on the far end of link i-1; link n is the bucket and its far end is the tip.
``a<i>`` (= ``joint<i>.angle``) is the relative ("exterior") angle at joint i: the angle of
link i measured from the direction of link i-1 (link 0 is the +x axis), counter-clockwise
positive, radians. With absolute link angles ``th_i = a_1 + ... + a_i``:

    bucket.reach = base_x + sum_i L_i cos th_i     (world x of the tip, m)
    bucket.lift  = base_y + sum_i L_i sin th_i     (world y of the tip, m)
    bucket.tilt  = th_n                            (inclination of the bucket, rad)

so d reach/d a_j = -sum_{i>=j} L_i sin th_i, d lift/d a_j = sum_{i>=j} L_i cos th_i,
d tilt/d a_j = 1 and d a_i/d a_j = [i == j]. The signals are these functions of the
measured joint angles; ``tip.x`` / ``tip.y`` are the simulated tip (the bucket body's
end) in the world, which the path metrics use.

Actuators: ``joint<i>.torque`` (N m, clipped to the joint's torque limit) and
``joint<i>.effort`` (a fraction of the torque limit, clipped to [-1, 1]); both add up.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from typing import Any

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
    check_finite,
    max_abs,
    maximum,
    minimum,
    rms,
)

GRAVITY = 9.81
_BACKHOE_LENGTHS = (2.5, 1.8, 0.7)
_BACKHOE_ANGLES_DEG = (40.0, -110.0, -50.0)


class ArmParams(PlantParams):
    """Parameters of the arm; lists have one entry per joint (boom first, bucket last)."""

    n: int = Field(3, ge=3, le=8, description="number of revolute joints (3 = backhoe)")
    lengths: tuple[float, ...] | None = Field(
        None,
        description="link lengths, m (default: boom 2.5, bucket 0.7, the middle links "
        "sharing 1.8 m for n=3 and 2.4 m otherwise)",
    )
    masses: tuple[float, ...] | None = Field(
        None, description="link masses, kg (default 20 kg/m of length, bucket 20 kg)"
    )
    base: tuple[float, float] = Field((0.0, 1.5), description="world position of joint 1, m")
    torque_limits: tuple[float, ...] | None = Field(
        None,
        description="|torque| limit per joint, N m (default: 3 x the gravity torque about "
        "that joint with the arm stretched out horizontally)",
    )
    joint_limits_deg: tuple[tuple[float, float], ...] | None = Field(
        None,
        description="[low, high] relative angle per joint, degrees (default: boom "
        "[-30, 85], others [-160, 160])",
    )
    initial_deg: tuple[float, ...] | None = Field(
        None,
        description="initial relative joint angles, degrees (default for n=3: 40, -110, "
        "-50; otherwise the middle joints share -110 deg)",
    )
    joint_damping: float | tuple[float, ...] = Field(
        0.0,
        description="viscous friction per joint (one value for all, or a list), N m s/rad; "
        "applied explicitly every physics step (keep damping * physics_dt well below the "
        "smallest link inertia about its joint)",
    )
    joint_damper: float | tuple[float, ...] = Field(
        0.0,
        description="pymunk DampedRotarySpring damping per joint (stiffness 0), N m s/rad. "
        "The constraint solver applies it every iteration, so when it is large against the "
        "two links' own inertias it resists relative motion far more than a viscous "
        "coefficient of that size (see docs/backhoe.md); stable at any value",
    )
    iterations: int = Field(30, ge=1, le=10_000, description="pymunk solver iterations")
    max_rate: float = Field(50.0, gt=0, description="|joint rate| beyond this is divergence")

    @model_validator(mode="after")
    def _sizes(self) -> ArmParams:
        for name in ("lengths", "masses", "torque_limits", "joint_limits_deg", "initial_deg"):
            value = getattr(self, name)
            if value is not None and len(value) != self.n:
                raise ValueError(f"{name} has {len(value)} entries; n is {self.n}")
        for name in ("lengths", "masses", "torque_limits"):
            value = getattr(self, name)
            if value is not None and min(value) <= 0:
                raise ValueError(f"{name} must be positive")
        for name in ("joint_damping", "joint_damper"):
            value = getattr(self, name)
            if isinstance(value, tuple) and len(value) != self.n:
                raise ValueError(f"{name} has {len(value)} entries; n is {self.n}")
            if min(np.atleast_1d(np.asarray(value, dtype=float))) < 0:
                raise ValueError(f"{name} must not be negative")
        for lo, hi in self.joint_limits_deg or ():
            if lo >= hi:
                raise ValueError(f"joint limit [{lo}, {hi}] needs low < high")
        return self

    # resolved values ---------------------------------------------------------------
    def link_lengths(self) -> np.ndarray:
        if self.lengths is not None:
            return np.array(self.lengths, dtype=float)
        if self.n == 3:
            return np.array(_BACKHOE_LENGTHS)
        middle = [2.4 / (self.n - 2)] * (self.n - 2)
        return np.array([2.5, *middle, 0.7])

    def link_masses(self) -> np.ndarray:
        if self.masses is not None:
            return np.array(self.masses, dtype=float)
        m = 20.0 * self.link_lengths()
        m[-1] = 20.0
        return m

    def limits_torque(self) -> np.ndarray:
        if self.torque_limits is not None:
            return np.array(self.torque_limits, dtype=float)
        lengths, masses = self.link_lengths(), self.link_masses()
        out = np.empty(self.n)
        for j in range(self.n):
            ends = np.concatenate([[0.0], np.cumsum(lengths[j:])])
            centres = (ends[:-1] + ends[1:]) / 2.0
            out[j] = 3.0 * GRAVITY * float(np.dot(masses[j:], centres))
        return out

    def limits_joint(self) -> np.ndarray:
        if self.joint_limits_deg is not None:
            return np.radians(np.array(self.joint_limits_deg, dtype=float))
        lim = np.array([[-160.0, 160.0]] * self.n)
        lim[0] = [-30.0, 85.0]
        return np.radians(lim)

    def initial(self) -> np.ndarray:
        if self.initial_deg is not None:
            return np.radians(np.array(self.initial_deg, dtype=float))
        if self.n == 3:
            return np.radians(np.array(_BACKHOE_ANGLES_DEG))
        middle = [-110.0 / (self.n - 2)] * (self.n - 2)
        return np.radians(np.array([40.0, *middle, -50.0]))

    def damping(self) -> np.ndarray:
        return np.broadcast_to(np.asarray(self.joint_damping, dtype=float), (self.n,)).copy()

    def dampers(self) -> np.ndarray:
        return np.broadcast_to(np.asarray(self.joint_damper, dtype=float), (self.n,)).copy()


# ------------------------------------------------------------------ kinematics (numpy)


def forward(q: np.ndarray, lengths: np.ndarray,
            base: Sequence[float] | np.ndarray) -> np.ndarray:
    """(reach, lift, tilt) of the tip for relative joint angles q."""
    th = np.cumsum(q)
    return np.array([
        base[0] + float(np.dot(lengths, np.cos(th))),
        base[1] + float(np.dot(lengths, np.sin(th))),
        float(th[-1]),
    ])


def task_jacobian(q: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """d(reach, lift, tilt)/d q, shape (3, n)."""
    th = np.cumsum(q)
    xs = lengths * np.cos(th)
    ys = lengths * np.sin(th)
    tail_x = np.cumsum(xs[::-1])[::-1]  # sum_{i>=j}
    tail_y = np.cumsum(ys[::-1])[::-1]
    return np.vstack([-tail_y, tail_x, np.ones_like(q)])


def joint_names(n: int) -> tuple[str, ...]:
    return tuple(f"joint{i}.angle" for i in range(1, n + 1))


def describe(p: ArmParams) -> Interface:
    n = p.n
    joints = joint_names(n)
    rates = tuple(f"joint{i}.rate" for i in range(1, n + 1))
    exterior = tuple(f"a{i}" for i in range(1, n + 1))
    task = ("bucket.reach", "bucket.lift", "bucket.tilt")
    return Interface(
        signals=joints + rates + exterior + task
        + ("bucket.reach_rate", "bucket.lift_rate", "bucket.tilt_rate", "tip.x", "tip.y"),
        actuators=tuple(f"joint{i}.torque" for i in range(1, n + 1))
        + tuple(f"joint{i}.effort" for i in range(1, n + 1)),
        kinematics=task + exterior + joints,
        joints=joints,
        joint_rates=rates,
        disturbances={"force": {"bucket": 2}, "impulse": {"bucket": 2}},
        metrics=("max_torque_fraction", "tip_travel"),
        task_metrics=TASK_METRICS,
        records=("tip.x", "tip.y", "bucket.tilt", *exterior),
    )


# ------------------------------------------------------------------ task metrics (numpy)

TASK_METRICS = (
    "path_max_deviation", "path_rms_deviation", "tilt_max_error_deg",
    "equalise_max_error_deg", "dlift_djoint2_min", "dlift_djoint2_max",
)


def path_deviation(tip: np.ndarray, reach: np.ndarray, lift: np.ndarray) -> np.ndarray:
    """Distance of each tip point (T, 2) from the straight line the reference (reach, lift)
    traverses: through its first point and the point farthest from that. A line, not a
    segment: lag or overshoot along it is tracking, not deviation from the path. From the
    first point itself when the reference stands still."""
    ref = np.stack([reach, lift], axis=1)
    a = ref[0]
    b = ref[int(np.argmax(np.linalg.norm(ref - a, axis=1)))]
    ab, rel = b - a, tip - a
    length = float(np.linalg.norm(ab))
    if length < 1e-9:
        return np.asarray(np.linalg.norm(rel, axis=1))
    return np.asarray(np.abs(ab[0] * rel[:, 1] - ab[1] * rel[:, 0]) / length)


def dlift_djoint2(q: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """d lift / d a_2 = sum_{i>=2} L_i cos th_i for each row of joint angles q (T, n)."""
    th = np.cumsum(q, axis=1)
    return np.asarray(np.cos(th[:, 1:]) @ lengths[1:])


def equaliser_errors_deg(trace: TaskTrace, n: int) -> list[np.ndarray]:
    """r - p (degrees) of every controller perceiving a combination of two or more joint
    angles (``a<i>`` or ``joint<i>.angle``): the equalisers, such as a3 - k a2."""
    angles = {f"a{i}" for i in range(1, n + 1)} | set(joint_names(n))
    return [np.degrees(c.reference - c.perception) for c in trace.controllers.values()
            if len(c.perceive) >= 2 and set(c.perceive) <= angles]


def task_metrics(trace: TaskTrace) -> dict[str, Any]:
    """Over the window, against the references of the controllers perceiving exactly
    bucket.reach, bucket.lift and bucket.tilt (None where a controller is missing): the
    tip's distance from the reference's straight path, the bucket's tilt error, the
    equalisers' largest error, and the range of d lift / d a_2."""
    p = trace.params
    assert isinstance(p, ArmParams)
    s, refs = trace.signals, trace.references
    dev = None
    if "bucket.reach" in refs and "bucket.lift" in refs and len(trace):
        tip = np.stack([s["tip.x"], s["tip.y"]], axis=1)
        dev = path_deviation(tip, refs["bucket.reach"], refs["bucket.lift"])
    tilt = refs.get("bucket.tilt")
    tilt_err = None if tilt is None else np.degrees(s["bucket.tilt"] - tilt)
    peaks = [x for e in equaliser_errors_deg(trace, p.n) if (x := max_abs(e)) is not None]
    dlift = dlift_djoint2(np.stack([s[f"a{i}"] for i in range(1, p.n + 1)], axis=1),
                          p.link_lengths())
    return {
        "path_max_deviation": max_abs(dev),
        "path_rms_deviation": rms(dev),
        "tilt_max_error_deg": max_abs(tilt_err),
        "equalise_max_error_deg": max(peaks) if peaks else None,
        "dlift_djoint2_min": minimum(dlift),
        "dlift_djoint2_max": maximum(dlift),
    }


# ------------------------------------------------------------------ plant


class Arm(Plant[ArmParams]):
    """The arm in a pymunk space; torques are assigned before every physics step."""

    def __init__(self, params: ArmParams, physics_dt: float, *,
                 spec: PlantSpec[ArmParams] | None = None, gui: bool = False) -> None:
        super().__init__(params, physics_dt, spec=spec, gui=gui)
        p: ArmParams = params
        self.n = p.n
        self.lengths = p.link_lengths()
        self.masses = p.link_masses()
        self.base = np.array(p.base, dtype=float)
        self.tau_max = p.limits_torque()
        names = self.interface.readable
        self._rows = NameIndex(names, self.spec.key, "signal")
        self._cols = NameIndex(self.interface.actuators, self.spec.key, "actuator")
        self._kin_index = {name: i for i, name in enumerate(self.interface.kinematics)}
        self._joint_index = {name: i for i, name in enumerate(self.interface.joints)}

    # -- world
    def reset(self, seed: int) -> None:
        from hpct.backends.pymunk_world import new_space, pymunk, rod_moment

        pm = pymunk()
        p: ArmParams = self.params
        self.time = 0.0
        self.space = new_space(-GRAVITY, p.iterations)
        self.bodies: list[Any] = []
        q0 = p.initial()
        th = np.cumsum(q0)
        group = pm.ShapeFilter(group=1)
        joint_at = self.base.copy()
        prev = self.space.static_body
        lim = p.limits_joint()
        self._damping = p.damping()
        self._damped = bool(np.any(self._damping > 0))
        dampers = p.dampers()
        for i in range(self.n):
            length, mass = float(self.lengths[i]), float(self.masses[i])
            direction = np.array([math.cos(th[i]), math.sin(th[i])])
            body = pm.Body(mass, rod_moment(mass, length))
            body.position = tuple(joint_at + direction * length / 2.0)
            body.angle = float(th[i])
            shape = pm.Segment(body, (-length / 2.0, 0.0), (length / 2.0, 0.0), 0.05)
            shape.filter = group
            pivot = pm.PivotJoint(prev, body, tuple(joint_at))
            pivot.collide_bodies = False
            limit = pm.RotaryLimitJoint(prev, body, float(lim[i, 0]), float(lim[i, 1]))
            limit.collide_bodies = False
            self.space.add(body, shape, pivot, limit)
            if dampers[i] > 0:
                damper = pm.DampedRotarySpring(prev, body, 0.0, 0.0, float(dampers[i]))
                self.space.add(damper)
            self.bodies.append(body)
            prev = body
            joint_at = joint_at + direction * length
        self._cmd = np.zeros(2 * self.n)
        self._force = np.zeros(2)
        self._values: np.ndarray | None = None
        self._peak_tau = 0.0
        self._travel = 0.0
        self._last_tip: np.ndarray | None = None

    def _tip_world(self) -> np.ndarray:
        body = self.bodies[-1]
        x, y = body.local_to_world((float(self.lengths[-1]) / 2.0, 0.0))
        return np.array([x, y])

    def torques(self) -> np.ndarray:
        """Joint torques applied on the next step (after clipping), N m."""
        effort = np.clip(self._cmd[self.n:], -1.0, 1.0) * self.tau_max
        return np.clip(self._cmd[: self.n] + effort, -self.tau_max, self.tau_max)

    def step(self) -> None:
        tau = self.torques()
        if self._damped:  # viscous joint friction, explicit at the physics step
            w = np.array([b.angular_velocity for b in self.bodies])
            tau = tau - self._damping * np.diff(w, prepend=0.0)
        net = tau.copy()
        net[:-1] -= tau[1:]  # reaction of joint i+1 on link i
        for body, t in zip(self.bodies, net, strict=True):
            body.torque = float(t)
        if np.any(self._force):
            self.bodies[-1].apply_force_at_world_point(
                tuple(self._force), tuple(self._tip_world())
            )
        self.space.step(self.physics_dt)
        self.time += self.physics_dt
        self._values = None

    # -- signals
    def _angles(self) -> tuple[np.ndarray, np.ndarray]:
        th = np.array([b.angle for b in self.bodies])
        w = np.array([b.angular_velocity for b in self.bodies])
        return np.diff(th, prepend=0.0), np.diff(w, prepend=0.0)

    def _all(self) -> np.ndarray:
        if self._values is None:
            q, qd = self._angles()
            task = forward(q, self.lengths, self.base)
            task_rate = task_jacobian(q, self.lengths) @ qd
            self._values = np.concatenate([q, qd, q, task, task_rate, self._tip_world()])
        return self._values

    def read(self, names: Sequence[str]) -> np.ndarray:
        return self._all()[self._rows(names)]

    def write(self, names: Sequence[str], values: np.ndarray) -> None:
        self._cmd[self._cols(names)] = values

    def jacobian(self, perceptions: Sequence[str], wrt: Sequence[str]) -> np.ndarray:
        """Analytic d(kinematic)/d(joint angle) at the measured angles."""
        q, _ = self._angles()
        full = np.vstack([task_jacobian(q, self.lengths), np.eye(self.n), np.eye(self.n)])
        try:
            rows = [self._kin_index[k] for k in perceptions]
            cols = [self._joint_index[k] for k in wrt]
        except KeyError as err:
            raise PlantError(
                f"{self.spec.key}: {err.args[0]!r} is not a kinematic function or joint"
            ) from None
        return full[np.ix_(rows, cols)]

    def kinematics_at(self, perceptions: Sequence[str], offset: np.ndarray) -> np.ndarray:
        """Tip pose and joint angles at the measured angles plus ``offset``."""
        q = self._angles()[0] + np.asarray(offset, dtype=float)
        full = np.concatenate([forward(q, self.lengths, self.base), q, q])
        try:
            return full[[self._kin_index[k] for k in perceptions]]
        except KeyError as err:
            raise PlantError(
                f"{self.spec.key}: {err.args[0]!r} is not a kinematic function"
            ) from None

    def disturb(self, event: Disturbance) -> None:
        if event.target != "bucket":
            raise PlantError(f"{self.spec.key}: unknown disturbance target {event.target!r}")
        value = np.asarray(event.value, dtype=float).reshape(2)
        if event.kind == "force":
            self._force = value.copy()
        elif event.kind == "impulse":
            self.bodies[-1].apply_impulse_at_world_point(
                tuple(value), tuple(self._tip_world())
            )
            self._values = None
        else:
            raise PlantError(f"{self.spec.key} does not support disturbance {event.kind!r}")

    # -- metrics
    def after_tick(self) -> None:
        q, qd = self._angles()
        check_finite(np.concatenate([q, qd]), "joint state")
        if np.max(np.abs(qd)) > self.params.max_rate:
            raise PlantDiverged(f"joint rate beyond {self.params.max_rate} rad/s")
        tip = self._tip_world()
        if self._last_tip is not None:
            self._travel += float(np.linalg.norm(tip - self._last_tip))
        self._last_tip = tip
        self._peak_tau = max(self._peak_tau, float(np.max(np.abs(self.torques()) / self.tau_max)))

    def metrics(self) -> dict[str, Any]:
        return {"max_torque_fraction": self._peak_tau, "tip_travel": self._travel}

    def render(self, size: tuple[int, int] | None = None,
               markers: Mapping[str, float] | None = None) -> np.ndarray:
        """The links; with ``bucket.reach`` and ``bucket.lift`` markers, the commanded tip
        as a red cross and the path commanded so far as a thin red line."""
        from hpct.backends.pymunk_world import draw_segments

        marks = markers or {}
        guides: list[tuple[tuple[float, float], tuple[float, float]]] = []
        target: list[tuple[float, float]] = []
        if "bucket.reach" in marks and "bucket.lift" in marks:
            point = (float(marks["bucket.reach"]), float(marks["bucket.lift"]))
            path = self.__dict__.setdefault("_commanded_path", [])  # drawing only
            if not path or math.dist(path[-1], point) > 1e-3:
                path.append(point)
            guides = list(itertools.pairwise(path))
            target = [point]

        points = [tuple(self.base)]
        points += [tuple(b.local_to_world((float(L) / 2.0, 0.0)))
                   for b, L in zip(self.bodies, self.lengths, strict=True)]
        segments = list(itertools.pairwise(points))
        reach = float(np.sum(self.lengths))
        bounds = (self.base[0] - 1.0, self.base[1] - reach - 0.5,
                  self.base[0] + reach + 0.5, self.base[1] + reach + 0.5)
        hw = (320, 320) if size is None else (size[1], size[0])
        return draw_segments(segments, bounds, guides=guides, size=hw, marks=target)


SPEC = PlantSpec(
    backend="pymunk",
    model="arm",
    summary="planar n-joint arm with a bucket (backhoe for n=3): torque-driven joints, "
    "kinematic reach/lift/tilt with analytic jacobians",
    params=ArmParams,
    describe=describe,
    factory="hpct.backends.pymunk_arm:Arm",
    default_physics_dt=0.001,
    task_metrics=task_metrics,
)
# a plant built directly (not through the registry) is built for this spec
Arm.default_spec = SPEC
