"""The legged robot on pybullet (plant ``pybullet:legged``).

A box body carried by N legs (N even, 4 to 12), each with shoulder yaw, shoulder pitch and
knee joints driven by torque. Geometry, leg numbering and joint sign conventions are in
:mod:`hpct.backends.pybullet_world`; the ground is built by
:mod:`hpct.backends.pybullet_terrain`.

Perceptions. ``body.height`` is the height of the body's origin above the ground directly
below it (a sensed quantity, not kinematic; with ``height_sensing: feet``, its distance
from the plane of the feet, from the joint angles). The other five body perceptions come from
forward kinematics of the joint angles of the legs that are still attached, in the body
frame, never from world foot positions:

* ``body.pitch`` / ``body.roll``: attitude of the body relative to the least-squares plane
  through the feet (``plane: footholds``: every foot where it is down or was last down);
  pitch is a right-handed turn about the body's y axis (nose down positive), roll about
  its x axis (left side up positive).
* ``body.yaw``: heading of the body relative to the footprint, where the footprint's
  heading is the 2D rotation that best fits the nominal stance footprint onto the current
  feet (Kabsch); counter-clockwise positive.
* ``body.surge`` / ``body.sway``: forward / leftward offset of the body's origin from the
  footprint centre (the centroid of the attached feet), in footprint axes. When a leg is
  removed the centroid moves toward the remaining feet, so holding surge and sway at zero
  carries the body over its new support polygon.

Joint signals ``leg<i>.<yaw|pitch|knee>.angle`` and ``.rate``; actuators
``leg<i>.<joint>.torque`` (N m, clipped to the joint's torque limit).
"""

from __future__ import annotations

import contextlib
import functools
import math
import struct
from collections.abc import Hashable, Mapping, Sequence
from typing import Any, Literal

import numpy as np
from pydantic import Field, field_validator, model_validator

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
from hpct.backends.legged_navigation import (
    FOOD_METRICS,
    FOOD_SIGNALS,
    LANDMARK_METRICS,
    Food,
    Targets,
    landmark_signals,
    scatter,
)
from hpct.backends.legged_walking import (
    TERRAIN_METRICS,
    WALKING_METRICS,
    centroid_drift,
    climbed,
    cost_of_transport,
    stairs_cleared,
    touchdown_error,
    touchdowns,
    turn_radius,
    walking_metrics,
)
from hpct.backends.pybullet_world import JOINTS, LegGeometry, feet, stance_for_height

BODY = ("body.height", "body.pitch", "body.roll", "body.yaw", "body.surge", "body.sway")
EXTRA = ("body.tilt", "body.x", "body.y", "body.z", "body.heading",
         "body.vx", "body.vy", "body.vz")
# the body's velocity over the ground in its own axes, from the joint rates of the feet
# that bear load (odometry, not the simulator's truth)
GROUND = ("body.ground_vx", "body.ground_vy", "body.ground_yaw_rate")
FOOT = ("foot.x", "foot.y", "foot.z")
MIN_LEGS_ATTACHED = 3  # remove_leg never leaves fewer (hpct validate checks it too)


def foot_names(legs: int) -> tuple[str, ...]:
    return tuple(f"leg{i}.{f}" for i in range(legs) for f in FOOT)


def _foot(name: str) -> tuple[int, int]:
    """(leg, axis index) of a ``leg<i>.foot.<x|y|z>`` signal."""
    leg_part, _, axis = name.rpartition(".")
    return int(leg_part.removeprefix("leg").removesuffix(".foot")), "xyz".index(axis)


def contact_names(legs: int) -> tuple[str, ...]:
    """Per leg, in blocks: ``contact`` (0/1), ``load`` (N) and ``load_excess`` (N, see
    :func:`load_excess`)."""
    return tuple(f"leg{i}.{part}" for part in ("contact", "load", "load_excess")
                 for i in range(legs))


def load_excess(xy: np.ndarray, load: np.ndarray) -> np.ndarray:
    """The part of each foot's load that a load varying linearly over the footprint does
    not explain (N): the residual of the least-squares fit ``load ~ a + b x + c y`` over
    these feet (x, y rows). It has no total, and no moment about any point: the loads
    minus it have the same total and centre of pressure, shared as evenly as they can
    be. The load the statics of a rigid body leave undetermined (a fourth foot or more
    down); zero for three feet or fewer."""
    if len(load) < 4:
        return np.zeros(len(load))
    a = np.column_stack([np.ones(len(load)), xy])
    coef, *_ = np.linalg.lstsq(a, load, rcond=None)
    return load - a @ coef


def attached_names(legs: int) -> tuple[str, ...]:
    """1 while the leg is attached, 0 once ``remove_leg`` took it (a presence switch)."""
    return tuple(f"leg{i}.attached" for i in range(legs))


# a reused world needs the body this far above the ground at the start (Bullet's contact
# breaking threshold is 0.02 m)
START_CLEARANCE = 0.05
MAX_HEIGHTFIELD_CELLS = 1_000_000  # rough terrain: (rough_size / rough_cell + 1)^2


