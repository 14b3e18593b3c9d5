"""What the legged robot senses of its feet (``plant.params.sensing``): contact with
hysteresis and a debounce, the stance the body perceptions are fitted over, the plane
they are measured against, and the ground velocity from the support feet (odometry).

Contact. A foot counts as down once its load (the normal forces of Bullet's contact
points on it) exceeds ``contact_on``, and as lifted only after its load has stayed below
``contact_off`` for ``contact_release`` s. With ``stance: sensed`` the pose
(:mod:`hpct.backends.legged.pose`) is fitted over the feet that are down.

Odometry. Feet fixed on the ground move in the body frame by -(v + w x r): the body's
velocity ``v`` and yaw rate ``w`` are fitted to the support feet's velocities (from the
joint rates through each leg's foot jacobian), weighted equally or by load, then
low-pass filtered (``odometry_filter``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator


class SensingParams(BaseModel):
    """``plant.params.sensing``."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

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
        "(and body.height with height: feet): through the feet that are down (three or "
        "more, else every attached foot), or through every attached foot where it is down "
        "or was last down (footholds: it does not jump when a foot lifts)",
    )
    foothold_blend: float | None = Field(
        None, gt=0, le=10.0, description="plane: footholds: a foot that touches down moves "
        "into the plane from where it was last down to where it now stands over this "
        "long, s (so a landing higher or lower moves the plane over that time, not in "
        "one tick); unset: at once",
    )
    height: Literal["ground", "feet"] = Field(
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

    @model_validator(mode="after")
    def _hysteresis(self) -> SensingParams:
        if self.contact_off >= self.contact_on:
            raise ValueError("contact_off must be below contact_on")
        return self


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



class Sensing:
    """The legged plant's foot sensing, run from its refresh (a part of
    :class:`hpct.backends.legged.plant.LeggedPlant`, which sets the attributes used).
    It reads the tick's feet (``_feet``: x, y, z per leg) and foot jacobians
    (``_jacobians()``: (legs, 3, joints per leg)) that the refresh computed once for the
    pose, these signals and the jacobian callback."""

    _sensing: SensingParams
    _legs: int
    kin: Any
    contact: list[bool]
    load: list[float]
    _loaded_at: list[float]
    _ground_vel: list[float]
    _odometry_time: float | None
    _want_excess: bool
    _sense: bool
    time: float
    present: np.ndarray
    robot: int
    _cid: int
    _contacts: Callable[..., Any]  # pybullet.getContactPoints
    _foot_leg: Callable[[int], int | None]  # the body's
    _link_leg: list[int | None]  # the leg of Bullet link i - 1 (the base is -1)
    _base_contact: bool
    _feet: list[float]
    _jac: list[float] | None  # the tick's foot jacobians, flat (None: not computed yet)
    _jac_array: np.ndarray | None
    _jpl: int
    _list: list[float]

    def _map_links(self, links: int) -> None:
        """The leg of each of the robot's ``links`` Bullet links and the base, looked up
        by index as the contact points are bucketed."""
        # the base (-1) is no foot, whatever a body's foot rule would make of its index
        self._link_leg = [None, *(self._foot_leg(link) for link in range(links))]

    def _jacobians(self) -> np.ndarray:
        """Every leg's foot jacobian at the refreshed joint angles, (legs, 3, joints per
        leg): made once per refresh, shared by the odometry and :meth:`jacobian`."""
        if self._jac_array is None:
            if self._jac is None:  # the refresh computed the feet only
                self._jac = self.kin.legs_at(self._list[6:6 + self._jpl * self._legs])[1]
            self._jac_array = np.array(self._jac).reshape(self._legs, 3, self._jpl)
        return self._jac_array

    def _sense_contacts(self) -> None:
        """Foot loads from Bullet's contact points (one call for every link of the robot,
        bucketed by foot); whether the base touches anything (for the fall check);
        contact with hysteresis; the support set of the body perceptions when stance is
        sensed."""
        load = [0.0] * self._legs
        link_leg, base = self._link_leg, False
        for pt in self._contacts(self.robot, physicsClientId=self._cid):
            leg = link_leg[pt[3] + 1]
            if leg is not None:
                load[leg] += pt[9]
            elif pt[3] == -1:
                base = True
        self._base_contact = base
        s, now = self._sensing, self.time
        for i, f in enumerate(load):
            if f > s.contact_on:
                self.contact[i] = True
            if f >= s.contact_off:
                self._loaded_at[i] = now
            elif self.contact[i] and now - self._loaded_at[i] >= s.contact_release - 1e-9:
                self.contact[i] = False
        self.load = load
        if self._sense:
            support = tuple(i for i in self.kin.legs if self.contact[i])
            if support != self.kin.support:
                self.kin.set_support(support)

    def _stepping_signals(self, rates: Sequence[float]) -> list[float]:
        """GROUND odometry, foot positions, contacts, loads, load excess and attached, in
        layout order, from the tick's feet and foot jacobians."""
        kin, feet, load = self.kin, self._feet, self.load
        by_load = self._sensing.odometry_weights == "load" and sum(
            load[leg] for leg in kin.support) > 1e-9
        # every leg's foot velocity in the body frame (x, y) from its joint rates: one
        # batched product (the same floats as each leg's block times its rates)
        jac = self._jacobians()
        v = np.matmul(jac[:, :2], np.array(rates).reshape(len(jac), -1, 1)).ravel().tolist()
        moving = [(load[leg] if by_load else 1.0, feet[3 * leg], feet[3 * leg + 1],
                   v[2 * leg], v[2 * leg + 1]) for leg in sorted(kin.support)]
        sx = sy = svx = svy = sw = 0.0
        for k, x, y, vx, vy in moving:
            sx, sy, svx, svy = sx + k * x, sy + k * y, svx + k * vx, svy + k * vy
            sw += k
        xm, ym, vxm, vym = sx / sw, sy / sw, svx / sw, svy / sw
        # feet fixed on the ground move in the body frame by -(v + w x r): fit v and w
        num = den = 0.0
        for k, x, y, vx, vy in moving:
            dx, dy = x - xm, y - ym
            num += k * (dx * (vy - vym) - dy * (vx - vxm))
            den += k * (dx * dx + dy * dy)
        w = -num / den if den > 1e-12 else 0.0
        raw = (-vxm + w * ym, -vym - w * xm, w)
        last, self._odometry_time = self._odometry_time, self.time
        tau = self._sensing.odometry_filter
        if last is None or tau <= 0:
            self._ground_vel = list(raw)
        else:
            a = min(1.0, (self.time - last) / tau)
            self._ground_vel = [g + a * (x - g) for g, x in zip(self._ground_vel, raw,
                                                                 strict=True)]
        n = self._legs
        excess = [0.0] * n
        if self._want_excess:
            down = [leg for leg in kin.legs if self.contact[leg]]
            if len(down) >= 4:
                xy = np.array([[feet[3 * leg], feet[3 * leg + 1]] for leg in down])
                part = load_excess(xy, np.array([load[leg] for leg in down]))
                for leg, e in zip(down, part.tolist(), strict=True):
                    excess[leg] = e
        return [*self._ground_vel, *feet, *map(float, self.contact), *load,
                *excess, *map(float, self.present.tolist())]
