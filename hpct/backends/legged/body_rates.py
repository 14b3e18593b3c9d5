"""Joint rates that move a legged robot's body over feet that stay where they are: the
rows of a linkage's ``velocity_rows`` (resolved rate).

A foot fixed on the ground moves in the body frame by ``-(v + w x r)`` when the body moves
at ``v`` and turns at ``w`` (the odometry of :mod:`hpct.backends.legged.sensing` fits ``v``
and the yaw part of ``w`` to exactly that). For a unit rate of one perception (its twist:
``TWISTS``), each leg's foot velocity is known, and the leg's joint rates that produce it
are its foot jacobian's damped inverse applied to it, ``J^T (J J^T + d^2 I)^-1 u``
(damped least squares; with ``d`` 0 and three joints, ``J^-1 u``). The damping ``d`` (m)
keeps the rates bounded where a leg nears a singular pose (stretched, or folded over its
hip). Rotations are about the body's
origin, the point whose velocity ``body.ground_vx`` and ``ground_vy`` report.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from hpct.backends.base import PlantError

# the body's motion each perception measures, as a unit twist (vx, vy, vz, wx, wy, wz) in
# the body frame: the odometry's velocities, the pose's coordinates over the feet
# (hpct.backends.legged.interface; pitch is nose down, roll left side up)
TWISTS = {
    "body.ground_vx": (1, 0, 0, 0, 0, 0), "body.surge": (1, 0, 0, 0, 0, 0),
    "body.ground_vy": (0, 1, 0, 0, 0, 0), "body.sway": (0, 1, 0, 0, 0, 0),
    "body.height": (0, 0, 1, 0, 0, 0),
    "body.roll": (0, 0, 0, 1, 0, 0),
    "body.pitch": (0, 0, 0, 0, 1, 0),
    "body.ground_yaw_rate": (0, 0, 0, 0, 0, 1), "body.yaw": (0, 0, 0, 0, 0, 1),
}


def unit_foot_velocities(feet: np.ndarray, twists: np.ndarray) -> np.ndarray:
    """Each foot's velocity in the body frame, (len(twists), legs, 3), for each unit body
    twist (vx, vy, vz, wx, wy, wz) over feet fixed on the ground at ``feet`` (legs, 3):
    ``-(v + w x r)``."""
    v, w = twists[:, None, :3], twists[:, None, 3:]
    return -(v + np.cross(w, feet[None, :, :]))


def resolved_rates(jac: np.ndarray, velocities: np.ndarray, damping: float) -> np.ndarray:
    """Joint rates (rows, legs, joints per leg) giving each leg's foot ``velocities``
    (rows, legs, 3) through its jacobian ``jac`` (legs, 3, joints per leg), by damped
    least squares with ``damping`` (m)."""
    gram = np.matmul(jac, jac.transpose(0, 2, 1)) + damping * damping * np.eye(3)
    # solve per leg for every row at once: (legs, 3, rows)
    x = np.linalg.solve(gram, velocities.transpose(1, 2, 0))
    return np.matmul(jac.transpose(0, 2, 1), x).transpose(2, 0, 1)


class BodyRates:
    """:meth:`body_rates` of :class:`hpct.backends.legged.plant.LeggedPlant` (a part of
    it, which sets the attributes used)."""

    body: Any
    kin: Any
    _fresh: bool
    _want_stepping: bool
    _feet: list[float]
    _list: list[float]
    _jpl: int
    _legs: int
    _rates_plans: dict[tuple[tuple[str, ...], tuple[str, ...]], Any]

    _refresh: Callable[[], None]  # the plant's
    _jacobians: Callable[[], np.ndarray]  # the plant's sensing

    def body_rates(self, perceptions: Sequence[str], wrt: Sequence[str],
                   damping: float) -> np.ndarray:
        """(len(perceptions), len(wrt)): the rate of each joint of ``wrt`` that moves the
        body at a unit rate of each perception (``body.ground_vx``, ``ground_vy`` in m/s,
        ``ground_yaw_rate`` in rad/s) with every foot fixed where it is, at the current
        joint angles (the module docstring has the construction)."""
        if not self._fresh:
            self._refresh()
        key = (tuple(perceptions), tuple(wrt))
        plan = self._rates_plans.get(key)
        if plan is None:
            plan = self._rates_plans[key] = self._rates_plan(*key)
        twists, cols = plan
        q = self._list[6:6 + self._jpl * self._legs]
        feet = self._feet if self._want_stepping else self.kin.legs_at(q, False)[0]
        velocities = unit_foot_velocities(np.reshape(feet, (self._legs, 3)), twists)
        rates = resolved_rates(self._jacobians(), velocities, damping)
        return rates.reshape(len(twists), -1)[:, cols]

    def _rates_plan(self, perceptions: tuple[str, ...], wrt: tuple[str, ...]
                    ) -> tuple[np.ndarray, np.ndarray]:
        """The unit twist of each perception, and the flat (leg, joint) index of each joint
        of ``wrt``."""
        unknown = [p for p in perceptions if p not in TWISTS]
        if unknown:
            raise PlantError(f"body_rates: {unknown[0]!r} is not one of {', '.join(TWISTS)}")
        return np.array([TWISTS[p] for p in perceptions], dtype=float), np.array(
            [self.body.joints.index(w) for w in wrt], dtype=int)