class LeggedParams(PlantParams):
    legs: int = Field(4, ge=4, le=12, description="number of legs (even, 4 to 12)")
    body_length: float = Field(0.5, gt=0, description="body length along x, m")
    body_width: float = Field(0.3, gt=0, description="body width along y, m")
    body_thickness: float = Field(0.08, gt=0, description="body thickness, m")
    body_mass: float = Field(8.0, gt=0, description="body mass, kg")
    hip_mass: float = Field(0.1, gt=0, description="mass of each shoulder (yaw) link, kg")
    thigh_length: float = Field(0.16, gt=0, description="hip to knee, m")
    thigh_mass: float = Field(0.5, gt=0, description="kg")
    shin_length: float = Field(0.26, gt=0, description="knee to foot centre, m")
    shin_mass: float = Field(0.3, gt=0, description="kg")
    foot_radius: float = Field(0.02, gt=0, description="radius of the spherical foot, m")
    foot_friction: float = Field(1.0, ge=0, description="lateral friction of the feet")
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
    joint_damping: float = Field(0.02, ge=0, description="passive joint damping, N m s/rad")
    armature: float = Field(
        0.02, ge=0, description="reflected rotor inertia of each joint's motor, kg m^2 "
        "(added to the inertia of the link it turns, on every axis)",
    )
    start_height: float = Field(
        0.18, gt=0, description="initial crouch: body height with vertical shins, m"
    )
    footprint_height: float = Field(
        0.30, gt=0, description="body height of the vertical-shin stance whose footprint "
        "is the nominal one body.yaw is fitted against, m",
    )
    start_yaw: float = Field(0.0, description="initial world heading, rad")
    terrain: Literal["flat", "rough", "stairs"] = Field("flat", description="ground kind")
    ground_friction: float = Field(1.0, ge=0, description="lateral friction of the ground")
    rough_amplitude: float = Field(
        0.04, ge=0, description="rough: heights uniform in [-a, a], m"
    )
    rough_cell: float = Field(0.15, gt=0, description="rough: heightfield grid spacing, m")
    rough_size: float = Field(8.0, gt=0, description="rough: side of the square field, m")
    stairs_start: float = Field(0.8, description="stairs: x of the first riser, m")
    stairs_riser: float = Field(0.04, gt=0, description="stairs: step height, m")
    stairs_tread: float = Field(0.3, gt=0, description="stairs: step depth, m")
    stairs_count: int = Field(5, ge=1, le=1000, description="stairs: number of steps")
    stairs_width: float = Field(2.0, gt=0, description="stairs: width along y, m")
    stairs_landing: float | None = Field(
        None, gt=0, description="stairs up: length of the landing at the top, m (default "
        "three treads)",
    )
    stairs_direction: Literal["up", "down"] = Field(
        "up", description="stairs: `up` from the ground to a landing, or `down` from a "
        "landing (the robot starts on it) to the ground",
    )
    kinematic_errors: tuple[tuple[float, float], ...] = Field(
        (), max_length=12, description="errors of the robot's own kinematic model: per leg, "
        "(thigh, shin) as fractions, the model assuming (1 + e) x the real length; every "
        "perception, jacobian and odometry computed from the joint angles uses the model "
        "(body.height from the range sensor does not). Empty: the model is exact",
    )
    fall_tilt_deg: float = Field(45.0, gt=0, description="tilt counted as a fall, degrees")
    drop_removed_legs: bool = Field(
        True, description="remove_leg: drop a loose copy of the leg (seen in videos)"
    )
    solver_iterations: int = Field(50, ge=1, le=10_000,
                                   description="Bullet constraint solver iterations")
    stance: Literal["attached", "sensed"] = Field(
        "attached", description="feet the body perceptions are fitted over: every attached "
        "foot, or only those sensed bearing load (for walking)",
    )
    contact_on: float = Field(
        4.0, gt=0, description="foot load above which a foot counts as down, N"
    )
    contact_off: float = Field(
        1.0, ge=0, description="foot load below which a foot counts as lifted, N "
        "(hysteresis with contact_on)",
    )
    contact_release: float = Field(
        0.05, ge=0, description="a foot counts as lifted only after its load has stayed "
        "below contact_off this long, s (debounce, as for a foot switch)",
    )
    plane: Literal["support", "footholds"] = Field(
        "support", description="the plane body.pitch and body.roll are measured against "
        "(and body.height with height_sensing: feet): through the feet that are down "
        "(three or more, else every attached foot), or through every attached foot where "
        "it is down or was last down (footholds: it does not jump when a foot lifts)",
    )
    foothold_blend: float | None = Field(
        None, gt=0, le=10.0, description="plane: footholds: a foot that touches down moves "
        "into the plane from where it was last down to where it now stands over this "
        "long, s (so a landing higher or lower moves the plane over that time, not in "
        "one tick); unset: at once",
    )
    height_sensing: Literal["ground", "feet"] = Field(
        "ground", description="body.height: above the ground directly below the body (a "
        "range sensor), or above the plane of the feet the pose is fitted over (from the "
        "joint angles; on stairs it does not jump as the body passes a riser)",
    )
    odometry_filter: float = Field(
        0.1, ge=0, description="time constant of the low-pass filter on the ground "
        "velocity perceptions body.ground_*, s",
    )
    odometry_weights: Literal["equal", "load"] = Field(
        "equal", description="weights of the support feet in the odometry fit: equal, or "
        "each foot's sensed load (a foot being lifted or set down, still counted in "
        "contact by the debounce, bears little and counts little)",
    )

    food: Food | None = Field(
        None, description="food blobs scattered from the seed (senses food.bearing, "
        "food.distance, food.ahead, food.visible)",
    )
    landmarks: tuple[tuple[float, float], ...] = Field(
        (), max_length=100, description="landmark positions (x, y) in the world, m "
        "(senses landmark<k>.bearing, .distance, .ahead)",
    )
    landmark_radius: float = Field(
        0.3, gt=0, le=100.0, description="a landmark counts as reached within this "
        "horizontal distance of the body centre, m",
    )

    @field_validator("legs")
    @classmethod
    def _even(cls, v: int) -> int:
        if v % 2:
            raise ValueError(f"legs must be even (pairs), got {v}")
        return v

    @model_validator(mode="after")
    def _ranges(self) -> LeggedParams:
        cells = (round(self.rough_size / self.rough_cell) + 1) ** 2
        if self.terrain == "rough" and cells > MAX_HEIGHTFIELD_CELLS:
            raise ValueError(f"rough_size / rough_cell gives a heightfield of {cells:.3g} "
                             f"cells (limit {MAX_HEIGHTFIELD_CELLS:,}): raise rough_cell or "
                             "lower rough_size")
        if self.kinematic_errors and len(self.kinematic_errors) != self.legs:
            raise ValueError(f"kinematic_errors needs one (thigh, shin) pair per leg "
                             f"({self.legs}), got {len(self.kinematic_errors)}")
        if any(e <= -1.0 for pair in self.kinematic_errors for e in pair):
            raise ValueError("kinematic_errors must be above -1 (a length stays positive)")
        if self.contact_off >= self.contact_on:
            raise ValueError("contact_off must be below contact_on")
        for name in ("yaw_limits", "pitch_limits", "knee_limits"):
            lo, hi = getattr(self, name)
            if lo >= hi:
                raise ValueError(f"{name} needs low < high, got {[lo, hi]}")
        return self


def geometry(p: LeggedParams) -> LegGeometry:
    return LegGeometry(
        legs=p.legs,
        body_size=(p.body_length, p.body_width, p.body_thickness),
        body_mass=p.body_mass,
        hip_mass=p.hip_mass,
        thigh_length=p.thigh_length,
        thigh_mass=p.thigh_mass,
        shin_length=p.shin_length,
        shin_mass=p.shin_mass,
        foot_radius=p.foot_radius,
        leg_span=p.leg_span,
        limits=(p.yaw_limits, p.pitch_limits, p.knee_limits),
        torque_limits=(p.yaw_torque, p.pitch_torque, p.knee_torque),
        joint_damping=p.joint_damping,
        armature=p.armature,
    )


def joint_names(legs: int) -> tuple[str, ...]:
    return tuple(f"leg{i}.{j}" for i in range(legs) for j in JOINTS)


def target_signals(p: LeggedParams) -> tuple[str, ...]:
    """The senses of food and landmarks (see :mod:`hpct.backends.legged_navigation`)."""
    return (FOOD_SIGNALS if p.food is not None else ()) + landmark_signals(len(p.landmarks))


def target_metrics(p: LeggedParams) -> tuple[str, ...]:
    names = (FOOD_METRICS if p.food is not None else ()) \
        + (LANDMARK_METRICS if p.landmarks else ())
    return tuple(dict.fromkeys(names))


def stance(p: LeggedParams) -> tuple[Kinematics, list[float], int]:
    """The kinematics, the joint angles of the vertical-shin stance at
    ``footprint_height`` (the nominal footprint) and the joints per leg."""
    g = geometry(p)
    pitch0, knee0 = stance_for_height(g, p.footprint_height)
    angles = np.tile([0.0, pitch0, knee0], (p.legs, 1))
    kin = Kinematics(g, feet(g, angles)[:, :2].copy(), p.kinematic_errors)  # its own model
    return kin, angles.ravel().tolist(), 3


def describe(p: LeggedParams, joints: tuple[str, ...] | None = None) -> Interface:
    """The interface; ``joints`` (``leg<i>.<joint>``, leg by leg) default to the built-in
    robot's."""
    joints = joint_names(p.legs) if joints is None else joints
    per_joint = tuple(f"{j}.{part}" for j in joints for part in ("angle", "rate"))
    return Interface(
        signals=BODY + per_joint + EXTRA + GROUND + foot_names(p.legs)
        + contact_names(p.legs) + attached_names(p.legs) + target_signals(p),
        actuators=tuple(f"{j}.torque" for j in joints),
        kinematics=BODY + foot_names(p.legs),
        joints=joints,
        joint_rates=tuple(f"{j}.rate" for j in joints),
        disturbances={
            "impulse": {"body": 3},
            "velocity": {"body": 3, "body.angular": 3},
            "force": {"body": 3},
            "displace": {"body": 3},
            "remove_leg": {f"leg{i}": 0 for i in range(p.legs)},
        },
        metrics=("fell", "fell_time", "max_tilt_deg", "min_height", "final_height",
                 "legs_removed", *target_metrics(p)),
        task_metrics=TASK_METRICS,
        records=("body.height", "body.pitch", "body.roll", "body.tilt", "body.x", "body.y",
                 "body.z", "body.heading")
        + tuple(f"{j}.rate" for j in joints)
        + (contact_names(p.legs)[:p.legs] + foot_names(p.legs) if p.stance == "sensed"
           else ()),
        stance=functools.partial(stance, p),
    )


TASK_METRICS = ("max_rel_tilt_deg", "max_world_tilt_deg", "height_rms_error", "max_height_error",
                *WALKING_METRICS,
                *TERRAIN_METRICS)


