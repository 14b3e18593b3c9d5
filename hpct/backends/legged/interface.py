"""What the legged plant offers the control loop: its signals, actuators, disturbances
and metrics (:func:`describe`, from the parameters alone, without an engine).

The built-in robot: a box body carried by N legs (N even, 4 to 12), each with shoulder
yaw, shoulder pitch and knee joints driven by torque (geometry, leg numbering and joint
sign conventions in :mod:`hpct.backends.legged.procedural`); a URDF robot's joints are
named by role (:mod:`hpct.backends.legged.body_urdf`).

Perceptions. ``body.height`` is the height of the body's origin above the ground directly
below it (a sensed quantity, not kinematic; with ``sensing.height: feet``, its distance
from the plane of the feet, from the joint angles). The other five body perceptions come from
forward kinematics of the joint angles of the legs that are still attached, in the body
frame, never from world foot positions:

* ``body.pitch`` / ``body.roll``: attitude of the body relative to the least-squares plane
  through the feet (``sensing.plane: footholds``: every foot where it is down or was last down);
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

from hpct.backends.base import Interface
from hpct.backends.legged.metrics import TASK_METRICS
from hpct.backends.legged.params import LeggedParams

BODY = ("body.height", "body.pitch", "body.roll", "body.yaw", "body.surge", "body.sway")
EXTRA = ("body.tilt", "body.x", "body.y", "body.z", "body.heading",
         "body.vx", "body.vy", "body.vz")
# the body's velocity over the ground in its own axes, from the joint rates of the feet
# that bear load (odometry, not the simulator's truth)
GROUND = ("body.ground_vx", "body.ground_vy", "body.ground_yaw_rate")
# the yaw gyro's rate and its integral, the heading from the start (hpct.backends.legged.gyro)
GYRO = ("body.gyro_yaw_rate", "body.gyro_heading")
FOOT = ("foot.x", "foot.y", "foot.z")


def foot_names(legs: int) -> tuple[str, ...]:
    return tuple(f"leg{i}.{f}" for i in range(legs) for f in FOOT)


def foot_of(name: str) -> tuple[int, int]:
    """(leg, axis index) of a ``leg<i>.foot.<x|y|z>`` signal."""
    leg_part, _, axis = name.rpartition(".")
    return int(leg_part.removeprefix("leg").removesuffix(".foot")), "xyz".index(axis)


def contact_names(legs: int) -> tuple[str, ...]:
    """Per leg, in blocks: ``contact`` (0/1), ``load`` (N) and ``load_excess`` (N, see
    :func:`hpct.backends.legged.sensing.load_excess`)."""
    return tuple(f"leg{i}.{part}" for part in ("contact", "load", "load_excess")
                 for i in range(legs))


def attached_names(legs: int) -> tuple[str, ...]:
    """1 while the leg is attached, 0 once ``remove_leg`` took it (a presence switch)."""
    return tuple(f"leg{i}.attached" for i in range(legs))


def describe(p: LeggedParams) -> Interface:
    """The interface of the plant with these parameters (its body's joints, leg by leg;
    remove_leg where the body's legs can be removed)."""
    joints = p.body.joints()
    legs = p.legs
    removable = p.body.removable_legs
    per_joint = tuple(f"{j}.{part}" for j in joints for part in ("angle", "rate"))
    return Interface(
        signals=BODY + per_joint + EXTRA + GYRO + GROUND + foot_names(legs)
        + contact_names(legs) + attached_names(legs) + p.objects.signals(),
        actuators=tuple(f"{j}.torque" for j in joints),
        kinematics=BODY + foot_names(legs),
        velocities=GROUND + BODY + GYRO[:1],
        joints=joints,
        joint_rates=tuple(f"{j}.rate" for j in joints),
        disturbances={
            "impulse": {"body": 3},
            "velocity": {"body": 3, "body.angular": 3},
            "force": {"body": 3},
            "displace": {"body": 3},
            **({"remove_leg": {f"leg{i}": 0 for i in range(legs)}} if removable else {}),
        },
        metrics=("fell", "fell_time", "max_tilt_deg", "min_height", "final_height",
                 "legs_removed", *p.objects.metrics(),
                 *(("randomised",) if p.randomise is not None else ())),
        task_metrics=TASK_METRICS,
        records=("body.height", "body.pitch", "body.roll", "body.tilt", "body.x", "body.y",
                 "body.z", "body.heading")
        + tuple(f"{j}.rate" for j in joints)
        + (contact_names(legs)[:legs] + foot_names(legs) if p.sensing.stance == "sensed"
           else ()),
        stance=p.body.stance,
    )
