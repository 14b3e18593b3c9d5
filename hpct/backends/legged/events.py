"""What happens to the legged robot during a run (``plant.params.events``): the
disturbances it takes (a push, a held force, a displacement, a removed leg) and what the
plant watches for after every tick (a fall, a diverging simulation, food eaten).

A fall: the body's box touches the ground, or the body tilts past ``fall_tilt_deg``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from hpct.backends.base import Disturbance, PlantDiverged, PlantError

MIN_LEGS_ATTACHED = 3  # remove_leg never leaves fewer (hpct validate checks it too)


class EventsParams(BaseModel):
    """``plant.params.events``."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    fall_tilt_deg: float = Field(45.0, gt=0, description="tilt counted as a fall, degrees")
    drop_removed_legs: bool = Field(
        True, description="remove_leg: drop a loose copy of the leg (seen in videos; "
        "the built-in robot only)"
    )


class Events:
    """The legged plant's disturbances and after-tick checks (a part of
    :class:`hpct.backends.legged.plant.LeggedPlant`, which sets the attributes used)."""

    _client: Any
    robot: int
    _cid: int
    body: Any
    kin: Any
    targets: Any
    time: float
    n_joints: int
    present: np.ndarray
    torque: np.ndarray
    dropped: list[int]
    _legs: int
    _drop_legs: bool
    _fall_tilt: float
    _pending_impulse: tuple[float, ...] | None
    _held_force: tuple[float, ...] | None
    _fresh: bool
    _all_present: bool
    _world_changed: bool
    _mask: np.ndarray
    _torque_list: list[float]
    _list: list[float]
    _last_pos: tuple[float, float, float, float] | None
    _max_tilt: float
    _fell: bool
    _fell_time: float | None
    _min_h: float
    _rot: Any
    _half: tuple[float, float, float]
    _ground: float
    _contact_margin: float
    _has_targets: bool
    _blob_bodies: list[int]
    _contacts: Callable[..., Any]
    _contacts_sensed: bool  # the refresh read the robot's contact points
    _base_contact: bool  # and among them the base's
    _refresh: Callable[[], None]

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
        if not 0 <= leg < self._legs:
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
        if self._drop_legs:
            self.dropped.append(self.body.drop_leg(c, r, leg))
        for link in range(3 * leg, 3 * leg + 3):
            mass, _, inertia, *_ = c.getDynamicsInfo(r, link)
            c.changeDynamics(r, link, mass=mass * 1e-3,
                             localInertiaDiagonal=[x * 1e-3 for x in inertia],
                             jointDamping=0.0)
            c.setCollisionFilterGroupMask(r, link, 0, 0)
            c.changeVisualShape(r, link, rgbaColor=(0.85, 0.55, 0.2, 0.0))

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
            # the base's contacts: those the refresh read with the feet's, if it did
            touching = lowest - self._ground < self._contact_margin and (
                self._base_contact if self._contacts_sensed else
                bool(self._contacts(self.robot, -1, -1, physicsClientId=self._cid)))
            if touching or tilt > self._fall_tilt:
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