def task_metrics(trace: TaskTrace, joints: tuple[str, ...] | None = None,
                 limits: np.ndarray | None = None, mass: float | None = None
                 ) -> dict[str, Any]:
    """Over the window: the largest tilt relative to the plane of the feet (the angle
    between the body's z axis and the plane's normal, from pitch and roll, as the robot
    perceives them), the largest world tilt (the simulator's truth), and the RMS and
    largest error of ``body.height`` against the height controller's reference (None
    without a controller perceiving exactly ``body.height``); the walking metrics with
    ``joints``, ``limits`` and ``mass`` as :func:`_walking` takes them."""
    pitch, roll = trace.signals["body.pitch"], trace.signals["body.roll"]
    rel = np.degrees(np.arccos(np.clip(np.cos(pitch) * np.cos(roll), -1.0, 1.0)))
    ref = trace.references.get("body.height")
    err = None if ref is None else trace.signals["body.height"] - ref
    world = trace.signals.get("body.tilt")
    return {"max_rel_tilt_deg": maximum(rel),
            "max_world_tilt_deg": None if world is None else maximum(np.degrees(world)),
            "height_rms_error": rms(err),
            "max_height_error": max_abs(err), **_walking(trace, joints, limits, mass),
            **_terrain(trace)}


def _terrain(trace: TaskTrace) -> dict[str, Any]:
    """``climbed`` (m, from the body's world height) and ``stairs_cleared`` (on stairs
    only, else None); see :mod:`hpct.backends.legged_walking`."""
    p = trace.params
    assert isinstance(p, LeggedParams)
    sig = trace.signals
    z, x = sig.get("body.z"), sig.get("body.x")
    edges = [p.stairs_start + k * p.stairs_tread for k in range(p.stairs_count)]
    return {"climbed": None if z is None else climbed(z),
            "stairs_cleared": stairs_cleared(x, edges)
            if x is not None and p.terrain == "stairs" else None}


def _walking(trace: TaskTrace, joints: tuple[str, ...] | None = None,
             limits: np.ndarray | None = None, mass: float | None = None) -> dict[str, Any]:
    """The walking metrics (see :mod:`hpct.backends.legged_walking`); steps and
    touchdown_error need sensed stance (``stance: sensed``), else they are None.
    ``joints``, their torque ``limits`` and the robot's ``mass`` default to the built-in
    robot's."""
    p = trace.params
    assert isinstance(p, LeggedParams)
    sig = trace.signals
    if "body.x" not in sig:  # a trace recorded without the body's track
        return dict.fromkeys(WALKING_METRICS)
    out: dict[str, Any] = walking_metrics(trace.time, sig["body.x"], sig["body.y"],
                                          sig["body.heading"], trace.control_dt)
    if joints is None:
        joints = joint_names(p.legs)
        limits = np.tile(np.array(geometry(p).torque_limits), p.legs)
        mass = geometry(p).total_mass()
    assert limits is not None and mass is not None
    torques = np.stack([trace.commands[f"{j}.torque"] for j in joints
                        if f"{j}.torque" in trace.commands] or [np.zeros(len(trace))])
    rates = np.stack([sig[f"{j}.rate"] for j in joints if f"{j}.torque" in trace.commands]
                     or [np.zeros(len(trace))])
    limit = np.asarray(limits, dtype=float)[:len(torques), None]
    torques = np.clip(torques, -limit, limit)  # what the motors could deliver
    out["cost_of_transport"] = cost_of_transport(torques, rates, trace.control_dt,
                                                 mass, out["distance"])
    out["turn_radius"] = turn_radius(sig["body.x"], sig["body.y"])
    out["centroid_drift"] = centroid_drift(sig["body.x"], sig["body.y"])
    if p.stance != "sensed" or len(trace) < 2:
        out.update(steps=None, touchdown_error=None)
        return {k: out[k] for k in WALKING_METRICS}
    events = touchdowns([sig[f"leg{i}.contact"] for i in range(p.legs)])
    by_signal = {next(iter(c.perceive)): c for c in trace.controllers.values()
                 if len(c.perceive) == 1}
    targets, feet_xy = [], []
    for i in range(p.legs):
        cx, cy = by_signal.get(f"leg{i}.foot.x"), by_signal.get(f"leg{i}.foot.y")
        targets.append(None if cx is None or cy is None else (cx.reference, cy.reference))
        feet_xy.append((sig[f"leg{i}.foot.x"], sig[f"leg{i}.foot.y"]))
    out["steps"] = int(sum(e.size for e in events))
    out["touchdown_error"] = touchdown_error(events, targets, feet_xy)
    return {k: out[k] for k in WALKING_METRICS}


# --------------------------------------------------------------------------- kinematics


class Kinematics:
    """Forward kinematics of the body relative to its feet.

    ``pose(q)`` gives (height proxy, pitch, roll, yaw, surge, sway) from the flat joint
    angle sequence (yaw, pitch, knee per leg). The height proxy is the distance from the
    body origin to the plane through the feet's contact points (used only for jacobians;
    ``body.height`` itself is sensed). Plain Python floats: for 4 to 12 legs this beats
    numpy's per-call overhead.

    The pose is taken over a *support set* of legs (:meth:`set_support`): the attached legs
    by default, or those whose feet bear load when the plant senses stance. The plane and
    the heading fit use the support feet only; surge and sway are measured from where the
    centroid of all attached feet would be if the support feet held their nominal shape,
    so lifting a leg does not move the point the body is held over. A support set of fewer
    than three feet cannot define a plane: the plane then comes from every attached foot.
    With footholds (:meth:`use_footholds`) the plane comes from every attached foot, each
    where it is while in the support set and where it last was otherwise; with a settling
    time (:meth:`use_footholds`), a foot that touches down moves from where it last was
    to where it stands over that time.
    """

    def __init__(self, geom: LegGeometry, nominal: np.ndarray,
                 errors: Sequence[tuple[float, float]] = ()) -> None:
        self.geom = geom
        hips = geom.hips()
        self.hx, self.hy = hips[:, 0].tolist(), hips[:, 1].tolist()
        self.side = geom.side().tolist()
        # the link lengths this model assumes, per leg (the real ones unless errors are given)
        scale = list(errors) or [(0.0, 0.0)] * geom.legs
        self.l1s = [geom.thigh_length * (1.0 + e1) for e1, _ in scale]
        self.l2s = [geom.shin_length * (1.0 + e2) for _, e2 in scale]
        self.radius = geom.foot_radius
        self.nominal = nominal
        self._cache: dict[tuple[int, ...], tuple[list[Any], float, float, float]] = {}
        self.footholds: list[tuple[float, float, float] | None] | None = None
        self.settle: float | None = None  # s a new foothold takes to count fully
        self.share = [0.0] * geom.legs  # with settle: each foot's weight where it stands
        self._down_at: list[float | None] = [None] * geom.legs  # when each foot touched
        self._counted: list[tuple[float, float, float] | None] = [None] * geom.legs
        self.set_present(np.ones(geom.legs, dtype=bool))

    def set_present(self, present: np.ndarray) -> None:
        self.legs = tuple(int(i) for i in np.flatnonzero(present))
        self._cache.clear()
        self.set_support(self.legs)

    def set_support(self, legs: Sequence[int]) -> None:
        """Fit the pose over these attached legs (fewer than two: all attached legs)."""
        key = tuple(legs) if len(legs) >= 2 else self.legs
        self._rows, self.inv_n, self._offx, self._offy = self._entry(key)
        self.support = key
        if self.footholds is not None:  # every attached foot, down or last down
            self._plane_rows = self._entry(self.legs)[0]
        else:
            self._plane_rows = self._rows if len(key) >= 3 else self._entry(self.legs)[0]

    def use_footholds(self, settle: float | None = None) -> None:
        """Fit the plane through every attached foot: those in the support set where they
        are, the others where they were last down (:meth:`hold_footholds`, each tick), or
        where they are if they have not been down yet. A foot that lifts then stays in
        the plane where it was. With ``settle`` (s), a foot that touches down counts at
        ``f`` of the way from where it was last down to where it stands, ``f`` rising
        from 0 to 1 over ``settle`` s (a foot that lifts before then is held where it
        counted)."""
        self.footholds = [None] * self.geom.legs
        self.settle = settle
        self.share = [0.0] * self.geom.legs
        self._down_at = [None] * self.geom.legs
        self._counted = [None] * self.geom.legs
        self.set_support(self.support)

    def hold_footholds(self, q: Sequence[float], down: Sequence[bool],
                       now: float = 0.0) -> None:
        """Remember where the feet that are down are now (with a settling time: each
        foot's share of the plane where it stands, and where it counted once it lifts)."""
        if self.footholds is None:
            return
        if self.settle is None:
            for leg in self.legs:
                if down[leg]:
                    self.footholds[leg] = self.foot(q, leg)
            return
        for leg in self.legs:
            held, since = self.footholds[leg], self._down_at[leg]
            if down[leg]:
                if since is None:
                    self._down_at[leg] = since = now
                share = 1.0 if held is None else min(1.0, (now - since) / self.settle)
                x, y, z = self.foot(q, leg)
                if share >= 1.0 or held is None:
                    self.footholds[leg] = self._counted[leg] = (x, y, z)
                else:  # where it counts this tick (and stays, if it lifts next)
                    self._counted[leg] = (held[0] + share * (x - held[0]),
                                          held[1] + share * (y - held[1]),
                                          held[2] + share * (z - held[2]))
                self.share[leg] = share
            elif since is not None:  # lifted: held where it last counted
                self._down_at[leg] = None
                self.footholds[leg] = self._counted[leg]
                self.share[leg] = 0.0

    def _entry(self, key: tuple[int, ...]) -> tuple[list[Any], float, float, float]:
        entry = self._cache.get(key)
        if entry is None:
            p = self.nominal[list(key)]
            centre = p.mean(axis=0)
            pc = p - centre  # centred nominal footprint of the support legs
            # nominal offset of the support centroid from the centroid of all attached feet
            off = centre - self.nominal[list(self.legs)].mean(axis=0)
            rows = [(3 * i, self.side[i], self.hx[i], self.hy[i], float(px), float(py),
                     self.l1s[i], self.l2s[i]) for i, (px, py) in zip(key, pc, strict=True)]
            entry = (rows, 1.0 / len(key), float(off[0]), float(off[1]))
            self._cache[key] = entry
        return entry

    def foot(self, q: Sequence[float], leg: int) -> tuple[float, float, float]:
        """Foot-sphere centre (x, y, z) of one leg in the body frame."""
        j = 3 * leg
        yaw, pitch, a2 = q[j], q[j + 1], q[j + 1] + q[j + 2]
        l1, l2 = self.l1s[leg], self.l2s[leg]
        r = self.side[leg] * (l1 * math.cos(pitch) + l2 * math.cos(a2))
        return (self.hx[leg] - r * math.sin(yaw), self.hy[leg] + r * math.cos(yaw),
                l1 * math.sin(pitch) + l2 * math.sin(a2))

    def foot_jacobian(self, q: Sequence[float], leg: int) -> np.ndarray:
        """d(foot x, y, z)/d(yaw, pitch, knee) of one leg, (3, 3), analytic."""
        j = 3 * leg
        yaw, pitch, a2 = q[j], q[j + 1], q[j + 1] + q[j + 2]
        l1, l2, side = self.l1s[leg], self.l2s[leg], self.side[leg]
        reach = l1 * math.cos(pitch) + l2 * math.cos(a2)
        dr_dp = -(l1 * math.sin(pitch) + l2 * math.sin(a2))
        dr_dk = -l2 * math.sin(a2)
        cy, sy = math.cos(yaw), math.sin(yaw)
        return np.array([
            [-side * reach * cy, -side * sy * dr_dp, -side * sy * dr_dk],
            [-side * reach * sy, side * cy * dr_dp, side * cy * dr_dk],
            [0.0, reach, l2 * math.cos(a2)],
        ])

    def feet(self, q: Sequence[float]) -> list[tuple[float, float, float]]:
        """Foot-sphere centres (x, y, z) in the body frame of the attached legs."""
        return [self.foot(q, leg) for leg in self.legs]

    def pose(self, q: Sequence[float]) -> tuple[float, float, float, float, float, float]:
        cos, sin = math.cos, math.sin
        if self._plane_rows is self._rows and self.footholds is None:
            return self._pose_support(q)
        sx = sy = hxx = hxy = hyx = hyy = 0.0
        for j, side, hx, hy, px, py, l1, l2 in self._rows:
            yaw, a2 = q[j], q[j + 1] + q[j + 2]
            r = side * (l1 * cos(q[j + 1]) + l2 * cos(a2))
            x = hx - r * sin(yaw)
            y = hy + r * cos(yaw)
            sx += x
            sy += y
            hxx += x * px
            hxy += x * py
            hyx += y * px
            hyy += y * py
        inv = self.inv_n
        xm, ym = sx * inv, sy * inv
        # plane z = a + b x + c y through the plane feet, least squares
        sx = sy = sz = sxx = sxy = sxz = syy = syz = 0.0
        settle = self.settle is not None
        for j, side, hx, hy, _, _, l1, l2 in self._plane_rows:
            held = None if self.footholds is None or (j // 3 in self.support
                                                      and not settle) \
                else self.footholds[j // 3]
            share = self.share[j // 3] if settle else 0.0
            if held is not None and share <= 0.0:
                x, y, z = held  # where this foot was last down
            else:
                yaw, pitch, a2 = q[j], q[j + 1], q[j + 1] + q[j + 2]
                r = side * (l1 * cos(pitch) + l2 * cos(a2))
                x, y = hx - r * sin(yaw), hy + r * cos(yaw)
                z = l1 * sin(pitch) + l2 * sin(a2)
                if held is not None and share < 1.0:  # settling: part where it was
                    x = held[0] + share * (x - held[0])
                    y = held[1] + share * (y - held[1])
                    z = held[2] + share * (z - held[2])
            sx += x
            sy += y
            sz += z
            sxx += x * x
            sxy += x * y
            sxz += x * z
            syy += y * y
            syz += y * z
        return self._fit(xm, ym, hxx, hxy, hyx, hyy,
                         (sx, sy, sz, sxx, sxy, sxz, syy, syz), len(self._plane_rows))

    def _pose_support(self, q: Sequence[float]
                      ) -> tuple[float, float, float, float, float, float]:
        """:meth:`pose` when the plane is fitted through the support feet themselves (no
        footholds): one pass computes each foot once and every sum (the same operations
        in the same order as the two passes, so the same floats)."""
        cos, sin = math.cos, math.sin
        sx = sy = sz = sxx = sxy = sxz = syy = syz = hxx = hxy = hyx = hyy = 0.0
        for j, side, hx, hy, px, py, l1, l2 in self._rows:
            yaw, pitch, a2 = q[j], q[j + 1], q[j + 1] + q[j + 2]
            r = side * (l1 * cos(pitch) + l2 * cos(a2))
            x = hx - r * sin(yaw)
            y = hy + r * cos(yaw)
            z = l1 * sin(pitch) + l2 * sin(a2)
            sx += x
            sy += y
            sz += z
            hxx += x * px
            hxy += x * py
            hyx += y * px
            hyy += y * py
            sxx += x * x
            sxy += x * y
            sxz += x * z
            syy += y * y
            syz += y * z
        inv = self.inv_n
        return self._fit(sx * inv, sy * inv, hxx, hxy, hyx, hyy,
                         (sx, sy, sz, sxx, sxy, sxz, syy, syz), len(self._rows))

    def _fit(self, xm: float, ym: float, hxx: float, hxy: float, hyx: float, hyy: float,
             sums: tuple[float, ...], n: int
             ) -> tuple[float, float, float, float, float, float]:
        """The pose from the support feet's centroid (xm, ym) and their products with the
        nominal footprint (hxx = sum x px, ...), and the plane feet's sums (x, y, z, xx,
        xy, xz, yy, yz) over ``n`` feet."""
        sx, sy, sz, sxx, sxy, sxz, syy, syz = sums
        inv_p = 1.0 / n
        pxm, pym, pzm = sx * inv_p, sy * inv_p, sz * inv_p
        sxx -= sx * pxm
        sxy -= sx * pym
        sxz -= sx * pzm
        syy -= sy * pym
        syz -= sy * pzm
        det = sxx * syy - sxy * sxy
        b = (syy * sxz - sxy * syz) / det
        c = (sxx * syz - sxy * sxz) / det
        a = pzm - b * pxm - c * pym
        height = -a / math.sqrt(1.0 + b * b + c * c) + self.radius
        pitch_ = math.atan2(b, math.sqrt(1.0 + c * c))
        roll = math.atan2(-c, 1.0)
        # heading: the rotation best fitting the nominal footprint onto the feet (Kabsch)
        psi = math.atan2(hyx - hxy, hxx + hyy)
        cs, sn = math.cos(psi), math.sin(psi)
        # body origin relative to the (support-corrected) centroid, in footprint axes
        surge = -(cs * xm + sn * ym - self._offx)
        sway = -(-sn * xm + cs * ym - self._offy)
        return height, pitch_, roll, -psi, surge, sway

# --------------------------------------------------------------------------- plant


def _restore(c: Any, state: int, robot: int) -> None:
    """Return a used world to the state saved right after its build. ``restoreState``
    sets positions and velocities but keeps the run's contact pairs, whose stale points
    ``getContactPoints`` would report before the first step (a fresh world has none):
    so the robot is first moved out of reach of everything and a collision pass drops
    every pair of it, then the state is restored again."""
    c.restoreState(state)
    c.resetBasePositionAndOrientation(robot, (0.0, 0.0, 1e6), (0.0, 0.0, 0.0, 1.0))
    c.performCollisionDetection()
    c.restoreState(state)


class LeggedPlant(Plant[LeggedParams]):
    """One BulletClient per plant, built on reset or taken over, restored, from an
    earlier plant with the same parameters (:mod:`hpct.backends.world_cache`)."""

    _jpl = 3  # joints per leg

    def _kinematics(self) -> Kinematics:
        """The robot's own kinematic model, fitted over the nominal footprint."""
        return stance(self.params)[0]

    def _torque_limits(self) -> np.ndarray:
        """Each joint's torque limit, N m, in joint order."""
        return np.tile(np.array(self.geom.torque_limits), self.params.legs)

    def _joint_names(self) -> tuple[str, ...]:
        return joint_names(self.params.legs)

    def _foot_leg(self, link: int) -> int | None:
        """The leg whose foot is Bullet link ``link`` (None: not a foot)."""
        return link // 3 if link % 3 == 2 else None

    def __init__(self, params: LeggedParams, physics_dt: float, *, gui: bool = False) -> None:
        super().__init__(params, physics_dt, gui=gui)
        p: LeggedParams = params
        self.geom = geometry(p)
        n = p.legs
        self.n_joints = self._jpl * n
        self._client: Any = None
        # layout of the full signal vector: BODY, angles, rates, EXTRA, then the stepping
        # signals (GROUND, feet, contacts, loads, attached), computed only once asked for
        names = self._joint_names()
        layout = (list(BODY) + [f"{j}.angle" for j in names]
                  + [f"{j}.rate" for j in names] + list(EXTRA) + list(GROUND)
                  + list(foot_names(n)) + list(contact_names(n)) + list(attached_names(n)))
        self._n_stepping_end = len(layout)
        layout += list(target_signals(p))
        self._n_signals = len(layout)
        self._n_base = len(BODY) + 2 * self.n_joints + len(EXTRA)
        # the refreshed values go into the signal vector's bytes in one call each
        self._pack_base = struct.Struct(f"{self._n_base}d").pack_into
        self._pack_stepping = struct.Struct(
            f"{self._n_stepping_end - self._n_base}d").pack_into
        self._read_names: object = None  # the last names read and written, and their
        self._read_rows = np.zeros(0, dtype=int)  # index (read and write get the same
        self._write_names: object = None  # tuple every tick: one identity test)
        self._jacobian_plans: dict[tuple[tuple[str, ...], tuple[str, ...]], Any] = {}
        self._blocks: dict[int, np.ndarray] = {}  # foot jacobians at the refreshed angles
        # the written columns, their low and high torque limits, all joints in order
        self._write: tuple[np.ndarray, np.ndarray, np.ndarray, bool] = (
            np.zeros(0, dtype=int), np.zeros(0), np.zeros(0), False)
        self._sense = p.stance == "sensed"
        self._height_from_feet = p.height_sensing == "feet"
        self._footholds = p.plane == "footholds"
        self._want_stepping = False
        self._want_excess = False  # leg<i>.load_excess, computed only once asked for
        self._excess_at = layout.index("leg0.load_excess")
        self._signal_index = NameIndex(layout, "pybullet:legged", "signal", self._asked_for)
        self._actuator_index = NameIndex([f"{j}.torque" for j in names],
                                         "pybullet:legged", "actuator", self._will_write)
        self._in_order: set[tuple[str, ...]] = set()
        self._want_vel = False
        self.torque_limit = self._torque_limits()
        self.kin = self._kinematics()
        self.nominal = self.kin.nominal
        self.jids = list(range(self.n_joints))
        # below this clearance of the body's lowest corner, ask Bullet about contacts
        self._contact_margin = 0.01 + {
            "flat": 0.0, "rough": 2.0 * p.rough_amplitude, "stairs": 3.0 * p.stairs_riser
        }[p.terrain]
        half = (0.5 * p.body_length, 0.5 * p.body_width, 0.5 * p.body_thickness)
        self._half = half

    # ------------------------------------------------------------------ world

    # what the world build sets on the plant, kept with a reused world (see _world_key)
    _built: tuple[str, ...] = ("terrain", "robot", "_blob_bodies")

    def _world_key(self, seed: int) -> Hashable | None:
        """Everything the built world depends on, the key it is reused under (see
        :mod:`hpct.backends.world_cache`); None: build it afresh and never reuse it."""
        from hpct.backends.world_cache import enabled

        p: LeggedParams = self.params
        if self.gui or not enabled() or not self._restorable():
            return None
        if p.drop_removed_legs and "remove_leg" in self.scheduled:
            # the leg's loose copy is a body added mid-run: in a restored world it meets
            # the ground in another order than in a fresh one (measured: the runs part
            # from that tick), so such a run builds its own world
            return None
        return (type(self).__module__, type(self).__qualname__, p.model_dump_json(),
                self.physics_dt, seed if p.food is not None else None)  # blobs: seeded

    def _restorable(self) -> bool:
        """Whether a restored world runs bit for bit as a fresh one (see :func:`_restore`):
        measured so on flat ground, with only the foot spheres near it at the start. Not
        on a heightfield or on stairs: there a world restored after a run that touched the
        terrain differs from a fresh one in the last bits from the first touchdown (Bullet
        keeps more than the saved state: the order the broadphase finds contacts in among
        several static bodies, it seems), so those are built afresh every run."""
        p: LeggedParams = self.params
        return p.terrain == "flat" and p.start_height - 0.5 * p.body_thickness > START_CLEARANCE

    def reset(self, seed: int) -> None:
        """A world in its initial state: the one an earlier plant with the same key left
        (restored to the state saved right after it was built, bit for bit the same run),
        else a fresh build."""
        from hpct.backends.pybullet_world import connect, pybullet_module
        from hpct.backends.world_cache import WORLDS, World

        pybullet = pybullet_module()

        self.close()
        p: LeggedParams = self.params
        self.time = 0.0
        self.targets = Targets(p.food, np.zeros((0, 2)) if p.food is None
                               else scatter(p.food, seed), np.array(p.landmarks, dtype=float)
                               .reshape(-1, 2), p.landmark_radius)
        key = self._world_key(seed)
        world = None if key is None else WORLDS.take(key)
        if world is not None:
            c = world.client
            self.__dict__.update(world.built)
            self._client = c
            _restore(c, world.state, self.robot)
        else:
            self._client = c = connect(self.gui)
            self._build_world(c, pybullet, seed)
            if key is not None:
                world = World(key, c, c.saveState(),
                              {name: getattr(self, name) for name in self._built},
                              lambda: c.disconnect())  # naming c.disconnect disconnects
        self._world = world
        self._world_changed = False  # set by whatever restoring the state cannot undo
        self._cid = c._client
        self._step = pybullet.stepSimulation
        self._motor = pybullet.setJointMotorControlArray
        self._states = pybullet.getJointStates
        self._base = pybullet.getBasePositionAndOrientation
        self._vel = pybullet.getBaseVelocity
        self._contacts = pybullet.getContactPoints
        self._force = pybullet.applyExternalForce
        self._matrix = pybullet.getMatrixFromQuaternion
        self._torque_mode = pybullet.TORQUE_CONTROL
        self._world_frame = pybullet.WORLD_FRAME
        self.torque = np.zeros(self.n_joints)
        self._torque_list = [0.0] * self.n_joints
        self._mask = np.ones(self.n_joints)
        self.present = np.ones(p.legs, dtype=bool)
        self._all_present = True
        self.kin.set_present(self.present)
        self.kin.footholds = None
        if self._footholds:
            self.kin.use_footholds(p.foothold_blend)
        self.dropped: list[int] = []
        self._last_pos: tuple[float, float, float, float] | None = None
        self._held_force: tuple[float, ...] | None = None
        self._pending_impulse: tuple[float, ...] | None = None
        self._values = np.zeros(self._n_signals)
        self._list: list[float] = []
        self.load = [0.0] * p.legs
        self.contact = [False] * p.legs
        self._loaded_at = [0.0] * p.legs  # last time each foot's load reached contact_off
        self._ground_vel = [0.0, 0.0, 0.0]
        self._odometry_time: float | None = None
        self._fresh = False
        self._fell = False
        self._fell_time: float | None = None
        self._max_tilt = 0.0
        self._min_h = math.inf
        self._has_targets = self._n_signals > self._n_stepping_end

    def _build_world(self, c: Any, pybullet: Any, seed: int) -> None:
        """Engine settings, the terrain, the robot at its start pose and the targets; sets
        the attributes named in ``_built``."""
        from hpct.backends.pybullet_terrain import Terrain, TerrainSpec

        p: LeggedParams = self.params
        c.setGravity(0, 0, -9.81)
        c.setPhysicsEngineParameter(fixedTimeStep=self.physics_dt,
                                    numSolverIterations=p.solver_iterations)
        spec = TerrainSpec(
            kind=p.terrain, friction=p.ground_friction, rough_amplitude=p.rough_amplitude,
            rough_cell=p.rough_cell, rough_size=p.rough_size, stairs_start=p.stairs_start,
            stairs_riser=p.stairs_riser, stairs_tread=p.stairs_tread,
            stairs_count=p.stairs_count, stairs_width=p.stairs_width,
            stairs_direction=p.stairs_direction, stairs_landing=p.stairs_landing,
        )
        self.terrain = Terrain(c, spec, np.random.default_rng(seed))
        self._load_robot(c, pybullet)
        self._blob_bodies = self._draw_targets(c)

    def _load_robot(self, c: Any, pybullet: Any) -> None:
        """Load the robot standing on the terrain at its start pose, motors off."""
        from hpct.backends.pybullet_world import load_robot

        p: LeggedParams = self.params
        pitch0, knee0 = stance_for_height(self.geom, p.start_height)
        start = np.tile([0.0, pitch0, knee0], (p.legs, 1))
        f = feet(self.geom, start)
        cy, sy = math.cos(p.start_yaw), math.sin(p.start_yaw)
        world_xy = np.stack([cy * f[:, 0] - sy * f[:, 1], sy * f[:, 0] + cy * f[:, 1]], 1)
        ground = self.terrain.max_height_near(world_xy)
        # hip height above the contact point of the feet, plus a hair of clearance
        z0 = ground - float(f[:, 2].min()) + p.foot_radius + 0.002
        self.robot = r = load_robot(c, self.geom, (0.0, 0.0, z0), p.start_yaw)
        if c.getNumJoints(r) != self.n_joints:
            raise PlantError("robot URDF has an unexpected number of joints")
        for j in range(self.n_joints):
            c.resetJointState(r, j, float(start.ravel()[j]), 0.0)
            c.setJointMotorControl2(r, j, pybullet.VELOCITY_CONTROL, force=0.0)
        for leg in range(p.legs):
            c.changeDynamics(r, 3 * leg + 2, lateralFriction=p.foot_friction)

    def _draw_targets(self, c: Any) -> list[int]:
        """Food as green spheres and landmarks as red poles: drawn, never touched."""
        blobs: list[int] = []
        food = self.params.food
        for x, y in self.targets.blobs:
            assert food is not None
            shape = c.createVisualShape(c.GEOM_SPHERE, radius=food.radius,
                                        rgbaColor=(0.2, 0.8, 0.2, 1.0))
            z = self.terrain.height_at(float(x), float(y), 2.0) + food.radius
            blobs.append(c.createMultiBody(0.0, -1, shape, (float(x), float(y), z)))
        for x, y in self.targets.landmarks:
            shape = c.createVisualShape(c.GEOM_CYLINDER, radius=0.03, length=0.6,
                                        rgbaColor=(0.85, 0.2, 0.2, 1.0))
            z = self.terrain.height_at(float(x), float(y), 2.0) + 0.3
            c.createMultiBody(0.0, -1, shape, (float(x), float(y), z))
        return blobs

    def close(self) -> None:
        """Hand a world the run left restorable to the cache for the next plant with the
        same key; disconnect any other."""
        from hpct.backends.world_cache import WORLDS

        world, self.__dict__["_world"] = self.__dict__.get("_world"), None
        if world is not None and not self.__dict__.get("_world_changed", True):
            self._client = None
            WORLDS.give(world)
        self._disconnect()

    def _disconnect(self) -> None:
        client, self.__dict__["_client"] = self.__dict__.get("_client"), None
        if client is not None:
            with contextlib.suppress(Exception):  # already disconnected
                client.disconnect()

    @property
    def client(self) -> Any:
        """The plant's BulletClient. Whoever takes it may change the world in ways that
        restoring its saved state does not undo, so a world handed out here is not
        reused (the plant's own code uses ``_client``)."""
        self._world_changed = True
        return self._client

    def __del__(self) -> None:
        self._disconnect()  # never the cache: not from the garbage collector

    # ------------------------------------------------------------------ stepping

    def step(self) -> None:
        cid = self._cid
        self._motor(self.robot, self.jids, self._torque_mode, forces=self._torque_list,
                    physicsClientId=cid)
        if self._held_force is not None:
            self._force(self.robot, -1, self._held_force, (0, 0, 0), self._world_frame,
                        physicsClientId=cid)
        if self._pending_impulse is not None:
            j = self._pending_impulse
            dt = self.physics_dt
            self._force(self.robot, -1, (j[0] / dt, j[1] / dt, j[2] / dt), (0, 0, 0),
                        self._world_frame, physicsClientId=cid)
            self._pending_impulse = None
        self._step(physicsClientId=cid)
        self.time += self.physics_dt
        self._fresh = False

    def _refresh(self) -> None:
        cid, r = self._cid, self.robot
        self._blocks = {}
        q, rates, _, _ = zip(*self._states(r, self.jids, physicsClientId=cid),
                               strict=True)
        pos, orn = self._base(r, physicsClientId=cid)
        lin = self._vel(r, physicsClientId=cid)[0] if self._want_vel else (0.0, 0.0, 0.0)
        self._rot = rot = self._matrix(orn)
        if self._sense or self._want_stepping:
            self._sense_contacts()
        if self._footholds:
            self.kin.hold_footholds(q, self.contact, self.time)
        pose = self.kin.pose(q)
        self._ground = ground = self.terrain.height_at(
            pos[0], pos[1], pos[2] - self._half[2] - 0.005)
        height = pose[0] if self._height_from_feet else pos[2] - ground
        values = [height, *pose[1:], *q, *rates,
                  math.acos(max(-1.0, min(1.0, rot[8]))), *pos,
                  math.atan2(rot[3], rot[0]), *lin]
        self._list = values
        self._pack_base(self._values, 0, *values)  # type: ignore[arg-type]  # a buffer
        if self._want_stepping:
            self._pack_stepping(self._values, 8 * self._n_base,  # type: ignore[arg-type]
                                *self._stepping_signals(q, rates))
        if self._has_targets:
            self._values[self._n_stepping_end:] = self.targets.signals(
                pos[0], pos[1], values[len(BODY) + 2 * self.n_joints + 4])
        self._fresh = True

    def _sense_contacts(self) -> None:
        """Foot loads from Bullet's contact points; contact with hysteresis; the support
        set of the body perceptions when stance is sensed."""
        load = [0.0] * self.params.legs
        for pt in self._contacts(self.robot, physicsClientId=self._cid):
            leg = self._foot_leg(pt[3])
            if leg is not None:
                load[leg] += pt[9]
        p, now = self.params, self.time
        for i, f in enumerate(load):
            if f > p.contact_on:
                self.contact[i] = True
            if f >= p.contact_off:
                self._loaded_at[i] = now
            elif self.contact[i] and now - self._loaded_at[i] >= p.contact_release - 1e-9:
                self.contact[i] = False
        self.load = load
        if self._sense:
            support = tuple(i for i in self.kin.legs if self.contact[i])
            if support != self.kin.support:
                self.kin.set_support(support)

    def _stepping_signals(self, q: Sequence[float], rates: Sequence[float]) -> list[float]:
        """GROUND odometry, foot positions, contacts, loads and attached, in layout
        order."""
        kin, jpl = self.kin, self._jpl
        feet_xyz: list[float] = []
        sx = sy = svx = svy = sw = 0.0
        moving: list[tuple[float, float, float, float, float]] = []
        by_load = self.params.odometry_weights == "load" and sum(
            self.load[leg] for leg in kin.support) > 1e-9
        for leg in range(self.params.legs):
            x, y, z = kin.foot(q, leg)
            feet_xyz += (x, y, z)
            if leg in kin.support:
                jac = self._foot_block(q, leg)
                v = jac[:2] @ rates[jpl * leg:jpl * leg + jpl]
                k = self.load[leg] if by_load else 1.0
                moving.append((x, y, float(v[0]), float(v[1]), k))
                sx, sy, svx, svy = sx + k * x, sy + k * y, svx + k * v[0], svy + k * v[1]
                sw += k
        xm, ym, vxm, vym = sx / sw, sy / sw, svx / sw, svy / sw
        # feet fixed on the ground move in the body frame by -(v + w x r): fit v and w
        num = den = 0.0
        for x, y, vx, vy, k in moving:
            dx, dy = x - xm, y - ym
            num += k * (dx * (vy - vym) - dy * (vx - vxm))
            den += k * (dx * dx + dy * dy)
        w = -num / den if den > 1e-12 else 0.0
        raw = (-vxm + w * ym, -vym - w * xm, w)
        last, self._odometry_time = self._odometry_time, self.time
        tau = self.params.odometry_filter
        if last is None or tau <= 0:
            self._ground_vel = list(raw)
        else:
            a = min(1.0, (self.time - last) / tau)
            self._ground_vel = [g + a * (x - g) for g, x in zip(self._ground_vel, raw,
                                                                 strict=True)]
        n = self.params.legs
        excess = [0.0] * n
        if self._want_excess:
            down = [leg for leg in kin.legs if self.contact[leg]]
            if len(down) >= 4:
                xy = np.array([[feet_xyz[3 * leg], feet_xyz[3 * leg + 1]] for leg in down])
                part = load_excess(xy, np.array([self.load[leg] for leg in down]))
                for leg, e in zip(down, part.tolist(), strict=True):
                    excess[leg] = e
        return [*self._ground_vel, *feet_xyz, *map(float, self.contact), *self.load,
                *excess, *map(float, self.present.tolist())]

    def _asked_for(self, names: tuple[str, ...], index: np.ndarray) -> None:
        if not self._want_vel and {"body.vx", "body.vy", "body.vz"} & set(names):
            self._want_vel = True  # the base velocity is fetched only once asked for
            self._fresh = False
        if not self._want_stepping and bool((index >= self._n_base).any()):
            self._want_stepping = True  # feet, contacts and odometry likewise
            self._fresh = False
        n = self.params.legs
        if not self._want_excess and bool(((index >= self._excess_at)
                                           & (index < self._excess_at + n)).any()):
            self._want_excess = True
            self._fresh = False

    def _will_write(self, names: tuple[str, ...], cols: np.ndarray) -> None:
        if np.array_equal(cols, np.arange(self.n_joints)):
            self._in_order.add(names)  # all joints in order: clip in place

    def read(self, names: Sequence[str]) -> np.ndarray:
        if names is self._read_names:
            rows = self._read_rows
        else:
            rows = self._signal_index(names)
            if type(names) is tuple:  # immutable: the next call may reuse the index
                self._read_names, self._read_rows = names, rows
        if not self._fresh:
            self._refresh()
        return self._values[rows]

    def write(self, names: Sequence[str], values: np.ndarray) -> None:
        if names is not self._write_names:
            cols = self._actuator_index(names)
            lim = self.torque_limit[cols]
            self._write = (cols, -lim, lim, tuple(names) in self._in_order)
            self._write_names = names if type(names) is tuple else None
        cols, low, high, ordered = self._write
        # np.clip's floats (max, then min) without its wrapper's cost
        if ordered:
            np.minimum(np.maximum(values, low, out=self.torque), high, out=self.torque)
        else:
            self.torque[cols] = np.minimum(np.maximum(values, low), high)
        if self._all_present:
            self._torque_list = self.torque.tolist()
        else:
            self._torque_list = (self.torque * self._mask).tolist()

    # ------------------------------------------------------------------ events

    def disturb(self, event: Disturbance) -> None:
        c, r = self._client, self.robot  # velocities and poses: restored with the state
        value = np.asarray(event.value, dtype=float).ravel()
        vec = tuple(float(x) for x in value[:3]) if value.size else (0.0, 0.0, 0.0)
        kind, target = event.kind, event.target
        if kind == "remove_leg":
            self._remove_leg(target, value)
        elif target not in ("body", "body.angular"):
            raise PlantError(f"pybullet:legged: unknown disturbance target {target!r}")
        elif kind == "velocity":
            lin, ang = c.getBaseVelocity(r)
            if target == "body":
                lin = tuple(a + b for a, b in zip(lin, vec, strict=True))
            else:
                ang = tuple(a + b for a, b in zip(ang, vec, strict=True))
            c.resetBaseVelocity(r, lin, ang)
        elif kind == "impulse":
            self._pending_impulse = vec
        elif kind == "force":
            self._held_force = vec if any(vec) else None
        elif kind == "displace":
            pos, orn = c.getBasePositionAndOrientation(r)
            c.resetBasePositionAndOrientation(
                r, tuple(a + b for a, b in zip(pos, vec, strict=True)), orn
            )
        else:
            raise PlantError(f"pybullet:legged does not support disturbance {kind!r}")
        self._fresh = False

    def _remove_leg(self, target: str, value: np.ndarray) -> None:
        """Detach a leg. Bullet cannot split a multibody, so the leg stays in the chain as
        an invisible phantom: torques zeroed, no collision shape (it touches nothing), a
        thousandth of its mass and inertia, hanging limp. A loose rigid copy of it drops
        to the ground in its place (``drop_removed_legs``; it never touches the robot).
        The leg leaves the footprint the body perceptions are computed from."""
        try:
            leg = int(target.removeprefix("leg")) if target.startswith("leg") \
                else int(value[0])
        except (ValueError, IndexError):
            raise PlantError(f"remove_leg: cannot tell which leg from {target!r}") from None
        if not 0 <= leg < self.params.legs:
            raise PlantError(f"remove_leg: no leg {leg}")
        if not self.present[leg]:
            return
        if int(self.present.sum()) <= MIN_LEGS_ATTACHED:
            raise PlantError("remove_leg: at least three legs must stay attached")
        self.present[leg] = False
        self._all_present = False
        self._world_changed = True  # dynamics, filters, a new body: not restorable
        self.kin.set_present(self.present)
        self._mask[3 * leg:3 * leg + 3] = 0.0
        self._torque_list = (self.torque * self._mask).tolist()
        c, r = self._client, self.robot
        if self.params.drop_removed_legs:
            from hpct.backends.pybullet_world import drop_leg_copy

            self.dropped.append(drop_leg_copy(c, r, leg, self.geom))
        for link in range(3 * leg, 3 * leg + 3):
            mass, _, inertia, *_ = c.getDynamicsInfo(r, link)
            c.changeDynamics(r, link, mass=mass * 1e-3,
                             localInertiaDiagonal=[x * 1e-3 for x in inertia],
                             jointDamping=0.0)
            c.setCollisionFilterGroupMask(r, link, 0, 0)
            c.changeVisualShape(r, link, rgbaColor=(0.85, 0.55, 0.2, 0.0))

    # ------------------------------------------------------------------ metrics

    def after_tick(self) -> None:
        if not self._fresh:
            self._refresh()
        v = self._list
        k = 6 + 2 * self.n_joints
        # a finite sum means every value is finite (as the run loop checks its readings)
        if not math.isfinite(sum(v)) and not all(map(math.isfinite, v)):
            raise PlantDiverged("non-finite legged state")
        t, x, y, z = self.time, v[k + 1], v[k + 2], v[k + 3]
        last, self._last_pos = self._last_pos, (t, x, y, z)
        # a runaway speed, judged from positions (the velocity is not always fetched)
        if last is not None and t > last[0] and max(
                abs(x - last[1]), abs(y - last[2]), abs(z - last[3])) > 100.0 * (t - last[0]):
            raise PlantDiverged("legged body moves faster than 100 m/s")
        if abs(z) > 1e3:
            raise PlantDiverged("legged body left the world")
        tilt = math.degrees(v[k])
        if tilt > self._max_tilt:
            self._max_tilt = tilt
        height = v[0]
        if not self._fell:
            rot, (hx, hy, hz) = self._rot, self._half
            lowest = v[k + 3] - abs(rot[6]) * hx - abs(rot[7]) * hy - abs(rot[8]) * hz
            touching = lowest - self._ground < self._contact_margin and bool(
                self._contacts(self.robot, -1, -1, physicsClientId=self._cid))
            if touching or tilt > self.params.fall_tilt_deg:
                self._fell = True
                self._fell_time = self.time
        if height < self._min_h:
            self._min_h = height
        if self._has_targets:
            for i in self.targets.update(t, x, y):
                self._client.removeBody(self._blob_bodies[i])
                self._world_changed = True  # a body gone: not restorable
                self._fresh = False  # sense the next blob from here on

    def metrics(self) -> dict[str, Any]:
        return {
            "fell": self._fell,
            "fell_time": self._fell_time,
            "max_tilt_deg": self._max_tilt,
            "min_height": self._min_h if math.isfinite(self._min_h) else None,
            "final_height": self._list[0] if self._list else None,
            "legs_removed": int((~self.present).sum()),
            **self.targets.metrics(),
        }

    # ------------------------------------------------------------------ kinematics

    def jacobian(self, perceptions: Sequence[str], wrt: Sequence[str]) -> np.ndarray:
        """d(perception)/d(joint angle). Foot positions ``leg<i>.foot.*``: that leg's
        analytic block (zero for other legs' joints). Body perceptions: central
        differences of the forward kinematics (``body.height`` uses its kinematic proxy,
        the distance from the body to the plane of the feet)."""
        if not self._fresh:
            self._refresh()
        key = (tuple(perceptions), tuple(wrt))
        plan = self._jacobian_plans.get(key)
        if plan is None:
            plan = self._jacobian_plans[key] = self._jacobian_plan(*key)
        cols, feet_plan, body = plan
        q = self._list[6:6 + self.n_joints]
        out = np.zeros((len(perceptions), len(cols)))
        for leg, out_index, block_index in feet_plan:
            out[out_index] = self._foot_block(q, leg)[block_index]
        if body:
            rows = [r for _, r in body]
            at = [i for i, _ in body]
            h = 1e-5
            for jcol, j in enumerate(cols):
                plus, minus = list(q), list(q)
                plus[j] += h
                minus[j] -= h
                dp = np.subtract(self.kin.pose(plus), self.kin.pose(minus))
                out[at, jcol] = dp[rows] / (2 * h)
        return out

    def _jacobian_plan(self, perceptions: tuple[str, ...], wrt: tuple[str, ...]
                       ) -> tuple[list[int], list[tuple[int, Any, Any]],
                                  list[tuple[int, int]]]:
        """Where :meth:`jacobian`'s entries come from, for these names: the joint columns;
        per leg, the (rows, columns) of the output its foot block fills and the (axes,
        joints) of the block they take; the body perceptions (output row, pose index)."""
        names = self._joint_names()
        cols = [names.index(w) for w in wrt]
        jpl = self._jpl
        body = [(i, BODY.index(s)) for i, s in enumerate(perceptions) if s in BODY]
        by_leg: dict[int, list[tuple[int, int]]] = {}
        for i, s in enumerate(perceptions):
            if s not in BODY:
                leg, axis = _foot(s)
                by_leg.setdefault(leg, []).append((i, axis))
        feet_plan = []
        for leg, entries in by_leg.items():
            jcols = [jcol for jcol, j in enumerate(cols) if j // jpl == leg]
            if not jcols:
                continue
            rows = np.array([i for i, _ in entries])[:, None]
            axes = np.array([a for _, a in entries])[:, None]
            within = np.array([cols[jcol] % jpl for jcol in jcols])[None, :]
            feet_plan.append((leg, (rows, np.array(jcols)[None, :]), (axes, within)))
        return cols, feet_plan, body

    def _foot_block(self, q: Sequence[float], leg: int) -> np.ndarray:
        """The leg's foot jacobian at the refreshed joint angles ``q`` (computed once per
        refresh: odometry and :meth:`jacobian` share it)."""
        block = self._blocks.get(leg)
        if block is None:
            block = self._blocks[leg] = self.kin.foot_jacobian(q, leg)
        return block

    def kinematics_at(self, perceptions: Sequence[str], offset: np.ndarray) -> np.ndarray:
        """The body pose of :class:`Kinematics` (``body.height`` as its kinematic proxy) and
        the feet ``leg<i>.foot.*`` at the measured joint angles plus ``offset``."""
        if not self._fresh:
            self._refresh()
        q = np.add(self._list[6:6 + self.n_joints], offset).tolist()
        pose = self.kin.pose(q) if any(s in BODY for s in perceptions) else ()
        out = []
        for s in perceptions:
            if s in BODY:
                out.append(pose[BODY.index(s)])
            else:
                leg, axis = _foot(s)
                out.append(self.kin.foot(q, leg)[axis])
        return np.array(out)

    def render(self, size: tuple[int, int] | None = None,
               markers: Mapping[str, float] | None = None) -> np.ndarray:
        """The camera follows the body: aimed at it from behind-left, turning with its
        heading (smoothed, so a wobble does not shake the picture)."""
        import pybullet

        c = self._client  # drawing changes nothing restoring the state would not undo
        pos, orn = c.getBasePositionAndOrientation(self.robot)
        heading = math.degrees(c.getEulerFromQuaternion(orn)[2])
        yaw = self.__dict__.get("_camera_yaw")  # drawing only: never read by the physics
        if yaw is None or size is None:
            yaw = heading
        else:  # follow the heading with a lag of a few frames (shortest way round)
            yaw += 0.2 * ((heading - yaw + 180.0) % 360.0 - 180.0)
        self.__dict__["_camera_yaw"] = yaw
        w, h = (320, 240) if size is None else size
        cam_yaw = 45.0 if size is None else yaw - 45.0
        view = c.computeViewMatrixFromYawPitchRoll(pos, 1.4, cam_yaw, -25.0, 0.0, 2)
        proj = c.computeProjectionMatrixFOV(60.0, w / h, 0.05, 20.0)
        w, h, rgb, _, _ = c.getCameraImage(w, h, view, proj,
                                           renderer=pybullet.ER_TINY_RENDERER)
        return np.asarray(rgb, dtype=np.uint8).reshape(h, w, 4)[:, :, :3].copy()


SPEC = PlantSpec(
    backend="pybullet",
    model="legged",
    summary="box body on N three-joint legs (N even, 4-12) over flat, rough or stair ground",
    params=LeggedParams,
    describe=describe,
    factory="hpct.backends.pybullet_legged:LeggedPlant",
    default_physics_dt=1.0 / 240.0,
    task_metrics=task_metrics,
)
